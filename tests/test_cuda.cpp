// Backend agreement on a GPU machine: the CUDA backend renders what the OpenCL backend (PoCL,
// and NVIDIA's OpenCL where registered) renders, from the same kernel source and seed.
// Without a CUDA device these tests print SKIP: and ctest counts them as skipped.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>

#include <iostream>

#include "render/session.h"
#include "test_support.h"

using namespace caustic;

namespace {

struct Agreement { double max_mean_diff = 0, relmse = 0; };

Agreement compare(const Image& a, const Image& b) {
    Agreement r;
    double ma[3] = {0, 0, 0}, mb[3] = {0, 0, 0}, s = 0;
    size_t n = a.rgb.size() / 3;
    for (size_t i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c) {
            ma[c] += a.rgb[3 * i + c];
            mb[c] += b.rgb[3 * i + c];
            double d = a.rgb[3 * i + c] - b.rgb[3 * i + c];
            s += d * d / ((double)b.rgb[3 * i + c] * b.rgb[3 * i + c] + 0.01);
        }
    for (int c = 0; c < 3; ++c) r.max_mean_diff = std::max(r.max_mean_diff, std::fabs(ma[c] - mb[c]) / mb[c]);
    r.relmse = s / (3.0 * n);
    return r;
}

// A render through one kernel cache for the whole process: cases that build the same program
// (the same integrator on the same scene, another structure or setting) compile it once per
// backend, where render_image without a cache compiles it for every case (one CUDA build takes
// about 20 s, and sixteen cases on three backends outlasted a device call). *seconds: its time.
Image render_cached(Device& device, const Scene& scene, const RenderSettings& rs, double* seconds) {
    static const std::string cache = test_temp_dir() + "/kernel-cache";
    auto t0 = std::chrono::steady_clock::now();
    Image img = render_image(device, scene, rs, nullptr, cache);
    *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return img;
}

// CAUSTIC_TEST_SHARD=i/n: this process takes the i-th of n runs of consecutive cases of a list
// of `count` (the GPU machine runs n processes side by side: the kernel builds are
// single-threaded and it has 16 cores; neighbours in the list share programs). Unset: every case.
bool in_shard(size_t index, size_t count) {
    const char* env = std::getenv("CAUSTIC_TEST_SHARD");
    unsigned i = 0, n = 1;
    if (!env || std::sscanf(env, "%u/%u", &i, &n) != 2 || n == 0 || i >= n) return true;
    return index * n / count == i;
}

}  // namespace

TEST_CASE("CUDA and OpenCL render the same image from the same seed", "[cuda][may-skip][cuda-render]") {
    auto cuda = cuda_devices(nullptr);
    if (cuda.empty()) {
        std::cout << "SKIP: no CUDA device here (runs on the GPU machine)\n";
        return;
    }
    std::unique_ptr<Device> cu = cuda_open(0);
    const char* scenes[] = {"cornell-spheres.xml", "glass-bunny.xml", "textures.xml", "mesh-files.xml", "textured-materials.xml",
                            "normal-maps.xml", "masks.xml", "instances.xml", "textured-lights.xml", "conductors.xml",
                            "anisotropic.xml", "envmap.xml", "plastic.xml", "roughplastic.xml", "principled.xml"};
    const int count = (int)(sizeof(scenes) / sizeof(scenes[0]));
    for (int index = 0; index < count; ++index) {
        if (!in_shard(index, count)) continue;
        const char* name = scenes[index];
        Scene s = load_scene(test_source_dir() + "/scenes/" + name);
        RenderSettings rs = render_settings("whitted").size(64).spp(64);
        Image on_cuda = render_image(*cu, s, rs);
        Image on_pocl = render_image(test_device(), s, rs);
        Agreement a = compare(on_pocl, on_cuda);
        std::cout << name << ": CUDA vs PoCL: max |mean diff| / mean = " << a.max_mean_diff << ", relMSE = " << a.relmse << "\n";
        CHECK(a.max_mean_diff < 1e-3);
        CHECK(a.relmse < 1e-3);
        for (const auto& d : opencl_devices(nullptr)) {
            if (!d.is_gpu) continue;
            auto ocl = opencl_open(d.index);
            Image on_ocl = render_image(*ocl, s, rs);
            Agreement b = compare(on_ocl, on_cuda);
            std::cout << name << ": CUDA vs OpenCL on " << d.name << ": max |mean diff| / mean = " << b.max_mean_diff
                      << ", relMSE = " << b.relmse << "\n";
            CHECK(b.max_mean_diff < 1e-3);
            CHECK(b.relmse < 1e-3);
        }
    }
}

