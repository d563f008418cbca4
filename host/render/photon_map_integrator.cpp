#include "photon_map_integrator.h"

#include "cl/features.h"
#include "cl/types.h"
#include "cl/ray.h"
#include "cl/surface.h"
#include "cl/photon/hit_point.h"

#include <algorithm>
#include <cmath>

namespace caustic {

int knn_max_k(const RenderContext& ctx) {
    int kmax = ctx.param_int("knn_max_k");
    return kmax == 0 ? ctx.param_int("k") : kmax;
}

PhotonMapSettings photon_map_settings(const RenderContext& ctx, PhotonMapMode mode) {
    PhotonMapSettings m;
    m.paths = (uint32_t)ctx.settings.photons;
    if (m.paths == 0) m.paths = (uint32_t)ctx.param_int("photon_count");
    m.seed = ctx.settings.seed;
    m.max_depth = (uint32_t)ctx.param_int("max_photon_depth");
    // max_depth counts the segments of a whole path, the camera's included, as the path tracer
    // does: a photon stored at its (d+1)-th hit ends a path of d + 2 segments when seen directly
    if (ctx.settings.max_depth > 1) m.max_depth = std::min<uint32_t>(m.max_depth, (uint32_t)ctx.settings.max_depth - 1);
    // pm_accurate reads its global map one bounce further from the eye (at the gather rays'
    // hits), so its photons may have one hit fewer (without this the Cornell box came out 5%
    // bright against a max_depth 8 reference: the light of 9-segment paths)
    if (mode == PhotonMapMode::Accurate && ctx.settings.max_depth > 2)
        m.max_depth = std::min<uint32_t>(m.max_depth, (uint32_t)ctx.settings.max_depth - 2);
    // each value's range is the registry's (checked as it is read), k against knn_max_k by the registry's rules
    m.grid_cells = (uint32_t)ctx.param_int("grid_cells");
    int k = ctx.param_int("k");
    m.k = (uint32_t)k;
    m.max_radius = (float)ctx.param_float("max_radius");
    m.filter = (uint32_t)ctx.param_choice("filter");  // none, cone, gaussian: FILTER_* order
    m.cone_k = (float)ctx.param_float("cone_k");
    m.ellipsoid = (float)ctx.param_float("ellipsoid");
    m.trace_flags = 0;
    if (mode == PhotonMapMode::Global || mode == PhotonMapMode::Accurate || mode == PhotonMapMode::Probabilistic)
        m.trace_flags |= TRACE_STORE_DIRECT;
    if (ctx.param_choice("store") == 1) m.trace_flags |= TRACE_STORE_ABSORBED;
    if (ctx.param_choice("photon_sampling") == 1) m.trace_flags |= TRACE_LINEAR_SAMPLING;
    m.map_flags = 0;
    if (ctx.param_int("normal_filter")) m.map_flags |= MAP_NORMAL_FILTER;
    if (ctx.param_choice("knn_heap") == 0) m.map_flags |= MAP_HEAP;
    int sum = ctx.param_choice("knn_sum");  // auto, indices, rescan
    if (sum == 2 || (sum == 0 && k > 32)) m.map_flags |= MAP_RESCAN;
    if (ctx.param_choice("grid_expand") == 1) m.map_flags |= MAP_EXPAND_BLOCK;
    if (ctx.param_choice("flux") == 1) {
        m.trace_flags |= TRACE_FLUX_OUTGOING;
        m.map_flags |= MAP_FLUX_OUTGOING;
    }
    int structure = ctx.param_choice("structure");  // grid, brute, kdtree, hashgrid
    if (structure == 1) m.map_flags |= MAP_BRUTE;
    if (structure == 2) m.map_flags |= MAP_KDTREE;
    if (structure == 3) m.map_flags |= MAP_HASHGRID;
    if (mode == PhotonMapMode::Probabilistic) m.map_flags = (m.map_flags | MAP_FIXED_RADIUS) & ~MAP_RESCAN;
    m.kd.axis = ctx.param_choice("kd_split_axis") == 0 ? KdBuildOptions::NodeBox : KdBuildOptions::PhotonBox;
    m.kd.split = (KdBuildOptions::Split)ctx.param_choice("kd_split");
    m.kd.min_leaf = (uint32_t)ctx.param_int("kd_min_leaf");
    m.kd.max_depth = (uint32_t)ctx.param_int("kd_max_depth");
    if (ctx.param_choice("kd_range_check") == 0) m.map_flags |= MAP_KD_RANGE_CHECK;
    if (ctx.param_choice("hash_cell") == 0) m.map_flags |= MAP_HASH_27;
    m.hash_table_size = (uint32_t)ctx.param_int("hash_table_size");
    return m;
}

PhotonMapSettings caustic_map_settings(const RenderContext& ctx) {
    PhotonMapSettings m = photon_map_settings(ctx, PhotonMapMode::Direct);
    int n = ctx.param_int("caustic_photons");
    if (n > 0) m.paths = (uint32_t)n;
    m.trace_flags = (m.trace_flags & ~TRACE_STORE_DIRECT) | TRACE_CAUSTIC_ONLY;
    if (ctx.param_choice("caustic_projection") == 0) m.trace_flags |= TRACE_PROJECTION;  // aimed at the specular objects
    m.seed = ctx.settings.seed ^ 0x5bd1e995u;  // its own photons, not the global map's first ones
    return m;
}

std::function<std::unique_ptr<Integrator>(RenderContext&)> make_photon_map_integrator(PhotonMapMode mode) {
    return [mode](RenderContext& ctx) -> std::unique_ptr<Integrator> { return std::make_unique<PhotonMapIntegrator>(ctx, mode); };
}

void PhotonMapIntegrator::prepare() {
    // pppm's samples are its passes: --passes counts them where it is given (else --spp)
    if (mode_ == PhotonMapMode::Probabilistic && ctx_.settings.passes) ctx_.settings.spp = ctx_.settings.passes;
    const auto& s = ctx_.settings;
    // bad input before anything compiles (20 s on PoCL): the ranges are checked as each value is
    // read, the registry's rules between them here
    check_rules(ctx_.algorithm, ctx_.settings.params);
    // the candidate heap's size is a compile-time bound
    std::vector<std::string> defines = ctx_.defines();
    defines.push_back("KNN_MAX_K=" + std::to_string(mode_ == PhotonMapMode::OneBounce ? 1 : knn_max_k(ctx_)));
    // the eye's specular stack sized to max_depth (max_depth + 2 entries suffice): less private
    // memory for eye_hit_points than the 26 entries of an unbounded depth
    if (s.max_depth >= 1 && s.max_depth < 24) defines.push_back("WHITTED_STACK=" + std::to_string(s.max_depth + 2));
    Program& prog = ctx_.programs.get(defines);
    program_ = &prog;
    if (mode_ != PhotonMapMode::OneBounce) map_ = std::make_unique<PhotonMap>(ctx_, prog, photon_map_settings(ctx_, mode_));
    // the caustic map only where something is specular (FEATURE_* of the scene)
    const uint32_t specular = FEATURE_DIELECTRIC | FEATURE_CONDUCTOR | FEATURE_MIXTURE;
    if (mode_ == PhotonMapMode::Accurate && (ctx_.gpu.features & specular))
        caustic_ = std::make_unique<PhotonMap>(ctx_, prog, caustic_map_settings(ctx_));
    if (mode_ == PhotonMapMode::Accurate && ctx_.param_choice("gather_lookup") == 0) make_irradiance_map();
    no_map_ = ctx_.device.alloc(sizeof(PhotonMapInfo));
    ctx_.device.fill_zero(*no_map_);
    sampler_ = std::make_unique<PixelSampler>(ctx_, prog);
    int slots = ctx_.param_int("max_hit_points_per_pixel");
    // without a specular surface a pixel has one hit point at most: one estimate launch a frame
    estimate_slots_ = (ctx_.gpu.features & specular) ? (uint32_t)slots : 1u;
    size_t pixels = (size_t)s.width * s.height;
    hit_points_ = ctx_.device.alloc(pixels * (size_t)slots * sizeof(HitPoint));
    point_count_ = ctx_.device.alloc(pixels * sizeof(uint32_t));
    dropped_ = ctx_.device.alloc(sizeof(uint32_t));
    ctx_.device.fill_zero(*dropped_);

    eye_ = Stage(prog, "eye_hit_points");
    eye_.scene(ctx_.dscene);
    eye_.buffers(*hit_points_, *point_count_, *dropped_, sampler_->film().sums(), sampler_->ray_counter());
    int first = eye_.u32(0);
    eye_.u32(s.seed);
    bool global = mode_ == PhotonMapMode::Global || mode_ == PhotonMapMode::Probabilistic;
    eye_.u32(global ? DIFFUSE_HIT_POINTS : DIFFUSE_DIRECT | DIFFUSE_HIT_POINTS);
    eye_.u32((uint32_t)slots);
    sampler_->bind(&eye_, first);
    sampler_->warm_up();
    estimate_chunks_ = ChunkedLaunch(estimate_, ctx_.launch_policy());
    caustic_chunks_ = ChunkedLaunch(caustic_estimate_, ctx_.launch_policy());
    bind_estimate();

    if (mode_ == PhotonMapMode::Probabilistic) {
        // the first radius: initial_radius, or the one that would hold k photons were one photon of
        // each path spread evenly over the scene's surfaces
        double r0 = ctx_.param_float("initial_radius");
        double area = scene_surface_area(ctx_.gpu);
        if (r0 == 0 && area > 0) r0 = std::sqrt(ctx_.param_int("k") * area / (CS_PI * (double)map_->info().capacity / 4.0));
        if (!(r0 > 0)) r0 = std::sqrt((double)map_->info().max_radius2);
        pppm_r0_ = r0;
        map_->set_max_radius((float)pppm_radius(0));
    }
    if (map_) map_->add_build_steps(build_);
    if (caustic_) caustic_->add_build_steps(build_);
    if (irradiance_) build_.add("photon_irradiance", [this] { return build_irradiance(); });
    // a sample of every pixel: its eye pass, the caustic map's estimate, the estimate or the gather,
    // each in chunks of pixels, then the fold into the film
    gather_pass_.add("eye_hit_points", [this] { return sampler_->launch_step(); });
    if (caustic_) gather_pass_.add("caustic_estimate", [this] { return caustic_chunks_.step(this->pixels()); });
    gather_pass_.add(gathers() ? "final_gather" : "hit_point_estimate", [this] {
        if (gather_sample_slot_ >= 0 && estimate_chunks_.at_start())
            estimate_.set_u32(gather_sample_slot_, (uint32_t)sampler_->film().samples_per_pixel());
        if (!estimate_chunks_.step(this->pixels())) return false;
        sampler_->end_chunk();
        return true;
    });
}

// The precomputed irradiance (cl/photon/irradiance.h): a derived map of one stored photon of the
// global map in irradiance_stride, the nearest of them read per gather ray.
void PhotonMapIntegrator::make_irradiance_map() {
    int stride = ctx_.param_int("irradiance_stride");
    const PhotonMapInfo& g = map_->info();
    PhotonMapSettings m;
    m.derived = true;
    // 1 in stride chosen by a hash: room for the binomial spread over the count
    uint64_t mean = ((uint64_t)map_->capacity() + stride - 1) / stride;
    m.capacity = (uint32_t)std::min<uint64_t>(map_->capacity(), mean + mean / 8 + 64);
    m.paths = std::max<uint32_t>(1, m.capacity / 4);
    m.k = 1;
    // the search radius: twice the global map's k-photon radius at the scene's mean density (one
    // photon a path), at most the global map's own; cells of half of it
    double area = scene_surface_area(ctx_.gpu), paths = std::max(1.0, (double)map_->capacity() / 4.0);
    double r = std::sqrt((double)g.max_radius2);
    if (area > 0) r = std::min(r, 2.0 * std::sqrt(g.k * area / (CS_PI * paths)));
    m.max_radius = (float)r;
    const SceneInfo& si = ctx_.gpu.info;
    double extent = std::max({(double)si.bounds_max.x - si.bounds_min.x, (double)si.bounds_max.y - si.bounds_min.y,
                              (double)si.bounds_max.z - si.bounds_min.z});
    m.grid_cells = (uint32_t)std::clamp(std::round(extent / (0.5 * r)), 2.0, 256.0);
    m.map_flags = MAP_NORMAL_FILTER | MAP_HEAP;
    // the unit of the stored radiance: white Lambertian radiance if one photon of each path
    // spread evenly over the scene's surfaces, so the values sit near 1 in rgb9e5
    m.flux_scale = area > 0 ? map_->emission().flux_scale * paths / (CS_PI * area) * CS_INV_PI : 1.0;
    if (!(m.flux_scale > 0) || !std::isfinite(m.flux_scale)) m.flux_scale = 1.0;
    irradiance_ = std::make_unique<PhotonMap>(ctx_, *program_, m);
    irradiance_stage_ = Stage(*program_, "photon_irradiance");
    map_->bind_lookup(irradiance_stage_);
    map_->bind_point_positions(irradiance_stage_);  // unsorted: their w holds the normals
    irradiance_->bind_points(irradiance_stage_);
    irradiance_stage_.u32((uint32_t)stride);
    irradiance_stage_.u32(m.capacity);
    irradiance_stage_.f32((float)(1.0 / m.flux_scale));
    irradiance_chunks_ = ChunkedLaunch(irradiance_stage_, ctx_.launch_policy());
    irradiance_chunks_.warm_up(map_->capacity());  // build_irradiance()'s launches
}

// The irradiance at one stored photon in irradiance_stride, in chunks of the global map's
// photons, then its grid.
bool PhotonMapIntegrator::build_irradiance() {
    if (irradiance_chunks_.at_start()) irradiance_->reset();
    if (!irradiance_chunks_.step(map_->capacity())) return false;
    return irradiance_->build_grid();
}

// The estimate stages read the maps' buffers: bound again whenever a map reallocates them.
void PhotonMapIntegrator::bind_estimate() {
    size_t pixels = this->pixels();
    // the density estimate at every hit point of a pixel (up to estimate_slots_): pm's and
    // pm_direct's map, pm_accurate's caustic map
    auto density_estimate = [this, pixels](PhotonMap& m) {
        Stage st(*program_, "hit_point_estimate");
        st.buffer(ctx_.dscene.info());
        m.bind_lookup(st);
        st.buffers(*hit_points_, *point_count_, sampler_->film().sums());
        st.u32(0);
        st.u32(estimate_slots_);
        st.warm_up(1, estimate_chunks_.most_items(pixels));  // the launch sizes of its chunks
        return st;
    };
    if (!gathers()) {
        estimate_ = density_estimate(*map_);
        return;
    }
    if (caustic_) caustic_estimate_ = density_estimate(*caustic_);
    int rays = ctx_.param_int("final_gather_rays");
    uint32_t sampling = (uint32_t)ctx_.param_choice("gather_sampling");  // GATHER_* order
    // the kernel with a k-nearest search only where one is run: per-ray estimates, importance
    bool search = (mode_ == PhotonMapMode::Accurate && !irradiance_) || sampling >= 3;
    estimate_ = Stage(*program_, search ? "final_gather_search" : "final_gather");
    estimate_.scene(ctx_.dscene);
    for (PhotonMap* m : {map_.get(), irradiance_.get()}) {
        if (m) m->bind_lookup(estimate_);
        else PhotonMap::bind_none(estimate_, *no_map_);
    }
    estimate_.buffers(*hit_points_, *point_count_, sampler_->film().sums(), sampler_->ray_counter());
    gather_sample_slot_ = estimate_.u32(0);
    estimate_.u32(ctx_.settings.seed);
    estimate_.u32((uint32_t)rays);
    estimate_.u32(sampling);
    estimate_.u32(mode_ == PhotonMapMode::Accurate ? 0u : 1u);      // GATHER_MAP, GATHER_DIRECT
    float min_dist = mode_ == PhotonMapMode::Accurate ? (float)ctx_.param_float("gather_min_dist") : 0.0f;
    estimate_.f32(min_dist);
    estimate_chunks_.warm_up(pixels);
}

bool PhotonMapIntegrator::iterate() {
    if (done()) return false;
    if (!map_built_) {
        map_built_ = build_.run_next();
        // the first build tells how many photons the scene stores: read the counters once (not
        // per frame) and build again with room for all of them or a grid fitted to them
        if (map_built_ && !capacity_checked_) {
            capacity_checked_ = true;
            bool rebind = false, retrace = false;
            for (PhotonMap* m : {map_.get(), caustic_.get()}) {
                if (!m) continue;
                PhotonMap::Refit refit = m->refit_after_first_build();
                rebind |= refit != PhotonMap::Refit::None;
                retrace |= refit == PhotonMap::Refit::Retrace;
            }
            if (irradiance_ && rebind) {
                // over the global map's new buffers; computed again (its build step once more) unless
                // all is retraced
                make_irradiance_map();
                if (!retrace) {
                    build_.rewind_to("photon_irradiance");
                    map_built_ = false;
                }
            }
            if (rebind) bind_estimate();
            if (retrace) {
                // both maps again (a refit map starts over; the other one is rebuilt the same)
                for (PhotonMap* m : {map_.get(), caustic_.get()}) if (m) m->reset();
                build_.rewind();
                map_built_ = false;
            }
        }
    } else if (gather_pass_.run_next() && mode_ == PhotonMapMode::Probabilistic && !done()) {
        // pppm: the next sample is a pass of its own, a pure function of (scene, seed, pass):
        // new photons, a smaller radius
        uint64_t pass = sampler_->film().samples_per_pixel();
        map_->reset();
        map_->set_pass((uint32_t)pass);
        map_->set_max_radius((float)pppm_radius(pass));
        build_.rewind();
        map_built_ = false;
    }
    return !done();
}

void PhotonMapIntegrator::reset(ResetScope scope) {
    sampler_->reset();
    gather_pass_.rewind();
    // a sample cut short (the preview's camera moved) starts again at its first pixel
    for (ChunkedLaunch* c : {&estimate_chunks_, &caustic_chunks_}) c->rewind();
    if (scope == ResetScope::Scene || mode_ == PhotonMapMode::Probabilistic) {
        irradiance_chunks_.rewind();
        if (mode_ == PhotonMapMode::Probabilistic) {  // from pass 0 again
            map_->set_pass(0);
            map_->set_max_radius((float)pppm_radius(0));
        }
        for (PhotonMap* m : {map_.get(), caustic_.get()}) if (m) m->reset();
        build_.rewind();
        map_built_ = false;
    }
}

// r_pass^2 = r_0^2 prod_{i=1..pass} (i + alpha) / (i + 1) = r_0^2 Gamma(pass + 1 + alpha) / (Gamma(1 + alpha) (pass + 1)!):
// in closed form, so a million passes cost no more than one.
double PhotonMapIntegrator::pppm_radius(uint64_t pass) const {
    double alpha = ctx_.param_float("alpha"), n = (double)pass;
    double log_ratio = std::lgamma(n + 1.0 + alpha) - std::lgamma(1.0 + alpha) - std::lgamma(n + 2.0);
    return pppm_r0_ * std::exp(0.5 * log_ratio);
}

Progress PhotonMapIntegrator::progress() const {
    Progress p;
    p.stage = map_built_ ? gather_pass_.current() : build_.current();
    sampler_->fill_progress(p);
    // the photon paths whose light is in the image: the maps' (both of pm_accurate's) once a sample
    // has read them; pppm's whole passes' maps
    if (p.spp > 0) p.photons = (map_ ? map_->paths_traced() : 0u) + (caustic_ ? caustic_->paths_traced() : 0u);
    if (mode_ == PhotonMapMode::Probabilistic) {
        p.passes = sampler_->film().samples_per_pixel();
        p.photons = p.passes * (uint64_t)map_->paths();
        p.radius = pppm_radius(p.passes);
    }
    if (!map_built_) p.fraction = 0;
    return p;
}

namespace {

// The summary lines of one map.
void describe_map(const char* what, const PhotonMap& map, std::vector<std::string>& out) {
    PhotonMapStats st = map.stats();
    const PhotonMapInfo& g = map.info();
    const char* structure = (g.flags & MAP_BRUTE) ? "brute force" : (g.flags & MAP_KDTREE) ? "KD-tree"
                            : (g.flags & MAP_HASHGRID) ? "hash grid" : "uniform grid";
    std::string grid = (g.flags & MAP_HASHGRID) ? std::to_string(g.num_cells) + " buckets"
                                                 : std::to_string(g.dim_x) + "x" + std::to_string(g.dim_y) + "x" + std::to_string(g.dim_z) + " cells";
    out.push_back(std::string(what) + ": " + std::to_string(map.paths_traced()) + " paths, " + std::to_string(st.stored) +
                  " photons stored (" + structure + ", " + grid + "), " + std::to_string(st.rays) + " photon rays, k " +
                  std::to_string(g.k) + ", max radius " + std::to_string(std::sqrt(g.max_radius2)));
    if (g.flags & MAP_KDTREE) {
        const KdTreeStats& kd = map.kd_stats();
        out.push_back("KD-tree: " + std::to_string(kd.nodes) + " nodes, " + std::to_string(kd.leaves) + " leaves, depth " +
                      std::to_string(kd.max_depth) + " (mean leaf depth " + std::to_string(kd.mean_leaf_depth) + ")");
    }
    if (st.overflow) out.push_back("warning: " + std::to_string(st.overflow) + " photons did not fit the " + what + "'s capacity of " +
                                   std::to_string(map.capacity()) + " and were dropped");
    for (const auto& n : map.emission().notes) out.push_back("warning: " + n);
}

}  // namespace

std::vector<std::string> PhotonMapIntegrator::summary() const {
    std::vector<std::string> out;
    if (map_) describe_map(mode_ == PhotonMapMode::Accurate ? "global photon map" : "photon map", *map_, out);
    if (caustic_) describe_map("caustic photon map", *caustic_, out);
    else if (mode_ == PhotonMapMode::Accurate) out.push_back("caustic photon map: none (nothing in the scene is specular)");
    if (gathers())
        out.push_back("final gather: " + std::to_string(ctx_.param_int("final_gather_rays")) + " rays per hit point (" +
                      (mode_ == PhotonMapMode::Accurate ? "global map at their hits" : "one path-traced bounce") + ")");
    uint32_t dropped = 0;
    ctx_.device.download(*dropped_, &dropped, sizeof dropped);
    if (dropped)
        out.push_back("note: " + std::to_string(dropped) + " diffuse hits of glass pixels exceeded max_hit_points_per_pixel (" +
                      std::to_string(ctx_.param_int("max_hit_points_per_pixel")) + ") and the least important were dropped");
    return out;
}

}  // namespace caustic
