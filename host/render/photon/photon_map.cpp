#include "render/photon/photon_map.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace caustic {
namespace {

double average(const glm::dvec3& v) { return (v.x + v.y + v.z) / 3.0; }
glm::dvec3 rgb(const float4& v) { return {v.x, v.y, v.z}; }

// Solid angle of a spot light weighted by Mitsuba's linear fall-off from the beam width to the
// cutoff angle: 2 pi * integral of falloff(theta) sin(theta) over [0, cutoff].
double spot_effective_solid_angle(double cutoff, double beam) {
    double full = 2.0 * M_PI * (1.0 - std::cos(std::min(beam, cutoff)));
    if (cutoff <= beam) return full;
    const int steps = 256;
    double h = (cutoff - beam) / steps, sum = 0;
    for (int i = 0; i < steps; ++i) {
        double t = beam + (i + 0.5) * h;
        sum += (cutoff - t) / (cutoff - beam) * std::sin(t) * h;
    }
    return full + 2.0 * M_PI * sum;
}

}  // namespace

PhotonEmission plan_photon_emission(const GpuScene& gpu, uint32_t paths) {
    PhotonEmission em;
    const SceneInfo& info = gpu.info;
    glm::dvec3 lo = rgb(info.bounds_min), hi = rgb(info.bounds_max);
    double radius = 0.5 * glm::length(hi - lo);
    struct Source { int light; glm::dvec3 power, flux_basis; };  // flux_basis: what one photon's flux is made of
    std::vector<Source> sources;
    for (int i = 0; i < (int)gpu.lights.size(); ++i) {
        const Light& l = gpu.lights[i];
        glm::dvec3 I = rgb(l.intensity);
        glm::dvec3 power(0.0), basis(0.0);
        if (l.type == LIGHT_AREA) {
            power = basis = I * (double)l.area * M_PI;
            // a textured radiance (I its mean): the device multiplies in the radiance at each
            // photon's point over the point's density (cl/photon/trace.h)
            int shape;
            std::memcpy(&shape, &gpu.prims[l.prim].a.w, sizeof shape);
            if (gpu.shapes[shape].radiance_texture >= 0) basis = glm::dvec3((double)l.area * M_PI);
        }
        else if (l.type == LIGHT_POINT) power = basis = I * (4.0 * M_PI);
        else if (l.type == LIGHT_SPOT) {
            // sampled uniformly in the cone: each photon is scaled by the fall-off on the device
            double cos_cut = l.params.x, cutoff = l.params.y, beam = l.params.z;
            power = I * spot_effective_solid_angle(cutoff, beam);
            basis = I * (2.0 * M_PI * (1.0 - cos_cut));
        } else if (l.type == LIGHT_DIRECTIONAL) power = basis = I * (M_PI * radius * radius);
        sources.push_back({i, power, basis});
    }
    glm::dvec3 env = rgb(info.env_radiance);
    if (average(env) > 0) {
        // a constant's photons leave uniformly over the sphere of directions; an envmap's by its
        // tables, the device multiplying each by the radiance over the density (env is its mean)
        glm::dvec3 p = env * (4.0 * M_PI * M_PI * radius * radius);
        glm::dvec3 basis = info.env_texture >= 0 ? glm::dvec3(M_PI * radius * radius) : p;
        sources.push_back({-1, p, basis});
    }
    double total = 0;
    for (auto& s : sources) total += std::max(0.0, average(s.power));
    em.flux_scale = total > 0 && paths > 0 ? total / paths : 1.0;
    double before = 0;
    for (auto& s : sources) {
        double share = std::max(0.0, average(s.power));
        uint32_t first = total > 0 ? (uint32_t)std::llround(paths * (before / total)) : 0u;
        uint32_t next = total > 0 ? (uint32_t)std::llround(paths * ((before + share) / total)) : 0u;
        before += share;
        uint32_t count = next - first;
        PhotonEmitter e{};
        e.first = first;
        e.light = s.light;
        glm::dvec3 f = count ? s.flux_basis / (double)count : glm::dvec3(0.0);
        e.flux = float4{(float)f.x, (float)f.y, (float)f.z, 0.0f};
        if (count == 0 && share > 0)
            em.notes.push_back("light " + std::to_string(s.light) + " gets no path of " + std::to_string(paths) +
                               " (its power share is too small): its light is missing");
        em.emitters.push_back(e);
        em.power.push_back(s.power);
    }
    if (em.emitters.empty()) em.emitters.push_back(PhotonEmitter{});  // no light: a dark map
    return em;
}

