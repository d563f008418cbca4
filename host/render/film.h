// film.h - the accumulated image, in double precision. Kernels return per-launch float sums
// (plus a count of discarded non-finite samples per pixel) that are folded in here.
#pragma once
#include <cstdint>
#include <vector>

#include "common/prelude_cpp.h"

namespace caustic {

class Film {
public:
    Film() = default;
    Film(int w, int h) : width_(w), height_(h), sum_((size_t)w * h * 3, 0.0) {}
    int width() const { return width_; }
    int height() const { return height_; }
    // Adds a launch's per-pixel sums (float4: r, g, b, discarded) of `samples` samples each.
    void accumulate(const std::vector<float4>& sums, uint32_t samples);
    void clear();
    uint64_t samples_per_pixel() const { return spp_; }
    uint64_t discarded() const { return discarded_; }
    // The mean radiance, linear RGB, 3 floats per pixel, top row first. Never NaN.
    std::vector<float> mean() const;
    // The raw sums (3 a pixel) and each pixel's kept samples, for a unit's merge (fixed_film.h).
    const std::vector<double>& sums() const { return sum_; }
    std::vector<uint32_t> kept() const;
private:
    int width_ = 0, height_ = 0;
    std::vector<double> sum_;
    std::vector<uint32_t> kept_;  // per-pixel kept-sample count when some were discarded
    uint64_t spp_ = 0, discarded_ = 0;
};

}  // namespace caustic
