#include "integrator.h"

#include <algorithm>
#include <cstdlib>

#include "components.h"
#include "common/prelude_cpp.h"
#include "cl/integrators/components.h"

namespace caustic {

static_assert(COMPONENT_DIRECT == 1u << ((int)Component::Direct - 1) && COMPONENT_SPECULAR == 1u << ((int)Component::Specular - 1) &&
                  COMPONENT_CAUSTIC == 1u << ((int)Component::Caustic - 1) && COMPONENT_INDIRECT == 1u << ((int)Component::Indirect - 1),
              "the components' choices after all are in COMPONENT_* bit order");

UnitPlan pixel_unit_plan(const RenderSettings& s, uint64_t spp) {
    UnitPlan plan;
    uint64_t pixels = std::max<uint64_t>(1, (uint64_t)s.width * s.height);
    uint64_t samples = s.unit_gpu_only ? (1u << 22) : (1u << 18);
    uint64_t per_unit = std::clamp<uint64_t>(samples / pixels, 1, 256);
    uint64_t spread = (spp + 4ull * s.unit_workers - 1) / (4ull * s.unit_workers);  // 4 units a worker
    plan.per_unit = s.unit_samples ? s.unit_samples : (uint32_t)std::max<uint64_t>(1, std::min(per_unit, spread));
    plan.work = spp;
    plan.units = (spp + plan.per_unit - 1) / plan.per_unit;
    return plan;
}

LaunchPolicy RenderContext::launch_policy() const {
    LaunchPolicy p;
    p.target_seconds = settings.launch_target_ms * 1e-3;
    p.fixed_items = settings.launch_items;
    // tuning runs: CAUSTIC_LAUNCH_ITEMS=N, every chunked launch N items (the image does not change)
    static const size_t env_items = [] {
        const char* e = std::getenv("CAUSTIC_LAUNCH_ITEMS");
        return e ? (size_t)std::strtoull(e, nullptr, 10) : size_t(0);
    }();
    if (env_items) p.fixed_items = env_items;
    if (device.info().is_gpu) {
        p.first_items = size_t(1) << 22;  // a frame's stages at 1024^2 or a pass of 4 M photons in one launch
    } else {
        p.first_items = 1024;
        p.max_items = kCpuMaxItemsPerLaunch;
    }
    return p;
}

std::vector<std::string> RenderContext::defines() const {
    std::vector<std::string> d = feature_defines(settings.specialise ? gpu.features : FEATURE_ALL);
    d.insert(d.end(), settings.kernel_defines.begin(), settings.kernel_defines.end());
    // one component of the rendering equation alone (cl/integrators/components.h): its own build
    if (algorithm.param("components")) {
        // COMPONENT_DIRECT = 1, SPECULAR = 2, CAUSTIC = 4, INDIRECT = 8: the enum's order after All
        int c = (int)param_enum<Component>("components");
        if (c > 0) d.push_back("COMPONENTS=" + std::to_string(1u << (c - 1)) + "u");
    }
    return d;
}

}  // namespace caustic
