#include "render_options.h"

#include <algorithm>
#include <filesystem>

#include "device/kernel_cache.h"
#include "render/image_io.h"
#include "scene/scene_error.h"

namespace caustic {
int integrator_param_int(const std::map<std::string, std::string>& params, const std::string& key, int def) {
    auto it = params.find(key);
    if (it == params.end()) return def;
    char* e = nullptr;
    long v = std::strtol(it->second.c_str(), &e, 10);
    if (it->second.empty() || *e != '\0') throw InputError("integrator", 0, "parameter " + key + "='" + it->second + "' is not an integer");
    return (int)v;
}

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

PreparedRender prepare_render(const RenderCommand& cmd) {
    auto defines = parse_defines(cmd.defines);
    PreparedRender pr;
    pr.scene = load_scene(cmd.scene, defines);
    Scene& scene = pr.scene;
    // -D keys that are not <default>s set integrator parameters
    for (const auto& kv : defines) scene.integrator_params[kv.first] = kv.second;
    if (!cmd.camera.empty()) apply_camera_override(scene, cmd.camera);

    RenderSettings& settings = pr.settings;
    settings.algo = canonical_algo(cmd.algo.empty() ? scene.integrator : cmd.algo);
    auto known = known_algos();
    if (std::find(known.begin(), known.end(), settings.algo) == known.end() || !algo_implemented(settings.algo)) {
        std::string list;
        for (auto& k : known) list += (list.empty() ? "" : ", ") + k;
        if (std::find(known.begin(), known.end(), settings.algo) == known.end())
            throw InputError("--algo", 0, "unknown algorithm '" + settings.algo + "' (one of " + list + ")");
        throw InputError("--algo", 0, "algorithm '" + settings.algo + "' is not implemented yet in this version (available: whitted, path)");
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
    // Mitsuba's defaults: the path tracer is unlimited (Russian roulette ends it); whitted stops at 8
    settings.max_depth = integrator_param_int(scene.integrator_params, "max_depth", settings.algo == "path" ? -1 : 8);
    if (settings.max_depth == 0 || settings.max_depth < -1)
        throw InputError("integrator", 0, "max_depth must be -1 (unlimited) or positive");
    settings.specialise = !cmd.all_features;
    settings.params = scene.integrator_params;
    if (cmd.error_log.empty() != cmd.reference.empty())
        throw InputError("--reference/--error-log", 0, "--error-log and --reference go together");

    std::vector<std::string>& outputs = pr.outputs;
    outputs = cmd.outputs;
    if (outputs.empty()) outputs = {scene.name + ".png", scene.name + ".exr"};
    for (const auto& o : outputs) {
        if (!is_supported_output(o)) throw InputError(o, 0, "unknown output format (use .exr, .pfm or .png)");
        auto dir = std::filesystem::path(o).parent_path();
        if (!dir.empty() && !std::filesystem::is_directory(dir)) throw InputError(o, 0, "the output folder does not exist");
    }

    return pr;
}

}  // namespace caustic
