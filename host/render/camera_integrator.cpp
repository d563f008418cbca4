#include "camera_integrator.h"

#include "render_options.h"
#include "scene/scene_error.h"

#include <algorithm>
#include <chrono>

namespace caustic {

void CameraIntegrator::prepare() {
    const auto& s = ctx_.settings;
    film_ = Film(s.width, s.height);
    Program& prog = ctx_.programs.get(ctx_.defines());
    kernel_ = prog.kernel("render_camera");
    rr_depth_ = integrator_param_int(s.params, "rr_depth", 5);
    if (rr_depth_ < 1) throw InputError("integrator", 0, "rr_depth must be at least 1");
    nan_period_ = (uint32_t)integrator_param_int(s.params, "debug_nan_period", 0);
    heatmap_ = prog.kernel("bvh_heatmap");
    size_t pixels = (size_t)s.width * s.height;
    out_ = ctx_.device.alloc(pixels * sizeof(float4));
    rays_buf_ = ctx_.device.alloc(sizeof(uint32_t));
    host_.resize(pixels);
    uint32_t budget = s.max_samples_per_launch ? s.max_samples_per_launch
                                               : (ctx_.device.info().is_gpu ? (1u << 24) : (1u << 20));
    chunk_cap_ = (uint32_t)std::max<size_t>(1, std::min<size_t>(256, budget / pixels));
    chunk_ = 1;
    arg_ = ctx_.dscene.bind(*kernel_);
    kernel_->set_buffer(arg_, *out_);
    kernel_->set_buffer(arg_ + 1, *rays_buf_);
}

bool CameraIntegrator::iterate() {
    const auto& s = ctx_.settings;
    uint32_t have = (uint32_t)film_.samples_per_pixel();
    if (have >= s.spp) return false;
    uint32_t n = std::min(chunk_, s.spp - have);
    auto t0 = std::chrono::steady_clock::now();
    ctx_.device.fill_zero(*rays_buf_);
    kernel_->set_u32(arg_ + 2, have);
    kernel_->set_u32(arg_ + 3, n);
    kernel_->set_u32(arg_ + 4, s.seed);
    kernel_->set_u32(arg_ + 5, (uint32_t)kind_);
    kernel_->set_u32(arg_ + 6, (uint32_t)rr_depth_);
    kernel_->set_u32(arg_ + 7, nan_period_);
    kernel_->launch((size_t)s.width * s.height);
    ctx_.device.download(*out_, host_.data(), host_.size() * sizeof(float4));
    uint32_t rays = 0;
    ctx_.device.download(*rays_buf_, &rays, sizeof rays);
    double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    film_.accumulate(host_, n);
    rays_ += rays;
    if (s.adaptive_launches) {
        // grow the launch until it takes about the target time (launch overhead, readback)
        if (ms < s.launch_target_ms * 0.5 && chunk_ < 1024) chunk_ *= 2;
        else if (ms > s.launch_target_ms * 2.0 && chunk_ > 1) chunk_ /= 2;
    } else {
        chunk_ = std::min(chunk_ * 2, chunk_cap_);
    }
    return film_.samples_per_pixel() < s.spp;
}

Image CameraIntegrator::image() const {
    return Image{film_.width(), film_.height(), film_.mean()};
}

Progress CameraIntegrator::progress() const {
    Progress p;
    p.spp = film_.samples_per_pixel();
    p.target_spp = ctx_.settings.spp;
    p.rays = rays_;
    p.fraction = p.target_spp ? (double)p.spp / p.target_spp : 1.0;
    return p;
}

Image CameraIntegrator::debug_view(int index) {
    if (index == 0) return image();
    const auto& s = ctx_.settings;
    heatmap_->set_buffer(ctx_.dscene.bind(*heatmap_), *out_);
    heatmap_->launch((size_t)s.width * s.height);
    ctx_.device.download(*out_, host_.data(), host_.size() * sizeof(float4));
    float mx = 1.0f;
    for (const auto& v : host_) mx = std::max(mx, v.x);
    Image img{s.width, s.height, std::vector<float>(host_.size() * 3)};
    for (size_t i = 0; i < host_.size(); ++i) {
        float t = host_[i].x / mx;  // blue -> red by node visits
        img.rgb[3 * i] = t;
        img.rgb[3 * i + 1] = 1.0f - std::abs(2.0f * t - 1.0f);
        img.rgb[3 * i + 2] = 1.0f - t;
    }
    return img;
}

}  // namespace caustic
