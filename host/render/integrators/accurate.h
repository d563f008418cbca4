// accurate.h - the final-gathering family: pm_accurate (Jensen's accurate mode: direct light
// sampled, caustics from a caustic map of L S+ D photons, indirect light by final gathering,
// each gather ray reading the global map at its diffuse hit) and fg1 (the same gather rays, each
// a path-traced bounce with next-event estimation: no photon map, the reference the map's
// approximation is measured against). The sample: eye_hit_points -> caustic_estimate (when the
// scene has a specular surface) -> final_gather. The parameters: accurate.cpp's table.
#pragma once
#include "render/photon/photon_mapper.h"

namespace caustic {

class AccurateIntegrator : public PhotonMapper {
public:
    // one_bounce: fg1
    AccurateIntegrator(RenderContext& ctx, bool one_bounce) : PhotonMapper(ctx), one_bounce_(one_bounce) {}
    std::vector<PhotonMap*> traced_maps() const override { return {map_.get(), caustic_.get()}; }
    PhotonMap* caustic_map() { return caustic_.get(); }        // in a scene with specular surfaces
    PhotonMap* irradiance_map() { return irradiance_.get(); }  // with gather_lookup=precomputed
    // gather: the last sample's gather rays of this pixel's first hit point, coloured by what each
    // met (green diffuse, yellow specular, red an emitter, grey nothing)
    std::vector<std::string> debug_views() const override;
    Image debug_view(int index) override;

protected:
    int knn_heap_size() const override { return one_bounce_ ? 1 : PhotonMapper::knn_heap_size(); }
    void read_params() override;
    void make_maps(Program& prog) override;
    PhotonMapSettings map_settings() const override;
    uint32_t eye_mode() const override;
    void bind_estimate() override;
    void add_build_steps() override;
    void add_sample_steps() override;
    void after_refit(bool rebind, bool retrace) override;
    void on_reset(ResetScope scope) override;
    void map_lines(std::vector<std::string>& out) const override;
    PhotonMap* debug_photon_map() override;

private:
    PhotonMapSettings caustic_map_settings() const;
    void make_irradiance_map();  // the map and its two stages, over the global map's current buffers
    bool build_irradiance();     // its points from the global map, then its grid
    Image gather_view(const Image& base);
    uint32_t gather_chunks() const;  // final_gather's chunks of a pixel's rays (cl/integrators/accurate.h)
    bool one_bounce_;
    // the family's parameters (accurate.cpp's table), read once; the map's are pm_accurate's only
    uint32_t rays_ = 64, sampling_ = 0;        // final_gather_rays; gather_sampling as GATHER_*
    float min_dist_ = 0.0f;                    // gather_min_dist
    bool precomputed_ = true, debug_caustic_ = false, caustic_projection_ = true;  // gather_lookup, debug_map
    uint32_t caustic_photons_ = 0, irradiance_stride_ = 4;
    std::unique_ptr<PhotonMap> caustic_, irradiance_;
    Stage caustic_estimate_, irradiance_pick_, irradiance_stage_;
    uint32_t gather_chunks_ = 1;
    std::unique_ptr<Buffer> gather_partial_;  // the chunks' shares, with gather_chunks_ > 1
    Stage gather_sum_;                        // final_gather_sum, with gather_chunks_ > 1
    ChunkedLaunch caustic_chunks_, irradiance_pick_chunks_, irradiance_chunks_;
    bool irradiance_picked_ = false;  // build_irradiance() is past its picks
};

}  // namespace caustic
