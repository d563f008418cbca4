// ptracer.h - the light tracer family (ptracer): light paths (light_trace, cl/integrators/ptracer.h) splat onto
// a 64-bit fixed-point film on the device. A run traces photon_count light paths (--photons) or,
// when that is 0, --spp passes of width x height, so a pass costs about what a sample per pixel
// of the path tracer does.
#pragma once
#include "render/integrator.h"
#include "render/pass.h"
#include "render/photon/photon_map.h"
#include "render/stage.h"

namespace caustic {

class PtracerIntegrator : public Integrator {
public:
    explicit PtracerIntegrator(RenderContext& ctx) : ctx_(ctx) {}
    std::string name() const override { return ctx_.algorithm.name; }
    void prepare() override;
    bool iterate() override;
    bool done() const override { return unit_ ? passes_ > unit_index_ : passes_ >= total_passes_; }
    void reset(ResetScope) override;
    Image image() const override;
    Progress progress() const override;
    uint64_t discarded_samples() const override;
    // the light paths, in how many passes; a light whose share rounds to no path of a pass
    std::vector<std::string> summary() const override;
    // a unit is a pass (its index picks its random numbers and its plan)
    UnitPlan unit_plan() const override;
    void begin_unit(uint64_t index) override;
    void add_unit(UnitSink& sink) override;
private:
    // One pass size's emission: its stratified emitters (fluxes scaled by paths / full_pass_) and
    // trace parameters.
    struct PassPlan {
        uint32_t paths = 0;
        std::unique_ptr<Buffer> emitters, params;
    };
    PassPlan make_plan(uint32_t paths, int max_photon_depth);
    const PassPlan& plan_of(uint64_t pass) const { return pass < long_passes_ ? plans_.front() : plans_.back(); }
    bool trace_chunk();
    RenderContext& ctx_;
    std::vector<PassPlan> plans_;  // one size, or two: the first long_passes_ passes one path longer
    std::vector<std::string> notes_;  // the plans' lights without a path (their light is missing)
    std::unique_ptr<Buffer> film_, pass_film_, counters_;  // the whole passes' splats; the pass under way's
    Stage trace_, fold_;
    ChunkedLaunch chunks_;  // light_trace in chunks of paths
    Pass pass_;
    int pass_slot_ = 0, emitters_slot_ = 0, params_slot_ = 0;
    uint32_t full_pass_ = 0, next_path_ = 0;
    uint64_t total_passes_ = 0, long_passes_ = 0;
    uint64_t passes_ = 0, traced_paths_ = 0;  // whole passes so far (a unit's: its index + 1) and their paths
    uint64_t traced_passes_ = 0;              // whole passes traced (a worker's, over its units)
    bool unit_ = false;                       // rendering unit unit_index_ alone
    uint64_t unit_index_ = 0;
};

}  // namespace caustic
