// progressive.cpp - ppm and sppm: their registry entries and parameters (the names of docs/photon-mapping.md), then
// the passes.
#include "progressive.h"

#include <cstring>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

#include "families.h"
#include "common/input_error.h"
#include "cl/features.h"
#include "cl/types.h"
#include "cl/ray.h"
#include "cl/surface.h"
#include "cl/photon/hit_point.h"

namespace caustic {

namespace {

std::vector<ParamSpec> progressive_params(bool stochastic) {
    using P = ParamSpec;
    std::vector<ParamSpec> p = {
        P{"photon_count", P::Int, "262144", "photon paths per pass (--photons sets the same)"}.in(between(1, kMaxPathsPerMap)),
        P{"alpha", P::Float, "0.7", "the share of a pass's photons a hit point keeps: its radius shrinks by it"}.in(strictly_between(0, 1)),
        P{"initial_radius", P::Float, "0", "every hit point's first radius; 0: footprint pixels at its distance"}.in(at_least(0)),
        P{"footprint", P::Float, "2", "the first radius in pixels' widths at the hit point's distance (initial_radius 0)"}.in(above(0)),
        choice_param("structure", HitPointLookup::Grid,
                     "hit-point lookup: a uniform grid over the hit points (cells >= the largest radius, 27 a photon), every hit "
                     "point per photon, a hash grid (cells of twice the largest radius, 8 a photon), or the pass's photons stored "
                     "and every photon per hit point, or a KD-tree over the hit points (split on their own extent, at the median)"),
        P{"max_hit_points_per_pixel", P::Int, "4", "diffuse hits of a pixel's specular tree kept as hit points"}.in(between(1, kMaxHitPointsPerPixel)),
        P{"max_photon_depth", P::Int, "32", "photon path vertices at most"}.in(between(1, kMaxPhotonDepth)),
        choice_param("photon_end", PhotonEnd::Terminate,
                     "a photon path that stores nothing (absorbed, or gone before a diffuse surface): ends, or is emitted again up "
                     "to 8 times (every emission counted)"),
        choice_param("store", PhotonStore::EveryHit,
                     "where a photon is deposited: at every diffuse hit, or only where Russian roulette absorbs it (flux / P(absorbed))"),
        switch_param("light_vertex", false,
                     "a photon also deposited where an area light emits it, its density there estimating the light's radiance "
                     "(which the eye pass then leaves out where it stores a hit point)"),
        switch_param("aggregate", true,
                     "a work-group's deposits to one hit point summed in shared memory before the global atomics (many photons "
                     "into few hit points)"),
    };
    // sppm's eye pass runs every pass; ppm's once, with this many samples a pixel
    if (!stochastic)
        p.push_back(P{"eye_samples", P::Int, "1",
                      "samples a pixel in ppm's one eye pass, each with hit points of its own (rough surfaces, a lens and the "
                      "pixel's area averaged over them)"}.in(between(1, kMaxPpmEyeSamples)));
    return p;
}

}  // namespace

std::vector<AlgorithmInfo> progressive_algorithms() {
    auto make = [](bool stochastic) {
        return [stochastic](RenderContext& ctx) -> std::unique_ptr<Integrator> { return std::make_unique<PpmIntegrator>(ctx, stochastic); };
    };
    // a light's photon deposited at the hit points around it: a structure over the hit points
    const ParamRule light_vertex_lookup = {{"light_vertex", "structure"}, [](const AlgorithmInfo& a, const Params& p) -> std::string {
        return param_on(a, p, "light_vertex") && param_enum<HitPointLookup>(a, p, "structure") == HitPointLookup::BruteHitPoints
                   ? "light_vertex=on needs a structure over the hit points, not brute_hitpoints" : "";
    }};
    std::vector<AlgorithmInfo> family = {
        {"ppm", {}, "progressive photon mapping: hit points stored once, photon passes shrink their radii", 8, '7',
         progressive_params(false), make(false), {light_vertex_lookup}},
        {"sppm", {}, "stochastic progressive photon mapping: the eye pass every pass, a statistic per pixel", 8, '8',
         progressive_params(true), make(true), {light_vertex_lookup}},
    };
    for (auto& a : family) a.spreads_as_chains = true;  // each hit point's statistics carry from pass to pass
    return in_program(family, "cl/programs/progressive.cl");
}

void PpmIntegrator::prepare() {
    const auto& s = ctx_.settings;
    Device& dev = ctx_.device;
    std::vector<std::string> defines = ctx_.defines();
    if (s.max_depth >= 1 && s.max_depth < 24) defines.push_back("WHITTED_STACK=" + std::to_string(s.max_depth + 2));
    // each value's range is the registry's (checked as it is read); what is left, how they go together
    alpha_ = (float)ctx_.param_float("alpha");
    slots_ = (uint32_t)ctx_.param_int("max_hit_points_per_pixel");
    eye_samples_ = stochastic_ ? 1u : (uint32_t)ctx_.param_int("eye_samples");
    float initial_radius = (float)ctx_.param_float("initial_radius");
    float footprint = (float)ctx_.param_float("footprint");
    photons_per_pass_ = s.photons ? (uint32_t)s.photons : (uint32_t)ctx_.param_int("photon_count");  // bench tables set s.photons
    uint32_t photon_depth = (uint32_t)ctx_.param_int("max_photon_depth");
    // a photon at its (d+1)-th hit ends a path of d + 2 segments when seen directly (as pm)
    if (s.max_depth > 1) photon_depth = std::min<uint32_t>(photon_depth, (uint32_t)s.max_depth - 1);
    const bool light_vertex = ctx_.param_on("light_vertex");
    structure_ = ctx_.param_enum<HitPointLookup>("structure");
    aggregate_ = ctx_.param_on("aggregate");
    const bool absorbed = ctx_.param_enum<PhotonStore>("store") == PhotonStore::Absorbed;
    const bool reshoot = ctx_.param_enum<PhotonEnd>("photon_end") == PhotonEnd::Reshoot;
    check_rules(ctx_.algorithm, ctx_.settings.params);  // how they go together
    size_t pixels = (size_t)s.width * s.height, n = pixels * slots_ * eye_samples_, nstat = statistic_count();
    if (!stochastic_ && n > kMaxPpmHitPointSlots)  // (a statistic each: their 64-bit sums' indices stay 32-bit)
        throw InputError("integrator", 0,
                         "ppm: " + std::to_string(s.width) + " x " + std::to_string(s.height) + " pixels x max_hit_points_per_pixel " +
                             std::to_string(slots_) + " x eye_samples " + std::to_string(eye_samples_) + " = " + std::to_string(n) +
                             " hit points, more than " + std::to_string(kMaxPpmHitPointSlots) +
                             " (about 200 bytes each with their statistics and grid): lower eye_samples or max_hit_points_per_pixel");
    // after the parameters' checks: bad input costs no compile
    program_ = &ctx_.programs.get(defines, ctx_.algorithm.program);
    Program& prog = *program_;

    hit_points_ = dev.alloc(n * sizeof(HitPoint));
    point_count_ = dev.alloc(pixels * sizeof(uint32_t));
    dropped_ = dev.alloc(sizeof(uint32_t));
    eye_ = dev.alloc(pixels * sizeof(float4));
    eye_sum_ = dev.alloc(pixels * sizeof(float4));
    out_ = dev.alloc(pixels * sizeof(float4));
    rays_ = dev.alloc(2 * sizeof(uint64_t));
    stats_ = dev.alloc(nstat * sizeof(PpmStat));
    radius2_ = dev.alloc(nstat * sizeof(float));
    acc_ = dev.alloc(nstat * 4 * sizeof(uint64_t));
    totals_ = dev.alloc(2 * sizeof(uint64_t));
    committed_totals_ = dev.alloc(2 * sizeof(uint64_t));
    bound_ = dev.alloc(sizeof(uint32_t));

    // the statistics are doubles: a device without them cannot run ppm
    try {
        update_ = Stage(prog, stochastic_ ? "ppm_update" : "ppm_update_records");
    } catch (const DeviceError&) {
        throw InputError("--algo", 0, "ppm needs a device with double precision (cl_khr_fp64); " + dev.info().name + " has none");
    }

    eye_stage_ = Stage(prog, "eye_hit_points");
    eye_stage_.scene(ctx_.dscene);
    eye_stage_.buffers(*hit_points_, *point_count_, *dropped_, *eye_, *rays_);
    eye_sample_slot_ = eye_stage_.u32(0);  // ppm: the eye sample, the hit points stored once; sppm: the pass
    eye_stage_.u32(s.seed);
    // rough surfaces' lobes sampled: sppm afresh every pass (exact); ppm once, with its eye
    // samples (exact on average over pixels; each pixel keeps its samples' noise)
    uint32_t eye_mode = light_vertex ? DIFFUSE_HIT_POINTS | DIFFUSE_EMISSION_BY_PHOTONS : DIFFUSE_HIT_POINTS;
    eye_mode |= DIFFUSE_SAMPLE_ROUGH;
    eye_stage_.u32(eye_mode);
    eye_stage_.u32(slots_);
    eye_append_slot_ = eye_stage_.u32(0);  // ppm's later eye samples append their hit points
    eye_chunks_ = ChunkedLaunch(eye_stage_, ctx_.launch_policy());
    eye_chunks_.warm_up(pixels);

    // the grid over the hit points: a derived photon map (its resolution set once the radii are)
    PhotonMapSettings m;
    m.derived = true;
    m.capacity = (uint32_t)n;
    m.paths = (uint32_t)pixels;
    m.k = 1;
    m.grid_cells = 1;
    m.map_flags = MAP_HEAP;
    if (structure_ == HitPointLookup::KdTree) {  // the thesis's "new" split axis, median splits
        m.map_flags |= MAP_KDTREE;
        m.kd.axis = KdBuildOptions::PhotonBox;
        m.kd.split = KdBuildOptions::Median;
    }
    if (structure_ == HitPointLookup::HashGrid) {  // twice as many buckets as hit points
        m.map_flags |= MAP_HASHGRID;
        m.hash_table_size = (uint32_t)std::min<size_t>(2 * n, 1u << 28);
    }
    m.flux_scale = 1.0;
    grid_ = std::make_unique<PhotonMap>(ctx_, prog, m);

    if (!stochastic_) {
        init_ = Stage(prog, "ppm_init");
        init_.buffers(ctx_.dscene.info(), *hit_points_, *point_count_);
        init_.u32(slots_ * eye_samples_);
        init_.f32(initial_radius);
        init_.f32(footprint);
        init_.buffers(*stats_, *radius2_, *acc_, *bound_);
    } else {
        init_ = Stage(prog, "sppm_pass_init");
        init_.buffers(ctx_.dscene.info(), *hit_points_, *point_count_);
        init_.f32(initial_radius);
        init_.f32(footprint);
        init_max_r_slot_ = init_.f32(0.0f);  // set once the grid's cells are
        init_.buffers(*stats_, *radius2_, *bound_);
    }
    grid_->bind_points(init_);
    init_.warm_up(pixels, pixels);

    emission_ = plan_photon_emission(ctx_.gpu, photons_per_pass_);
    uint32_t flags = TRACE_STORE_DIRECT;
    if (absorbed) flags |= TRACE_STORE_ABSORBED;
    if (reshoot) flags |= TRACE_RESHOOT;
    if (light_vertex) flags |= TRACE_LIGHT_VERTEX;
    flags |= TRACE_SAMPLE_ROUGH;
    trace_params_ = make_trace_params(ctx_.gpu, emission_, photons_per_pass_, flags, s.seed, photon_depth, 0u);
    emitters_ = dev.upload_new(emission_.emitters.data(), emission_.emitters.size() * sizeof(PhotonEmitter));
    params_ = dev.upload_new(&trace_params_, sizeof trace_params_);

    const SceneInfo& si = ctx_.gpu.info;
    double diag = std::sqrt(std::pow(si.bounds_max.x - si.bounds_min.x, 2.0) + std::pow(si.bounds_max.y - si.bounds_min.y, 2.0) +
                            std::pow(si.bounds_max.z - si.bounds_min.z, 2.0));
    // the update over the statistics (sppm), or over the hit points' records, whose radii it keeps
    // (ppm); its stage was made above, where a device without doubles is refused
    if (!stochastic_) grid_->bind_records(update_);
    update_.buffers(*stats_, *acc_, *radius2_, *bound_);
    if (stochastic_) update_.buffers(*eye_, *eye_sum_);  // the pass's emission, summed at its end
    update_.f32(alpha_);
    update_.f32((float)std::pow(1e-6 * diag, 2.0));  // the radius floor: a millionth of the scene
    // sppm: every statistic; ppm: the hit points there are, up to every slot
    if (stochastic_) update_.warm_up(nstat, nstat);
    else update_.warm_up(1, nstat);

    if (!stochastic_) {
        resolve_ = Stage(prog, "ppm_resolve");
        resolve_.buffers(ctx_.dscene.info(), *hit_points_, *point_count_, *stats_, *eye_);
    } else {
        resolve_ = Stage(prog, "sppm_resolve");
        resolve_.buffers(*stats_, *eye_sum_);
    }
    resolve_.buffer(*out_);
    resolve_passes_slot_ = resolve_.f32(0.0f);
    resolve_.f32((float)emission_.flux_scale);
    if (!stochastic_) resolve_.f32((float)eye_samples_);
    if (stochastic_) resolve_eye_slot_ = resolve_.f32(0.0f);
    resolve_.warm_up(pixels, pixels);

    photon_chunks_ = ChunkedLaunch(photons_, ctx_.launch_policy());
    bind_photons();
    photon_chunks_.warm_up(photons_per_pass_);  // photon_chunk()'s launches

    if (structure_ == HitPointLookup::BruteHitPoints) {
        // brute_hitpoints: the pass's photons into a photon map's arrays, then every hit point
        // over all of them (no grid over the hit points is read)
        PhotonMapSettings pm;
        pm.paths = photons_per_pass_;
        pm.seed = s.seed;
        pm.max_depth = photon_depth;
        pm.k = 1;
        pm.grid_cells = 1;
        pm.trace_flags = trace_params_.flags & ~TRACE_RESHOOT;  // photons are stored: each path counts once
        pm.map_flags = MAP_BRUTE;
        pass_map_ = std::make_unique<PhotonMap>(ctx_, prog, pm);
        gather_ = Stage(prog, "ppm_gather_photons");
        gather_.buffer(ctx_.dscene.info());
        pass_map_->bind_points(gather_);
        gather_.u32(pass_map_->capacity());
        gather_.buffers(*hit_points_, *point_count_, *radius2_, *acc_);
        gather_.u32(stochastic_ ? 1u : 0u);
        gather_chunks_ = ChunkedLaunch(gather_, ctx_.launch_policy());
        gather_chunks_.warm_up(pixels);
        pass_map_->add_build_steps(pass_map_build_);
    }
    setup_.add(stochastic_ ? "sppm_start" : "eye_hit_points", [this] { return setup_chunk(); });
    if (stochastic_) pass_.add("eye_hit_points", [this] { return sppm_eye_chunk(); });
    pass_.add("ppm_photons", [this] { return photon_chunk(); });
    pass_.add("ppm_update", [this] { update(); return true; });
    reset(ResetScope::Scene);
}

// The photon stage over the grid's current buffers.
void PpmIntegrator::bind_photons() {
    photons_ = Stage(*program_, "ppm_photons");
    photons_.scene(ctx_.dscene);
    photons_.buffers(*emitters_, *params_);
    grid_->bind_lookup(photons_);
    photons_.buffers(*hit_points_, *radius2_, *acc_, *totals_, *bound_);
    photons_.u32(structure_ == HitPointLookup::BrutePhotons ? 1u : 0u);  // PPM_LOOKUP_BRUTE, else the (hash) grid
    photons_.u32(stochastic_ ? 1u : 0u);                        // a statistic per pixel (sppm)
    photons_.u32((uint32_t)((size_t)ctx_.settings.width * ctx_.settings.height));
    photons_.u32(aggregate_ ? 1u : 0u);
    photons_pass_slot_ = photons_.u32((uint32_t)passes_);  // each pass its own photons
}

uint64_t PpmIntegrator::reshot_paths(bool committed) const {
    uint64_t t[2] = {0, 0};
    ctx_.device.download(committed ? *committed_totals_ : *totals_, t, sizeof t);
    return t[1];
}

size_t PpmIntegrator::statistic_count() const {
    size_t pixels = (size_t)ctx_.settings.width * ctx_.settings.height;
    return stochastic_ ? pixels : pixels * slots_ * eye_samples_;
}

// The grid's cells from the largest radius (read back once): at least as large, so a photon's 27
// cells hold every hit point that can take it (at most 256 a side).
void PpmIntegrator::fit_grid() {
    size_t n = statistic_count();
    std::vector<float> r2(n);
    ctx_.device.download(*radius2_, r2.data(), n * sizeof(float));
    float max_r2 = 0;
    for (float v : r2) max_r2 = std::max(max_r2, v);
    const SceneInfo& si = ctx_.gpu.info;
    double extent = std::max({(double)si.bounds_max.x - si.bounds_min.x, (double)si.bounds_max.y - si.bounds_min.y,
                              (double)si.bounds_max.z - si.bounds_min.z});
    double r = std::sqrt((double)max_r2);
    grid_->set_max_radius((float)r);  // the KD-tree's search bound
    if (grid_->info().flags & MAP_HASHGRID) {
        // cells of twice the largest radius (unbounded: hashed), so 8 of them hold the ball
        float side = (float)std::max(2.0 * r, 1e-6 * extent);
        grid_->set_hash_cell(side);
        max_r_ = 0.5f * side;
    } else {
        uint32_t cells = r > 0 ? (uint32_t)std::clamp(std::floor(extent / r), 1.0, 256.0) : 1u;
        grid_->regrid(cells);
        max_r_ = grid_->info().lo.w;  // the cell side: no radius may exceed it
    }
    if (stochastic_) init_.set_f32(init_max_r_slot_, max_r_);
    bind_photons();  // the grid's cell buffers are new (the update reads only its records: unchanged)
}

void PpmIntegrator::reset(ResetScope) {
    passes_ = 0;
    next_path_ = 0;
    eye_sample_ = 0;
    set_up_ = false;
    pass_map_started_ = pass_map_ready_ = false;
    pass_map_build_.rewind();
    for (ChunkedLaunch* c : {&eye_chunks_, &photon_chunks_, &gather_chunks_}) c->rewind();
    mean_radius_pass_ = ~0ull;
    setup_.rewind();
    pass_.rewind();
    ctx_.device.fill_zero(*rays_);
    ctx_.device.fill_zero(*totals_);
    ctx_.device.fill_zero(*bound_);
    ctx_.device.fill_zero(*dropped_);
    ctx_.device.fill_zero(*committed_totals_);
}

// ppm: the eye pass (in chunks of pixels), then the hit points' start and their grid. sppm: the
// statistics start empty (each pixel's radius is set by its first hit point).
bool PpmIntegrator::setup_chunk() {
    const auto& s = ctx_.settings;
    Device& dev = ctx_.device;
    size_t pixels = (size_t)s.width * s.height;
    if (stochastic_) {
        for (Buffer* b : {stats_.get(), radius2_.get(), acc_.get(), eye_sum_.get()}) dev.fill_zero(*b);
        max_r_ = 0;
        set_up_ = true;
        return true;
    }
    // the eye samples one after another, each appending its hit points to the pixel's
    if (eye_chunks_.at_start()) {
        eye_stage_.set_u32(eye_sample_slot_, eye_sample_);
        eye_stage_.set_u32(eye_append_slot_, eye_sample_ > 0 ? 1u : 0u);
    }
    if (!eye_chunks_.step(pixels)) return false;
    if (++eye_sample_ < eye_samples_) return false;
    grid_->reset();
    init_.launch(pixels);
    hit_point_count_ = grid_->stats().stored;
    fit_grid();
    build_structure();
    set_up_ = true;
    return true;
}

// The structure over the hit points: the grid's counting sort, and the KD-tree over it.
void PpmIntegrator::build_structure() {
    grid_->build_grid();
    if (grid_->info().flags & MAP_KDTREE) grid_->build_kdtree_step();
}

// sppm, each pass: new hit points (the pass's pixel positions, in chunks of pixels), then their
// statistics' start and their grid.
bool PpmIntegrator::sppm_eye_chunk() {
    size_t pixels = (size_t)ctx_.settings.width * ctx_.settings.height;
    if (eye_chunks_.at_start()) eye_stage_.set_u32(eye_sample_slot_, (uint32_t)passes_);
    if (!eye_chunks_.step(pixels)) return false;
    grid_->reset();
    init_.launch(pixels);
    if (passes_ == 0) {
        hit_point_count_ = grid_->stats().stored;
        fit_grid();
    }
    build_structure();
    return true;
}

bool PpmIntegrator::photon_chunk() {
    size_t pixels = (size_t)ctx_.settings.width * ctx_.settings.height;
    if (pass_map_) {
        // brute_hitpoints: trace and store the whole pass (its build steps), then gather it per
        // pixel in chunks of pixels
        if (!pass_map_ready_) {
            if (!pass_map_started_) {
                pass_map_->set_pass((uint32_t)passes_);
                pass_map_->reset();
                pass_map_started_ = true;
            }
            pass_map_ready_ = pass_map_build_.run_next();
            return false;
        }
        if (!gather_chunks_.step(pixels)) return false;
        pass_map_started_ = pass_map_ready_ = false;
        next_path_ = photons_per_pass_;
        return true;
    }
    if (photon_chunks_.at_start()) photons_.set_u32(photons_pass_slot_, (uint32_t)passes_);  // an argument: no upload, no wait
    bool done = photon_chunks_.step(photons_per_pass_);
    next_path_ = done ? photons_per_pass_ : (uint32_t)photon_chunks_.position();
    return done;
}

void PpmIntegrator::update() {
    ctx_.device.fill_zero(*bound_);  // the update finds the new largest radius
    update_.launch(stochastic_ ? statistic_count() : (size_t)hit_point_count_);
    // the paths emitted again up to this pass, which the image's normalisation counts (a pass cut
    // short by a stop must not count its own): a copy in queue order, after the update
    ctx_.device.copy(*totals_, *committed_totals_, sizeof(uint64_t) * 2);
    next_path_ = 0;
    ++passes_;
}

void PpmIntegrator::trace_pass_only() {
    while (!set_up_) setup_.run_next();
    if (stochastic_) while (!sppm_eye_chunk()) {}
    while (!photon_chunk()) {}
    next_path_ = 0;
}

std::vector<uint64_t> PpmIntegrator::pass_sums() const {
    size_t n = statistic_count() * 4;
    std::vector<uint64_t> out(n);
    ctx_.device.download(*acc_, out.data(), n * sizeof(uint64_t));
    return out;
}

std::vector<PpmStat> PpmIntegrator::statistics() const {
    size_t n = statistic_count();
    std::vector<PpmStat> out(n);
    ctx_.device.download(*stats_, out.data(), n * sizeof(PpmStat));
    return out;
}

// The buffers a chain's state holds, and the state's first bytes.
std::vector<Buffer*> PpmIntegrator::state_buffers() const {
    // (rays_ and dropped_ only for the summary's counts)
    std::vector<Buffer*> b = {stats_.get(), radius2_.get(), acc_.get(), totals_.get(), committed_totals_.get(), bound_.get(), rays_.get(),
                              dropped_.get()};
    if (stochastic_) b.push_back(eye_sum_.get());
    return b;
}
static std::string state_head(bool stochastic) { return stochastic ? "sppm state 1" : "ppm state 1"; }

std::string PpmIntegrator::save_state() {
    if (!set_up_ || !pass_.at_start() || next_path_ != 0) return "";
    Device& dev = ctx_.device;
    std::string out = state_head(stochastic_);
    auto put = [&](const void* p, size_t n) { out.append((const char*)p, n); };
    auto buffer = [&](Buffer& b) {
        uint64_t n = b.size();
        put(&n, sizeof n);
        size_t at = out.size();
        out.resize(at + n);
        dev.download(b, out.data() + at, n);
    };
    put(&passes_, sizeof passes_);
    for (Buffer* b : state_buffers()) buffer(*b);
    return out;
}

void PpmIntegrator::restore_state(const std::string& state) {
    const std::string head = state_head(stochastic_);
    if (state.compare(0, head.size(), head) != 0) throw InputError("--resume", 0, "the checkpoint's chain state is not " + name() + "'s");
    Device& dev = ctx_.device;
    size_t at = head.size();
    auto get = [&](void* p, size_t n) {
        if (at + n > state.size()) throw InputError("--resume", 0, "the checkpoint's chain state is truncated");
        std::memcpy(p, state.data() + at, n);
        at += n;
    };
    uint64_t passes = 0;
    get(&passes, sizeof passes);
    if (passes > target_passes()) throw InputError("--resume", 0, "the checkpoint's chain state has more passes than its chain");
    // the start as the chain ran it (ppm: the eye pass, the hit points and their structure), and
    // sppm's pass 0 eye pass, which fits the grid to its hit points
    while (!set_up_) setup_.run_next();
    if (stochastic_) while (!sppm_eye_chunk()) {}
    for (Buffer* b : state_buffers()) {
        uint64_t n = 0;
        get(&n, sizeof n);
        if (n != b->size() || at + n > state.size()) throw InputError("--resume", 0, "the checkpoint's chain state is of another film");
        // the radii and their bound as floats: finite and not negative (a crafted file must not
        // make every lookup unbounded)
        if (b == radius2_.get() || b == bound_.get())
            for (size_t i = 0; i + 4 <= n; i += 4) {
                float v;
                std::memcpy(&v, state.data() + at + i, 4);
                if (!(v >= 0.0f) || !std::isfinite(v)) throw InputError("--resume", 0, "the checkpoint's chain state holds a radius of " + std::to_string(v));
            }
        dev.upload(*b, state.data() + at, n);
        at += n;
    }
    if (!stochastic_) {
        Stage sync(*program_, "ppm_sync_records");
        grid_->bind_records(sync);
        sync.buffers(*radius2_);
        sync.launch(statistic_count());
    }
    passes_ = passes;
    next_path_ = 0;
    pass_.rewind();
}

bool PpmIntegrator::iterate() {
    if (done()) return false;
    if (!set_up_) setup_.run_next();
    else pass_.run_next();
    return !done();
}

Image PpmIntegrator::image() const {
    const auto& s = ctx_.settings;
    size_t pixels = (size_t)s.width * s.height;
    Image img{s.width, s.height, std::vector<float>(pixels * 3, 0.0f)};
    if (!set_up_) return img;
    // every path emitted counts, the reshot ones too: in passes' worth of photons
    resolve_.set_f32(resolve_passes_slot_, (float)((double)passes_ + (double)reshot_paths(true) / photons_per_pass_));
    if (stochastic_) resolve_.set_f32(resolve_eye_slot_, (float)passes_);
    resolve_.launch(pixels);
    std::vector<float4> px(pixels);
    ctx_.device.download(*out_, px.data(), pixels * sizeof(float4));
    for (size_t i = 0; i < pixels; ++i) {
        img.rgb[3 * i] = px[i].x;
        img.rgb[3 * i + 1] = px[i].y;
        img.rgb[3 * i + 2] = px[i].z;
    }
    return img;
}

Progress PpmIntegrator::progress() const {
    Progress p;
    p.stage = set_up_ ? pass_.current() : setup_.current();
    p.passes = passes_;
    p.spp = passes_;
    p.target_passes = target_passes();
    p.target_spp = p.target_passes;
    p.photons = passes_ * photons_per_pass_;  // the whole passes' (in the image); reshot ones in the summary
    p.fraction = p.target_passes ? (double)passes_ / (double)p.target_passes : 1.0;
    // what lives on the device (rays, the mean radius over the hit points) is read back (a wait,
    // and a copy of every radius) at most every quarter second, and once more when done: a
    // progress line must not put a host synchronisation inside fast passes
    auto now = std::chrono::steady_clock::now();
    bool first = mean_radius_pass_ == ~0ull, finished = done() && mean_radius_pass_ != passes_;
    if (first || finished || now - mean_radius_time_ > std::chrono::milliseconds(250)) {
        mean_radius_time_ = now;
        mean_radius_pass_ = passes_;
        uint64_t r[2] = {0, 0}, t[2] = {0, 0};
        ctx_.device.download(*rays_, r, sizeof r);
        ctx_.device.download(*totals_, t, sizeof t);
        rays_read_ = r[0] + t[0];
        if (set_up_) {
            size_t n = statistic_count();
            std::vector<float> r2(n);
            ctx_.device.download(*radius2_, r2.data(), n * sizeof(float));
            double sum = 0;
            uint64_t count = 0;
            for (float v : r2)
                if (v > 0) { sum += std::sqrt((double)v); ++count; }
            mean_radius_ = count ? sum / count : 0;
        }
    }
    p.rays = rays_read_;
    p.radius = mean_radius_;
    return p;
}

std::vector<std::string> PpmIntegrator::summary() const {
    std::vector<std::string> out;
    out.push_back(std::string(stochastic_ ? "stochastic progressive photon mapping: " : "progressive photon mapping: ") +
                  std::to_string(passes_) + " passes of " + std::to_string(photons_per_pass_) + " photon paths, " +
                  std::to_string(hit_point_count_) + (stochastic_ ? " hit points in the first pass" : " hit points") +
                  (eye_samples_ > 1 ? " of " + std::to_string(eye_samples_) + " eye samples a pixel" : "") + ", alpha " +
                  std::to_string(alpha_) +
                  // brute_photons: each photon runs over every hit point; brute_hitpoints: each hit
                  // point over the pass's stored photons
                  (structure_ == HitPointLookup::BrutePhotons ? ", brute force over the hit points"
                   : structure_ == HitPointLookup::HashGrid     ? ", hash grid"
                   : structure_ == HitPointLookup::BruteHitPoints ? ", brute force over the stored photons"
                   : structure_ == HitPointLookup::KdTree       ? ", KD-tree"
                                                                : ", uniform grid"));
    if (trace_params_.flags & TRACE_RESHOOT)
        out.push_back("photon paths emitted again (photon_end=reshoot): " + std::to_string(reshot_paths(false)));
    for (const auto& n : emission_.notes) out.push_back("warning: " + n);
    uint32_t dropped = 0;
    ctx_.device.download(*dropped_, &dropped, sizeof dropped);
    if (dropped)
        out.push_back("note: " + std::to_string(dropped) + " diffuse hits of glass pixels exceeded max_hit_points_per_pixel (" +
                      std::to_string(slots_) + ") and the least important were dropped");
    return out;
}

}  // namespace caustic