TEST_CASE("CUDA and OpenCL agree on the photon mappers and the light tracer", "[cuda][may-skip][cuda-photon]") {
    auto cuda = cuda_devices(nullptr);
    if (cuda.empty()) {
        std::cout << "SKIP: no CUDA device here (runs on the GPU machine)\n";
        return;
    }
    std::unique_ptr<Device> cu = cuda_open(0);
    std::vector<std::pair<std::string, std::unique_ptr<Device>>> others;
    for (const auto& d : opencl_devices(nullptr)) others.emplace_back(d.name, opencl_open(d.index));
    struct Case { const char* scene; const char* algo; const char* structure; std::map<std::string, std::string> params; };
    const std::vector<Case> cases = {Case{"cornell-spheres.xml", "pm", "grid", {}}, Case{"cornell-spheres.xml", "pm", "kdtree", {}},
                   Case{"cornell-spheres.xml", "pm", "hashgrid", {}}, Case{"cornell-box.xml", "pm_direct", "grid", {}},
                   Case{"cornell-spheres.xml", "ptracer", "", {}}, Case{"glass-bunny.xml", "ptracer", "", {}},
                   Case{"cornell-spheres.xml", "pm_accurate", "grid", {{"final_gather_rays", "16"}}},
                   Case{"cornell-spheres.xml", "pm_accurate", "grid",
                        {{"final_gather_rays", "16"}, {"gather_lookup", "estimate"}, {"gather_sampling", "importance"}}},
                   Case{"cornell-box.xml", "fg1", "", {{"final_gather_rays", "16"}, {"gather_sampling", "stratified"}}},
                   Case{"cornell-spheres.xml", "ppm", "grid", {}}, Case{"cornell-spheres.xml", "ppm", "kdtree", {}},
                   Case{"cornell-spheres.xml", "ppm", "hashgrid", {{"photon_end", "reshoot"}}},
                   Case{"cornell-spheres.xml", "sppm", "grid", {}}, Case{"glass-bunny.xml", "sppm", "hashgrid", {}},
                   Case{"cornell-spheres.xml", "sppm", "brute_hitpoints", {}}, Case{"cornell-spheres.xml", "pppm", "grid", {}},
                   // Beckmann and anisotropic microfacets, sampled and evaluated
                   Case{"anisotropic.xml", "ptracer", "", {}}, Case{"anisotropic.xml", "sppm", "grid", {}},
                   // an environment map's photons, and plastic's coat at the photons and the final gather
                   Case{"envmap.xml", "sppm", "grid", {}}, Case{"plastic.xml", "pm_accurate", "grid", {{"final_gather_rays", "16"}}},
                   Case{"plastic.xml", "ptracer", "", {}},
                   // roughplastic's tabulated coat; the pm family's sampled rough lobes, light sampling
                   // there, and the final gather's choice between a diffuse part and the lobes
                   Case{"roughplastic.xml", "pm", "grid", {}}, Case{"roughplastic.xml", "ptracer", "", {}},
                   Case{"cornell-rough.xml", "pm_accurate", "grid", {{"final_gather_rays", "16"}}},
                   Case{"principled.xml", "sppm", "grid", {}}, Case{"principled.xml", "ptracer", "", {}},
                   // ppm's appended eye samples; photons stored where absorbed, under the capped roulette
                   Case{"cornell-rough.xml", "ppm", "grid", {{"eye_samples", "4"}}},
                   Case{"principled.xml", "sppm", "grid", {{"store", "absorbed"}}}};
    for (size_t index = 0; index < cases.size(); ++index) {
        if (!in_shard(index, cases.size())) continue;
        const Case& c = cases[index];
        Scene s = load_scene(test_source_dir() + "/scenes/" + c.scene);
        RenderSettings rs = render_settings(c.algo).size(64).spp(16);
        if (std::string(c.algo) != "ptracer" && std::string(c.algo) != "fg1") {
            rs.photons = 100000;
            rs.params["structure"] = c.structure;
        }
        for (const auto& kv : c.params) rs.params[kv.first] = kv.second;
        double cuda_s = 0, other_s = 0;
        Image on_cuda = render_cached(*cu, s, rs, &cuda_s);
        for (auto& o : others) {
            Image on_ocl = render_cached(*o.second, s, rs, &other_s);
            Agreement a = compare(on_ocl, on_cuda);
            std::string extra;
            for (const auto& kv : c.params) extra += " " + kv.first + "=" + kv.second;
            // flushed: a device call that runs out of time still returns the cases done
            std::cout << c.scene << " " << c.algo << " " << c.structure << extra << ": CUDA vs OpenCL on " << o.first
                      << ": max |mean diff| / mean = " << a.max_mean_diff << ", relMSE = " << a.relmse << " (" << cuda_s
                      << " s, " << other_s << " s)" << std::endl;
            CHECK(a.max_mean_diff < 1e-3);
            CHECK(a.relmse < 1e-3);
        }
    }
}

TEST_CASE("ppm on the GPU: 5e9 photons into one hit point keep tau = N f within 1e-6", "[cuda][may-skip][cuda-ppm]") {
    auto cuda = cuda_devices(nullptr);
    if (cuda.empty()) {
        std::cout << "SKIP: no CUDA device here (runs on the GPU machine)\n";
        return;
    }
    std::unique_ptr<Device> cu = cuda_open(0);
    for (bool aggregate : {true, false}) {
        OnePointResult r = ppm_one_hit_point(*cu, 5000000000ull, 1u << 26, aggregate);
        double p = 1.0 / 6.0, sigma = std::sqrt(p * (1 - p) / r.emitted);
        std::cout << "one hit point, aggregate " << (aggregate ? "on" : "off") << ": " << r.emitted << " photons, " << r.deposits
                  << " deposits, |tau / (N f) - 1| = " << r.tau_error << ", " << r.seconds << " s\n";
        CHECK(r.emitted >= 5e9);
        CHECK(r.tau_error < 1e-6);
        CHECK(std::fabs(r.deposits / r.emitted - p) < 5 * sigma);
    }
}
