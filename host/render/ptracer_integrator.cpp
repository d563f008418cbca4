#include "ptracer_integrator.h"

#include <algorithm>
#include <cmath>


namespace caustic {

void PtracerIntegrator::prepare() {
    const auto& s = ctx_.settings;
    Device& dev = ctx_.device;
    paths_ = (uint32_t)std::min<uint64_t>((uint64_t)s.width * s.height, 1u << 26);
    int max_photon_depth = ctx_.param_int("max_photon_depth");  // 1 .. 1024: the registry's range
    Program& prog = ctx_.program();  // after the parameters' checks: bad input costs no compile
    emission_ = plan_photon_emission(ctx_.gpu, paths_);
    PhotonTraceParams tp = make_trace_params(ctx_.gpu, emission_, paths_, 0u, s.seed, (uint32_t)max_photon_depth, 0u);
    emitters_ = dev.upload_new(emission_.emitters.data(), emission_.emitters.size() * sizeof(PhotonEmitter));
    params_ = dev.upload_new(&tp, sizeof tp);
    film_ = dev.alloc((size_t)s.width * s.height * 3 * sizeof(uint64_t));
    counters_ = dev.alloc(4 * sizeof(uint32_t));
    trace_ = Stage(prog, "light_trace");
    trace_.scene(ctx_.dscene);
    trace_.buffers(*emitters_, *params_, *film_, *counters_);
    pass_slot_ = trace_.u32(0);
    // a GPU takes a pass in one launch; PoCL in launches of 2^16 paths (preview frames)
    paths_per_launch_ = dev.info().is_gpu ? paths_ : std::min<uint32_t>(paths_, kCpuPathsPerLaunch);
    trace_.warm_up_chunks(paths_, paths_per_launch_);  // trace_chunk()'s launches
    pass_.add("light_trace", [this] { return trace_chunk(); });
    reset(ResetScope::Scene);
}

void PtracerIntegrator::reset(ResetScope) {
    ctx_.device.fill_zero(*film_);
    ctx_.device.fill_zero(*counters_);
    passes_ = 0;
    next_path_ = 0;
    pass_.rewind();
}

bool PtracerIntegrator::trace_chunk() {
    uint32_t n = std::min(paths_per_launch_, paths_ - next_path_);
    trace_.set_u32(pass_slot_, (uint32_t)passes_);
    trace_.launch(n, next_path_);
    next_path_ += n;
    if (next_path_ < paths_) return false;
    next_path_ = 0;
    ++passes_;
    return true;
}

bool PtracerIntegrator::iterate() {
    if (done()) return false;
    pass_.run_next();
    return !done();
}

Image PtracerIntegrator::image() const {
    const auto& s = ctx_.settings;
    size_t n = (size_t)s.width * s.height * 3;
    std::vector<uint64_t> fixed(n);
    ctx_.device.download(*film_, fixed.data(), n * sizeof(uint64_t));
    Image img{s.width, s.height, std::vector<float>(n, 0.0f)};
    if (passes_ == 0) return img;
    double scale = 1.0 / (4294967296.0 * (double)passes_);  // FIXED_SCALE of cl/util/atomics.h
    for (size_t i = 0; i < n; ++i) {
        double v = (double)fixed[i] * scale;
        img.rgb[i] = std::isfinite(v) ? (float)std::min(v, 3.0e38) : 0.0f;
    }
    return img;
}

Progress PtracerIntegrator::progress() const {
    Progress p;
    p.stage = pass_.current();
    p.spp = passes_;
    p.passes = passes_;
    p.target_spp = ctx_.settings.spp;
    p.photons = passes_ * paths_ + next_path_;
    p.fraction = p.target_spp ? (double)passes_ / p.target_spp : 1.0;
    uint32_t c[4];
    ctx_.device.download(*counters_, c, sizeof c);
    p.rays = (uint64_t)c[0] | ((uint64_t)c[1] << 32);
    return p;
}

uint64_t PtracerIntegrator::discarded_samples() const {
    uint32_t c[4];
    ctx_.device.download(*counters_, c, sizeof c);
    return c[2];
}

}  // namespace caustic
