// ptracer.cpp - the light tracer: its registry entry and parameters, then the integrator.
#include "ptracer.h"

#include <algorithm>
#include <cmath>

#include "families.h"

namespace caustic {

std::vector<AlgorithmInfo> ptracer_algorithms() {
    using P = ParamSpec;
    AlgorithmInfo ptracer{
        "ptracer", {"lighttracer"}, "light tracer: light paths connected to the camera (unbiased)", -1, '0',
        {
            P{"photon_count", P::Int, "0", "light paths in all (--photons sets the same); 0: --spp passes of width x height"}
                .in(between(0, 2147483647)),
            P{"max_photon_depth", P::Int, "1024", "light path vertices at most (Russian roulette ends paths)"}.in(between(1, 1024)),
        },
        [](RenderContext& ctx) -> std::unique_ptr<Integrator> { return std::make_unique<PtracerIntegrator>(ctx); }};
    ptracer.photons_replace_spp = true;
    ptracer.light_paths_to_camera = true;
    return in_program({ptracer}, "cl/programs/ptracer.cl");
}

// N light paths go in P = ceil(N / full pass) passes, the first N mod P of them one path longer,
// so that each pass is a whole emission plan (every light its exact share: a pass cut short
// would give its first lights all the paths). A pass of n paths scales its photons' flux by
// n / full pass: the film over (paths so far / full pass) is then the mean over every path, and
// with --spp (every pass full) nothing is scaled.
PtracerIntegrator::PassPlan PtracerIntegrator::make_plan(uint32_t paths, int max_photon_depth) {
    PhotonEmission emission = plan_photon_emission(ctx_.gpu, paths);
    notes_ = emission.notes;  // the shorter plan's, made last: a light the longer one misses it misses too
    double share = (double)paths / full_pass_;
    if (share != 1.0)
        for (auto& e : emission.emitters) e.flux = float4{(float)(e.flux.x * share), (float)(e.flux.y * share), (float)(e.flux.z * share), 0.0f};
    PhotonTraceParams tp = make_trace_params(ctx_.gpu, emission, paths, 0u, ctx_.settings.seed, (uint32_t)max_photon_depth, 0u);
    PassPlan plan;
    plan.paths = paths;
    plan.emitters = ctx_.device.upload_new(emission.emitters.data(), emission.emitters.size() * sizeof(PhotonEmitter));
    plan.params = ctx_.device.upload_new(&tp, sizeof tp);
    return plan;
}

void PtracerIntegrator::prepare() {
    const auto& s = ctx_.settings;
    Device& dev = ctx_.device;
    full_pass_ = (uint32_t)std::min<uint64_t>((uint64_t)s.width * s.height, 1u << 26);
    int max_photon_depth = ctx_.param_int("max_photon_depth");  // 1 .. 1024: the registry's range
    uint64_t total_paths = s.photons ? s.photons : (uint64_t)s.spp * full_pass_;
    Program& prog = ctx_.program();  // after the parameters' checks: bad input costs no compile
    total_passes_ = (total_paths + full_pass_ - 1) / full_pass_;
    uint32_t short_pass = (uint32_t)(total_paths / total_passes_);
    long_passes_ = total_paths % total_passes_;
    plans_.clear();
    if (long_passes_) plans_.push_back(make_plan(short_pass + 1u, max_photon_depth));
    plans_.push_back(make_plan(short_pass, max_photon_depth));
    size_t values = (size_t)s.width * s.height * 3;
    film_ = dev.alloc(values * sizeof(uint64_t));
    pass_film_ = dev.alloc(values * sizeof(uint64_t));
    counters_ = dev.alloc(4 * sizeof(uint32_t));
    trace_ = Stage(prog, "light_trace");
    trace_.scene(ctx_.dscene);
    emitters_slot_ = trace_.buffer(*plans_.front().emitters);
    params_slot_ = trace_.buffer(*plans_.front().params);
    trace_.buffers(*pass_film_, *counters_);
    pass_slot_ = trace_.u32(0);
    // a pass in chunks of paths (the GPU takes a usual pass in one), then its fold into the film
    chunks_ = ChunkedLaunch(trace_, ctx_.launch_policy());
    chunks_.warm_up(plans_.front().paths);  // trace_chunk()'s launches: the longer plan's are the largest
    fold_ = Stage(prog, "light_film_fold");
    fold_.buffers(*film_, *pass_film_);
    fold_.warm_up(values, values);
    pass_.add("light_trace", [this] { return trace_chunk(); });
    reset(ResetScope::Scene);
}

void PtracerIntegrator::reset(ResetScope) {
    ctx_.device.fill_zero(*film_);
    ctx_.device.fill_zero(*pass_film_);
    chunks_.rewind();
    ctx_.device.fill_zero(*counters_);
    passes_ = 0;
    traced_paths_ = 0;
    traced_passes_ = 0;
    next_path_ = 0;
    unit_ = false;
    pass_.rewind();
}

bool PtracerIntegrator::trace_chunk() {
    const auto& s = ctx_.settings;
    const PassPlan& plan = plan_of(passes_);
    if (chunks_.at_start()) {
        if (plans_.size() > 1) {
            trace_.set_buffer(emitters_slot_, *plan.emitters);
            trace_.set_buffer(params_slot_, *plan.params);
        }
        trace_.set_u32(pass_slot_, (uint32_t)passes_);
    }
    bool traced = chunks_.step(plan.paths);
    next_path_ = traced ? plan.paths : (uint32_t)chunks_.position();
    if (!traced) return false;
    fold_.launch((size_t)s.width * s.height * 3);
    next_path_ = 0;
    ++passes_;
    ++traced_passes_;
    traced_paths_ += plan.paths;
    return true;
}

UnitPlan PtracerIntegrator::unit_plan() const {
    UnitPlan plan;
    plan.units = plan.work = total_passes_;
    plan.mean = FixedFilm::Mean::PerPass;
    return plan;
}

void PtracerIntegrator::begin_unit(uint64_t index) {
    ctx_.device.fill_zero(*film_);
    ctx_.device.fill_zero(*pass_film_);
    chunks_.rewind();
    pass_.rewind();
    next_path_ = 0;
    unit_ = true;
    unit_index_ = passes_ = index;
}

void PtracerIntegrator::add_unit(UnitSink& sink) { sink.add_pass_unit(*film_, plan_of(unit_index_).paths, full_pass_); }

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
    // FIXED_SCALE of cl/util/atomics.h; full passes so far (passes_ exactly when all are full)
    double scale = 1.0 / (4294967296.0 * ((double)traced_paths_ / full_pass_));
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
    p.target_spp = total_passes_;
    p.photons = traced_paths_;  // the whole passes' (in the image)
    p.fraction = total_passes_ ? (double)passes_ / total_passes_ : 1.0;
    uint32_t c[4];
    ctx_.device.download(*counters_, c, sizeof c);
    p.rays = (uint64_t)c[0] | ((uint64_t)c[1] << 32);
    return p;
}

std::vector<std::string> PtracerIntegrator::summary() const {
    std::vector<std::string> out;
    out.push_back("light paths: " + std::to_string(traced_paths_ + next_path_) + " in " + std::to_string(traced_passes_) + " passes of " +
                  (plans_.size() > 1 ? std::to_string(plans_.back().paths) + "-" : std::string()) + std::to_string(plans_.front().paths));
    for (const auto& n : notes_) out.push_back("warning: " + n);
    return out;
}

uint64_t PtracerIntegrator::discarded_samples() const {
    uint32_t c[4];
    ctx_.device.download(*counters_, c, sizeof c);
    return c[2];
}

}  // namespace caustic
