// pixel_sampler.h - the host side of a per-pixel estimator stage (render_camera,
// photon_map_gather): launches it over the film a few samples per pixel at a time and folds each
// launch into the device film. The samples per launch double from 1 up to a cap set by the device
// and the film size (deterministic, so the same seed gives the same image bit for bit), or adapt
// to a target launch time in the preview.
#pragma once
#include <memory>

#include "device_film.h"
#include "integrator.h"
#include "stage.h"

namespace caustic {

class PixelSampler {
public:
    PixelSampler(RenderContext& ctx, Program& program);
    DeviceFilm& film() { return *film_; }
    const DeviceFilm& film() const { return *film_; }
    Buffer& ray_counter() { return *rays_buf_; }
    // The stage to launch and its argument slots of the first sample and the sample count.
    void bind(Stage* stage, int first_sample_slot, int sample_count_slot);
    // One launch of the stage and its accumulation; true (a pass step that is always complete).
    bool run_chunk();
    bool done() const { return film_->samples_per_pixel() >= ctx_.settings.spp; }
    void reset() { film_->clear(); rays_ = 0; chunk_ = 1; }
    uint32_t samples_per_launch() const { return chunk_; }  // of the next launch, before the deadline cap
    uint64_t rays() const { return rays_; }
    void fill_progress(Progress& p) const;
private:
    RenderContext& ctx_;
    std::unique_ptr<DeviceFilm> film_;
    std::unique_ptr<Buffer> rays_buf_;
    Stage* stage_ = nullptr;
    int first_slot_ = 0, count_slot_ = 0;
    uint32_t chunk_ = 1, chunk_cap_ = 1;
    double last_ms_per_sample_ = 0;
    uint64_t rays_ = 0;
};

}  // namespace caustic
