// camera_integrator.h - the host side of the integrators that estimate each pixel from
// independent camera samples: whitted and path (the unbiased reference). Launches render_camera
// over the film, a few samples per pixel at a time, and folds each launch into the film.
#pragma once
#include "integrator.h"

namespace caustic {

class CameraIntegrator : public Integrator {
public:
    enum Kind { Whitted = 0, Path = 1 };  // INTEGRATOR_* of cl/kernels.cl
    CameraIntegrator(RenderContext& ctx, Kind kind) : ctx_(ctx), kind_(kind) {}
    std::string name() const override { return kind_ == Path ? "path" : "whitted"; }
    void prepare() override;
    bool iterate() override;
    bool done() const override { return film_.samples_per_pixel() >= ctx_.settings.spp; }
    void reset() override { film_.clear(); rays_ = 0; chunk_ = 1; }
    Image image() const override;
    const Film& film() const override { return film_; }
    Progress progress() const override;
    uint64_t discarded_samples() const override { return film_.discarded(); }
    std::vector<std::string> debug_views() const override { return {"image", "BVH heat map"}; }
    Image debug_view(int index) override;
private:
    RenderContext& ctx_;
    Kind kind_;
    int rr_depth_ = 5;
    uint32_t nan_period_ = 0;
    Film film_;
    std::unique_ptr<Kernel> kernel_, heatmap_;
    std::unique_ptr<Buffer> out_, rays_buf_;
    std::vector<float4> host_;
    uint32_t chunk_ = 1, chunk_cap_ = 1;
    int arg_ = 0;  // first argument after the scene arrays
    uint64_t rays_ = 0;
};

}  // namespace caustic
