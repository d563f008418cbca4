// pppm.cpp - probabilistic PPM: its registry entry (the photon map's parameters and the radius
// sequence's), then the passes.
#include "pppm.h"

#include <cmath>

#include "families.h"
#include "render/photon/photon_params.h"
#include "cl/features.h"
#include "cl/types.h"
#include "cl/ray.h"
#include "cl/surface.h"
#include "cl/photon/hit_point.h"

namespace caustic {

std::vector<AlgorithmInfo> pppm_algorithms() {
    using P = ParamSpec;
    std::vector<ParamSpec> params = photon_map_params();
    params.push_back(P{"alpha", P::Float, "0.7", "the radius sequence r_{i+1}^2 = r_i^2 (i + alpha) / (i + 1)"}.in(strictly_between(0, 1)));
    params.push_back(P{"initial_radius", P::Float, "0", "the first pass's radius; 0: the radius that would hold k photons spread evenly"}
                         .in(at_least(0)));
    return in_program({{"pppm", {}, "probabilistic progressive photon mapping: independent photon-map passes, a shrinking radius, averaged",
                        8, '9', params, [](RenderContext& ctx) -> std::unique_ptr<Integrator> { return std::make_unique<PppmIntegrator>(ctx); },
                        photon_map_rules()}},
                      "cl/programs/photon_map.cl");  // pm's stages at a radius of the pass
}

void PppmIntegrator::prepare() {
    // the samples are the passes: --passes counts them where it is given (else --spp)
    if (ctx_.settings.passes) ctx_.settings.spp = ctx_.settings.passes;
    PhotonMapper::prepare();
}

PhotonMapSettings PppmIntegrator::map_settings() const {
    PhotonMapSettings m = photon_map_settings(ctx_);
    m.trace_flags |= TRACE_STORE_DIRECT;
    // every photon within the pass's radius: no k-nearest search, so no second scan
    m.map_flags = (m.map_flags | MAP_FIXED_RADIUS) & ~MAP_RESCAN;
    return m;
}

uint32_t PppmIntegrator::eye_mode() const { return DIFFUSE_HIT_POINTS | DIFFUSE_SAMPLE_ROUGH; }

void PppmIntegrator::read_params() {
    alpha_ = ctx_.param_float("alpha");
    initial_radius_ = ctx_.param_float("initial_radius");
    k_ = ctx_.param_int("k");
}

void PppmIntegrator::after_prepare() {
    // the first radius: initial_radius, or the one that would hold k photons were one photon of
    // each path spread evenly over the scene's surfaces
    double r0 = initial_radius_;
    double area = scene_surface_area(ctx_.gpu);
    if (r0 == 0 && area > 0) r0 = std::sqrt(k_ * area / (CS_PI * (double)map_->info().capacity / 4.0));
    if (!(r0 > 0)) r0 = std::sqrt((double)map_->info().max_radius2);
    r0_ = r0;
    map_->set_max_radius((float)radius(0));
}

// the next sample is a pass of its own: new photons, a smaller radius
void PppmIntegrator::after_sample() {
    uint64_t pass = sampler_->sample_index();
    map_->set_pass((uint32_t)pass);
    map_->set_max_radius((float)radius(pass));
    restart_build();
}

// A unit of passes: its first pass's map. Pass 0's map is built first, once, so that every device
// fits the map's capacity and grid to the photons of the same pass, as one device does.
void PppmIntegrator::on_begin_unit(uint64_t first) {
    while (!capacity_checked_ || !map_built_) iterate();
    map_->set_pass((uint32_t)first);
    map_->set_max_radius((float)radius(first));
    restart_build();
}

void PppmIntegrator::on_reset(ResetScope) {
    map_->set_pass(0);
    map_->set_max_radius((float)radius(0));
}

void PppmIntegrator::add_progress(Progress& p) const {
    p.passes = sampler_->film().samples_per_pixel();
    p.photons = p.passes * (uint64_t)map_->paths();
    p.radius = radius(p.passes);
}

void PppmIntegrator::map_lines(std::vector<std::string>& out) const {
    uint64_t passes = sampler_->film().samples_per_pixel();
    out.push_back("probabilistic progressive photon mapping: " + std::to_string(passes) + " passes of " + std::to_string(map_->paths()) +
                  " photon paths in the image, radius " + std::to_string(radius(passes == 0 ? 0 : passes - 1)) + " in the last");
    describe_map("the latest pass's photon map", *map_, out);
}

// r_pass^2 = r_0^2 prod_{i=1..pass} (i + alpha) / (i + 1) = r_0^2 Gamma(pass + 1 + alpha) / (Gamma(1 + alpha) (pass + 1)!):
// in closed form, so a million passes cost no more than one.
double PppmIntegrator::radius(uint64_t pass) const {
    double alpha = alpha_, n = (double)pass;
    double log_ratio = std::lgamma(n + 1.0 + alpha) - std::lgamma(1.0 + alpha) - std::lgamma(n + 2.0);
    return r0_ * std::exp(0.5 * log_ratio);
}

}  // namespace caustic
