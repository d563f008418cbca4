// pixel_sampler.h - the host side of a per-pixel estimator stage (render_camera, or
// eye_hit_points followed by other stages over the same pixels): runs it over the film a few
// samples per pixel at a time (a "pass" of the film) and folds each pass into the device film. A
// pass is launched in chunks of pixels (chunked_launch.h), one chunk a call. The samples per
// pass double from 1 up to a cap set by the device and the film size (deterministic, so the same
// seed gives the same image bit for bit), or adapt to the time in the preview and under a
// deadline. A stage that takes one sample per launch (no count argument) runs one sample a pass.
// The host waits for a pass only when it needs its time (a deadline, adaptive launches); the ray
// counter is read when progress is asked for.
#pragma once
#include <chrono>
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
    // The stage to launch and its argument slots of the first sample and the sample count (-1:
    // the stage takes one sample a launch).
    void bind(Stage* stage, int first_sample_slot, int sample_count_slot = -1);
    // The next chunk of the pass, and the fold once the pass is launched whole: true when it was
    // (a pass step, complete then).
    bool run_chunk() {
        if (!launch_step()) return false;
        end_chunk();
        return true;
    }
    // The two halves, for an integrator that launches stages of its own in between: the next
    // chunk of pixels of the pass (a new pass begins when none is under way; true once the whole
    // film is launched, or when every sample is done and nothing was), then the fold.
    bool launch_step();
    void end_chunk();
    // The warm-up of the bound stage: the launch sizes a pass uses.
    void warm_up() { chunks_.warm_up((size_t)ctx_.settings.width * ctx_.settings.height); }
    bool done() const { return film_->samples_per_pixel() >= target_; }
    void reset();
    // A unit of a render spread over devices (unit_render.h): the film cleared, then samples
    // first .. first + count - 1 of every pixel, as one pass (its split must not depend on the
    // device or the clock: the unit is rendered whole, or dropped when the render stops).
    void set_range(uint64_t first, uint32_t count);
    // Unit `index` of the plan (its sample range, set_range), and the finished unit into a merged film.
    void begin_unit(const UnitPlan& plan, uint64_t index);
    void add_unit(UnitSink& sink) { sink.add_pixel_unit(*film_); }
    // The first sample of the pass under way, or of the next one (the film's samples after the range's first).
    uint64_t sample_index() const { return first_ + film_->samples_per_pixel(); }
    uint32_t samples_per_launch() const { return chunk_; }  // of the next launch, before the deadline cap
    uint64_t rays() const;
    void fill_progress(Progress& p) const;
private:
    RenderContext& ctx_;
    std::unique_ptr<DeviceFilm> film_;
    std::unique_ptr<Buffer> rays_buf_;
    Stage* stage_ = nullptr;
    int first_slot_ = 0, count_slot_ = 0;
    uint32_t chunk_ = 1, chunk_cap_ = 1;
    uint32_t pending_ = 0;  // samples of the pass begun
    uint64_t first_ = 0;    // the sample the film's first is (set_range)
    uint64_t target_ = 0;   // samples the film is to hold: --spp, or the unit's
    bool unit_ = false;     // a unit: one pass of target_ samples
    ChunkedLaunch chunks_;
    std::chrono::steady_clock::time_point started_;
    double last_ms_per_sample_ = 0;
};

}  // namespace caustic
