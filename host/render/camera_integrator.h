// camera_integrator.h - the host side of the integrators that estimate each pixel from
// independent camera samples: whitted and path (the unbiased reference). Its pass is one stage,
// render_camera, run by a PixelSampler.
#pragma once
#include "integrator.h"
#include "pass.h"
#include "pixel_sampler.h"
#include "stage.h"

namespace caustic {

class CameraIntegrator : public Integrator {
public:
    enum Kind { Whitted = 0, Path = 1 };  // INTEGRATOR_* of cl/kernels.cl
    CameraIntegrator(RenderContext& ctx, Kind kind) : ctx_(ctx), kind_(kind) {}
    std::string name() const override { return kind_ == Path ? "path" : "whitted"; }
    void prepare() override;
    bool iterate() override;
    bool done() const override { return sampler_->done(); }
    void reset(ResetScope) override { sampler_->reset(); }
    Image image() const override { return sampler_->film().image(); }
    Progress progress() const override;
    uint64_t discarded_samples() const override { return sampler_->film().discarded(); }
    std::vector<std::string> debug_views() const override { return {"image", "BVH heat map"}; }
    Image debug_view(int index) override;
private:
    RenderContext& ctx_;
    Kind kind_;
    std::unique_ptr<PixelSampler> sampler_;
    Stage render_, heatmap_;
    std::unique_ptr<Buffer> heatmap_out_;
    Pass pass_;
};

}  // namespace caustic
