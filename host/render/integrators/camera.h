// camera.h - the camera family: each pixel estimated from independent camera samples, whitted
// (deterministic: direct light, perfect reflection and refraction) and path (the unbiased
// reference: next-event estimation and MIS). Its pass is one stage, render_camera
// (cl/integrators/camera.h), run by a PixelSampler. The parameters: camera.cpp's table.
#pragma once
#include "render/integrator.h"
#include "render/pass.h"
#include "render/pixel_sampler.h"
#include "render/stage.h"

namespace caustic {

class CameraIntegrator : public Integrator {
public:
    enum Kind { Whitted = 0, Path = 1 };  // INTEGRATOR_* of cl/integrators/camera.h
    CameraIntegrator(RenderContext& ctx, Kind kind) : ctx_(ctx), kind_(kind) {}
    std::string name() const override { return ctx_.algorithm.name; }
    void prepare() override;
    bool iterate() override;
    bool done() const override { return sampler_->done(); }
    void reset(ResetScope) override { sampler_->reset(); }
    Image image() const override { return sampler_->film().image(); }
    Progress progress() const override;
    uint64_t discarded_samples() const override { return sampler_->film().discarded(); }
    std::vector<std::string> debug_views() const override { return {"image", "BVH heat map"}; }
    Image debug_view(int index) override;
    UnitPlan unit_plan() const override { return pixel_unit_plan(ctx_.settings, ctx_.settings.spp); }
    void begin_unit(uint64_t index) override {
        sampler_->begin_unit(unit_plan(), index);
        pass_.rewind();
    }
    void add_unit(UnitSink& sink) override { sampler_->add_unit(sink); }
private:
    RenderContext& ctx_;
    Kind kind_;
    std::unique_ptr<PixelSampler> sampler_;
    Stage render_, heatmap_;
    std::unique_ptr<Buffer> heatmap_out_;
    Pass pass_;
};

}  // namespace caustic