double scene_surface_area(const GpuScene& gpu) {
    // the world's primitives and every instance's (a group's own, in its space, not as such)
    double area = 0;
    for (const Prim& p : gpu.prims) {
        int shape;
        std::memcpy(&shape, &p.a.w, sizeof shape);
        if (shape >= 0 && (gpu.shapes[shape].flags & SHAPE_IN_GROUP)) continue;
        area += prim_area(p);
    }
    for (double a : gpu.instance_area) area += a;
    return area;
}

uint32_t auto_grid_cells(const GpuScene& gpu, uint64_t photons, uint32_t k) {
    // cells somewhat smaller than the radius that holds k photons if the photons spread evenly
    // over the scene's surfaces: a query visits more cells and scans fewer photons. On the H100
    // (docs/benchmarks.md, table 9, 2026-12-21) the best grid for k = 20 had cells of 0.75 times
    // that radius (128 cells a side on cornell-spheres at 262,144 paths: 512 frames/s, against
    // 497 at the radius itself), for k = 100 of 0.55 times it, and finer still cost more in the
    // build than it saved in the search
    const SceneInfo& si = gpu.info;
    double extent = std::max({(double)si.bounds_max.x - si.bounds_min.x, (double)si.bounds_max.y - si.bounds_min.y,
                              (double)si.bounds_max.z - si.bounds_min.z});
    double area = scene_surface_area(gpu);
    if (!(area > 0) || !(extent > 0) || photons == 0) return 64;
    double r = std::sqrt(k * area / (M_PI * (double)photons));
    double finer = std::max(4.0 / 3.0, std::sqrt(k / 32.0));
    return (uint32_t)std::max(2.0, std::min(256.0, std::round(finer * extent / r)));
}

