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

std::vector<std::string> device_kinds(const std::vector<DeviceChoice>& devices) {
    std::vector<std::string> kinds;
    std::vector<DeviceInfo> listed = list_devices();
    for (const DeviceChoice& c : devices) {
        std::string kind = c.backend + ":" + std::to_string(c.index);
        for (const DeviceInfo& d : listed)
            if (backend_name(d.backend) == c.backend && d.index == c.index) kind = c.backend + " " + d.name + " (" + d.driver + ")";
        kinds.push_back(kind);
    }
    return kinds;
}

CheckpointKey render_checkpoint_key(const RenderCommand& cmd, const Scene& scene, const RenderSettings& settings,
                                    const std::vector<std::string>& kinds) {
    std::string defines;
    for (const auto& d : cmd.defines) defines += (defines.empty() ? "" : " ") + d;
    return checkpoint_key(scene, settings, kinds, {{"--camera", cmd.camera}, {"-D", defines}});
}

Checkpoint read_resumed_checkpoint(const std::string& path, const CheckpointKey& key) {
    Checkpoint c = read_checkpoint(path);
    std::string differs = c.key.difference(key);
    if (!differs.empty()) throw InputError(path, 0, "the checkpoint is of another render: " + differs);
    return c;
}

std::map<std::string, std::string> unit_render_meta(const RenderCommand& cmd, const std::string& algorithm, const Progress& p, uint64_t units,
                                                    double seconds, uint32_t seed, const std::string& devices) {
    return {{"caustic.algorithm", algorithm},
            {"caustic.spp", std::to_string(p.spp)},
            {"caustic.passes", std::to_string(p.passes)},
            {"caustic.units", std::to_string(units)},
            {"caustic.seconds", std::to_string(seconds)},
            {"caustic.seed", std::to_string(seed)},
            {"caustic.command_line", cmd.command_line},
            {"caustic.version", std::string(CAUSTIC_VERSION) + " (" + CAUSTIC_COMMIT + ")"},
            {"caustic.device", devices}};
}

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
    CheckpointKey key;
    if (!cmd.checkpoint.empty() || !cmd.resume.empty()) key = render_checkpoint_key(cmd, scene, settings, device_kinds(devices));
    Checkpoint resumed;
    if (!cmd.resume.empty()) {
        resumed = read_resumed_checkpoint(cmd.resume, key);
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
        write_claimed_outputs(claimed, img, unit_render_meta(cmd, name, p, render.units_done(), seconds, settings.seed, cmd.devices),
                              cmd.exposure, again, failed);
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

    UnitRenderEnd end;
    end.name = name;
    end.progress = render.progress();
    end.plan = render.plan();
    end.units_done = render.units_done();
    end.elapsed = elapsed;
    end.timed = timed;
    end.interrupted = interrupted;
    end.reports = render.reports();
    end.written_at = written_at;
    end.resumed_units = options.resume ? resumed.units.size() : 0;
    end.resumed_chains = options.resume ? resumed.chains.size() : 0;
    end.where = "on " + std::to_string(end.reports.size()) + " devices";
    auto write_last = [&](std::vector<std::string>& failed, std::vector<std::string>& last_checkpoint_failed) {
        write_outputs(elapsed, false, failed);
        if (!cmd.checkpoint.empty()) write_checkpoint_now();  // the render's last state, whole
        last_checkpoint_failed = checkpoint_failed;
        end.discarded = render.discarded();  // of the last image
        end.saturated = render.saturated();
    };
    return finish_unit_render(cmd, pr, end, stats_file, write_last);
}

}  // namespace caustic
