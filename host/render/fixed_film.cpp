#include "fixed_film.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace caustic {

bool to_fixed_64(double v, uint64_t& out) {
    double x = std::floor(v * FixedFilm::kScale + 0.5);  // as cl/film.h rounds
    if (!(x >= 0.0)) { out = 0; return true; }  // NaN or negative: never sent (discarded on the device)
    if (x >= 18446744073709551616.0) { out = UINT64_MAX; return false; }
    out = (uint64_t)x;
    return true;
}

FixedFilm::FixedFilm(int width, int height, Mean mean)
    : width_(width), height_(height), mean_(mean), sum_((size_t)width * height * 3, 0) {
    if (mean == Mean::PerPixel) kept_.assign((size_t)width * height, 0);
}

// A sum that reaches the limit is counted once, when it gets there.
void FixedFilm::add_value(uint64_t& sum, uint64_t v) {
    uint64_t s;
    if (__builtin_add_overflow(sum, v, &s)) s = UINT64_MAX;
    if (s == UINT64_MAX && sum != UINT64_MAX) ++saturated_;
    sum = s;
}

void FixedFilm::add_pixel_sums(const std::vector<double>& rgb, const std::vector<uint32_t>& kept, uint32_t samples) {
    if (mean_ != Mean::PerPixel || rgb.size() != sum_.size() || kept.size() != kept_.size())
        throw std::logic_error("FixedFilm::add_pixel_sums: a unit of another film");
    for (size_t i = 0; i < sum_.size(); ++i) {
        uint64_t v;
        to_fixed_64(rgb[i], v);  // UINT64_MAX past the range: the sum reaches the limit
        add_value(sum_[i], v);
    }
    for (size_t i = 0; i < kept_.size(); ++i) kept_[i] += kept[i];
    samples_ += samples;
}

void FixedFilm::add_pass_film(const std::vector<uint64_t>& fixed, uint64_t paths, uint64_t full_pass) {
    if (mean_ != Mean::PerPass || fixed.size() != sum_.size() || full_pass == 0)
        throw std::logic_error("FixedFilm::add_pass_film: a unit of another film");
    for (size_t i = 0; i < sum_.size(); ++i) add_value(sum_[i], fixed[i]);
    samples_ += paths;
    full_pass_ = full_pass;
}

void FixedFilm::add_fixed_sums(const std::vector<uint64_t>& sums, const std::vector<uint32_t>& kept, uint64_t samples,
                               uint64_t full_pass, uint64_t saturated) {
    if (sums.size() != sum_.size() || kept.size() != kept_.size() || full_pass == 0)
        throw std::logic_error("FixedFilm::add_fixed_sums: sums of another film");
    for (size_t i = 0; i < sum_.size(); ++i) add_value(sum_[i], sums[i]);
    for (size_t i = 0; i < kept_.size(); ++i) kept_[i] += kept[i];
    samples_ += samples;
    full_pass_ = full_pass;
    saturated_ += saturated;
}

void FixedFilm::add_weighted_image(const Image& image, uint64_t weight) {
    if (mean_ != Mean::PerWeight || image.rgb.size() != sum_.size())
        throw std::logic_error("FixedFilm::add_weighted_image: an image of another size");
    for (size_t i = 0; i < sum_.size(); ++i) {
        uint64_t v;
        to_fixed_64((double)image.rgb[i] * (double)weight, v);
        add_value(sum_[i], v);
    }
    samples_ += weight;
}

void FixedFilm::add(const FixedFilm& o) {
    if (o.sum_.empty()) return;
    if (sum_.empty()) { *this = o; return; }
    if (o.mean_ != mean_ || o.sum_.size() != sum_.size()) throw std::logic_error("FixedFilm::add: another film");
    for (size_t i = 0; i < sum_.size(); ++i) add_value(sum_[i], o.sum_[i]);
    for (size_t i = 0; i < kept_.size(); ++i) kept_[i] += o.kept_[i];
    samples_ += o.samples_;
    saturated_ += o.saturated_;
    full_pass_ = std::max(full_pass_, o.full_pass_);
}

uint64_t FixedFilm::discarded() const {
    uint64_t total = 0;
    for (uint64_t k : kept_) total += samples_ - k;
    return total;
}

Image FixedFilm::image() const {
    size_t pixels = (size_t)width_ * height_;
    Image img{width_, height_, std::vector<float>(pixels * 3, 0.0f)};
    for (size_t i = 0; i < pixels; ++i) {
        // the light tracer's passes as full ones (ptracer.cpp's normalisation); a pixel's kept samples
        double count = mean_ == Mean::PerPass ? (double)samples_ / (double)full_pass_
                       : mean_ == Mean::PerWeight ? (double)samples_ : (double)kept_[i];
        if (!(count > 0)) continue;
        for (int c = 0; c < 3; ++c) {
            double v = (double)sum_[3 * i + c] / (kScale * count);
            img.rgb[3 * i + c] = std::isfinite(v) ? (float)std::min(v, 3.0e38) : 0.0f;
        }
    }
    return img;
}

}  // namespace caustic
