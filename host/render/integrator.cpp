#include "integrator.h"

namespace caustic {

std::vector<std::string> RenderContext::defines() const {
    return feature_defines(settings.specialise ? gpu.features : FEATURE_ALL);
}

}  // namespace caustic
