/* photon_types.h - the host-shared structs of the photon passes (scalars and float4 only). */
#ifndef CS_PHOTON_TYPES_H
#define CS_PHOTON_TYPES_H

/* One emitter of photons: a light, or the environment (light = -1). Photon paths
   [first, next emitter's first) leave it, each carrying flux = its RGB power / its photon count,
   so every light emits exactly its power whatever the count (the stratified choice); a textured
   area light's photons carry pi area / count, times the radiance at their point over its
   density (cl/photon/trace.h): its power in expectation. */
typedef struct {
    float4 flux;
    uint32_t first;
    int light;
    uint32_t pad0, pad1;
} PhotonEmitter;

/* Photon-tracing parameters of one pass. */
#define TRACE_STORE_DIRECT (1u << 0)      /* store photons at their first hit (pm; not pm_direct) */
#define TRACE_STORE_ABSORBED (1u << 1)    /* store only where Russian roulette absorbs */
#define TRACE_CAUSTIC_ONLY (1u << 2)      /* store only L S+ D photons (the caustic map) */
#define TRACE_LINEAR_SAMPLING (1u << 3)   /* fixed stratified directions at the light and 1st bounce */
#define TRACE_FLUX_OUTGOING (1u << 4)     /* store flux times the surface's diffuse reflectance */
#define TRACE_PROJECTION (1u << 5)        /* aim emission at the target spheres (the caustic map) */
#define TRACE_RESHOOT (1u << 6)           /* ppm: a path that stores nothing is emitted again (counted) */
#define TRACE_LIGHT_VERTEX (1u << 7)      /* ppm: a photon also deposits where an area light emits it */
#define TRACE_SAMPLE_ROUGH (1u << 8)      /* rough surfaces sampled, not their smooth lobes (every photon mapper) */
#define PHOTON_MAX_RESHOOTS 8
#define PHOTON_MAX_TARGETS 8
typedef struct {
    uint32_t num_paths, num_emitters, capacity, flags;
    uint32_t seed, max_depth, pass, num_targets;
    float4 scene_centre;                  /* xyz: bounding sphere centre, w: its radius */
    float inv_flux_scale, pad1, pad2, pad3;
    /* with TRACE_PROJECTION: bounding spheres (xyz centre, w radius) of the specular objects,
       at which point, spot and area lights aim their photons (trace.h, the projection map) */
    float4 targets[PHOTON_MAX_TARGETS];
} PhotonTraceParams;

/* The uniform grid over a photon map (or any point set): cubic cells of side cell over
   [lo, lo + dims * cell). */
#define MAP_NORMAL_FILTER (1u << 0)
#define MAP_HEAP (1u << 1)            /* max-heap of candidates; else a sorted list */
#define MAP_FLUX_OUTGOING (1u << 2)   /* the stored flux includes the reflectance already */
#define MAP_EXPAND_BLOCK (1u << 3)    /* grow a cube of cells; else ring by ring */
#define MAP_BRUTE (1u << 4)           /* search every photon (the reference) */
#define MAP_KDTREE (1u << 5)          /* the KD-tree (kd_nodes) */
#define MAP_HASHGRID (1u << 6)        /* cells hashed into num_cells buckets; fixed-radius query */
#define MAP_KD_RANGE_CHECK (1u << 7)  /* re-test a popped KD node against the current bound */
#define MAP_HASH_27 (1u << 8)         /* hash cell = r, 27-cell query; else cell = 2r, 8 cells */
#define MAP_RESCAN (1u << 9)          /* sum the estimate by a second search within the k-th distance */
#define MAP_FIXED_RADIUS (1u << 10)   /* every photon within max_radius, no k nearest (pppm) */
#define FILTER_NONE 0u
#define FILTER_CONE 1u
#define FILTER_GAUSSIAN 2u
typedef struct {
    float4 lo;                        /* xyz: grid origin; w: cell side */
    uint32_t dim_x, dim_y, dim_z, capacity;
    uint32_t k, flags, filter, num_cells;
    float max_radius2, cone_k, flux_scale, inv_cell;
    float flatten2;                   /* ellipsoid search: distance^2 + flatten2 (d.n)^2; 0 = sphere */
    float pad0, pad1, pad2;
} PhotonMapInfo;

/* A KD-tree node over the photons of a map (built on the host, tests/test_photon.cpp checks it
   against brute force). axis 0-2: interior, children a and b, split plane at `split` on that
   axis; axis 3: a leaf of photons [a, b) in the map's photon order. */
#define KD_LEAF 3u
typedef struct {
    float split;
    uint32_t axis, a, b;
} KdNode;

#endif
