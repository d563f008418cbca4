#include "photon_mapper.h"

#include "photon_params.h"

#include <cmath>

#include "cl/features.h"
#include "cl/types.h"
#include "cl/ray.h"
#include "cl/surface.h"
#include "cl/photon/hit_point.h"

namespace caustic {

bool scene_has_specular(const RenderContext& ctx) {
    return (ctx.gpu.features & FEATURE_SPECULAR_ANY) != 0;
}

void PhotonMapper::prepare() {
    const auto& s = ctx_.settings;
    // bad input before anything compiles (20 s on PoCL): the ranges are checked as each value is
    // read, the registry's rules between them here
    check_rules(ctx_.algorithm, ctx_.settings.params);
    slots_ = (uint32_t)ctx_.param_int("max_hit_points_per_pixel");
    read_params();
    // the candidate heap's size is a compile-time bound
    std::vector<std::string> defines = ctx_.defines();
    defines.push_back("KNN_MAX_K=" + std::to_string(knn_heap_size()));
    for (auto& d : knn_heap_defines(ctx_.device, knn_heap_size())) defines.push_back(d);
    // the eye's specular stack sized to max_depth (max_depth + 2 entries suffice): less private
    // memory for eye_hit_points than the 26 entries of an unbounded depth
    if (s.max_depth >= 1 && s.max_depth < 24) defines.push_back("WHITTED_STACK=" + std::to_string(s.max_depth + 2));
    Program& prog = ctx_.programs.get(defines, ctx_.algorithm.program);
    program_ = &prog;
    make_maps(prog);
    no_map_ = ctx_.device.alloc(sizeof(PhotonMapInfo));
    ctx_.device.fill_zero(*no_map_);
    sampler_ = std::make_unique<PixelSampler>(ctx_, prog);
    // without a specular surface a pixel has one hit point at most: one estimate launch a frame
    estimate_slots_ = scene_has_specular(ctx_) ? slots_ : 1u;
    hit_points_ = ctx_.device.alloc(pixels() * (size_t)slots_ * sizeof(HitPoint));
    point_count_ = ctx_.device.alloc(pixels() * sizeof(uint32_t));
    dropped_ = ctx_.device.alloc(sizeof(uint32_t));
    ctx_.device.fill_zero(*dropped_);

    eye_ = Stage(prog, "eye_hit_points");
    eye_.scene(ctx_.dscene);
    eye_.buffers(*hit_points_, *point_count_, *dropped_, sampler_->film().sums(), sampler_->ray_counter());
    int first = eye_.u32(0);
    eye_.u32(s.seed);
    eye_.u32(eye_mode());
    eye_.u32(slots_);
    eye_.u32(0);  // append: each sample's hit points replace the last one's
    sampler_->bind(&eye_, first);
    sampler_->warm_up();
    estimate_chunks_ = ChunkedLaunch(estimate_, ctx_.launch_policy());
    bind_estimate();
    after_prepare();
    add_build_steps();
    // a sample of every pixel: its eye pass, then the family's estimate stages, each in chunks of
    // pixels; the last one's last chunk folds the sample into the film
    gather_pass_.add("eye_hit_points", [this] { return sampler_->launch_step(); });
    add_sample_steps();
}

int PhotonMapper::knn_heap_size() const { return knn_max_k(ctx_); }

std::vector<std::string> knn_heap_defines(const Device& device, int max_k) {
    // on a GPU the candidates of a small heap in the work-group's shared memory, distances and
    // indices (8 bytes a candidate), where a group's take at most 24 KiB (k <= 24 at 128 threads):
    // that leaves the residency the gather's registers allow (docs/benchmarks.md, "The candidate
    // heap in shared memory"). A larger heap stays private. (ProgramCache adds KNN_GROUP.)
    std::vector<std::string> d;
    if (device.info().is_gpu && (size_t)max_k * 8 * device.local_size() <= 24 * 1024) d.push_back("KNN_SHARED_HEAP=2");
    return d;
}

Stage PhotonMapper::density_estimate(PhotonMap& m) {
    Stage st(*program_, "hit_point_estimate");
    st.buffer(ctx_.dscene.info());
    m.bind_lookup(st);
    st.buffers(*hit_points_, *point_count_, sampler_->film().sums());
    st.u32(0);
    st.u32(estimate_slots_);
    st.warm_up(1, estimate_chunks_.most_items(pixels()));  // the launch sizes of its chunks
    return st;
}

bool PhotonMapper::estimate_step(size_t items, Stage* then) {
    if (gather_sample_slot_ >= 0 && estimate_chunks_.at_start())
        estimate_.set_u32(gather_sample_slot_, (uint32_t)sampler_->sample_index());
    if (!estimate_chunks_.step(items ? items : pixels())) return false;
    if (then) then->launch(pixels());
    sampler_->end_chunk();
    return true;
}

void PhotonMapper::begin_unit(uint64_t index) {
    UnitPlan plan = unit_plan();
    sampler_->begin_unit(plan, index);
    gather_pass_.rewind();
    estimate_chunks_.rewind();
    on_begin_unit(index * plan.per_unit);
}

void PhotonMapper::restart_build() {
    for (PhotonMap* m : traced_maps())
        if (m) m->reset();
    build_.rewind();
    map_built_ = false;
}

bool PhotonMapper::iterate() {
    if (done()) return false;
    if (!map_built_) {
        map_built_ = build_.run_next();
        // the first build tells how many photons the scene stores: read the counters once (not
        // per frame) and build again with room for all of them or a grid fitted to them
        if (map_built_ && !capacity_checked_) {
            capacity_checked_ = true;
            bool rebind = false, retrace = false;
            for (PhotonMap* m : traced_maps()) {
                if (!m) continue;
                PhotonMap::Refit refit = m->refit_after_first_build();
                rebind |= refit != PhotonMap::Refit::None;
                retrace |= refit == PhotonMap::Refit::Retrace;
            }
            after_refit(rebind, retrace);
            if (rebind) bind_estimate();
            // every map again (a refit map starts over; another one is rebuilt the same)
            if (retrace) restart_build();
        }
    } else if (gather_pass_.run_next() && !done()) {
        after_sample();
    }
    return !done();
}

void PhotonMapper::reset(ResetScope scope) {
    sampler_->reset();
    gather_pass_.rewind();
    // a sample cut short (the preview's camera moved) starts again at its first pixel
    estimate_chunks_.rewind();
    on_reset(scope);
    if (rebuilds_on_reset(scope)) restart_build();
}

Progress PhotonMapper::progress() const {
    Progress p;
    p.stage = map_built_ ? gather_pass_.current() : build_.current();
    sampler_->fill_progress(p);
    // the photon paths whose light is in the image: the maps' once a sample has read them
    if (p.spp > 0)
        for (PhotonMap* m : traced_maps())
            if (m) p.photons += m->paths_traced();
    add_progress(p);
    if (!map_built_) p.fraction = 0;
    return p;
}

void PhotonMapper::describe_map(const char* what, const PhotonMap& map, std::vector<std::string>& out) {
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

void PhotonMapper::map_lines(std::vector<std::string>& out) const { describe_map("photon map", *map_, out); }

std::vector<std::string> PhotonMapper::summary() const {
    std::vector<std::string> out;
    map_lines(out);
    uint32_t dropped = 0;
    ctx_.device.download(*dropped_, &dropped, sizeof dropped);
    if (dropped)
        out.push_back("note: " + std::to_string(dropped) + " diffuse hits of glass pixels exceeded max_hit_points_per_pixel (" +
                      std::to_string(slots_) + ") and the least important were dropped");
    return out;
}

}  // namespace caustic