std::vector<float4> projection_targets(const GpuScene& gpu) {
    // the box of every specular shape's primitives (a lone sphere primitive: its own sphere)
    struct Box { glm::dvec3 lo{1e300}, hi{-1e300}; int prims = 0; bool sphere = false; float4 exact{}; };
    std::vector<Box> boxes(gpu.shapes.size());
    auto specular = [&](int shape) { return material_is_specular(gpu.materials[gpu.shapes[shape].material]); };
    // and of every instance whose group holds one (its group's primitives, in the group's space,
    // are skipped: an instance's box is the world's)
    std::vector<Box> instance_boxes(gpu.instances.size());
    auto in_group = [&](int shape) { return (gpu.shapes[shape].flags & SHAPE_IN_GROUP) != 0; };
    for (const Prim& p : gpu.prims) {
        int shape, kind, index;
        std::memcpy(&shape, &p.a.w, sizeof shape);
        std::memcpy(&kind, &p.b.w, sizeof kind);
        std::memcpy(&index, &p.c.w, sizeof index);
        if (kind == PRIM_INSTANCE) {
            if (index < 0 || index >= (int)instance_boxes.size() || !gpu.instance_specular[index]) continue;
            Box& b = instance_boxes[index];
            b.lo = glm::dvec3(p.a.x, p.a.y, p.a.z);
            b.hi = glm::dvec3(p.b.x, p.b.y, p.b.z);
            b.prims = 1;  // a box (not a sphere: no exact target)
            continue;
        }
        if (shape < 0 || shape >= (int)boxes.size() || !specular(shape) || in_group(shape)) continue;
        Box& b = boxes[shape];
        glm::dvec3 a(p.a.x, p.a.y, p.a.z), u(p.b.x, p.b.y, p.b.z), v(p.c.x, p.c.y, p.c.z);
        auto grow = [&](glm::dvec3 q, double r) { b.lo = glm::min(b.lo, q - r); b.hi = glm::max(b.hi, q + r); };
        if (kind == PRIM_SPHERE) { grow(a, p.b.x); b.sphere = true; b.exact = float4{p.a.x, p.a.y, p.a.z, p.b.x}; }
        else if (kind == PRIM_DISK) grow(a, glm::length(u) + glm::length(v));
        else { grow(a, 0); grow(u, 0); grow(v, 0); }
        ++b.prims;
    }
    boxes.insert(boxes.end(), instance_boxes.begin(), instance_boxes.end());
    std::vector<float4> out;
    glm::dvec3 all_lo(1e300), all_hi(-1e300);
    for (const Box& b : boxes) {
        if (!b.prims) continue;
        all_lo = glm::min(all_lo, b.lo);
        all_hi = glm::max(all_hi, b.hi);
        glm::dvec3 c = 0.5 * (b.lo + b.hi);
        double r = 0.5 * glm::length(b.hi - b.lo) * 1.0001;  // round-off: nothing of the shape outside
        out.push_back(b.prims == 1 && b.sphere ? float4{b.exact.x, b.exact.y, b.exact.z, b.exact.w * 1.0001f}
                                               : float4{(float)c.x, (float)c.y, (float)c.z, (float)r});
    }
    if (out.size() > PHOTON_MAX_TARGETS) {
        // more specular objects than the parameters hold: one sphere around all of them
        glm::dvec3 c = 0.5 * (all_lo + all_hi);
        out = {float4{(float)c.x, (float)c.y, (float)c.z, (float)(0.5 * glm::length(all_hi - all_lo) * 1.0001)}};
    }
    return out;
}

PhotonTraceParams make_trace_params(const GpuScene& gpu, const PhotonEmission& emission, uint32_t paths, uint32_t flags,
                                    uint32_t seed, uint32_t max_depth, uint32_t capacity) {
    const SceneInfo& si = gpu.info;
    glm::dvec3 lo = rgb(si.bounds_min), hi = rgb(si.bounds_max), c = 0.5 * (lo + hi);
    PhotonTraceParams tp{};
    tp.num_paths = paths;
    tp.num_emitters = (uint32_t)emission.emitters.size();
    tp.capacity = capacity;
    tp.flags = flags;
    tp.seed = seed;
    tp.max_depth = max_depth;
    tp.scene_centre = float4{(float)c.x, (float)c.y, (float)c.z, (float)(0.5 * glm::length(hi - lo))};
    tp.inv_flux_scale = (float)(1.0 / emission.flux_scale);
    if (flags & TRACE_PROJECTION) {
        std::vector<float4> t = projection_targets(gpu);
        tp.num_targets = (uint32_t)t.size();
        for (size_t i = 0; i < t.size(); ++i) tp.targets[i] = t[i];
        if (t.empty()) tp.flags &= ~TRACE_PROJECTION;
    }
    return tp;
}

void PhotonMap::check(const PhotonMapSettings& s) {
    bool ok = s.paths >= 1 && s.paths <= kMaxPathsPerMap && s.grid_cells <= kMaxGridCells && s.max_depth >= 1 &&
              s.max_depth <= kMaxPhotonDepth && s.kd.max_depth >= 1 && s.kd.max_depth <= kMaxKdDepth && s.kd.min_leaf >= 1 &&
              s.ellipsoid >= 1.0f && s.k >= 1 && s.k <= kMaxKnnK;
    if (!ok) throw std::invalid_argument("PhotonMapSettings out of bounds (paths " + std::to_string(s.paths) + ", depth " +
                                         std::to_string(s.max_depth) + ", k " + std::to_string(s.k) + ")");
}

