// bench_command.cpp - `caustic bench rays SCENE`: trace-only throughput of coherent camera rays
// (tinybvh's speedtest order: the samples of 4x4-pixel tiles adjacent in memory) and of
// incoherent cosine-distributed bounce rays, per backend and device; and whole 1-spp Whitted
// frames. Timings exclude kernel compilation, ray generation and uploads.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>

#include "commands.h"
#include "render/session.h"
#include "common/input_error.h"
#include "common/output_file.h"

namespace caustic {
namespace {

double seconds_per_call(Device& dev, const std::function<void()>& fn, int repeats) {
    dev.finish();
    auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < repeats; ++i) fn();
    dev.finish();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / repeats;
}

struct Row {
    std::string backend, device;
    double primary = 0, diffuse = 0, hit_primary = 0, hit_diffuse = 0, frame_ms = 0, frame_rays = 0;
};

double hit_fraction(Device& dev, Buffer& hits, size_t n) {
    std::vector<Hit> h(n);
    dev.download(hits, h.data(), n * sizeof(Hit));
    size_t k = 0;
    for (const auto& x : h) k += x.prim >= 0;
    return n ? (double)k / n : 0;
}

Row bench_device(Device& dev, const Scene& scene, const BenchCommand& cmd, const std::string& cache_dir) {
    RenderSettings s;
    s.width = cmd.width;
    s.height = cmd.height;
    s.spp = 1u << 30;
    s.max_depth = 8;
    s.max_samples_per_launch = 1;  // one sample per pixel per launch: a launch is a frame
    RenderSession session(dev, scene, s, cache_dir);
    session.programs().set_compile_notice(
        [&] { std::fprintf(stderr, "compiling kernels for %s / %s ...\n", backend_name(dev.info().backend), dev.info().name.c_str()); });
    session.prepare();
    Program& prog = session.programs().get(session.defines(), kBenchRaysProgram);
    auto gen = prog.kernel("generate_camera_rays");
    auto trace = prog.kernel("trace_rays");
    auto bounce = prog.kernel("generate_diffuse_rays");
    size_t n = (size_t)cmd.width * cmd.height * cmd.spp;
    auto rays = dev.alloc(n * sizeof(RayRecord));
    auto hits = dev.alloc(n * sizeof(Hit));
    DeviceScene& ds = session.device_scene();
    gen->set_buffer(0, ds.info());
    gen->set_buffer(1, *rays);
    gen->set_u32(2, (uint32_t)cmd.spp);
    gen->set_u32(3, 0u);
    gen->launch(n);
    trace->set_buffer(0, ds.nodes());
    trace->set_buffer(1, ds.prims());
    trace->set_buffer(2, ds.instances());
    trace->set_buffer(3, *rays);
    trace->set_buffer(4, *hits);
    trace->set_u32(5, (uint32_t)n);
    trace->launch(n);  // warm-up
    Row row;
    row.backend = backend_name(dev.info().backend);
    row.device = dev.info().name;
    double t = seconds_per_call(dev, [&] { trace->launch(n); }, cmd.repeats);
    row.primary = n / t;
    row.hit_primary = hit_fraction(dev, *hits, n);
    int a = ds.bind(*bounce);
    bounce->set_buffer(a, *rays);
    bounce->set_buffer(a + 1, *hits);
    bounce->set_u32(a + 2, (uint32_t)n);
    bounce->set_u32(a + 3, 7u);
    bounce->set_u32(a + 4, 0u);
    bounce->launch(n);
    trace->launch(n);  // warm-up
    t = seconds_per_call(dev, [&] { trace->launch(n); }, cmd.repeats);
    row.diffuse = n / t;
    row.hit_diffuse = hit_fraction(dev, *hits, n);
    rays.reset();
    hits.reset();
    Integrator& w = session.integrator();
    w.iterate();  // warm-up
    uint64_t r0 = w.progress().rays;
    t = seconds_per_call(dev, [&] { w.iterate(); }, cmd.repeats);
    row.frame_ms = t * 1e3;
    row.frame_rays = (double)(w.progress().rays - r0) / cmd.repeats;
    return row;
}

}  // namespace

