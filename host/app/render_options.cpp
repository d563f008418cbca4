#include "app/render_options.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "device/kernel_cache.h"
#include "render/image_io.h"
#include "render/session.h"
#include "common/input_error.h"

namespace caustic {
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

Scene load_scene_with_defines(const std::string& path, const std::vector<std::string>& define_args) {
    auto defines = parse_defines(define_args);
    Scene scene = load_scene(path, defines);
    for (const auto& kv : defines)
        if (!scene.default_names.count(kv.first)) {
            scene.integrator_params[kv.first] = kv.second;
            scene.integrator_param_lines.erase(kv.first);
        }
    return scene;
}

PreparedRender prepare_render(const RenderCommand& cmd) {
    if (!std::isfinite(cmd.exposure) || std::fabs(cmd.exposure) > 64)
        throw InputError("--exposure", 0, "the exposure must be a finite number of stops (-64 .. 64)");
    parse_device_choice(cmd.backend, cmd.device);  // a bad --device is bad input before any work
    PreparedRender pr;
    pr.scene = load_scene_with_defines(cmd.scene, cmd.defines);
    Scene& scene = pr.scene;
    if (!cmd.camera.empty()) apply_camera_override(scene, cmd.camera);

    RenderSettings& settings = pr.settings;
    const AlgorithmInfo& algo = algorithm_or_default(cmd.algo.empty() ? scene.integrator : cmd.algo);
    settings.algorithm = &algo;
    for (auto& w : check_params(algo, scene.integrator_params, scene.integrator_param_lines)) scene.warnings.push_back(w);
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
    if (cmd.time_limit > 0) {
        // a budget is kept by launches of about 100 ms, sized by the last one, and none planned
        // past the end (the fixed schedule of --spp alone would end with launches of seconds on a CPU)
        settings.adaptive_launches = true;
        settings.launch_target_ms = 100.0;
    }
    if (cmd.passes == 0 || cmd.passes < -1) throw InputError("--passes", 0, "the pass count must be positive");
    if (cmd.passes > 0) settings.passes = (uint32_t)cmd.passes;
    settings.seed = cmd.seed;
    // Mitsuba's defaults: the path tracer is unlimited (Russian roulette ends it); whitted stops at 8
    settings.max_depth = resolve_max_depth(algo, scene.integrator_params);
    if (cmd.photons == 0 || cmd.photons < -1) throw InputError("--photons", 0, "the photon count must be positive");
    if (cmd.photons > 0) {
        if (!algo.param("photon_count")) scene.warnings.push_back("warning: --photons is not used by " + algo.name);
        check_range(algo, "photon_count", (double)cmd.photons, "--photons");
        scene.integrator_params["photon_count"] = std::to_string(cmd.photons);
    }
    if (algo.param("photon_count")) settings.photons = (uint64_t)param_int(algo, scene.integrator_params, "photon_count");
    // the light tracer counts its paths by --photons or by --spp passes of the film, not both
    if (algo.photons_replace_spp && settings.photons && cmd.spp > 0)
        scene.warnings.push_back("warning: --spp is not used by " + algo.name + " when photon_count (--photons) is set");
    settings.specialise = !cmd.all_features;
    settings.params = scene.integrator_params;
    if (cmd.error_log.empty() != cmd.reference.empty())
        throw InputError("--reference/--error-log", 0, "--error-log and --reference go together");

    std::vector<std::string>& outputs = pr.outputs;
    outputs = cmd.outputs;
    if (outputs.empty()) outputs = {scene.name + ".png", scene.name + ".exr"};
    for (const auto& o : outputs)
        if (!is_supported_output(o)) throw InputError(o, 0, "unknown output format (use .exr, .pfm or .png)");

    return pr;
}

}  // namespace caustic