PhotonMap::PhotonMap(RenderContext& ctx, Program& program, const PhotonMapSettings& settings)
    : ctx_(ctx), settings_(settings) {
    Device& dev = ctx.device;
    check(settings_);
    if (settings_.derived && settings_.capacity == 0) throw DeviceError("PhotonMap: a derived map needs a capacity");
    if (settings_.capacity == 0) settings_.capacity = (uint32_t)std::min<uint64_t>(4ull * settings_.paths, 1ull << 28);
    auto_cells_ = settings_.grid_cells == 0 && !(settings_.map_flags & (MAP_HASHGRID | MAP_KDTREE | MAP_BRUTE));
    if (settings_.grid_cells == 0) settings_.grid_cells = auto_grid_cells(ctx.gpu, settings_.paths, settings_.k);
    if (!settings_.derived) emission_ = plan_photon_emission(ctx.gpu, settings_.paths);
    else emission_.flux_scale = settings_.flux_scale;

    set_grid_cells(settings_.grid_cells);
    const SceneInfo& si = ctx.gpu.info;
    float3 lo{si.bounds_min.x, si.bounds_min.y, si.bounds_min.z}, hi{si.bounds_max.x, si.bounds_max.y, si.bounds_max.z};
    float cell = info_.lo.w;
    info_.capacity = settings_.capacity;
    info_.k = settings_.k;
    info_.flags = settings_.map_flags;
    info_.filter = settings_.filter;
    double diag = std::sqrt(double(hi.x - lo.x) * (hi.x - lo.x) + double(hi.y - lo.y) * (hi.y - lo.y) + double(hi.z - lo.z) * (hi.z - lo.z));
    double r = settings_.max_radius > 0 ? settings_.max_radius : diag / 20.0;
    if ((settings_.map_flags & MAP_HASHGRID) && settings_.max_radius <= 0) {
        // the hash grid's query is a fixed radius: by default twice the radius that would hold k
        // photons if one photon per path landed evenly on the scene's surfaces
        double area = scene_surface_area(ctx.gpu);
        if (area > 0) r = std::min(r, 2.0 * std::sqrt(settings_.k * area / (M_PI * settings_.paths)));
    }
    info_.max_radius2 = (float)(r * r);
    if (settings_.map_flags & MAP_HASHGRID) {
        // cells of side r (27-cell query) or 2r (8 cells), hashed into a table of buckets
        float hc = (float)((settings_.map_flags & MAP_HASH_27) ? r : 2.0 * r);
        uint64_t table = settings_.hash_table_size ? settings_.hash_table_size : 2ull * settings_.paths;
        table = std::max<uint64_t>(1, std::min<uint64_t>(table, 1ull << 28));
        info_.lo.w = hc;
        info_.inv_cell = 1.0f / hc;
        info_.dim_x = info_.dim_y = info_.dim_z = 1;
        info_.num_cells = (uint32_t)table;
        cell = hc;
    }
    info_.cone_k = settings_.cone_k;
    info_.flatten2 = settings_.ellipsoid * settings_.ellipsoid - 1.0f;
    info_.flux_scale = (float)emission_.flux_scale;
    if (!(settings_.map_flags & MAP_HASHGRID)) info_.inv_cell = 1.0f / cell;

    PhotonTraceParams tp = make_trace_params(ctx.gpu, emission_, settings_.paths, settings_.trace_flags, settings_.seed,
                                             settings_.max_depth, settings_.capacity);
    tp.pass = settings_.pass;
    trace_params_ = tp;
    if (emission_.emitters.empty()) emission_.emitters.push_back(PhotonEmitter{});  // derived: never traced
    emitters_ = dev.upload_new(emission_.emitters.data(), emission_.emitters.size() * sizeof(PhotonEmitter));
    params_ = dev.alloc(sizeof tp);
    info_buf_ = dev.alloc(sizeof info_);
    counters_ = dev.alloc(4 * sizeof(uint32_t));
    allocate(settings_.capacity);
    cell_start_ = dev.alloc(((size_t)info_.num_cells + 1) * sizeof(uint32_t));
    cell_fill_ = dev.alloc(((size_t)info_.num_cells + 1) * sizeof(uint32_t));
    total_ = dev.alloc(sizeof(uint32_t));
    scan_ = std::make_unique<PrefixSum>(dev, program);
    scan_->warm_up();

    program_ = &program;
    trace_chunks_ = ChunkedLaunch(trace_, ctx.launch_policy());
    bind_stages();
    reset();
}

