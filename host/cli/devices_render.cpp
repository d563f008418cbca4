// devices_render.cpp - `caustic render --devices`: the render spread over devices
// (render/unit_render.h) under the same time budget, Ctrl-C, progress line, --write-every and
// outputs as a render on one device; the summary says which device rendered how many units.
#include <algorithm>
#include <csignal>
#include <map>

#include "caustic_version.h"
#include "common/input_error.h"
#include "render/checkpoint.h"
#include "render/image_io.h"
#include "render/unit_render.h"
#include "render_report.h"

namespace caustic {

int render_on_devices(const RenderCommand& cmd, PreparedRender& pr, const std::vector<DeviceChoice>& devices,
                      std::vector<OutputFile>& claimed, OutputFile& stats_file, std::atomic<bool>& interrupted, void (*handler)(int)) {
    Scene& scene = pr.scene;
    RenderSettings& settings = pr.settings;
    if (!cmd.no_warnings)
        for (const auto& w : scene.warnings) std::cerr << w << "\n";
    ProgressLine progress(cmd.quiet);
    const bool timed = cmd.time_limit > 0;
    std::chrono::steady_clock::time_point deadline{};
    UnitRenderOptions options;
    options.devices = devices;
    options.cache_dir = resolve_cache_dir(cmd.kernel_cache);
    options.stop = [&] { return interrupted.load() || (timed && std::chrono::steady_clock::now() >= deadline); };
    // tests: CAUSTIC_TEST_FAIL_DEVICE=W:N, worker W's device fails inside its N-th unit (from 0)
    if (const char* e = std::getenv("CAUSTIC_TEST_FAIL_DEVICE"); e && *e) {
        unsigned w = 0;
        unsigned long long n = 0;
        if (std::sscanf(e, "%u:%llu", &w, &n) == 2) {
            options.fail_worker = (int)w;
            options.fail_at_unit = n;
        }
    }
    // --resume: the checkpoint of this very render (its key), read before any work
    std::vector<std::string> kinds;
    {
        std::vector<DeviceInfo> listed = list_devices();
        for (const DeviceChoice& c : devices) {
            std::string kind = c.backend + ":" + std::to_string(c.index);
            for (const DeviceInfo& d : listed)
                if (backend_name(d.backend) == c.backend && d.index == c.index) kind = c.backend + " " + d.name + " (" + d.driver + ")";
            kinds.push_back(kind);
        }
    }
    CheckpointKey key;
    if (!cmd.checkpoint.empty() || !cmd.resume.empty()) {
        std::string defines;
        for (const auto& d : cmd.defines) defines += (defines.empty() ? "" : " ") + d;
        key = checkpoint_key(scene, settings, kinds, {{"--camera", cmd.camera}, {"-D", defines}});
    }
    Checkpoint resumed;
    if (!cmd.resume.empty()) {
        resumed = read_checkpoint(cmd.resume);
        std::string differs = resumed.key.difference(key);
        if (!differs.empty()) throw InputError(cmd.resume, 0, "the checkpoint is of another render: " + differs);
        options.resume = &resumed;
    }
    if (!cmd.checkpoint.empty()) OutputFile probe(cmd.checkpoint);  // a place that cannot be written is bad input now
    // the deadline is set before the stop can read it: no launch runs before start()
    deadline = std::chrono::steady_clock::time_point::max();
    UnitRender render(scene, settings, options);
    interrupted = false;
    auto old_handler = std::signal(SIGINT, handler);
    progress.message("compiling kernels on " + std::to_string(devices.size()) + " devices ...");
    render.prepare();
    auto t0 = std::chrono::steady_clock::now();
    deadline = timed ? t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(cmd.time_limit))
                     : std::chrono::steady_clock::time_point::max();
    render.start(timed, deadline);

