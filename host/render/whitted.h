// whitted.h - the Whitted ray tracer's host side: launches render_whitted over the film,
// a few samples per pixel at a time, and folds each launch into the double-precision film.
#pragma once
#include "integrator.h"

namespace caustic {

class WhittedIntegrator : public Integrator {
public:
    explicit WhittedIntegrator(RenderContext& ctx) : ctx_(ctx) {}
    std::string name() const override { return "whitted"; }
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
    Film film_;
    std::unique_ptr<Kernel> kernel_, heatmap_;
    std::unique_ptr<Buffer> out_, rays_buf_;
    std::vector<float4> host_;
    uint32_t chunk_ = 1, chunk_cap_ = 1;
    uint64_t rays_ = 0;
};

}  // namespace caustic
