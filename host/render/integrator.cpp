#include "integrator.h"

namespace caustic {

std::vector<std::string> RenderContext::defines() const {
    std::vector<std::string> d = feature_defines(settings.specialise ? gpu.features : FEATURE_ALL);
    // one component of the rendering equation alone (cl/integrators/components.h): its own build
    if (algorithm.param("components")) {
        int c = param_choice("components");  // all, direct, specular, caustic, indirect
        if (c > 0) d.push_back("COMPONENTS=" + std::to_string(1u << (c - 1)) + "u");
    }
    return d;
}

}  // namespace caustic
