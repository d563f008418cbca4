// render_command.cpp - `caustic render`: load, set up, iterate under a time budget with a
// progress line, write every output atomically, print the summary.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "commands.h"
#include "kernel_cache.h"
#include "render/image_io.h"
#include "render/session.h"
#include "scene/scene_error.h"

namespace caustic {
namespace {

std::atomic<bool> g_interrupted{false};
void on_sigint(int) { g_interrupted = true; }

std::string human_rate(double per_s) {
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
    void update(const Progress& p, double elapsed, double time_limit, bool force = false) {
        if (quiet_) return;
        auto now = std::chrono::steady_clock::now();
        double since = std::chrono::duration<double>(now - last_).count();
        if (!force && since < (tty_ ? 0.2 : 5.0)) return;
        last_ = now;
        double frac = p.fraction;
        if (time_limit > 0) frac = std::max(frac, std::min(1.0, elapsed / time_limit));
        double eta = frac > 0 ? elapsed * (1.0 - frac) / frac : 0.0;
        if (time_limit > 0) eta = std::min(eta, std::max(0.0, time_limit - elapsed));
        int width = 30, fill = (int)(frac * width);
        std::ostringstream s;
        s << "[" << std::string(fill, '#') << std::string(width - fill, '.') << "] " << (int)(frac * 100) << "%  "
          << p.spp << " spp  " << std::fixed;
        s.precision(1);
        s << elapsed << " s, ETA " << eta << " s  " << human_rate(elapsed > 0 ? p.rays / elapsed : 0) << "rays/s";
        std::cerr << (tty_ ? "\r\033[K" : "") << s.str() << (tty_ ? "" : "\n") << std::flush;
    }
    void done() { if (!quiet_ && tty_) std::cerr << "\n"; }
private:
    bool quiet_, tty_;
    std::chrono::steady_clock::time_point last_{};
};

int parse_int_param(const std::map<std::string, std::string>& params, const std::string& key, int def) {
    auto it = params.find(key);
    if (it == params.end()) return def;
    char* e = nullptr;
    long v = std::strtol(it->second.c_str(), &e, 10);
    if (it->second.empty() || *e != '\0') throw InputError("integrator", 0, "parameter " + key + "='" + it->second + "' is not an integer");
    return (int)v;
}

std::string json_escape(const std::string& s) {
    std::string o;
    for (char c : s) {
        if (c == '"' || c == '\\') { o += '\\'; o += c; }
        else if ((unsigned char)c < 0x20) { char b[8]; snprintf(b, sizeof b, "\\u%04x", c); o += b; }
        else o += c;
    }
    return o;
}

}  // namespace

std::map<std::string, std::string> parse_defines(const std::vector<std::string>& defines) {
    std::map<std::string, std::string> out;
    for (const auto& d : defines) {
        auto eq = d.find('=');
        if (eq == std::string::npos || eq == 0) throw InputError("-D", 0, "expected key=value, got '" + d + "'");
        out[d.substr(0, eq)] = d.substr(eq + 1);
    }
    return out;
}

std::string resolve_cache_dir(const std::string& flag) {
    if (flag == "off") return "";
    if (!flag.empty()) return flag;
    return default_kernel_cache_dir();
}

int run_render(const RenderCommand& cmd) {
    auto defines = parse_defines(cmd.defines);
    Scene scene = load_scene(cmd.scene, defines);
    // -D keys that are not <default>s set integrator parameters
    for (const auto& kv : defines) scene.integrator_params[kv.first] = kv.second;
    if (!cmd.camera.empty()) apply_camera_override(scene, cmd.camera);
    if (!cmd.quiet)
        for (const auto& w : scene.warnings) std::cerr << w << "\n";

    RenderSettings settings;
    settings.algo = canonical_algo(cmd.algo.empty() ? scene.integrator : cmd.algo);
    auto known = known_algos();
    if (std::find(known.begin(), known.end(), settings.algo) == known.end() || !algo_implemented(settings.algo)) {
        std::string list;
        for (auto& k : known) list += (list.empty() ? "" : ", ") + k;
        if (std::find(known.begin(), known.end(), settings.algo) == known.end())
            throw InputError("--algo", 0, "unknown algorithm '" + settings.algo + "' (one of " + list + ")");
        throw InputError("--algo", 0, "algorithm '" + settings.algo + "' is not implemented yet in this version (available: whitted)");
    }
    settings.width = cmd.width > 0 ? cmd.width : scene.width;
    settings.height = cmd.height > 0 ? cmd.height : scene.height;
    if (cmd.width == 0 || cmd.height == 0 || cmd.width < -1 || cmd.height < -1)
        throw InputError("--width/--height", 0, "the film size must be positive");
    if (settings.width > kMaxFilmSide || settings.height > kMaxFilmSide ||
        (long long)settings.width * settings.height > kMaxFilmPixels)
        throw InputError("--width/--height", 0, "film " + std::to_string(settings.width) + " x " + std::to_string(settings.height) +
                                                    " is too large (at most " + std::to_string(kMaxFilmSide) + " a side, " +
                                                    std::to_string(kMaxFilmPixels) + " pixels)");
    if (cmd.spp == 0 || cmd.spp < -1) throw InputError("--spp", 0, "samples per pixel must be positive");
    settings.spp = cmd.spp > 0 ? (uint32_t)cmd.spp : (uint32_t)scene.spp;
    if (cmd.time_limit < 0) throw InputError("--time", 0, "the time limit must not be negative");
    if (cmd.time_limit > 0 && cmd.spp < 0) settings.spp = 1u << 30;  // --time alone: run until the time is up
    settings.seed = cmd.seed;
    settings.max_depth = parse_int_param(scene.integrator_params, "max_depth", 8);
    if (settings.max_depth == 0 || settings.max_depth < -1)
        throw InputError("integrator", 0, "max_depth must be -1 (unlimited) or positive");
    settings.specialise = !cmd.all_features;
    settings.params = scene.integrator_params;
    if (!cmd.reference.empty() || !cmd.error_log.empty())
        throw InputError("--reference/--error-log", 0, "error logging is not implemented yet in this version");

    std::vector<std::string> outputs = cmd.outputs;
    if (outputs.empty()) outputs = {scene.name + ".png", scene.name + ".exr"};
    for (const auto& o : outputs) {
        if (!is_supported_output(o)) throw InputError(o, 0, "unknown output format (use .exr, .pfm or .png)");
        auto dir = std::filesystem::path(o).parent_path();
        if (!dir.empty() && !std::filesystem::is_directory(dir)) throw InputError(o, 0, "the output folder does not exist");
    }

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
    progress.message("compiling kernels for " + std::string(backend_name(dev.backend)) + " / " + dev.name + " ...");
    session.prepare();

    Integrator& integ = session.integrator();
    auto t0 = std::chrono::steady_clock::now();
    double elapsed = 0;
    for (int iteration = 0; iteration == 0 || !g_interrupted; ++iteration) {
        bool more = integ.iterate();
        elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        progress.update(integ.progress(), elapsed, cmd.time_limit);
        if (!more) break;
        if (cmd.time_limit > 0 && elapsed >= cmd.time_limit) break;
    }
    session.device().finish();
    elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    progress.update(integ.progress(), elapsed, cmd.time_limit, true);
    progress.done();
    std::signal(SIGINT, old_handler);
    if (g_interrupted && !cmd.quiet) std::cerr << "interrupted: writing what has accumulated\n";

    Progress p = integ.progress();
    Image img = integ.image();
    std::map<std::string, std::string> meta = {
        {"caustic.algorithm", integ.name()},      {"caustic.spp", std::to_string(p.spp)},
        {"caustic.passes", std::to_string(p.passes)}, {"caustic.photons", std::to_string(p.photons)},
        {"caustic.seconds", std::to_string(elapsed)}, {"caustic.seed", std::to_string(settings.seed)},
        {"caustic.command_line", cmd.command_line},
        {"caustic.version", std::string(CAUSTIC_VERSION) + " (" + CAUSTIC_COMMIT + ")"},
        {"caustic.device", std::string(backend_name(dev.backend)) + ": " + dev.name}};
    for (const auto& o : outputs) write_image(o, img, meta, cmd.exposure);

    double rays_per_s = elapsed > 0 ? p.rays / elapsed : 0;
    std::ostringstream sum;
    sum.setf(std::ios::fixed);
    sum.precision(3);
    sum << "caustic render: " << scene.name << " " << settings.width << "x" << settings.height << ", " << integ.name()
        << ", " << p.spp << " spp on " << backend_name(dev.backend) << " / " << dev.name << "\n"
        << "  setup (scene, BVH, upload) " << session.setup_seconds << " s (BVH " << session.gpu().bvh_build_seconds << " s, "
        << session.gpu().prims.size() << " primitives)\n"
        << "  kernel build               " << session.compile_seconds << " s (features: " << describe_features(session.gpu().features) << ")\n"
        << "  render                     " << elapsed << " s, " << p.rays << " rays, " << human_rate(rays_per_s) << "rays/s\n"
        << "  device memory              " << session.device_scene().bytes() / 1048576.0 << " MiB scene + "
        << (double)settings.width * settings.height * 16 / 1048576.0 << " MiB film\n"
        << "  discarded samples          " << integ.discarded_samples() << "\n";
    for (const auto& o : outputs) sum << "  wrote " << o << "\n";
    std::cout << sum.str();

    if (!cmd.stats_json.empty()) {
        std::ostringstream j;
        j << "{\n  \"scene\": \"" << json_escape(cmd.scene) << "\",\n  \"algorithm\": \"" << integ.name() << "\",\n"
          << "  \"backend\": \"" << backend_name(dev.backend) << "\",\n  \"device\": \"" << json_escape(dev.name) << "\",\n"
          << "  \"width\": " << settings.width << ",\n  \"height\": " << settings.height << ",\n"
          << "  \"spp\": " << p.spp << ",\n  \"passes\": " << p.passes << ",\n  \"photons\": " << p.photons << ",\n"
          << "  \"seed\": " << settings.seed << ",\n  \"seconds\": " << elapsed << ",\n"
          << "  \"setup_seconds\": " << session.setup_seconds << ",\n  \"compile_seconds\": " << session.compile_seconds << ",\n"
          << "  \"rays\": " << p.rays << ",\n  \"rays_per_second\": " << rays_per_s << ",\n"
          << "  \"discarded_samples\": " << integ.discarded_samples() << ",\n"
          << "  \"features\": \"" << describe_features(session.gpu().features) << "\",\n"
          << "  \"interrupted\": " << (g_interrupted ? "true" : "false") << ",\n"
          << "  \"outputs\": [";
        for (size_t i = 0; i < outputs.size(); ++i) j << (i ? ", " : "") << "\"" << json_escape(outputs[i]) << "\"";
        j << "]\n}\n";
        std::string tmp = cmd.stats_json + ".tmp";
        { std::ofstream out(tmp); out << j.str(); }
        std::filesystem::rename(tmp, cmd.stats_json);
    }
    return g_interrupted ? 130 : 0;
}

}  // namespace caustic
