// photon_map.h - the photon map family: pm and pm_direct, photon mapping's approximate mode. The
// pass (photon_mapper.h): photon_trace -> the map's structure, once per scene reset; then every
// sample eye_hit_points -> hit_point_estimate (the map's density estimate at each hit point) ->
// the film. pm reads the global map (direct photons included) at the first diffuse hit of each eye
// path and its specular branches; pm_direct samples direct light there as whitted does and reads
// only photons that bounced at least once. The parameters: photon_map.cpp's table.
#pragma once
#include "render/photon/photon_mapper.h"

namespace caustic {

class PhotonMapIntegrator : public PhotonMapper {
public:
    // direct_light: pm_direct (direct light sampled, the map without its direct photons)
    PhotonMapIntegrator(RenderContext& ctx, bool direct_light) : PhotonMapper(ctx), direct_light_(direct_light) {}

protected:
    PhotonMapSettings map_settings() const override;
    uint32_t eye_mode() const override;

private:
    bool direct_light_;
};

}  // namespace caustic