    const std::string name = render.name();
    auto write_outputs = [&](double seconds, bool again, std::vector<std::string>& failed) {
        Progress p = render.progress();
        Image img = render.image();
        std::map<std::string, std::string> meta = {
            {"caustic.algorithm", name},
            {"caustic.spp", std::to_string(p.spp)},
            {"caustic.passes", std::to_string(p.passes)},
            {"caustic.units", std::to_string(render.units_done())},
            {"caustic.seconds", std::to_string(seconds)},
            {"caustic.seed", std::to_string(settings.seed)},
            {"caustic.command_line", cmd.command_line},
            {"caustic.version", std::string(CAUSTIC_VERSION) + " (" + CAUSTIC_COMMIT + ")"},
            {"caustic.device", cmd.devices}};
        write_claimed_outputs(claimed, img, meta, cmd.exposure, again, failed);
    };
    // --write-every K: after every K samples or passes of finished units
    std::vector<uint64_t> written_at;
    uint64_t next_write = cmd.write_every > 0 ? (uint64_t)cmd.write_every : ~0ull;
    double elapsed = 0, checkpointed = 0;
    std::vector<std::string> checkpoint_failed;
    auto write_checkpoint_now = [&] {
        Checkpoint c = render.checkpoint();
        c.key = key;
        try {
            write_checkpoint(cmd.checkpoint, c);
        } catch (const std::exception& e) {
            checkpoint_failed.push_back(e.what());
        }
    };
    while (render.wait(0.05)) {
        elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (!cmd.checkpoint.empty() && elapsed - checkpointed >= cmd.checkpoint_every) {
            write_checkpoint_now();
            checkpointed = elapsed;
        }
        progress.update(render.progress(), elapsed, cmd.time_limit);
        uint64_t work = render.progress().spp;
        if (cmd.write_every > 0 && work >= next_write) {
            std::vector<std::string> failed;
            write_outputs(elapsed, true, failed);
            written_at.push_back(work);
            if (!failed.empty() && !cmd.quiet) progress.message("--write-every: " + failed.front());
            while (next_write <= work) next_write += (uint64_t)cmd.write_every;
        }
    }
    elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    progress.update(render.progress(), elapsed, cmd.time_limit, true);
    progress.done();
    std::signal(SIGINT, old_handler);

    Progress p = render.progress();
    std::vector<WorkerReport> reports = render.reports();
    size_t failed_workers = 0;
    for (const auto& r : reports) failed_workers += !r.failure.empty();
    // units left unrendered with no stop asked for: devices failed and none was left to take them
    // (a chain whose device failed is lost by design: the others' average stands), or every device failed
    const bool chains = render.plan().mean == FixedFilm::Mean::PerWeight;
    const bool lost = failed_workers > 0 && !interrupted &&
                      (failed_workers == reports.size() || (!timed && !chains && render.units_done() < render.plan().units));
    for (const auto& r : reports) {
        if (r.failure.empty()) continue;
        std::cerr << (lost ? "error: " : "warning: ") << r.device << " failed: " << r.failure;
        if (r.given_back) std::cerr << " (" << r.given_back << (r.given_back == 1 ? " unit" : " units") << " given back to the others)";
        std::cerr << "\n";
    }
    if (lost && render.units_done() < render.plan().units && !chains)
        std::cerr << "error: " << render.plan().units - render.units_done() << " of " << render.plan().units
                  << " units were not rendered: no device was left to take them\n";
    const bool nothing = render.units_done() == 0;
    if (nothing && interrupted) {
        if (!cmd.quiet) std::cerr << "interrupted before the first unit: no output written\n";
        return 130;
    }
    if (interrupted && !cmd.quiet) std::cerr << "interrupted: writing what has accumulated\n";
    if (nothing && lost) {
        std::cerr << "caustic: error: no device is left and no unit was complete: no output written\n";
        return 1;
    }
    if (nothing && !cmd.no_warnings) std::cerr << "warning: no unit was complete: the image is empty\n";
    std::vector<std::string> failed;
    write_outputs(elapsed, false, failed);
    if (!cmd.checkpoint.empty()) write_checkpoint_now();  // the render's last state, whole
    failed.insert(failed.end(), checkpoint_failed.begin(), checkpoint_failed.end());

