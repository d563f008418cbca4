// accurate.cpp - pm_accurate and fg1: their registry entries (the photon map's parameters and
// the gather's), then the caustic map, the precomputed irradiance, the final gather and its
// debug view.
#include "accurate.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "families.h"
#include "render/components.h"
#include "render/photon/debug_drawing.h"
#include "render/photon/photon_params.h"
#include "common/input_error.h"
#include "cl/features.h"
#include "cl/types.h"
#include "cl/ray.h"
#include "cl/surface.h"
#include "cl/photon/hit_point.h"
#include "cl/integrators/gather_sampling.h"

namespace caustic {

using namespace debug_drawing;
namespace {

#define CS_GATHER_SAMPLINGS(X) \
    X(Random, "random") X(Stratified, "stratified") X(Linear, "linear") X(Importance, "importance") X(ImportanceWeighted, "importance_weighted")
CS_CHOICES(GatherSampling, CS_GATHER_SAMPLINGS)  // GATHER_* order
static_assert((uint32_t)GatherSampling::Random == GATHER_RANDOM && (uint32_t)GatherSampling::Stratified == GATHER_STRATIFIED &&
                  (uint32_t)GatherSampling::Linear == GATHER_LINEAR && (uint32_t)GatherSampling::Importance == GATHER_IMPORTANCE &&
                  (uint32_t)GatherSampling::ImportanceWeighted == GATHER_IMPORTANCE_WEIGHTED,
              "gather_sampling's choices are in GATHER_* order (the importance ones last: >= Importance tests them)");
#define CS_DEBUG_MAPS(X) X(Global, "global") X(Caustic, "caustic")
CS_CHOICES(DebugMap, CS_DEBUG_MAPS)
#define CS_GATHER_LOOKUPS(X) X(Precomputed, "precomputed") X(Estimate, "estimate")
CS_CHOICES(GatherLookup, CS_GATHER_LOOKUPS)

using P = ParamSpec;

// What final gathering adds (pm_accurate, fg1).
std::vector<ParamSpec> gather_params() {
    return {
        components_param(),
        P{"final_gather_rays", P::Int, "64", "gather rays per hit point"}.in(between(1, 65536)),
        choice_param("gather_sampling", GatherSampling::Random,
                     "gather directions: random (cosine), stratified (jittered grid, one random shift per gather), linear (the same "
                     "grid every time: biased, for comparison), importance / importance_weighted (from the nearest photons' "
                     "directions, mixed half and half with the cosine pdf; pm_accurate only)"),
    };
}

std::vector<ParamSpec> accurate_params() {
    std::vector<ParamSpec> p = photon_map_params();
    for (auto& g : gather_params()) p.push_back(g);
    p.push_back(P{"caustic_photons", P::Int, "0", "photon paths of the caustic map (0: photon_count)"}.in(between(0, kMaxPathsPerMap)));
    p.push_back(switch_param("caustic_projection", true, "aim the caustic map's photons at the specular objects' bounding spheres "
                             "(a projection map; point, spot and area lights)"));
    p.push_back(P{"gather_min_dist", P::Float, "0", "gather rays shorter than this use one path-traced bounce instead of the map (corners)"}
                    .in(at_least(0)));
    p.push_back(choice_param("debug_map", DebugMap::Global, "the map the photons debug view draws"));
    p.push_back(choice_param("gather_lookup", GatherLookup::Precomputed,
                             "what a gather ray reads at its diffuse hit: the radiance precomputed at one stored photon in "
                             "irradiance_stride (the nearest on the ray's side), or a k-nearest estimate of its own"));
    p.push_back(P{"irradiance_stride", P::Int, "4", "precomputed irradiance at every N-th stored global photon"}.in(between(1, 1024)));
    return p;
}

std::vector<ParamSpec> fg1_params() {
    std::vector<ParamSpec> p = gather_params();
    p.push_back(P{"max_hit_points_per_pixel", P::Int, "4", "diffuse hits of a pixel sample's specular tree kept for the gather"}
                    .in(between(1, kMaxHitPointsPerPixel)));
    return p;
}

}  // namespace

std::vector<AlgorithmInfo> accurate_algorithms() {
    auto make = [](bool one_bounce) {
        return [one_bounce](RenderContext& ctx) -> std::unique_ptr<Integrator> {
            return std::make_unique<AccurateIntegrator>(ctx, one_bounce);
        };
    };
    AlgorithmInfo accurate{"pm_accurate", {},
                           "direct light sampled, caustics from a caustic map, indirect light by final gathering (Jensen's accurate mode)",
                           8, '5', accurate_params(), make(false), photon_map_rules()};
    ParamRule needs_map = {{"gather_sampling"}, [](const AlgorithmInfo& a, const Params& p) -> std::string {
                               return param_enum<GatherSampling>(a, p, "gather_sampling") >= GatherSampling::Importance
                                          ? "gather_sampling=importance needs a photon map: pm_accurate, not fg1" : "";
                           }};
    AlgorithmInfo fg1{"fg1", {}, "final gathering's rays as one path-traced bounce with next-event estimation (no photon map)", 8, '6',
                      fg1_params(), make(true), {needs_map}};
    return in_program({accurate, fg1}, "cl/programs/accurate.cl");
}

void AccurateIntegrator::read_params() {
    rays_ = (uint32_t)ctx_.param_int("final_gather_rays");
    sampling_ = (uint32_t)ctx_.param_enum<GatherSampling>("gather_sampling");
    if (one_bounce_) return;  // fg1 reads no map
    min_dist_ = (float)ctx_.param_float("gather_min_dist");
    precomputed_ = ctx_.param_enum<GatherLookup>("gather_lookup") == GatherLookup::Precomputed;
    debug_caustic_ = ctx_.param_enum<DebugMap>("debug_map") == DebugMap::Caustic;
    caustic_photons_ = (uint32_t)ctx_.param_int("caustic_photons");
    caustic_projection_ = ctx_.param_on("caustic_projection");
    irradiance_stride_ = (uint32_t)ctx_.param_int("irradiance_stride");
}

PhotonMapSettings AccurateIntegrator::map_settings() const {
    PhotonMapSettings m = photon_map_settings(ctx_);
    m.trace_flags |= TRACE_STORE_DIRECT;
    // the global map is read one bounce further from the eye (at the gather rays' hits), so its
    // photons may have one hit fewer (without this the Cornell box came out 5% bright against a
    // max_depth 8 reference: the light of 9-segment paths)
    if (ctx_.settings.max_depth > 2) m.max_depth = std::min<uint32_t>(m.max_depth, (uint32_t)ctx_.settings.max_depth - 2);
    return m;
}

// The caustic map: only L S+ D photons, caustic_photons paths (0: photon_count).
PhotonMapSettings AccurateIntegrator::caustic_map_settings() const {
    PhotonMapSettings m = photon_map_settings(ctx_);
    if (caustic_photons_ > 0) m.paths = caustic_photons_;
    m.trace_flags |= TRACE_CAUSTIC_ONLY;
    if (caustic_projection_) m.trace_flags |= TRACE_PROJECTION;  // aimed at the specular objects
    m.seed = ctx_.settings.seed ^ 0x5bd1e995u;  // its own photons, not the global map's first ones
    return m;
}

uint32_t AccurateIntegrator::eye_mode() const { return DIFFUSE_DIRECT | DIFFUSE_HIT_POINTS | DIFFUSE_SAMPLE_ROUGH; }

void AccurateIntegrator::make_maps(Program& prog) {
    if (one_bounce_) return;  // fg1's gather rays trace their bounce
    map_ = std::make_unique<PhotonMap>(ctx_, prog, map_settings());
    // the caustic map only where something is specular
    if (scene_has_specular(ctx_)) caustic_ = std::make_unique<PhotonMap>(ctx_, prog, caustic_map_settings());
    if (precomputed_) make_irradiance_map();
    caustic_chunks_ = ChunkedLaunch(caustic_estimate_, ctx_.launch_policy());
}

// The precomputed irradiance (cl/photon/irradiance.h): a derived map of one stored photon of the
// global map in irradiance_stride, the nearest of them read per gather ray.
void AccurateIntegrator::make_irradiance_map() {
    int stride = (int)irradiance_stride_;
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
    // the chosen photons' slots, then their estimates (the kernels' parameters are the same)
    for (Stage* st : {&irradiance_pick_, &irradiance_stage_}) {
        *st = Stage(*program_, st == &irradiance_pick_ ? "photon_irradiance_pick" : "photon_irradiance");
        map_->bind_lookup(*st);
        map_->bind_point_positions(*st);  // unsorted: their w holds the normals
        irradiance_->bind_points(*st);
        st->u32((uint32_t)stride);
        st->u32(m.capacity);
        st->f32((float)(1.0 / m.flux_scale));
    }
    irradiance_pick_chunks_ = ChunkedLaunch(irradiance_pick_, ctx_.launch_policy());
    irradiance_pick_chunks_.warm_up(map_->capacity());  // build_irradiance()'s launches
    irradiance_chunks_ = ChunkedLaunch(irradiance_stage_, ctx_.launch_policy());
    irradiance_chunks_.warm_up(m.capacity);
    irradiance_picked_ = false;
}

// The precomputed points: one stored photon in irradiance_stride picked, in chunks of the global
// map's photons; their irradiance, in chunks of the picks; then their grid.
bool AccurateIntegrator::build_irradiance() {
    if (!irradiance_picked_) {
        if (irradiance_pick_chunks_.at_start()) irradiance_->reset();
        if (!irradiance_pick_chunks_.step(map_->capacity())) return false;
        irradiance_picked_ = true;
        return false;  // one chunk a call: the estimates next time
    }
    if (!irradiance_chunks_.step(irradiance_->capacity())) return false;
    irradiance_picked_ = false;
    return irradiance_->build_grid();
}

void AccurateIntegrator::bind_estimate() {
    if (caustic_) caustic_estimate_ = density_estimate(*caustic_);
    const uint32_t sampling = sampling_;
    // the kernel with a k-nearest search only where one is run: per-ray estimates, importance
    bool search = (!one_bounce_ && !irradiance_) || sampling >= GATHER_IMPORTANCE;
    estimate_ = Stage(*program_, search ? "final_gather_search" : "final_gather");
    estimate_.scene(ctx_.dscene);
    for (PhotonMap* m : {map_.get(), irradiance_.get()}) {
        if (m) m->bind_lookup(estimate_);
        else PhotonMap::bind_none(estimate_, *no_map_);
    }
    gather_chunks_ = gather_chunks();
    size_t partial_bytes = (gather_chunks_ > 1 ? pixels() * gather_chunks_ : 1) * sizeof(float4);
    if (!gather_partial_ || gather_partial_->size() < partial_bytes) gather_partial_ = ctx_.device.alloc(partial_bytes);
    estimate_.buffers(*hit_points_, *point_count_, sampler_->film().sums(), *gather_partial_, sampler_->ray_counter());
    estimate_.u32(gather_chunks_);
    gather_sample_slot_ = estimate_.u32(0);
    estimate_.u32(ctx_.settings.seed);
    estimate_.u32(rays_);
    estimate_.u32(sampling);
    estimate_.u32(one_bounce_ ? 1u : 0u);  // GATHER_MAP, GATHER_DIRECT
    estimate_.f32(min_dist_);
    estimate_chunks_.warm_up(pixels() * gather_chunks_);
    gather_sum_ = Stage();
    if (gather_chunks_ > 1) {
        gather_sum_ = Stage(*program_, "final_gather_sum");
        gather_sum_.buffers(*gather_partial_, sampler_->film().sums());
        gather_sum_.u32((uint32_t)pixels());
        gather_sum_.u32(gather_chunks_);
        gather_sum_.warm_up(pixels(), pixels());
    }
}

// How many items share a pixel's gather rays. On a GPU GPU_GATHER_CHUNKS, so that a frame can
// have more, shorter items than pixels; on a CPU one: its few threads are kept busy by an item a
// pixel. Importance sampling builds its histogram once a hit point, so its rays stay in one
// item. CAUSTIC_GATHER_CHUNKS sets the count (1 to 64), for measuring (docs/tuning.md). At most
// the rays, and as many as keep the chunks' shares within 256 MiB and the items under 2^31.
uint32_t AccurateIntegrator::gather_chunks() const {
    constexpr uint32_t GPU_GATHER_CHUNKS = 16;  // the fastest of 1, 2, 4, 8, 16 on an H100
    if (sampling_ >= GATHER_IMPORTANCE) return 1;
    uint32_t n = ctx_.device.info().is_gpu ? GPU_GATHER_CHUNKS : 1;
    if (const char* e = std::getenv("CAUSTIC_GATHER_CHUNKS"); e && *e) n = (uint32_t)std::clamp(std::atoi(e), 1, 64);
    size_t fit = std::max<size_t>(1, std::min<size_t>((size_t(256) << 20) / (pixels() * sizeof(float4)), (size_t(1) << 31) / pixels()));
    return (uint32_t)std::min<size_t>({n, std::max(rays_, 1u), fit});
}

void AccurateIntegrator::add_build_steps() {
    for (PhotonMap* m : traced_maps())
        if (m) m->add_build_steps(build_);
    if (irradiance_) build_.add("photon_irradiance", [this] { return build_irradiance(); });
}

void AccurateIntegrator::add_sample_steps() {
    if (caustic_) gather_pass_.add("caustic_estimate", [this] { return caustic_chunks_.step(pixels()); });
    gather_pass_.add("final_gather", [this] {
        return estimate_step(pixels() * gather_chunks_, gather_chunks_ > 1 ? &gather_sum_ : nullptr);
    });
}

void AccurateIntegrator::after_refit(bool rebind, bool retrace) {
    if (!irradiance_ || !rebind) return;
    // over the global map's new buffers; computed again (its build step once more) unless all is
    // retraced
    make_irradiance_map();
    if (!retrace) {
        build_.rewind_to("photon_irradiance");
        map_built_ = false;
    }
}

void AccurateIntegrator::on_reset(ResetScope scope) {
    caustic_chunks_.rewind();
    if (scope == ResetScope::Scene) {
        irradiance_pick_chunks_.rewind();
        irradiance_chunks_.rewind();
        irradiance_picked_ = false;
    }
}

void AccurateIntegrator::map_lines(std::vector<std::string>& out) const {
    if (map_) describe_map("global photon map", *map_, out);
    if (caustic_) describe_map("caustic photon map", *caustic_, out);
    else if (!one_bounce_) out.push_back("caustic photon map: none (nothing in the scene is specular)");
    out.push_back("final gather: " + std::to_string(rays_) + " rays per hit point (" +
                  (one_bounce_ ? "one path-traced bounce" : "global map at their hits") + ")");
}

// debug_map: the global map or the caustic map
PhotonMap* AccurateIntegrator::debug_photon_map() {
    if (!debug_caustic_) return map_.get();
    if (!caustic_) throw InputError("--debug-view", 0, "photons of the caustic map: this scene has none (nothing is specular)");
    return caustic_.get();
}

std::vector<std::string> AccurateIntegrator::debug_views() const {
    std::vector<std::string> v = PhotonMapper::debug_views();
    v.push_back("gather");
    return v;
}

Image AccurateIntegrator::debug_view(int index) {
    std::vector<std::string> views = debug_views();
    if (index > 0 && index < (int)views.size() && views[index] == "gather") return gather_view(image());
    return PhotonMapper::debug_view(index);
}

Image AccurateIntegrator::gather_view(const Image& base) {
    const SceneInfo& si = ctx_.gpu.info;
    int x = debug_x_ >= 0 && debug_x_ < si.width ? debug_x_ : si.width / 2;
    int y = debug_y_ >= 0 && debug_y_ < si.height ? debug_y_ : si.height / 2;
    uint32_t pixel = (uint32_t)y * si.width + x;
    uint32_t rays = rays_;
    uint32_t spp = (uint32_t)sampler_->film().samples_per_pixel();
    Device& dev = ctx_.device;
    auto seg = dev.alloc((size_t)rays * 2 * sizeof(float4));
    Stage st(*program_, "gather_debug_rays");
    st.scene(ctx_.dscene);
    if (map_) map_->bind_lookup(st);
    else PhotonMap::bind_none(st, *no_map_);
    st.buffers(*hit_points_, *point_count_, *seg);
    st.u32(pixel);
    st.u32(spp > 0 ? spp - 1 : 0);  // the hit points and gathers of the last sample
    st.u32(ctx_.settings.seed);
    st.u32(rays);
    st.u32(sampling_);
    st.launch(1);
    std::vector<float4> s((size_t)rays * 2);
    dev.download(*seg, s.data(), s.size() * sizeof(float4));
    Image out = dimmed(base, 0.3f);
    for (uint32_t j = 0; j < rays; ++j) {
        if (s[2 * j].w == 0.0f) continue;
        float3 a{s[2 * j].x, s[2 * j].y, s[2 * j].z}, b{s[2 * j + 1].x, s[2 * j + 1].y, s[2 * j + 1].z};
        int seen = (int)s[2 * j + 1].w;  // GATHER_SEEN_* of cl/integrators/accurate.h
        float c[4][3] = {{0.5f, 0.5f, 0.5f}, {1, 0.1f, 0.1f}, {0.1f, 1, 0.1f}, {1, 1, 0.1f}};
        seen = std::clamp(seen, 0, 3);
        draw_segment(out, si, a, b, c[seen][0], c[seen][1], c[seen][2]);
    }
    // the pixel itself, a white cross
    for (int d = -2; d <= 2; ++d) {
        if (x + d >= 0 && x + d < si.width) put(out, (size_t)y * si.width + x + d, 1, 1, 1);
        if (y + d >= 0 && y + d < si.height) put(out, (size_t)(y + d) * si.width + x, 1, 1, 1);
    }
    return out;
}

}  // namespace caustic
