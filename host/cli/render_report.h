// render_report.h - what `caustic render` shows while it runs and writes when done: the
// progress line and the pieces of its summary and --stats-json, shared by the one-device render
// (render_command.cpp), the render over several devices (devices_render.cpp) and over MPI ranks
// (host/mpi/mpi_render.cpp).
#pragma once
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>

#include <atomic>
#include <functional>
#include <vector>

#include "app/render_options.h"
#include "common/output_file.h"
#include "render/image_io.h"
#include "render/checkpoint.h"
#include "render/integrator.h"
#include "render/unit_render.h"

namespace caustic {


inline std::string human_rate(double per_s) {
    char buf[64];
    if (per_s >= 1e9) snprintf(buf, sizeof buf, "%.2f G", per_s / 1e9);
    else if (per_s >= 1e6) snprintf(buf, sizeof buf, "%.2f M", per_s / 1e6);
    else if (per_s >= 1e3) snprintf(buf, sizeof buf, "%.2f k", per_s / 1e3);
    else snprintf(buf, sizeof buf, "%.0f ", per_s);
    return buf;
}

class ProgressLine {
public:
    explicit ProgressLine(bool quiet) : quiet_(quiet), tty_(isatty(2)) {}
    void message(const std::string& m) {
        if (quiet_) return;
        std::cerr << (tty_ ? "\r\033[K" : "") << m << (tty_ ? "" : "\n") << std::flush;
    }
    // Whether a line is due: the progress is read only then (reading it waits for the device).
    bool due() const {
        return !quiet_ && std::chrono::duration<double>(std::chrono::steady_clock::now() - last_).count() >= (tty_ ? 0.2 : 5.0);
    }
    void update(const Progress& p, double elapsed, double time_limit, bool force = false) {
        if (quiet_) return;
        auto now = std::chrono::steady_clock::now();
        double since = std::chrono::duration<double>(now - last_).count();
        if (!force && since < (tty_ ? 0.2 : 5.0)) return;
        last_ = now;
        double frac = std::min(1.0, std::max(0.0, p.fraction));
        if (time_limit > 0) frac = std::max(frac, std::min(1.0, elapsed / time_limit));
        double eta = frac > 0 ? elapsed * (1.0 - frac) / frac : 0.0;
        if (time_limit > 0) eta = std::min(eta, std::max(0.0, time_limit - elapsed));
        int width = 30, fill = (int)(frac * width);
        std::ostringstream s;
        s << "[" << std::string(fill, '#') << std::string(width - fill, '.') << "] " << (int)(frac * 100) << "%  "
          << p.spp << " spp  " << (p.photons ? std::to_string(p.photons) + " photons  " : std::string())
          << (p.stage.empty() ? std::string() : p.stage + "  ") << std::fixed;
        s.precision(1);
        s << elapsed << " s, ETA " << eta << " s";
        // no rate before a tenth of a second: the first launches' rays over almost no time
        if (elapsed >= 0.1) s << "  " << human_rate(p.rays / elapsed) << "rays/s";
        std::cerr << (tty_ ? "\r\033[K" : "") << s.str() << (tty_ ? "" : "\n") << std::flush;
    }
    void done() { if (!quiet_ && tty_) std::cerr << "\n"; }
private:
    bool quiet_, tty_;
    std::chrono::steady_clock::time_point last_{};
};

inline std::string json_escape(const std::string& s) {
    std::string o;
    for (char c : s) {
        if (c == '"' || c == '\\') { o += '\\'; o += c; }
        else if ((unsigned char)c < 0x20) { char b[8]; snprintf(b, sizeof b, "\\u%04x", c); o += b; }
        else o += c;
    }
    return o;
}

// Writes the image into every claimed output (each one tried: one that cannot be written does
// not cost the others; `again`: claimed anew for a later write); the errors go to `failed`.
inline void write_claimed_outputs(std::vector<OutputFile>& claimed, const Image& img, const std::map<std::string, std::string>& meta,
                                  double exposure, bool again, std::vector<std::string>& failed) {
    for (OutputFile& o : claimed) {
        if (!o.claimed()) {  // --write-every could not claim it again
            failed.push_back("cannot write " + o.path() + ": its temporary file could not be made again");
            continue;
        }
        try {
            write_image(o, img, meta, exposure, again);
        } catch (const std::exception& e) {
            failed.push_back(e.what());
        }
    }
}

// The summary's "wrote FILE" lines: the outputs no error names.
inline void wrote_lines(std::ostream& sum, const std::vector<std::string>& outputs, const std::vector<std::string>& failed) {
    for (const auto& o : outputs) {
        bool bad = false;
        for (const auto& f : failed) bad = bad || f.find(o + ":") != std::string::npos;
        if (!bad) sum << "  wrote " << o << "\n";
    }
}

// `caustic render --devices`: the render spread over devices (devices_render.cpp); outputs and
// the stats file claimed by run_render, interrupted set by `handler` on SIGINT.
int render_on_devices(const RenderCommand& cmd, PreparedRender& pr, const std::vector<DeviceChoice>& devices,
                      std::vector<OutputFile>& claimed, OutputFile& stats_file, std::atomic<bool>& interrupted, void (*handler)(int));

// --stats-json's last member, the outputs, and the file written (a failure joins `failed`).
inline void end_stats_json(std::ostringstream& j, const std::vector<std::string>& outputs, OutputFile& stats_file,
                           std::vector<std::string>& failed) {
    j << "  \"outputs\": [";
    for (size_t i = 0; i < outputs.size(); ++i) j << (i ? ", " : "") << "\"" << json_escape(outputs[i]) << "\"";
    j << "]\n}\n";
    try {
        stats_file.write_text(j.str());
    } catch (const std::exception& e) {
        failed.push_back(e.what());
    }
}

// The checks of render_command.cpp that a render over MPI ranks makes too: the counts
// (--write-every, --unit-samples, into settings), what a render in units refuses (`by`: the
// option that asks for units), and every output claimed (bad input where it cannot be written).
void check_render_counts(const RenderCommand& cmd, RenderSettings& settings);
void check_unit_render(const RenderCommand& cmd, const RenderSettings& settings, const char* by);
std::vector<OutputFile> claim_outputs(const std::vector<std::string>& outputs);

// The kinds of these devices, as a checkpoint's key names them, and the metadata of a render in
// units' outputs (devices_render.cpp).
std::vector<std::string> device_kinds(const std::vector<DeviceChoice>& devices);
std::map<std::string, std::string> unit_render_meta(const RenderCommand& cmd, const std::string& algorithm, const Progress& p, uint64_t units,
                                                    double seconds, uint32_t seed, const std::string& devices);

// A checkpoint's key for this command's render (--camera and -D beside the scene and settings),
// and the --resume checkpoint read and checked against it (InputError naming what differs).
CheckpointKey render_checkpoint_key(const RenderCommand& cmd, const Scene& scene, const RenderSettings& settings,
                                    const std::vector<std::string>& kinds);
Checkpoint read_resumed_checkpoint(const std::string& path, const CheckpointKey& key);

// How a render in units ended, on the devices of one host or over MPI ranks, for its end.
struct UnitRenderEnd {
    std::string name;  // the algorithm's
    Progress progress;
    UnitPlan plan;
    uint64_t units_done = 0, discarded = 0, saturated = 0;  // the last two: of the last image
    double elapsed = 0;
    bool timed = false, interrupted = false;
    std::vector<WorkerReport> reports;  // every worker's (over MPI, its device named with its rank)
    std::vector<uint64_t> written_at;   // the samples or passes of the --write-every outputs
    size_t resumed_units = 0, resumed_chains = 0;  // the checkpoint's finished units, and its chains under way
    std::string where;                  // "on 2 devices"
    std::vector<std::string> notes;     // more summary lines (after the workers')
};
// The end (unit_render_end.cpp): the devices that failed named, write_last's outputs and
// checkpoint (it fills the film's discarded and saturated counts), the summary and --stats-json;
// returns the exit code.
int finish_unit_render(const RenderCommand& cmd, PreparedRender& pr, UnitRenderEnd& end, OutputFile& stats_file,
                       const std::function<void(std::vector<std::string>& failed, std::vector<std::string>& checkpoint_failed)>& write_last);

}  // namespace caustic