    std::ostringstream sum;
    sum.setf(std::ios::fixed);
    sum.precision(3);
    sum << "caustic render: " << scene.name << " " << settings.width << "x" << settings.height << ", " << name << ", " << p.spp
        << (render.plan().mean == FixedFilm::Mean::PerPixel ? " spp" : " passes") << " in " << render.units_done() << " of "
        << render.plan().units << (render.plan().mean == FixedFilm::Mean::PerWeight ? " chains of up to " : " units of ")
        << render.plan().per_unit << ", on " << reports.size() << " devices\n"
        << "  render                     " << elapsed << " s, " << p.rays << " rays, " << human_rate(elapsed > 0 ? p.rays / elapsed : 0)
        << "rays/s\n"
        << "  discarded samples          " << render.discarded() << "\n";
    for (size_t i = 0; i < reports.size(); ++i) {
        const WorkerReport& r = reports[i];
        sum << "  worker " << i << "                   " << r.device << ": " << r.units.size() << " units, kernel build "
            << r.compile_seconds << " s" << (r.failure.empty() ? "" : ", failed: " + r.failure) << "\n";
    }
    if (render.saturated())
        sum << "  warning: " << render.saturated() << " pixel sums reached the fixed-point film's limit (4.29e9) and were held there\n";
    if (!reports.empty())
        for (const auto& line : reports.front().summary) sum << "  worker 0: " << line << "\n";
    if (!written_at.empty()) {
        sum << "  --write-every " << cmd.write_every << ": outputs also written after";
        for (size_t i = 0; i < written_at.size() && i < 8; ++i) sum << " " << written_at[i];
        if (written_at.size() > 8) sum << " ... " << written_at.back() << " (" << written_at.size() << " times)";
        sum << (render.plan().mean == FixedFilm::Mean::PerPixel ? " samples\n" : " passes\n");
    }
    if (options.resume) sum << "  resumed                    " << resumed.units.size() << " units from " << cmd.resume << "\n";
    if (!cmd.checkpoint.empty() && checkpoint_failed.empty()) sum << "  checkpoint                 " << cmd.checkpoint << "\n";
    wrote_lines(sum, pr.outputs, failed);
    std::cout << sum.str();

    if (stats_file.claimed()) {
        std::ostringstream j;
        j << "{\n  \"scene\": \"" << json_escape(cmd.scene) << "\",\n  \"algorithm\": \"" << name << "\",\n"
          << "  \"width\": " << settings.width << ",\n  \"height\": " << settings.height << ",\n"
          << "  \"spp\": " << p.spp << ",\n  \"passes\": " << p.passes << ",\n"
          << "  \"units\": " << render.plan().units << ",\n  \"units_done\": " << render.units_done() << ",\n"
          << "  \"unit_samples\": " << render.plan().per_unit << ",\n"
          << "  \"seed\": " << settings.seed << ",\n  \"seconds\": " << elapsed << ",\n"
          << "  \"rays\": " << p.rays << ",\n  \"discarded_samples\": " << render.discarded() << ",\n"
          << "  \"saturated_sums\": " << render.saturated() << ",\n"
          << "  \"interrupted\": " << (interrupted ? "true" : "false") << ",\n  \"devices\": [";
        for (size_t i = 0; i < reports.size(); ++i) {
            const WorkerReport& r = reports[i];
            j << (i ? "," : "") << "\n    {\"device\": \"" << json_escape(r.device) << "\", \"compile_seconds\": " << r.compile_seconds
              << ", \"rays\": " << r.rays << ", \"failure\": \"" << json_escape(r.failure) << "\", \"units\": [";
            for (size_t k = 0; k < r.units.size(); ++k) j << (k ? ", " : "") << r.units[k];
            j << "]}";
        }
        j << "\n  ],\n  \"outputs\": [";
        for (size_t i = 0; i < pr.outputs.size(); ++i) j << (i ? ", " : "") << "\"" << json_escape(pr.outputs[i]) << "\"";
        j << "]\n}\n";
        try {
            stats_file.write_text(j.str());
        } catch (const std::exception& e) {
            failed.push_back(e.what());
        }
    }
    for (const auto& f : failed) std::cerr << "caustic: error: " << f << "\n";
    if (!failed.empty() || lost) return 1;
    return interrupted ? 130 : 0;
}

}  // namespace caustic
