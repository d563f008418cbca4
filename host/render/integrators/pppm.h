// pppm.h - probabilistic progressive photon mapping (Knaus and Zwicker 2011): pm with a new photon
// map every sample (a pass), read with a fixed radius that shrinks from pass to pass,
// r_{i+1}^2 = r_i^2 (i + alpha) / (i + 1), the passes averaged. A pass is a pure function of
// (scene, seed, pass index). The parameters: pppm.cpp's table.
#pragma once
#include "render/photon/photon_mapper.h"

namespace caustic {

class PppmIntegrator : public PhotonMapper {
public:
    explicit PppmIntegrator(RenderContext& ctx) : PhotonMapper(ctx) {}
    void prepare() override;

protected:
    PhotonMapSettings map_settings() const override;
    uint32_t eye_mode() const override;
    void read_params() override;
    void after_prepare() override;
    void after_sample() override;
    void on_begin_unit(uint64_t first) override;
    void on_reset(ResetScope scope) override;
    bool rebuilds_on_reset(ResetScope) const override { return true; }  // from pass 0 again
    void add_progress(Progress& p) const override;
    // the passes in the image, then the map of the latest pass (one cut short by a stop among them)
    void map_lines(std::vector<std::string>& out) const override;

private:
    // the radius of pass i, in closed form
    double radius(uint64_t pass) const;
    double r0_ = 0;
    double alpha_ = 0.7, initial_radius_ = 0;  // alpha, initial_radius
    int k_ = 50;
};

}  // namespace caustic
