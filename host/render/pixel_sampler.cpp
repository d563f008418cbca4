#include "pixel_sampler.h"

#include <algorithm>
#include <chrono>

namespace caustic {

PixelSampler::PixelSampler(RenderContext& ctx, Program& program) : ctx_(ctx) {
    const auto& s = ctx.settings;
    size_t pixels = (size_t)s.width * s.height;
    film_ = std::make_unique<DeviceFilm>(ctx.device, program, s.width, s.height);
    rays_buf_ = ctx.device.alloc(sizeof(uint64_t));
    ctx.device.fill_zero(*rays_buf_);
    uint32_t budget = s.max_samples_per_launch ? s.max_samples_per_launch
                                               : (ctx.device.info().is_gpu ? (1u << 24) : (1u << 20));
    chunk_cap_ = (uint32_t)std::max<size_t>(1, std::min<size_t>(256, budget / pixels));
    target_ = s.spp;
}

void PixelSampler::set_range(uint64_t first, uint32_t count) {
    film_->clear();
    chunks_.rewind();
    pending_ = 0;
    first_ = first;
    target_ = count;
    unit_ = true;
}

void PixelSampler::bind(Stage* stage, int first_sample_slot, int sample_count_slot) {
    stage_ = stage;
    first_slot_ = first_sample_slot;
    count_slot_ = sample_count_slot;
    if (count_slot_ < 0) chunk_cap_ = chunk_ = 1;
    chunks_ = ChunkedLaunch(*stage, ctx_.launch_policy());
}

void PixelSampler::reset() {
    film_->clear();
    ctx_.device.fill_zero(*rays_buf_);
    chunk_ = 1;
    pending_ = 0;
    first_ = 0;
    target_ = ctx_.settings.spp;
    unit_ = false;
    chunks_.rewind();
}

void PixelSampler::begin_unit(const UnitPlan& plan, uint64_t index) {
    uint64_t first = index * plan.per_unit;
    set_range(first, (uint32_t)std::min<uint64_t>(plan.per_unit, plan.work - std::min(plan.work, first)));
}

bool PixelSampler::launch_step() {
    const auto& s = ctx_.settings;
    if (pending_ == 0) {  // a new pass
        uint32_t have = (uint32_t)film_->samples_per_pixel();
        if (have >= target_) return true;
        uint32_t n = unit_ && count_slot_ >= 0 ? (uint32_t)target_ - have : std::min<uint32_t>(chunk_, (uint32_t)target_ - have);
        started_ = std::chrono::steady_clock::now();
        if (!unit_ && s.has_deadline && last_ms_per_sample_ > 0) {
            // the last pass's cost per sample tells how many fit before the deadline (one at least)
            double left_ms = std::chrono::duration<double, std::milli>(s.deadline - started_).count();
            n = (uint32_t)std::max(1.0, std::min((double)n, std::floor(left_ms / last_ms_per_sample_)));
        }
        stage_->set_u32(first_slot_, (uint32_t)(first_ + have));
        if (count_slot_ >= 0) stage_->set_u32(count_slot_, n);
        chunks_.rewind();
        bool whole = chunks_.step((size_t)s.width * s.height, 0, n);
        pending_ = n;  // after the first chunk: a cancelled one (it throws) leaves no pass begun
        return whole;
    }
    return chunks_.step((size_t)s.width * s.height, 0, pending_);
}

void PixelSampler::end_chunk() {
    const auto& s = ctx_.settings;
    uint32_t n = pending_;
    if (n == 0) return;
    pending_ = 0;
    film_->accumulate(n);
    if (unit_) return;  // a unit's pass is the whole unit: nothing to plan
    if (!s.has_deadline && !s.adaptive_launches) {
        // the fixed schedule needs no time: no wait inside a frame
        chunk_ = std::min(chunk_ * 2, chunk_cap_);
        return;
    }
    ctx_.device.finish();
    double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started_).count();
    last_ms_per_sample_ = ms / n;
    if (s.adaptive_launches) {
        // grow the launch until it takes about the target time (launch overhead, readback)
        uint32_t cap = count_slot_ < 0 ? 1u : 1024u;
        if (ms < s.launch_target_ms * 0.5 && chunk_ < cap) chunk_ *= 2;
        else if (ms > s.launch_target_ms * 2.0 && chunk_ > 1) chunk_ /= 2;
    } else {
        chunk_ = std::min(chunk_ * 2, chunk_cap_);
    }
}

uint64_t PixelSampler::rays() const {
    uint64_t rays = 0;
    ctx_.device.download(*rays_buf_, &rays, sizeof rays);
    return rays;
}

void PixelSampler::fill_progress(Progress& p) const {
    p.spp = film_->samples_per_pixel();
    p.target_spp = ctx_.settings.spp;
    p.rays += rays();
    p.fraction = p.target_spp ? (double)p.spp / p.target_spp : 1.0;
}

}  // namespace caustic
