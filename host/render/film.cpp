#include "film.h"

#include <cmath>

namespace caustic {

void Film::accumulate(const std::vector<float4>& sums, uint32_t samples) {
    size_t n = (size_t)width_ * height_;
    for (size_t i = 0; i < n; ++i) {
        const float4& s = sums[i];
        if (s.w > 0.0f) {
            // discarded samples are left out of that pixel's mean, not counted as black
            if (kept_.empty()) kept_.assign(n, (uint32_t)spp_);
            discarded_ += (uint64_t)s.w;
        }
        if (!kept_.empty()) kept_[i] += samples - (uint32_t)s.w;
        sum_[3 * i] += s.x;
        sum_[3 * i + 1] += s.y;
        sum_[3 * i + 2] += s.z;
    }
    spp_ += samples;
}

std::vector<uint32_t> Film::kept() const {
    if (!kept_.empty()) return kept_;
    return std::vector<uint32_t>((size_t)width_ * height_, (uint32_t)spp_);
}

void Film::clear() {
    std::fill(sum_.begin(), sum_.end(), 0.0);
    kept_.clear();
    spp_ = discarded_ = 0;
}

std::vector<float> Film::mean() const {
    size_t n = (size_t)width_ * height_;
    std::vector<float> out(n * 3, 0.0f);
    for (size_t i = 0; i < n; ++i) {
        double count = kept_.empty() ? (double)spp_ : (double)kept_[i];
        if (count <= 0) continue;
        for (int c = 0; c < 3; ++c) {
            double v = sum_[3 * i + c] / count;
            out[3 * i + c] = std::isfinite(v) ? (float)std::min(v, 3.0e38) : 0.0f;
        }
    }
    return out;
}

}  // namespace caustic
