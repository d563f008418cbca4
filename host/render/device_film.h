// device_film.h - the accumulated image of the per-pixel integrators, kept on the device
// (cl/film.h): a launch writes its float sums into sums(), accumulate() folds them into the
// double film there, and only image() reads anything back. A device without doubles folds on
// the host instead (the same arithmetic, so the same image).
#pragma once
#include <memory>
#include <vector>

#include "backend.h"
#include "film.h"
#include "image_io.h"
#include "stage.h"

namespace caustic {

class DeviceFilm {
public:
    DeviceFilm(Device& device, Program& program, int width, int height);
    Buffer& sums() { return *sums_; }  // float4 per pixel: r, g, b sums and discarded samples
    void accumulate(uint32_t samples);  // samples per pixel in sums()
    void clear();
    int width() const { return width_; }
    int height() const { return height_; }
    uint64_t samples_per_pixel() const { return spp_; }
    uint64_t discarded() const;  // reads back the kept-sample counts
    std::vector<float> mean() const;  // reads back; never NaN
    // Reads back the raw sums (3 a pixel) and each pixel's kept samples (a unit's merge: fixed_film.h).
    void read_sums(std::vector<double>& rgb, std::vector<uint32_t>& kept) const;
    Image image() const { return Image{width_, height_, mean()}; }
    bool on_device() const { return accumulate_.valid(); }
    // The double sums (3 a pixel) and kept samples on the device (on_device() only).
    Buffer& film_buffer() { return *film_; }
    Buffer& kept_buffer() { return *kept_; }
private:
    Device& device_;
    int width_, height_;
    size_t pixels_;
    uint64_t spp_ = 0;
    std::unique_ptr<Buffer> sums_, film_, kept_;
    Stage accumulate_;
    int samples_slot_ = 0;
    Film host_;                        // fallback without device doubles
    mutable std::vector<float4> staging_;
};

}  // namespace caustic
