// render_command.cpp - `caustic render`: load, set up, iterate under a time budget with a
// progress line, write every output atomically, print the summary.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <utility>
#include <vector>
#include <sstream>

#include "caustic_version.h"
#include "commands.h"
#include "render_report.h"
#include "mpi/mpi_render.h"
#include "common/process_memory.h"
#include "render/error_log.h"
#include "render/image_io.h"
#include "render/session.h"
#include "common/input_error.h"
#include "common/output_file.h"

namespace caustic {
namespace {

std::atomic<bool> g_interrupted{false};
void on_sigint(int) { g_interrupted = true; }

}  // namespace

void check_render_counts(const RenderCommand& cmd, RenderSettings& settings) {
    if (cmd.write_every < 0) throw InputError("--write-every", 0, "the pass interval must not be negative");
    // a unit's pass is one launch a chunk of pixels: more than 256 samples a pixel would make launches the stop cannot cut short
    if (cmd.unit_samples < 0 || cmd.unit_samples > 256)
        throw InputError("--unit-samples", 0, "the samples a unit are 1 to 256 (0: from the film's size)");
    settings.unit_samples = (uint32_t)cmd.unit_samples;
}

void check_unit_render(const RenderCommand& cmd, const RenderSettings& settings, const char* by) {
    if (!cmd.checkpoint.empty() || !cmd.resume.empty()) {
        if (!(cmd.checkpoint_every > 0)) throw InputError("--checkpoint-every", 0, "the interval must be a positive number of seconds");
    }
    auto refuse = [&](bool given, const char* option) {
        if (given) throw InputError(by, 0, std::string(option) + " goes with a render on one device without units: leave " + by + " out to use it");
    };
    refuse(!cmd.device.empty() && !cmd.devices.empty(), "--device");
    refuse(!cmd.debug_view.empty(), "--debug-view");
    refuse(!cmd.reference.empty(), "--reference");
    refuse(cmd.stage_times, "--stage-times");
    if (cmd.write_every > 0 && settings.algo().spreads_as_chains)
        throw InputError(by, 0, "--write-every: " + settings.algo().name +
                                    "'s chains (one a device) are merged at their end only: leave --write-every out");
}

std::vector<OutputFile> claim_outputs(const std::vector<std::string>& outputs) {
    // every file written, claimed before any device work: a place that cannot be written is bad input
    std::vector<OutputFile> claimed;
    for (size_t i = 0; i < outputs.size(); ++i) {
        for (size_t j = 0; j < i; ++j)
            if (std::filesystem::absolute(outputs[i]).lexically_normal() == std::filesystem::absolute(outputs[j]).lexically_normal())
                throw InputError(outputs[i], 0, "given twice as an output");
        claimed.emplace_back(outputs[i]);
    }
    return claimed;
}

int run_render(const RenderCommand& cmd) {
    if (cmd.mpi) return run_mpi_render(cmd);
    PreparedRender pr = prepare_render(cmd);
    // voronoi: every photon's cell, by a two-photon estimate with the cone filter (the thesis's
    // picture of a map); the other views come from the integrator after the render
    const bool voronoi = cmd.debug_view == "voronoi";
    if (voronoi) {
        const AlgorithmInfo* a = &pr.settings.algo();
        auto searches = [](const AlgorithmInfo& x) { return x.param("k") != nullptr; };
        if (!a || !searches(*a))
            throw InputError("--debug-view", 0, "voronoi needs a photon map algorithm (" + algorithm_names(searches) + "), not " + a->name);
        pr.settings.params["k"] = "2";
        pr.settings.params["knn_max_k"] = "2";
        pr.settings.params["filter"] = "cone";
    }
    Scene& scene = pr.scene;
    RenderSettings& settings = pr.settings;
    std::vector<std::string>& outputs = pr.outputs;
    check_render_counts(cmd, settings);
    std::vector<DeviceChoice> devices;
    if (!cmd.devices.empty() || !cmd.checkpoint.empty() || !cmd.resume.empty()) {
        check_unit_render(cmd, settings, cmd.devices.empty() ? (cmd.checkpoint.empty() ? "--resume" : "--checkpoint") : "--devices");
        // a checkpoint is a render in units: on --devices, or on the one device of --device
        devices = cmd.devices.empty() ? std::vector<DeviceChoice>{resolve_device_choice(cmd.backend, cmd.device)}
                                      : parse_device_list(cmd.backend, cmd.devices);
    }
    std::vector<OutputFile> claimed = claim_outputs(outputs);
    OutputFile stats_file;
    if (!cmd.stats_json.empty()) stats_file = OutputFile(cmd.stats_json);
    if (!devices.empty()) return render_on_devices(cmd, pr, devices, claimed, stats_file, g_interrupted, on_sigint);
    std::unique_ptr<ErrorLog> error_log;
    if (!cmd.reference.empty()) {
        Image ref = read_image(cmd.reference);
        check_reference_size(ref, cmd.reference, settings.width, settings.height);
        error_log = std::make_unique<ErrorLog>(ref, cmd.error_log);
    }
    // --quiet silences the progress line only; --no-warnings the warnings
    if (!cmd.no_warnings)
        for (const auto& w : scene.warnings) std::cerr << w << "\n";

    SessionOptions so;
    so.backend = cmd.backend;
    so.device = cmd.device;
    so.cache_dir = resolve_cache_dir(cmd.kernel_cache);
    ProgressLine progress(cmd.quiet);
    RenderSession session(scene, settings, so);
    const DeviceInfo& dev = session.device().info();
    // Ctrl-C from here on (kernel compilation included) ends the render and writes what is there
    g_interrupted = false;
    auto old_handler = std::signal(SIGINT, on_sigint);
    session.programs().set_compile_notice(
        [&] { progress.message("compiling kernels for " + std::string(backend_name(dev.backend)) + " / " + dev.name + " ..."); });
    session.prepare();

    Integrator& integ = session.integrator();
    int debug_index = 0;
    if (!cmd.debug_view.empty() && !voronoi) {
        std::vector<std::string> views = integ.debug_views();
        auto it = std::find(views.begin(), views.end(), cmd.debug_view);
        if (it == views.end() || it == views.begin()) {
            std::string list;
            for (size_t i = 1; i < views.size(); ++i) list += (list.empty() ? "" : ", ") + views[i];
            throw InputError("--debug-view", 0, "'" + cmd.debug_view + "' is not a view of " + integ.name() +
                                                    (list.empty() ? " (it has none but voronoi for photon maps)" : " (" + list + ", or voronoi)"));
        }
        debug_index = (int)(it - views.begin());
    }
    // the outputs with what has accumulated (each written beside, then renamed over the old one;
    // `again`: claimed anew for a later write); the error of any that cannot be written
    auto write_outputs = [&](double seconds, bool again, std::vector<std::string>& failed) {
        Progress p = integ.progress();
        Image img = debug_index ? integ.debug_view(debug_index) : integ.image();
        std::map<std::string, std::string> meta = {
            {"caustic.algorithm", integ.name()},      {"caustic.spp", std::to_string(p.spp)},
            {"caustic.passes", std::to_string(p.passes)}, {"caustic.photons", std::to_string(p.photons)},
            {"caustic.seconds", std::to_string(seconds)}, {"caustic.seed", std::to_string(settings.seed)},
            {"caustic.command_line", cmd.command_line},
            {"caustic.version", std::string(CAUSTIC_VERSION) + " (" + CAUSTIC_COMMIT + ")"},
            {"caustic.device", std::string(backend_name(dev.backend)) + ": " + dev.name}};
        write_claimed_outputs(claimed, img, meta, cmd.exposure, again, failed);
    };
    std::vector<uint64_t> written_at;  // the passes after which --write-every wrote
    uint64_t next_write = cmd.write_every > 0 ? (uint64_t)cmd.write_every : ~0ull;
    auto t0 = std::chrono::steady_clock::now();
    auto deadline = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(cmd.time_limit));
    if (cmd.time_limit > 0) session.set_deadline(deadline);
    // From here no launch is enqueued once the time is up or Ctrl-C came (launch_window.h): the
    // one asked for throws LaunchCancelled, and at most two launches are in flight, so the render
    // ends within a launch of the stop.
    LaunchWindow& window = session.device().launches();
    window.reset_stats();
    const bool timed = cmd.time_limit > 0;
    // the render's clock leaves out the time the error log spends on its errors, and so does the stop
    auto excluded = [&] { return std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                              std::chrono::duration<double>(error_log ? error_log->excluded_seconds() : 0.0)); };
    window.set_stop([&] { return g_interrupted.load() || (timed && std::chrono::steady_clock::now() >= deadline + excluded()); });
    double elapsed = 0;
    // --stage-times: each stage's seconds (its enqueue and device time, a wait after every step),
    // the stages in the order they first ran; a step cut short by the stop counts too
    struct StageTime {
        std::string stage;
        double seconds = 0;
        uint64_t steps = 0;
    };
    std::vector<StageTime> stage_times;
    std::string stage;
    bool in_step = false;
    auto step_start = std::chrono::steady_clock::now();
    auto add_stage_time = [&] {
        in_step = false;
        session.device().finish();
        auto it = std::find_if(stage_times.begin(), stage_times.end(), [&](const StageTime& t) { return t.stage == stage; });
        if (it == stage_times.end()) it = stage_times.insert(stage_times.end(), StageTime{stage});
        it->seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - step_start).count();
        ++it->steps;
    };
    try {
        for (;;) {
            if (g_interrupted) break;
            if (cmd.stage_times) {
                stage = integ.progress().stage;
                step_start = std::chrono::steady_clock::now();
                in_step = true;
            }
            bool more = integ.iterate();
            if (cmd.stage_times) add_stage_time();
            elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            if (error_log && error_log->due(elapsed - error_log->excluded_seconds())) {
                session.device().finish();
                error_log->maybe_log(elapsed - error_log->excluded_seconds(), integ);
                elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                if (timed) session.set_deadline(deadline + excluded());  // the passes' planning too
            }
            elapsed -= error_log ? error_log->excluded_seconds() : 0.0;
            // the progress is read back from the device: only when a line is due or passes are counted
            if (progress.due()) progress.update(integ.progress(), elapsed, cmd.time_limit);
            if (more && cmd.write_every > 0 && integ.progress().passes >= next_write) {
                std::vector<std::string> failed;
                write_outputs(elapsed, true, failed);
                written_at.push_back(integ.progress().passes);
                // the render goes on; the end's write reports (and fails on) what still cannot be written
                if (!failed.empty() && !cmd.quiet) progress.message("--write-every: " + failed.front());
                while (next_write <= integ.progress().passes) next_write += (uint64_t)cmd.write_every;
            }
            if (!more) break;
            if (timed && elapsed >= cmd.time_limit) break;
        }
    } catch (const LaunchCancelled&) {
        // the stop came between two launches of a step: what the steps completed stands
        if (in_step) add_stage_time();
    }
    window.set_stop(nullptr);
    session.device().finish();
    const LaunchStats launches = window.stats();
    elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() -
              (error_log ? error_log->excluded_seconds() : 0.0);
    if (error_log) error_log->maybe_log(elapsed, integ, true);
    progress.update(integ.progress(), elapsed, cmd.time_limit, true);
    progress.done();
    std::signal(SIGINT, old_handler);

    Progress p = integ.progress();
    std::vector<std::string> failed;
    // Ctrl-C before the first sample or pass (while the kernels compiled, say): nothing to write,
    // and a user's earlier image is not replaced by an empty one
    const bool nothing = p.spp == 0 && p.passes == 0;
    if (nothing && g_interrupted) {
        if (!cmd.quiet) std::cerr << "interrupted before the first sample: no output written\n";
        return 130;
    }
    if (g_interrupted && !cmd.quiet) std::cerr << "interrupted: writing what has accumulated\n";
    if (nothing && !cmd.no_warnings)
        std::cerr << "warning: no sample or pass was complete within --time " << cmd.time_limit << " s: the image is empty\n";
    write_outputs(elapsed, false, failed);
    if (error_log) {
        try {
            error_log->finish();
        } catch (const std::exception& e) {
            failed.push_back(e.what());
        }
    }

    double rays_per_s = elapsed > 0 ? p.rays / elapsed : 0;
    std::ostringstream sum;
    sum.setf(std::ios::fixed);
    sum.precision(3);
    sum << "caustic render: " << scene.name << " " << settings.width << "x" << settings.height << ", " << integ.name()
        << ", " << p.spp << " spp" << (p.photons ? ", " + std::to_string(p.photons) + " photon paths" : std::string()) << " on "
        << backend_name(dev.backend) << " / " << dev.name << "\n"
        << "  setup (scene, BVH, upload) " << session.setup_seconds << " s (BVH " << session.gpu().bvh_build_seconds << " s, "
        << session.gpu().prims.size() << " primitives)\n"
        << "  kernel build               " << session.compile_seconds << " s (features: " << describe_features(session.gpu().features) << ")\n"
        << "  render                     " << elapsed << " s, " << p.rays << " rays, " << human_rate(rays_per_s) << "rays/s\n"
        << "  launches                   " << launches.launches << ", the longest " << launches.longest_seconds << " s, at most "
        << launches.max_in_flight << " in flight" << (timed || g_interrupted ? ", " + std::to_string(launches.after_stop) + " after the stop" : std::string())
        << "\n"
        << "  device memory              " << session.device().memory_in_use() / 1048576.0 << " MiB in buffers, at most "
        << session.device().memory_peak() / 1048576.0 << " (scene " << session.device_scene().bytes() / 1048576.0 << ")\n"
        << "  host memory                " << (process_memory_kib("VmHWM") >= 0 ? std::to_string(process_memory_kib("VmHWM") / 1024) + " MiB resident at most" : std::string("unknown")) << "\n"
        << "  discarded samples          " << integ.discarded_samples() << "\n";
    for (const auto& line : integ.summary()) sum << "  " << line << "\n";
    if (cmd.stage_times) {
        sum << "  stages (--stage-times)    ";
        const char* sep = "";
        for (const auto& t : stage_times) sum << std::exchange(sep, ",") << " " << t.stage << " " << t.seconds << " s (" << t.steps << " steps)";
        if (stage_times.empty()) sum << " none (no step ran)";
        sum << "\n";
    }
    if (!written_at.empty()) {
        sum << "  --write-every " << cmd.write_every << ": outputs also written after passes";
        for (size_t i = 0; i < written_at.size() && i < 8; ++i) sum << " " << written_at[i];
        if (written_at.size() > 8) sum << " ... " << written_at.back() << " (" << written_at.size() << " times)";
        sum << "\n";
    }
    wrote_lines(sum, outputs, failed);
    std::cout << sum.str();

    if (stats_file.claimed()) {
        std::ostringstream j;
        j << "{\n  \"scene\": \"" << json_escape(cmd.scene) << "\",\n  \"algorithm\": \"" << integ.name() << "\",\n"
          << "  \"backend\": \"" << backend_name(dev.backend) << "\",\n  \"device\": \"" << json_escape(dev.name) << "\",\n"
          << "  \"width\": " << settings.width << ",\n  \"height\": " << settings.height << ",\n"
          << "  \"spp\": " << p.spp << ",\n  \"passes\": " << p.passes << ",\n  \"photons\": " << p.photons << ",\n"
          << "  \"seed\": " << settings.seed << ",\n  \"seconds\": " << elapsed << ",\n"
          << "  \"setup_seconds\": " << session.setup_seconds << ",\n  \"compile_seconds\": " << session.compile_seconds << ",\n"
          << "  \"rays\": " << p.rays << ",\n  \"rays_per_second\": " << rays_per_s << ",\n"
          << "  \"discarded_samples\": " << integ.discarded_samples() << ",\n"
          << "  \"launches\": " << launches.launches << ",\n"
          << "  \"longest_launch_seconds\": " << launches.longest_seconds << ",\n"
          << "  \"launches_after_deadline\": " << launches.after_stop << ",\n"
          << "  \"max_in_flight\": " << launches.max_in_flight << ",\n"
          << "  \"features\": \"" << describe_features(session.gpu().features) << "\",\n"
          << "  \"interrupted\": " << (g_interrupted ? "true" : "false") << ",\n";
        if (cmd.stage_times) {
            j << "  \"stage_seconds\": {";
            const char* sep = "";
            for (const auto& t : stage_times) {
                j << sep << "\"" << json_escape(t.stage) << "\": " << t.seconds;
                sep = ", ";
            }
            j << "},\n  \"stage_steps\": {";
            sep = "";
            for (const auto& t : stage_times) {
                j << sep << "\"" << json_escape(t.stage) << "\": " << t.steps;
                sep = ", ";
            }
            j << "},\n";
        }
        end_stats_json(j, outputs, stats_file, failed);
    }
    for (const auto& f : failed) std::cerr << "caustic: error: " << f << "\n";
    if (!failed.empty()) return 1;
    return g_interrupted ? 130 : 0;
}

}  // namespace caustic