// The uniform grid: cubic cells over the scene's bounds, `cells` along the longest side.
void PhotonMap::set_grid_cells(uint32_t cells) {
    const SceneInfo& si = ctx_.gpu.info;
    settings_.grid_cells = cells;
    float3 lo{si.bounds_min.x, si.bounds_min.y, si.bounds_min.z}, hi{si.bounds_max.x, si.bounds_max.y, si.bounds_max.z};
    float extent = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z, 1e-30f});
    float cell = extent * 1.0001f / cells;
    auto dim = [&](float e) { return std::max<uint32_t>(1, std::min<uint32_t>(cells, (uint32_t)std::ceil(e * 1.0001f / cell))); };
    info_.lo = float4{lo.x, lo.y, lo.z, cell};
    info_.inv_cell = 1.0f / cell;
    info_.dim_x = dim(hi.x - lo.x);
    info_.dim_y = dim(hi.y - lo.y);
    info_.dim_z = dim(hi.z - lo.z);
    info_.num_cells = info_.dim_x * info_.dim_y * info_.dim_z;
}

void PhotonMap::allocate(uint32_t capacity) {
    Device& dev = ctx_.device;
    settings_.capacity = capacity;
    info_.capacity = capacity;
    trace_params_.capacity = capacity;
    dev.upload(*params_, &trace_params_, sizeof trace_params_);
    dev.upload(*info_buf_, &info_, sizeof info_);
    size_t cap = capacity;
    points_ = dev.alloc(cap * sizeof(float4));
    payload_ = dev.alloc(cap * sizeof(uint2));
    cell_of_ = dev.alloc(cap * sizeof(uint32_t));
    photon_pos_ = dev.alloc(cap * sizeof(uint4));
    photon_flux_ = dev.alloc(cap * sizeof(uint32_t));
    // a KD-tree over n photons has at most 2n + 1 nodes when no leaf is empty; the budget makes
    // the builder stop splitting before it could need more
    size_t kd = (settings_.map_flags & MAP_KDTREE) ? 2 * cap + 3 : 1;
    settings_.kd.max_nodes = (uint32_t)kd;
    kd_nodes_ = dev.alloc(kd * sizeof(KdNode));
}

void PhotonMap::bind_stages() {
    Program& program = *program_;
    RenderContext& ctx = ctx_;
    trace_ = Stage(program, "photon_trace");
    trace_.scene(ctx.dscene);
    trace_.buffers(*emitters_, *params_, *points_, *payload_, *counters_);
    count_ = Stage(program, "grid_count");
    count_.buffers(*info_buf_, *points_, *counters_, *cell_of_, *cell_start_);
    scatter_ = Stage(program, "grid_scatter");
    scatter_.buffers(*info_buf_, *counters_, *cell_of_, *cell_fill_, *points_, *payload_, *photon_pos_, *photon_flux_);
    // the launches' sizes: trace_chunk()'s chunks (a derived map is never traced), build_grid()'s
    // capacity
    if (!settings_.derived) trace_chunks_.warm_up(settings_.paths);
    for (Stage* st : {&count_, &scatter_}) st->warm_up(settings_.capacity, settings_.capacity);
}

