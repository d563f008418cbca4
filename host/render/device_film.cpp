#include "device_film.h"

#include <algorithm>
#include <cmath>

namespace caustic {

DeviceFilm::DeviceFilm(Device& device, Program& program, int width, int height)
    : device_(device), width_(width), height_(height), pixels_((size_t)width * height) {
    sums_ = device.alloc(pixels_ * sizeof(float4));
    try {
        accumulate_ = Stage(program, "film_accumulate");
    } catch (const DeviceError&) {
        accumulate_ = Stage();  // no cl_khr_fp64: the kernel is not compiled in
    }
    if (accumulate_.valid()) {
        film_ = device.alloc(pixels_ * 3 * sizeof(double));
        kept_ = device.alloc(pixels_ * sizeof(uint32_t));
        accumulate_.buffers(*film_, *kept_, *sums_);
        samples_slot_ = accumulate_.u32(0);
        accumulate_.warm_up(pixels_, pixels_);
    } else {
        host_ = Film(width, height);
    }
    clear();
}

void DeviceFilm::clear() {
    spp_ = 0;
    if (accumulate_.valid()) {
        device_.fill_zero(*film_);
        device_.fill_zero(*kept_);
    } else {
        host_.clear();
    }
}

void DeviceFilm::accumulate(uint32_t samples) {
    if (accumulate_.valid()) {
        accumulate_.set_u32(samples_slot_, samples);
        accumulate_.launch(pixels_);
    } else {
        staging_.resize(pixels_);
        device_.download(*sums_, staging_.data(), pixels_ * sizeof(float4));
        host_.accumulate(staging_, samples);
    }
    spp_ += samples;
}

uint64_t DeviceFilm::discarded() const {
    if (!accumulate_.valid()) return host_.discarded();
    std::vector<uint32_t> kept(pixels_);
    device_.download(*kept_, kept.data(), pixels_ * sizeof(uint32_t));
    uint64_t total = 0;
    for (uint32_t k : kept) total += spp_ - k;
    return total;
}

void DeviceFilm::read_sums(std::vector<double>& rgb, std::vector<uint32_t>& kept) const {
    if (!accumulate_.valid()) {
        rgb = host_.sums();
        kept = host_.kept();
        return;
    }
    rgb.resize(pixels_ * 3);
    kept.resize(pixels_);
    device_.download(*film_, rgb.data(), rgb.size() * sizeof(double));
    device_.download(*kept_, kept.data(), kept.size() * sizeof(uint32_t));
}

std::vector<float> DeviceFilm::mean() const {
    if (!accumulate_.valid()) return host_.mean();
    std::vector<double> sum(pixels_ * 3);
    std::vector<uint32_t> kept(pixels_);
    device_.download(*film_, sum.data(), sum.size() * sizeof(double));
    device_.download(*kept_, kept.data(), kept.size() * sizeof(uint32_t));
    std::vector<float> out(pixels_ * 3, 0.0f);
    for (size_t i = 0; i < pixels_; ++i) {
        double count = (double)kept[i];
        if (count <= 0) continue;
        for (int c = 0; c < 3; ++c) {
            double v = sum[3 * i + c] / count;
            out[3 * i + c] = std::isfinite(v) ? (float)std::min(v, 3.0e38) : 0.0f;
        }
    }
    return out;
}

}  // namespace caustic
