// photon_map.cpp - pm and pm_direct: their registry entries (the photon map's parameter table,
// photon_params.h), then what each asks of the shared photon mapper.
#include "photon_map.h"

#include "families.h"
#include "render/photon/photon_params.h"
#include "cl/features.h"
#include "cl/types.h"
#include "cl/ray.h"
#include "cl/surface.h"
#include "cl/photon/hit_point.h"

namespace caustic {

std::vector<AlgorithmInfo> photon_map_algorithms() {
    auto make = [](bool direct_light) {
        return [direct_light](RenderContext& ctx) -> std::unique_ptr<Integrator> {
            return std::make_unique<PhotonMapIntegrator>(ctx, direct_light);
        };
    };
    AlgorithmInfo pm{"pm", {"photonmapper"}, "photon map visualised at the first diffuse hit (specular by ray tracing)", 8, '3',
                     photon_map_params(), make(false), photon_map_rules()};
    AlgorithmInfo pm_direct{"pm_direct", {}, "direct light by ray tracing, indirect from the photon map", 8, '4', photon_map_params(),
                            make(true), photon_map_rules()};
    return in_program({pm, pm_direct}, "cl/programs/photon_map.cl");
}

PhotonMapSettings PhotonMapIntegrator::map_settings() const {
    PhotonMapSettings m = photon_map_settings(ctx_);
    if (!direct_light_) m.trace_flags |= TRACE_STORE_DIRECT;  // the map holds the direct light too
    return m;
}

uint32_t PhotonMapIntegrator::eye_mode() const {
    return (direct_light_ ? DIFFUSE_DIRECT | DIFFUSE_HIT_POINTS : DIFFUSE_HIT_POINTS) | DIFFUSE_SAMPLE_ROUGH;
}

}  // namespace caustic
