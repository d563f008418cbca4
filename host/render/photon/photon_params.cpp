#include "photon_params.h"

#include <algorithm>

#include "common/input_error.h"
#include "render/integrator.h"

namespace caustic {

std::vector<ParamSpec> photon_map_params() {
    using P = ParamSpec;
    return {
        P{"photon_count", P::Int, "262144", "emitted photon paths (--photons sets the same)"}.in(between(1, kMaxPathsPerMap)),
        P{"k", P::Int, "50", "photons per density estimate (at most knn_max_k)"}.in(between(1, kMaxKnnK)),
        P{"knn_max_k", P::Int, "0", "compile-time bound of k, the size of the candidate heap (0: k itself)"}.in(between(0, kMaxKnnK)),
        P{"max_hit_points_per_pixel", P::Int, "4", "diffuse hits of a pixel sample's specular tree kept for the estimate"}
            .in(between(1, kMaxHitPointsPerPixel)),
        P{"max_radius", P::Float, "0", "search radius bound; 0: 1/20 of the scene's bounding-box diagonal"}.in(at_least(0)),
        choice_param("structure", MapStructure::Grid, "photon map structure"),
        choice_param("filter", DensityFilter::None, "density estimation kernel"),
        P{"cone_k", P::Float, "1.1", "the cone filter's constant k"}.in(at_least(1)),
        P{"ellipsoid", P::Float, "1", "search sphere flattened along the normal by this factor (1: off; 3-5 against corner bleeding)"}
            .in(at_least(1)),
        P{"normal_filter", P::Int, "1", "skip photons arriving from behind the query's surface (1) or not (0)"}.in(between(0, 1)),
        choice_param("store", PhotonStore::EveryHit, "which diffuse hits store a photon"),
        choice_param("flux", StoredFlux::Incoming, "stored flux before or after the surface's reflectance"),
        choice_param("photon_sampling", PhotonSampling::Random, "directions at the light and the first diffuse bounce"),
        P{"max_photon_depth", P::Int, "32", "photon path vertices at most"}.in(between(1, kMaxPhotonDepth)),
        P{"grid_cells", P::Int, "0", "uniform grid cells per dimension (0: fitted to the stored photons and k)"}.in(between(0, kMaxGridCells)),
        choice_param("grid_expand", GridExpansion::Neighbour, "kNN search growth on the grid"),
        switch_param("knn_heap", true, "max-heap of candidates (on) or a sorted list (off)"),
        choice_param("knn_sum", KnnSum::Auto, "estimate from the candidates' indices, or from a second search within the k-th distance "
                                              "(less state per thread); auto: rescan for k > 32"),
        choice_param("kd_split_axis", KdSplitAxis::PhotonBox, "longest extent of the node's box (the thesis's old rule) or of its photons (new)"),
        choice_param("kd_split", KdSplit::Median, "where a KD-tree node is split"),
        P{"kd_min_leaf", P::Int, "8", "KD-tree leaves hold at most this many photons"}.in(at_least(1)),
        P{"kd_max_depth", P::Int, "32", "KD-tree depth bound"}.in(between(1, kMaxKdDepth)),
        switch_param("kd_range_check", true, "re-test a popped KD node against the current k-th distance"),
        choice_param("hash_cell", HashCell::TwiceRadius, "hash grid cell side: r (27-cell query) or 2r (8-cell query), r = max_radius"),
        P{"hash_table_size", P::Int, "0", "hash grid buckets; 0: twice the photon count"}.in(between(0, 4.0 * kMaxPathsPerMap)),
    };
}

std::vector<ParamRule> photon_map_rules() {
    // k within the compile-time heap it asks for
    return {{{"k", "knn_max_k"}, [](const AlgorithmInfo& a, const Params& p) -> std::string {
                 int k = param_int(a, p, "k"), kmax = param_int(a, p, "knn_max_k");
                 if (kmax == 0 || k <= kmax) return "";
                 return "k=" + std::to_string(k) + " must be 1 .. knn_max_k (" + std::to_string(kmax) + ")";
             }}};
}

int knn_max_k(const RenderContext& ctx) {
    int kmax = ctx.param_int("knn_max_k");
    return kmax == 0 ? ctx.param_int("k") : kmax;
}

static_assert((uint32_t)DensityFilter::Cone == FILTER_CONE && (uint32_t)DensityFilter::Gaussian == FILTER_GAUSSIAN,
              "the filter's choices are in FILTER_* order");

PhotonMapSettings photon_map_settings(const RenderContext& ctx) {
    PhotonMapSettings m;
    m.paths = (uint32_t)ctx.settings.photons;
    if (m.paths == 0) m.paths = (uint32_t)ctx.param_int("photon_count");
    m.seed = ctx.settings.seed;
    m.max_depth = (uint32_t)ctx.param_int("max_photon_depth");
    if (ctx.settings.max_depth > 1) m.max_depth = std::min<uint32_t>(m.max_depth, (uint32_t)ctx.settings.max_depth - 1);
    // each value's range is the registry's (checked as it is read), k against knn_max_k by the rules
    m.grid_cells = (uint32_t)ctx.param_int("grid_cells");
    int k = ctx.param_int("k");
    m.k = (uint32_t)k;
    m.max_radius = (float)ctx.param_float("max_radius");
    m.filter = (uint32_t)ctx.param_enum<DensityFilter>("filter");
    m.cone_k = (float)ctx.param_float("cone_k");
    m.ellipsoid = (float)ctx.param_float("ellipsoid");
    // photons follow a rough surface's lobes about a sampled visible normal, as the eye does
    // (DIFFUSE_SAMPLE_ROUGH): every photon mapper renders rough materials as they are
    m.trace_flags = TRACE_SAMPLE_ROUGH;
    if (ctx.param_enum<PhotonStore>("store") == PhotonStore::Absorbed) m.trace_flags |= TRACE_STORE_ABSORBED;
    if (ctx.param_enum<PhotonSampling>("photon_sampling") == PhotonSampling::Linear) m.trace_flags |= TRACE_LINEAR_SAMPLING;
    m.map_flags = 0;
    if (ctx.param_int("normal_filter")) m.map_flags |= MAP_NORMAL_FILTER;
    if (ctx.param_on("knn_heap")) m.map_flags |= MAP_HEAP;
    KnnSum sum = ctx.param_enum<KnnSum>("knn_sum");
    if (sum == KnnSum::Rescan || (sum == KnnSum::Auto && k > 32)) m.map_flags |= MAP_RESCAN;
    if (ctx.param_enum<GridExpansion>("grid_expand") == GridExpansion::Block) m.map_flags |= MAP_EXPAND_BLOCK;
    if (ctx.param_enum<StoredFlux>("flux") == StoredFlux::Outgoing) {
        // an outgoing flux is the photon's side of the BSDF alone: right for a Lambertian
        // surface, not for a plastic, whose light also depends on the view's side of the coat
        if (ctx.gpu.features & FEATURE_PLASTIC)
            throw InputError(ctx.scene.path, 0, "flux=outgoing assumes Lambertian surfaces: a scene with plastic needs flux=incoming");
        m.trace_flags |= TRACE_FLUX_OUTGOING;
        m.map_flags |= MAP_FLUX_OUTGOING;
    }
    switch (ctx.param_enum<MapStructure>("structure")) {
    case MapStructure::Grid: break;
    case MapStructure::Brute: m.map_flags |= MAP_BRUTE; break;
    case MapStructure::KdTree: m.map_flags |= MAP_KDTREE; break;
    case MapStructure::HashGrid: m.map_flags |= MAP_HASHGRID; break;
    }
    m.kd.axis = ctx.param_enum<KdSplitAxis>("kd_split_axis") == KdSplitAxis::NodeBox ? KdBuildOptions::NodeBox : KdBuildOptions::PhotonBox;
    switch (ctx.param_enum<KdSplit>("kd_split")) {
    case KdSplit::Centre: m.kd.split = KdBuildOptions::Centre; break;
    case KdSplit::Average: m.kd.split = KdBuildOptions::Average; break;
    case KdSplit::Median: m.kd.split = KdBuildOptions::Median; break;
    }
    m.kd.min_leaf = (uint32_t)ctx.param_int("kd_min_leaf");
    m.kd.max_depth = (uint32_t)ctx.param_int("kd_max_depth");
    if (ctx.param_on("kd_range_check")) m.map_flags |= MAP_KD_RANGE_CHECK;
    if (ctx.param_enum<HashCell>("hash_cell") == HashCell::Radius) m.map_flags |= MAP_HASH_27;
    m.hash_table_size = (uint32_t)ctx.param_int("hash_table_size");
    return m;
}

}  // namespace caustic
