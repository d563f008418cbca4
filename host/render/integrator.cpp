#include "integrator.h"

#include <algorithm>

#include "scene/scene_error.h"
#include "camera_integrator.h"

namespace caustic {

std::vector<std::string> RenderContext::defines() const {
    return feature_defines(settings.specialise ? gpu.features : FEATURE_ALL);
}

std::vector<std::string> known_algos() {
    return {"path", "whitted", "pm", "pm_direct", "pm_accurate", "fg1", "ppm", "sppm", "pppm"};
}

std::string canonical_algo(const std::string& name) {
    std::string n = name;
    std::replace(n.begin(), n.end(), '-', '_');
    std::transform(n.begin(), n.end(), n.begin(), ::tolower);
    if (n == "pt") n = "path";
    return n;
}

bool algo_implemented(const std::string& c) { return c == "whitted" || c == "path"; }

std::unique_ptr<Integrator> make_integrator(RenderContext& ctx) {
    std::string a = canonical_algo(ctx.settings.algo);
    auto known = known_algos();
    if (std::find(known.begin(), known.end(), a) == known.end()) {
        std::string list;
        for (auto& k : known) list += (list.empty() ? "" : ", ") + k;
        throw InputError("--algo", 0, "unknown algorithm '" + ctx.settings.algo + "' (one of " + list + ")");
    }
    if (a == "whitted") return std::make_unique<CameraIntegrator>(ctx, CameraIntegrator::Whitted);
    if (a == "path") return std::make_unique<CameraIntegrator>(ctx, CameraIntegrator::Path);
    throw InputError("--algo", 0, "algorithm '" + a + "' is not implemented yet in this version (available: whitted, path)");
}

}  // namespace caustic
