// photon_map_integrator.h - pm and pm_direct (the source's approximate photon mapping). The pass:
// photon_trace -> grid_build (once per scene reset), then for every sample per pixel
// eye_hit_points (the eye's specular tree, hit points at its diffuse hits) -> hit_point_estimate
// (the map's density estimate at each) -> the film. pm reads the global map (direct photons included) at the first diffuse
// hit of each eye path and its specular branches; pm_direct samples direct light there like
// whitted and reads only photons that bounced at least once.
#pragma once
#include "integrator.h"
#include "pass.h"
#include "photon_map.h"
#include "pixel_sampler.h"
#include "stage.h"

namespace caustic {

// Global: pm. Direct: pm_direct. Accurate: pm_accurate (direct light sampled, caustics from the
// caustic map, indirect light by final gathering on the global map). OneBounce: fg1 (final
// gathering's rays, each a path-traced bounce with next-event estimation; no photon map).
// The first hit point of each pixel as the debug views read it (valid = the pixel had one).
struct HitPointHost {
    float3 p, n;
    bool valid = false;
};

// Probabilistic: pppm (Knaus and Zwicker 2011): pm with a new photon map every sample, read
// with a fixed radius that shrinks from sample to sample, the samples averaged.
enum class PhotonMapMode { Global, Direct, Accurate, OneBounce, Probabilistic };

class PhotonMapIntegrator : public Integrator {
public:
    PhotonMapIntegrator(RenderContext& ctx, PhotonMapMode mode) : ctx_(ctx), mode_(mode) {}
    std::string name() const override {
        return mode_ == PhotonMapMode::Global ? "pm" : mode_ == PhotonMapMode::Direct ? "pm_direct"
             : mode_ == PhotonMapMode::Accurate ? "pm_accurate" : mode_ == PhotonMapMode::Probabilistic ? "pppm" : "fg1";
    }
    void prepare() override;
    bool iterate() override;
    bool done() const override { return map_built_ && sampler_->done(); }
    void reset(ResetScope scope) override;
    Image image() const override { return sampler_->film().image(); }
    Progress progress() const override;
    uint64_t discarded_samples() const override { return sampler_->film().discarded(); }
    std::vector<std::string> summary() const override;
    // image; with a photon map: photons (every stored photon of debug_map over the dimmed image),
    // density (share of k found within max_radius at each pixel's first hit point), structure
    // (the grid's cells or the KD-tree's leaves under each pixel, edges drawn, coloured by
    // occupancy or depth). host/render/photon_debug_views.cpp.
    std::vector<std::string> debug_views() const override;
    Image debug_view(int index) override;
    // gather (pm_accurate, fg1): the last sample's gather rays of this pixel's first hit point,
    // coloured by what each met (green diffuse, yellow specular, red an emitter, grey nothing)
    void set_debug_pixel(int x, int y) override { debug_x_ = x; debug_y_ = y; }
    // Whether this reset's maps are built (the build pass ran; the gather pass comes next).
    bool maps_built() const { return map_built_; }
    PhotonMap& photon_map() { return *map_; }  // not for fg1
    PhotonMap* caustic_map() { return caustic_.get(); }  // pm_accurate in a scene with specular surfaces
    PhotonMap* irradiance_map() { return irradiance_.get(); }  // pm_accurate with gather_lookup=precomputed
private:
    void bind_estimate();
    size_t pixels() const { return (size_t)ctx_.settings.width * ctx_.settings.height; }
    void make_irradiance_map();   // the map and its stage, over the global map's current buffers
    bool build_irradiance();      // its points from the global map, then its grid
    RenderContext& ctx_;
    PhotonMapMode mode_;
    std::vector<HitPointHost> first_hit_points() const;
    Image gather_view(const Image& base);
    int debug_x_ = -1, debug_y_ = -1;
    bool gathers() const { return mode_ == PhotonMapMode::Accurate || mode_ == PhotonMapMode::OneBounce; }
    std::unique_ptr<PhotonMap> map_, caustic_, irradiance_;
    Stage irradiance_stage_;
    std::unique_ptr<Buffer> no_map_;  // bound where a map is absent (never read there)
    ChunkedLaunch irradiance_chunks_;
    int gather_sample_slot_ = -1;
    uint32_t estimate_slots_ = 1;   // hit points a pixel can have: max_hit_points_per_pixel, 1 without specular surfaces
    std::unique_ptr<PixelSampler> sampler_;
    Program* program_ = nullptr;
    Stage eye_, estimate_, caustic_estimate_;
    ChunkedLaunch estimate_chunks_, caustic_chunks_;  // the estimate stages in chunks of pixels
    std::unique_ptr<Buffer> hit_points_, point_count_, dropped_;
    Pass build_, gather_pass_;
    bool map_built_ = false, capacity_checked_ = false;
    // pppm: the radius of pass i (r_1 = initial_radius, r_{i+1}^2 = r_i^2 (i + alpha) / (i + 1))
    double pppm_radius(uint64_t pass) const;
    double pppm_r0_ = 0;
};

// The registry's factory for pm / pm_direct.
std::function<std::unique_ptr<Integrator>(RenderContext&)> make_photon_map_integrator(PhotonMapMode mode);

// The caustic map of pm_accurate: only L S+ D photons, caustic_photons paths (0: photon_count).
PhotonMapSettings caustic_map_settings(const RenderContext& ctx);

// knn_max_k as compiled: the parameter, or k when it is 0.
int knn_max_k(const RenderContext& ctx);

// The photon-map settings of a render, from the integrator parameters (shared with the tests).
PhotonMapSettings photon_map_settings(const RenderContext& ctx, PhotonMapMode mode);

}  // namespace caustic
