// progressive.h - the progressive family: progressive photon mapping (ppm) and its stochastic
// form (sppm); kernels in cl/integrators/progressive.h and cl/progressive/. The eye pass
// stores each pixel's hit points once (the same eye_hit_points stage as pm: up to
// max_hit_points_per_pixel diffuse hits of the eye's specular tree, for each of eye_samples
// samples a pixel); ppm_init starts their
// statistics and a uniform grid is built over them (a derived photon map: the photon-map grid,
// its records hit points). Then each pass traces photon_count photon paths that deposit at the
// hit points around them (ppm_photons), and ppm_update folds the pass into each hit point's
// radius, count and flux. Memory is bounded by the film, not by the photons: a pass's photons
// are never stored. --passes (or --spp, or --time) says how many passes. sppm runs the eye pass
// every pass (new pixel positions and lens samples) into a statistic per pixel.
#pragma once
#include <chrono>
#include "render/integrator.h"
#include "render/pass.h"
#include "render/photon/photon_map.h"
#include "render/photon/photon_params.h"
#include "render/stage.h"
#include "cl/progressive/ppm_types.h"

namespace caustic {

// ppm's eye samples a pixel at most, and its hit points' slots (pixels x max_hit_points_per_pixel
// x eye_samples; about 200 bytes each on the device with their statistics and grid) at most: the
// largest film's at the default 4 a pixel (8192^2 x 4)
constexpr uint32_t kMaxPpmEyeSamples = 1024;
constexpr size_t kMaxPpmHitPointSlots = size_t(1) << 28;

// What finds the hit points around a photon: a uniform grid over them, every hit point per
// photon (brute_photons), a hash grid, the pass's photons stored and every photon per hit point
// (brute_hitpoints), a KD-tree.
#define CS_HIT_POINT_LOOKUPS(X) \
    X(Grid, "grid") X(BrutePhotons, "brute_photons") X(HashGrid, "hashgrid") X(BruteHitPoints, "brute_hitpoints") X(KdTree, "kdtree")
CS_CHOICES(HitPointLookup, CS_HIT_POINT_LOOKUPS)
// A photon path that stores nothing: ends, or is emitted again.
#define CS_PHOTON_ENDS(X) X(Terminate, "terminate") X(Reshoot, "reshoot")
CS_CHOICES(PhotonEnd, CS_PHOTON_ENDS)

class PpmIntegrator : public Integrator {
public:
    // stochastic: sppm (the eye pass every pass, a statistic per pixel)
    PpmIntegrator(RenderContext& ctx, bool stochastic) : ctx_(ctx), stochastic_(stochastic) {}
    std::string name() const override { return ctx_.algorithm.name; }
    void prepare() override;
    bool iterate() override;
    bool done() const override { return passes_ >= target_passes(); }
    void reset(ResetScope scope) override;
    Image image() const override;
    Progress progress() const override;
    uint64_t discarded_samples() const override { return 0; }
    std::vector<std::string> summary() const override;
    // The statistics after the passes so far (tests): ppm's per hit point in slot-major order,
    // sppm's per pixel.
    std::vector<PpmStat> statistics() const;
    // The per-pass sums of the pass being traced: a pass of photons without its update (tests).
    void trace_pass_only();
    std::vector<uint64_t> pass_sums() const;
    uint64_t hit_points() const { return hit_point_count_; }
    // the chain between passes: the statistics, their sums and the counts (sppm: the pixels'
    // emission sums too); ppm's records take their radii again from the statistics at a restore
    bool saves_state() const override { return true; }
    std::string save_state() override;
    void restore_state(const std::string& state) override;
private:
    uint64_t target_passes() const { return ctx_.settings.passes ? ctx_.settings.passes : ctx_.settings.spp; }
    bool setup_chunk();
    bool sppm_eye_chunk();
    void fit_grid();
    void build_structure();
    void bind_photons();
    // the paths emitted again: so far, or up to the last complete pass (committed)
    uint64_t reshot_paths(bool committed) const;
    size_t statistic_count() const;
    std::vector<Buffer*> state_buffers() const;
    bool photon_chunk();
    void update();
    RenderContext& ctx_;
    bool stochastic_ = false;
    HitPointLookup structure_ = HitPointLookup::Grid;
    bool aggregate_ = true;
    Program* program_ = nullptr;
    PhotonEmission emission_;
    PhotonTraceParams trace_params_{};
    std::unique_ptr<PhotonMap> grid_;
    std::unique_ptr<PhotonMap> pass_map_;  // structure=brute_hitpoints: the pass's photons, stored
    Pass pass_map_build_;
    Stage gather_;
    std::unique_ptr<Buffer> hit_points_, point_count_, dropped_, eye_, eye_sum_, rays_, stats_, radius2_, acc_, out_, emitters_,
        params_, totals_, committed_totals_,
        bound_;  // the largest squared radius of any statistic (float bits), found on the device each pass
    Stage eye_stage_, init_, photons_, update_;
    ChunkedLaunch eye_chunks_, photon_chunks_, gather_chunks_;  // pixels, photon paths, pixels (brute_hitpoints)
    bool pass_map_started_ = false, pass_map_ready_ = false;    // brute_hitpoints: the pass's photons stored
    mutable Stage resolve_;
    int resolve_passes_slot_ = 0, resolve_eye_slot_ = 0, eye_sample_slot_ = 0, eye_append_slot_ = 0, init_max_r_slot_ = 0, photons_pass_slot_ = 0;
    float max_r_ = 0;
    Pass setup_, pass_;
    bool set_up_ = false;
    uint32_t slots_ = 4, photons_per_pass_ = 0, next_path_ = 0;
    uint32_t eye_samples_ = 1, eye_sample_ = 0;  // ppm's eye samples a pixel, and the next one to trace
    uint64_t passes_ = 0, hit_point_count_ = 0;
    float alpha_ = 0.7f;
    mutable double mean_radius_ = 0;
    mutable uint64_t rays_read_ = 0;
    mutable uint64_t mean_radius_pass_ = ~0ull;
    mutable std::chrono::steady_clock::time_point mean_radius_time_{};
};

}  // namespace caustic