PhotonMap::Refit PhotonMap::refit_after_first_build() {
    PhotonMapStats st = stats();
    bool retrace = false, regrid_done = false;
    if (st.overflow > 0) {
        uint64_t want = (st.stored + st.overflow) + (st.stored + st.overflow) / 8 + 1024;
        if (want > (1ull << 28)) want = 1ull << 28;
        if (want > settings_.capacity) {
            allocate((uint32_t)want);
            retrace = true;
        }
    }
    if (auto_cells_) {
        // the automatic resolution assumed one stored photon per path; a scene stores more (every
        // diffuse bounce) or fewer (light lost): fit the cells to the photons there are
        uint32_t cells = auto_grid_cells(ctx_.gpu, std::max<uint64_t>(1, st.stored + st.overflow), settings_.k);
        auto_cells_ = false;
        if (cells != settings_.grid_cells) {
            regrid(cells);
            regrid_done = true;
        }
    }
    if (!retrace && !regrid_done) return Refit::None;
    bind_stages();
    if (retrace) {
        reset();
        return Refit::Retrace;
    }
    build_grid();  // the traced photons are still there: only their grid changes
    return Refit::Regridded;
}

void PhotonMap::regrid(uint32_t cells) {
    set_grid_cells(cells);
    ctx_.device.upload(*info_buf_, &info_, sizeof info_);
    cell_start_ = ctx_.device.alloc(((size_t)info_.num_cells + 1) * sizeof(uint32_t));
    cell_fill_ = ctx_.device.alloc(((size_t)info_.num_cells + 1) * sizeof(uint32_t));
    bind_stages();
}

void PhotonMap::set_pass(uint32_t pass) {
    trace_params_.pass = pass;
    ctx_.device.upload(*params_, &trace_params_, sizeof trace_params_);
}

void PhotonMap::set_max_radius(float r) {
    info_.max_radius2 = r * r;
    ctx_.device.upload(*info_buf_, &info_, sizeof info_);
}

void PhotonMap::set_hash_cell(float side) {
    info_.lo.w = side;
    info_.inv_cell = 1.0f / side;
    ctx_.device.upload(*info_buf_, &info_, sizeof info_);
}

void PhotonMap::reset() {
    next_path_ = 0;
    trace_chunks_.rewind();
    ctx_.device.fill_zero(*counters_);
}

void PhotonMap::load_points(const std::vector<float4>& points, const std::vector<uint2>& payload) {
    Device& dev = ctx_.device;
    if (points.size() > settings_.capacity || payload.size() != points.size())
        throw DeviceError("PhotonMap::load_points: more points than the capacity, or payload of another size");
    dev.upload(*points_, points.data(), points.size() * sizeof(float4));
    dev.upload(*payload_, payload.data(), payload.size() * sizeof(uint2));
    uint32_t c[4] = {(uint32_t)points.size(), 0, 0, 0};
    dev.upload(*counters_, c, sizeof c);
    build_grid();
    if (settings_.map_flags & MAP_KDTREE) build_kdtree_step();
    next_path_ = settings_.paths;
}

void PhotonMap::add_build_steps(Pass& pass) {
    pass.add("photon_trace", [this] { return trace_chunk(); });
    pass.add("grid_build", [this] { return build_grid(); });
    if (settings_.map_flags & MAP_KDTREE) pass.add("kdtree_build", [this] { return build_kdtree_step(); });
}

bool PhotonMap::trace_chunk() {
    if (trace_chunks_.at_start()) ctx_.device.fill_zero(*counters_);
    bool done = trace_chunks_.step(settings_.paths);
    next_path_ = done ? settings_.paths : (uint32_t)trace_chunks_.position();
    return done;
}

bool PhotonMap::build_grid() {
    Device& dev = ctx_.device;
    size_t cap = settings_.capacity, cells = info_.num_cells;
    dev.fill_zero(*cell_start_);
    count_.launch(cap);
    // the extra zero count: cell_start[cells] = total; the copy: the fill counters' start
    scan_->run(*cell_start_, (uint32_t)cells + 1, *total_, cell_fill_.get());
    scatter_.launch(cap);
    return true;
}

