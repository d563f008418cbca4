#include "camera_integrator.h"

#include <algorithm>
#include <chrono>

#include "common/input_error.h"

namespace caustic {

void CameraIntegrator::prepare() {
    const auto& s = ctx_.settings;
    Program& prog = ctx_.program();
    size_t pixels = (size_t)s.width * s.height;
    film_ = std::make_unique<DeviceFilm>(ctx_.device, prog, s.width, s.height);
    rays_buf_ = ctx_.device.alloc(sizeof(uint32_t));
    int rr_depth = kind_ == Path ? ctx_.param_int("rr_depth") : 5;
    if (rr_depth < 1) throw InputError("integrator", 0, "rr_depth must be at least 1");
    uint32_t nan_period = kind_ == Path ? (uint32_t)ctx_.param_int("debug_nan_period") : 0u;

    render_ = Stage(prog, "render_camera");
    render_.scene(ctx_.dscene);
    render_.buffer(film_->sums());
    render_.buffer(*rays_buf_);
    first_sample_slot_ = render_.u32(0);
    sample_count_slot_ = render_.u32(1);
    render_.u32(s.seed);
    render_.u32((uint32_t)kind_);
    render_.u32((uint32_t)rr_depth);
    render_.u32(nan_period);
    pass_.add("render_camera", [this] { return render_chunk(); });

    heatmap_ = Stage(prog, "bvh_heatmap");
    heatmap_.scene(ctx_.dscene);
    heatmap_.buffer(film_->sums());

    uint32_t budget = s.max_samples_per_launch ? s.max_samples_per_launch
                                               : (ctx_.device.info().is_gpu ? (1u << 24) : (1u << 20));
    chunk_cap_ = (uint32_t)std::max<size_t>(1, std::min<size_t>(256, budget / pixels));
    chunk_ = 1;
}

bool CameraIntegrator::render_chunk() {
    const auto& s = ctx_.settings;
    uint32_t have = (uint32_t)film_->samples_per_pixel();
    uint32_t n = std::min(chunk_, s.spp - have);
    auto t0 = std::chrono::steady_clock::now();
    ctx_.device.fill_zero(*rays_buf_);
    render_.set_u32(first_sample_slot_, have);
    render_.set_u32(sample_count_slot_, n);
    render_.launch((size_t)s.width * s.height);
    film_->accumulate(n);
    uint32_t rays = 0;
    ctx_.device.download(*rays_buf_, &rays, sizeof rays);  // also waits for the launch
    double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    rays_ += rays;
    if (s.adaptive_launches) {
        // grow the launch until it takes about the target time (launch overhead, readback)
        if (ms < s.launch_target_ms * 0.5 && chunk_ < 1024) chunk_ *= 2;
        else if (ms > s.launch_target_ms * 2.0 && chunk_ > 1) chunk_ /= 2;
    } else {
        chunk_ = std::min(chunk_ * 2, chunk_cap_);
    }
    return true;
}

bool CameraIntegrator::iterate() {
    if (done()) return false;
    pass_.run_next();
    return !done();
}

Progress CameraIntegrator::progress() const {
    Progress p;
    p.stage = pass_.current();
    p.spp = film_->samples_per_pixel();
    p.target_spp = ctx_.settings.spp;
    p.rays = rays_;
    p.fraction = p.target_spp ? (double)p.spp / p.target_spp : 1.0;
    return p;
}

Image CameraIntegrator::debug_view(int index) {
    if (index == 0) return image();
    const auto& s = ctx_.settings;
    size_t pixels = (size_t)s.width * s.height;
    heatmap_.launch(pixels);
    std::vector<float4> visits(pixels);
    ctx_.device.download(film_->sums(), visits.data(), pixels * sizeof(float4));
    float mx = 1.0f;
    for (const auto& v : visits) mx = std::max(mx, v.x);
    Image img{s.width, s.height, std::vector<float>(pixels * 3)};
    for (size_t i = 0; i < pixels; ++i) {
        float t = visits[i].x / mx;  // blue -> red by node visits
        img.rgb[3 * i] = t;
        img.rgb[3 * i + 1] = 1.0f - std::abs(2.0f * t - 1.0f);
        img.rgb[3 * i + 2] = 1.0f - t;
    }
    return img;
}

}  // namespace caustic
