// camera_integrator.h - the host side of the integrators that estimate each pixel from
// independent camera samples: whitted and path (the unbiased reference). Its pass is one stage,
// render_camera over the film a few samples per pixel at a time, folded into the device film.
#pragma once
#include "device_film.h"
#include "integrator.h"
#include "pass.h"
#include "stage.h"

namespace caustic {

class CameraIntegrator : public Integrator {
public:
    enum Kind { Whitted = 0, Path = 1 };  // INTEGRATOR_* of cl/kernels.cl
    CameraIntegrator(RenderContext& ctx, Kind kind) : ctx_(ctx), kind_(kind) {}
    std::string name() const override { return kind_ == Path ? "path" : "whitted"; }
    void prepare() override;
    bool iterate() override;
    bool done() const override { return film_->samples_per_pixel() >= ctx_.settings.spp; }
    void reset(ResetScope) override { film_->clear(); rays_ = 0; chunk_ = 1; }
    Image image() const override { return film_->image(); }
    Progress progress() const override;
    uint64_t discarded_samples() const override { return film_->discarded(); }
    std::vector<std::string> debug_views() const override { return {"image", "BVH heat map"}; }
    Image debug_view(int index) override;
private:
    bool render_chunk();
    RenderContext& ctx_;
    Kind kind_;
    std::unique_ptr<DeviceFilm> film_;
    Stage render_, heatmap_;
    Pass pass_;
    std::unique_ptr<Buffer> rays_buf_;
    int first_sample_slot_ = 0, sample_count_slot_ = 0;
    uint32_t chunk_ = 1, chunk_cap_ = 1;
    uint64_t rays_ = 0;
};

}  // namespace caustic
