// fixed_film.h - the image of a render spread over devices (unit_render.h), merged from its
// units in 64-bit fixed point: integer sums do not depend on the order in which the units arrive,
// so the image is the same whichever device rendered which unit.
//
// A value v is kept as round(v * 2^32) in an unsigned 64-bit sum (the light tracer's own film,
// cl/util/atomics.h, uses the same scale, so its passes add in unchanged): a resolution of 2.3e-10
// and a largest sum of 2^32 = 4.29e9 per pixel and channel, e.g. 10^5 samples of a pixel whose
// mean is 4.3e4, or a 4K film of 10^10 light paths (1,200 a pixel) that reach 3.6e6 each. Every
// estimate here is non-negative (a negative or non-finite sample is discarded on the device). A
// sum that would pass the limit is held at it and counted once (saturated()), never wrapped.
#pragma once
#include <cstdint>
#include <vector>

#include "image_io.h"

namespace caustic {

class FixedFilm {
public:
    // How the sums become the image: per pixel over its kept samples (the camera's estimators),
    // over the light paths traced, in full passes of the film (the light tracer), or over the
    // weights of whole images (the chains of ppm and sppm, each weighted by its passes).
    enum class Mean { PerPixel, PerPass, PerWeight };
    static constexpr double kScale = 4294967296.0;  // 2^32 steps per unit
    FixedFilm() = default;
    FixedFilm(int width, int height, Mean mean);
    // A per-pixel unit: the r, g, b sums of each pixel and the samples it kept.
    void add_pixel_sums(const std::vector<double>& rgb, const std::vector<uint32_t>& kept, uint32_t samples);
    // A light-tracing unit: its film already in fixed point, of `paths` light paths, full_pass a full pass.
    void add_pass_film(const std::vector<uint64_t>& fixed, uint64_t paths, uint64_t full_pass);
    // Sums already in fixed point (a device's, cl/film.h): 3 a pixel, the kept samples a pixel
    // (PerPixel; else empty), their samples or paths, and the sums the device held at the limit.
    void add_fixed_sums(const std::vector<uint64_t>& sums, const std::vector<uint32_t>& kept, uint64_t samples, uint64_t full_pass,
                        uint64_t saturated);
    // A chain's image, weighted (its passes).
    void add_weighted_image(const Image& image, uint64_t weight);
    void add(const FixedFilm& other);
    Image image() const;
    uint64_t samples() const { return samples_; }  // per pixel (PerPixel), light paths (PerPass), the weights (PerWeight)
    uint64_t discarded() const;                     // samples left out of the per-pixel means
    uint64_t saturated() const { return saturated_; }  // sums that reached the limit (each counted once)
    int width() const { return width_; }
    int height() const { return height_; }
    Mean mean() const { return mean_; }
    // the raw sums, for a checkpoint (checkpoint.h); add_fixed_sums restores them
    const std::vector<uint64_t>& sums() const { return sum_; }
    std::vector<uint32_t> kept() const { return std::vector<uint32_t>(kept_.begin(), kept_.end()); }
    uint64_t full_pass() const { return full_pass_; }
private:
    void add_value(uint64_t& sum, uint64_t v);
    int width_ = 0, height_ = 0;
    Mean mean_ = Mean::PerPixel;
    std::vector<uint64_t> sum_;   // 3 a pixel
    std::vector<uint64_t> kept_;  // PerPixel: a pixel's kept samples
    uint64_t samples_ = 0, full_pass_ = 1, saturated_ = 0;
};

// v * 2^32 rounded, for v >= 0 and finite; false where it passes the 64-bit range.
bool to_fixed_64(double v, uint64_t& out);

}  // namespace caustic
