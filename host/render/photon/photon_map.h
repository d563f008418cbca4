// photon_map.h - one photon map on the device, and the stages that make it: photon_trace (in
// chunks of paths), then the uniform grid's counting sort (grid_count, prefix sum, grid_scatter:
// cl/photon/grid.h). Nothing is read back while it is built; stats() reads the
// counters when a caller wants them. The caustic map of the accurate mode is a second instance
// with TRACE_CAUSTIC_ONLY.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "render/chunked_launch.h"
#include "render/integrator.h"
#include "render/pass.h"
#include "render/photon/kdtree_build.h"
#include "render/prefix_sum.h"
#include "render/stage.h"
#include "common/prelude_cpp.h"
#include "cl/math.h"
#include "cl/photon/photon_types.h"
#include "cl/photon/photon.h"
#include "cl/photon/knn.h"

namespace caustic {

// A map's bounds, which the parameter tables' ranges (photon_params.cpp, the families') are made of.
constexpr uint32_t kMaxPathsPerMap = 1u << 26;  // 4 stored photons a path fill 2^28 slots (5 GB)
constexpr uint32_t kMaxPhotonDepth = 64;
constexpr uint32_t kMaxGridCells = 512;
constexpr uint32_t kMaxKdDepth = 60;            // the traversal's stack (KD_STACK)
constexpr uint32_t kMaxKnnK = 1024;             // the largest candidate heap compiled
constexpr uint32_t kMaxHitPointsPerPixel = 64;  // an eye sample's diffuse hits kept (pm, fg1, ppm)

struct PhotonMapSettings {
    uint32_t paths = 262144;        // emitted photon paths
    uint32_t capacity = 0;          // stored photons at most (0: 4 per path; see grow_after_overflow)
    uint32_t trace_flags = 0;       // TRACE_*
    uint32_t max_depth = 32;
    uint32_t seed = 0, pass = 0;
    uint32_t grid_cells = 0;        // 0: auto_grid_cells
    uint32_t k = 50;
    float max_radius = 0;           // 0: 1/20 of the scene's diagonal
    uint32_t filter = FILTER_NONE;
    float cone_k = 1.1f;
    float ellipsoid = 1.0f;         // flattening of the search sphere along the normal (1: none)
    uint32_t map_flags = MAP_NORMAL_FILTER | MAP_HEAP;  // MAP_* (the structure bits included)
    KdBuildOptions kd;                 // with MAP_KDTREE
    uint32_t hash_table_size = 0;      // with MAP_HASHGRID; 0: twice the photon paths
    // A map over points that another stage writes (bind_points), not traced photons: the
    // precomputed irradiance of pm_accurate. paths is then the expected point count (for the
    // automatic grid), capacity must be set, and flux_scale is the unit of the stored values.
    bool derived = false;
    double flux_scale = 0;
};

// The emitters of the photon pass: every light and the environment, each given a share of the
// photon paths in proportion to its power (exactly, by integer ranges), its photons carrying
// RGB power / share. flux_scale: the mean flux of an emitted photon (stored fluxes are relative
// to it). Lights whose share rounds to zero photons are named in notes.
struct PhotonEmission {
    std::vector<PhotonEmitter> emitters;
    std::vector<glm::dvec3> power;   // RGB power of each emitter
    double flux_scale = 0;
    std::vector<std::string> notes;
};
PhotonEmission plan_photon_emission(const GpuScene& gpu, uint32_t paths);
// The area of every surface of the scene (the hash grid's default radius).
double scene_surface_area(const GpuScene& gpu);
// The uniform grid's resolution for grid_cells = 0 over a given number of stored photons: cells
// of 0.75 times the k-photon radius (finer for k > 57).
uint32_t auto_grid_cells(const GpuScene& gpu, uint64_t photons, uint32_t k);
// The projection map's targets: a bounding sphere per specular shape (conductor, dielectric,
// mixture with a specular part), or one around all of them when they are more than
// PHOTON_MAX_TARGETS.
std::vector<float4> projection_targets(const GpuScene& gpu);
// The tracing parameters of a pass of `paths` photon paths (flux relative to the plan's scale).
PhotonTraceParams make_trace_params(const GpuScene& gpu, const PhotonEmission& emission, uint32_t paths, uint32_t flags,
                                    uint32_t seed, uint32_t max_depth, uint32_t capacity);

struct PhotonMapStats {
    uint64_t stored = 0, overflow = 0, rays = 0;
};

class PhotonMap {
public:
    PhotonMap(RenderContext& ctx, Program& program, const PhotonMapSettings& settings);
    // Settings out of the bounds above are a caller's bug (std::invalid_argument): a user's
    // values were checked against the registry's ranges as they were read.
    static void check(const PhotonMapSettings& settings);
    // Appends this map's build steps to a pass.
    void add_build_steps(Pass& pass);
    void reset();  // the next build starts from the first path again
    // Builds the map over given points instead of traced photons (w: the sort key as bits; the
    // tests). Runs the grid build at once.
    void load_points(const std::vector<float4>& points, const std::vector<uint2>& payload);
    // Binds the unsorted point arrays (points, payload, counters) to a stage that writes them
    // (derived maps).
    void bind_points(Stage& stage);
    void bind_point_positions(Stage& stage);  // the unsorted points alone
    // The grid's counting sort over the points there are (add_build_steps runs it after tracing).
    bool build_grid();
    // The KD-tree over the points in the grid's order (MAP_KDTREE; add_build_steps runs it).
    bool build_kdtree_step();
    // A new resolution, `cells` along the longest side (the lookup buffers are new: bind again).
    void regrid(uint32_t cells);
    // pppm: the photons of pass `pass` (their own random numbers) at the next build, and the
    // fixed search radius of the estimate (MAP_FIXED_RADIUS).
    void set_pass(uint32_t pass);
    void set_max_radius(float r);
    // A hash grid's cell side (its bucket count stays).
    void set_hash_cell(float side);
    // Binds the lookup arguments (photon positions, fluxes, cell_start, counters, KD nodes, info)
    // to a stage, in that order.
    void bind_lookup(Stage& stage);
    // Binds `none` (a zeroed PhotonMapInfo's worth) where a stage's map is absent (never read there).
    static void bind_none(Stage& stage, Buffer& none);
    // The sorted records, writable (a derived map whose records change: ppm's radii), the point
    // count and the capacity.
    void bind_records(Stage& stage);
    PhotonMapStats stats() const;  // reads back the counters
    // After the first build, which tells how many photons the scene stores: when some did not
    // fit, a capacity for every one (up to 2^28: Retrace, the caller builds again and the same
    // seed stores the same photons); with grid_cells = 0, the grid's resolution fitted to the
    // stored count (Regridded: the grid is built again over the traced photons at once). Either
    // way the lookup buffers are new: the caller binds them again.
    enum class Refit { None, Regridded, Retrace };
    Refit refit_after_first_build();
    const PhotonMapInfo& info() const { return info_; }
    const PhotonEmission& emission() const { return emission_; }
    uint32_t paths_traced() const { return next_path_; }
    uint32_t paths() const { return settings_.paths; }  // a whole build's photon paths
    uint32_t capacity() const { return settings_.capacity; }
    // The stored photons in grid order (tests and the debug views).
    std::vector<Photon> download_photons() const;
    std::vector<uint32_t> download_cell_start() const;
    std::vector<KdNode> download_kd_nodes() const;  // with MAP_KDTREE
    const KdTreeStats& kd_stats() const { return kd_stats_; }
private:
    void allocate(uint32_t capacity);
    void set_grid_cells(uint32_t cells);
    void upload_photons(const std::vector<Photon>& photons);
    void bind_stages();
    bool trace_chunk();
    RenderContext& ctx_;
    PhotonMapSettings settings_;
    PhotonEmission emission_;
    PhotonMapInfo info_{};
    PhotonTraceParams trace_params_{};
    Program* program_ = nullptr;
    std::unique_ptr<Buffer> emitters_, params_, points_, payload_, counters_, cell_of_, cell_start_, cell_fill_,
        photon_pos_, photon_flux_, info_buf_, total_, kd_nodes_;
    Stage trace_, count_, scatter_;
    ChunkedLaunch trace_chunks_;  // photon_trace in chunks of paths
    std::unique_ptr<PrefixSum> scan_;
    uint32_t next_path_ = 0;
    bool auto_cells_ = false;  // grid_cells = 0: refit once the stored count is known
    KdTreeStats kd_stats_;
};

}  // namespace caustic