int run_bench(const BenchCommand& cmd) {
    if (cmd.width <= 0 || cmd.height <= 0 || cmd.spp <= 0 || cmd.repeats <= 0)
        throw InputError("bench", 0, "width, height, spp and repeats must be positive");
    if ((double)cmd.width * cmd.height * cmd.spp > 2.0e8)
        throw InputError("bench", 0, "at most 2e8 rays per launch (width x height x spp)");
    OutputFile csv_file;
    if (!cmd.csv.empty()) csv_file = OutputFile(cmd.csv);  // claimed before any work
    Scene scene = load_scene(cmd.scene, parse_defines(cmd.defines));
    if (!cmd.camera.empty()) apply_camera_override(scene, cmd.camera);
    std::string cache = resolve_cache_dir(cmd.kernel_cache);
    std::vector<DeviceInfo> devices;
    // --backend all (the default) takes every device; --device one of them (its name sets the backend)
    DeviceChoice choice = parse_device_choice(cmd.backend == "all" ? "auto" : cmd.backend, cmd.device);
    for (const auto& d : list_devices(nullptr)) {
        if (choice.backend != "all" && choice.backend != "auto" && choice.backend != backend_name(d.backend)) continue;
        if (choice.index >= 0 && d.index != choice.index) continue;
        devices.push_back(d);
    }
    if (devices.empty()) throw DeviceError("no device matches --backend " + cmd.backend + (cmd.device.empty() ? "" : " --device " + cmd.device));
    size_t tris = scene.triangle_count();
    std::vector<Row> rows;
    for (const auto& d : devices) {
        auto dev = d.backend == BackendKind::CUDA ? cuda_open(d.index) : opencl_open(d.index);
        rows.push_back(bench_device(*dev, scene, cmd, cache));
    }
    // the frame column: a frame of the default algorithm (what RenderSettings renders unset)
    const std::string frame_algo = default_algorithm().name;
    printf("bench rays: %s, %zu triangles, %dx%d x %d spp = %zu rays per launch, mean of %d launches\n",
           cmd.scene.c_str(), tris, cmd.width, cmd.height, cmd.spp,
           (size_t)cmd.width * cmd.height * cmd.spp, cmd.repeats);
    printf("%-7s %-40s %16s %7s %16s %7s %17s %16s\n", "backend", "device", "primary Mrays/s", "hit", "diffuse Mrays/s", "hit",
           (frame_algo + " frame ms").c_str(), "frame Mrays/s");
    for (const auto& r : rows)
        printf("%-7s %-40.40s %16.1f %6.1f%% %16.1f %6.1f%% %17.2f %16.1f\n", r.backend.c_str(), r.device.c_str(),
               r.primary / 1e6, r.hit_primary * 100, r.diffuse / 1e6, r.hit_diffuse * 100, r.frame_ms,
               r.frame_rays / (r.frame_ms * 1e-3) / 1e6);
    if (csv_file.claimed()) {
        std::ostringstream out;
        out << "backend,device,width,height,spp,triangles,primary_rays_per_s,primary_hit_fraction,diffuse_rays_per_s,"
               "diffuse_hit_fraction," << frame_algo << "_frame_ms," << frame_algo << "_rays_per_frame\n";
        for (const auto& r : rows)
            out << r.backend << ",\"" << r.device << "\"," << cmd.width << "," << cmd.height << "," << cmd.spp << "," << tris
                << "," << r.primary << "," << r.hit_primary << "," << r.diffuse << "," << r.hit_diffuse << "," << r.frame_ms << ","
                << r.frame_rays << "\n";
        csv_file.write_text(out.str());
    }
    return 0;
}

}  // namespace caustic
