#include "pixel_sampler.h"

#include <algorithm>
#include <chrono>

namespace caustic {

PixelSampler::PixelSampler(RenderContext& ctx, Program& program) : ctx_(ctx) {
    const auto& s = ctx.settings;
    size_t pixels = (size_t)s.width * s.height;
    film_ = std::make_unique<DeviceFilm>(ctx.device, program, s.width, s.height);
    rays_buf_ = ctx.device.alloc(sizeof(uint32_t));
    uint32_t budget = s.max_samples_per_launch ? s.max_samples_per_launch
                                               : (ctx.device.info().is_gpu ? (1u << 24) : (1u << 20));
    chunk_cap_ = (uint32_t)std::max<size_t>(1, std::min<size_t>(256, budget / pixels));
}

void PixelSampler::bind(Stage* stage, int first_sample_slot, int sample_count_slot) {
    stage_ = stage;
    first_slot_ = first_sample_slot;
    count_slot_ = sample_count_slot;
}

bool PixelSampler::run_chunk() {
    const auto& s = ctx_.settings;
    uint32_t have = (uint32_t)film_->samples_per_pixel();
    if (have >= s.spp) return true;
    uint32_t n = std::min(chunk_, s.spp - have);
    auto t0 = std::chrono::steady_clock::now();
    if (s.has_deadline && last_ms_per_sample_ > 0) {
        // the last launch's cost per sample tells how many fit before the deadline (one at least)
        double left_ms = std::chrono::duration<double, std::milli>(s.deadline - t0).count();
        n = (uint32_t)std::max(1.0, std::min((double)n, std::floor(left_ms / last_ms_per_sample_)));
    }
    ctx_.device.fill_zero(*rays_buf_);
    stage_->set_u32(first_slot_, have);
    stage_->set_u32(count_slot_, n);
    stage_->launch((size_t)s.width * s.height);
    film_->accumulate(n);
    uint32_t rays = 0;
    ctx_.device.download(*rays_buf_, &rays, sizeof rays);  // also waits for the launch
    double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    rays_ += rays;
    last_ms_per_sample_ = ms / n;
    if (s.adaptive_launches) {
        // grow the launch until it takes about the target time (launch overhead, readback)
        if (ms < s.launch_target_ms * 0.5 && chunk_ < 1024) chunk_ *= 2;
        else if (ms > s.launch_target_ms * 2.0 && chunk_ > 1) chunk_ /= 2;
    } else {
        chunk_ = std::min(chunk_ * 2, chunk_cap_);
    }
    return true;
}

void PixelSampler::fill_progress(Progress& p) const {
    p.spp = film_->samples_per_pixel();
    p.target_spp = ctx_.settings.spp;
    p.rays += rays_;
    p.fraction = p.target_spp ? (double)p.spp / p.target_spp : 1.0;
}

}  // namespace caustic
