// ptracer_integrator.h - the light tracer (--algo ptracer): each pass traces width x height
// light paths (light_trace) that splat onto a 64-bit fixed-point film on the device; --spp
// counts passes, so a pass costs about what a sample per pixel of the path tracer does.
#pragma once
#include "integrator.h"
#include "pass.h"
#include "photon_map.h"
#include "stage.h"

namespace caustic {

class PtracerIntegrator : public Integrator {
public:
    explicit PtracerIntegrator(RenderContext& ctx) : ctx_(ctx) {}
    std::string name() const override { return "ptracer"; }
    void prepare() override;
    bool iterate() override;
    bool done() const override { return passes_ >= ctx_.settings.spp; }
    void reset(ResetScope) override;
    Image image() const override;
    Progress progress() const override;
    uint64_t discarded_samples() const override;
private:
    bool trace_chunk();
    RenderContext& ctx_;
    PhotonEmission emission_;
    std::unique_ptr<Buffer> emitters_, params_, film_, counters_;
    Stage trace_;
    Pass pass_;
    int pass_slot_ = 0;
    uint32_t paths_ = 0, next_path_ = 0, paths_per_launch_ = 0;
    uint64_t passes_ = 0;
};

}  // namespace caustic