// The KD-tree is built on the host over the photons in grid order (so the same seed gives the
// same tree), and the photons go back in leaf order.
bool PhotonMap::build_kdtree_step() {
    std::vector<Photon> ph = download_photons();
    const SceneInfo& si = ctx_.gpu.info;
    std::vector<KdNode> nodes = build_kdtree(ph, float3{si.bounds_min.x, si.bounds_min.y, si.bounds_min.z},
                                             float3{si.bounds_max.x, si.bounds_max.y, si.bounds_max.z}, settings_.kd, &kd_stats_);
    upload_photons(ph);
    ctx_.device.upload(*kd_nodes_, nodes.data(), nodes.size() * sizeof(KdNode));
    return true;
}

void PhotonMap::bind_points(Stage& stage) {
    stage.buffers(*points_, *payload_, *counters_);
}

void PhotonMap::bind_point_positions(Stage& stage) { stage.buffer(*points_); }

// The arrays in the kernels' order (CS_PHOTON_MAP_ARRAYS of cl/photon/knn.h: these members share
// its names), then the info.
#define CS_PM_BIND_(T, p, name) stage.buffer(*name##_);
void PhotonMap::bind_lookup(Stage& stage) {
    CS_PHOTON_MAP_ARRAYS(CS_PM_BIND_, unused)
    stage.buffer(*info_buf_);
}

#define CS_PM_BIND_NONE_(T, p, name) stage.buffer(none);
void PhotonMap::bind_none(Stage& stage, Buffer& none) {
    CS_PHOTON_MAP_ARRAYS(CS_PM_BIND_NONE_, unused)
    stage.buffer(none);
}

void PhotonMap::bind_records(Stage& stage) {
    stage.buffers(*photon_pos_, *photon_flux_, *counters_);
    stage.u32(settings_.capacity);
}

PhotonMapStats PhotonMap::stats() const {
    uint32_t c[4] = {0, 0, 0, 0};
    ctx_.device.download(*counters_, c, sizeof c);
    PhotonMapStats s;
    s.stored = std::min<uint64_t>(c[0], settings_.capacity);
    s.overflow = c[1];
    s.rays = c[2];
    return s;
}

std::vector<Photon> PhotonMap::download_photons() const {
    size_t n = stats().stored;
    std::vector<uint4> pos(n);
    std::vector<uint32_t> flux(n);
    if (n) {
        ctx_.device.download(*photon_pos_, pos.data(), n * sizeof(uint4));
        ctx_.device.download(*photon_flux_, flux.data(), n * sizeof(uint32_t));
    }
    std::vector<Photon> out(n);
    for (size_t i = 0; i < n; ++i) out[i] = photon_from_parts(pos[i], flux[i]);
    return out;
}

void PhotonMap::upload_photons(const std::vector<Photon>& ph) {
    std::vector<uint4> pos(ph.size());
    std::vector<uint32_t> flux(ph.size());
    for (size_t i = 0; i < ph.size(); ++i) {
        pos[i] = photon_search_record(ph[i]);
        flux[i] = ph[i].flux;
    }
    if (ph.empty()) return;
    ctx_.device.upload(*photon_pos_, pos.data(), pos.size() * sizeof(uint4));
    ctx_.device.upload(*photon_flux_, flux.data(), flux.size() * sizeof(uint32_t));
}

std::vector<KdNode> PhotonMap::download_kd_nodes() const {
    std::vector<KdNode> out(kd_stats_.nodes);
    if (!out.empty()) ctx_.device.download(*kd_nodes_, out.data(), out.size() * sizeof(KdNode));
    return out;
}

std::vector<uint32_t> PhotonMap::download_cell_start() const {
    std::vector<uint32_t> out((size_t)info_.num_cells + 1);
    ctx_.device.download(*cell_start_, out.data(), out.size() * sizeof(uint32_t));
    return out;
}

}  // namespace caustic
