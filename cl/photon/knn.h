/* knn.h - the k nearest photons of a query point, within a maximum radius: candidates kept in a
   max-heap (the farthest on top, replaced in O(log k)) or, for the thesis's comparison, a sorted
   list; searched on the uniform grid ring by ring of neighbouring cells (the thesis's "parallel
   range expansion") or by growing a cube of cells from scratch, or over every photon (the
   reference). Photons arriving from behind the query's surface can be skipped (normal filter). */
#ifndef CS_KNN_H
#define CS_KNN_H

#include "filter.h"
#include "grid.h"
#include "grid_cells.h"
#include "photon.h"
#include "photon_types.h"
#include "../math.h"
#include "../util/atomics.h"

#ifndef KNN_MAX_K
#define KNN_MAX_K 64
#endif

/* Where the candidates live. In a thread's private memory by default. A GPU keeps private arrays
   that are indexed at run time in local memory behind L1, where a heap's scattered moves use a
   few bytes of each 32-byte sector (Nsight Compute, docs/benchmarks.md); KNN_SHARED_HEAP puts
   them in the work-group's shared memory instead: 1 the distances, 2 the indices too, the first
   KNN_SHARED_TOP entries of each (all by default; a heap's top levels, which every replacement
   passes, where a whole heap would take the shared memory that more resident threads need).
   Entry i < KNN_SHARED_TOP of thread t is at [i * KNN_GROUP + t], so whichever entries a warp's
   threads touch, each stays in its own bank. KNN_GROUP is the work-group size the host launches
   with; a kernel that searches declares the arrays with KNN_HEAP_STORAGE(pm) at its top (OpenCL
   allows shared arrays only at kernel scope), which points that map's refs at them (one map: a
   kernel that searched two would bind the second's refs to the same arrays). The heap
   reads entries with KNN_D2(q, i) / KNN_IDX(q, i) and writes them with KNN_SET_D2 / KNN_SET_IDX. */
#ifndef KNN_SHARED_HEAP
#define KNN_SHARED_HEAP 0
#endif
#if KNN_SHARED_HEAP && !defined(KNN_GROUP)
#error "KNN_SHARED_HEAP needs KNN_GROUP, the work-group size (host/device/program_cache.cpp defines it)"
#endif
#if !defined(KNN_SHARED_TOP) || KNN_SHARED_TOP > KNN_MAX_K
#define KNN_TOP_ KNN_MAX_K
#else
#define KNN_TOP_ KNN_SHARED_TOP
#endif
#if KNN_SHARED_HEAP && KNN_TOP_ < 1
#error "KNN_SHARED_TOP must be at least 1"
#endif
/* CUDA's static shared memory of a block is 48 KiB (OpenCL GPUs: at least 32 KiB, NVIDIA's 48) */
#if KNN_SHARED_HEAP && KNN_TOP_ * KNN_GROUP * (KNN_SHARED_HEAP >= 2 ? 8 : 4) > 49152
#error "the candidate heap in shared memory takes over 48 KiB a work-group: lower KNN_SHARED_TOP, KNN_MAX_K or the group size (CAUSTIC_CUDA_BLOCK)"
#endif
/* One array of a thread's candidates (name: d2 or idx) in shared memory: entry i < KNN_TOP_ at
   [i * KNN_GROUP] past the thread's pointer, any further ones in a private remainder name_rest. */
#define KNN_SHARED_AT_(q, name, i) (q)->name[(i) * (uint32_t)KNN_GROUP]
#if KNN_TOP_ < KNN_MAX_K
#define KNN_SHARED_FIELD_(T, name) CS_LOCAL T *name; T name##_rest[KNN_MAX_K - KNN_TOP_];
#define KNN_SHARED_GET_(q, name, i) ((i) < (uint32_t)KNN_TOP_ ? KNN_SHARED_AT_(q, name, i) : (q)->name##_rest[(i) - (uint32_t)KNN_TOP_])
#define KNN_SHARED_SET_(q, name, i, v)                                                        \
    do {                                                                                      \
        uint32_t knn_e_ = (i);                                                                \
        if (knn_e_ < (uint32_t)KNN_TOP_) KNN_SHARED_AT_(q, name, knn_e_) = (v);               \
        else (q)->name##_rest[knn_e_ - (uint32_t)KNN_TOP_] = (v);                             \
    } while (0)
#else
#define KNN_SHARED_FIELD_(T, name) CS_LOCAL T *name;
#define KNN_SHARED_GET_(q, name, i) KNN_SHARED_AT_(q, name, i)
#define KNN_SHARED_SET_(q, name, i, v) (KNN_SHARED_AT_(q, name, i) = (v))
#endif
#define KNN_SHARED_STORAGE_(T, name) CS_SHARED T knn_heap_##name##_[KNN_TOP_ * KNN_GROUP];
#define KNN_SHARED_BIND_(pm, name) (pm).heap_##name = knn_heap_##name##_ + cs_local_id();
/* ... or in private memory */
#define KNN_PRIVATE_FIELD_(T, name) T name[KNN_MAX_K];
#define KNN_PRIVATE_GET_(q, name, i) (q)->name[i]
#define KNN_PRIVATE_SET_(q, name, i, v) ((q)->name[i] = (v))
#if KNN_SHARED_HEAP
#define KNN_D2_FIELD KNN_SHARED_FIELD_(float, d2)
#define KNN_D2(q, i) KNN_SHARED_GET_(q, d2, i)
#define KNN_SET_D2(q, i, v) KNN_SHARED_SET_(q, d2, i, v)
#define KNN_D2_STORAGE KNN_SHARED_STORAGE_(float, d2)
#define KNN_D2_BIND(pm) KNN_SHARED_BIND_(pm, d2)
#else
#define KNN_D2_FIELD KNN_PRIVATE_FIELD_(float, d2)
#define KNN_D2(q, i) KNN_PRIVATE_GET_(q, d2, i)
#define KNN_SET_D2(q, i, v) KNN_PRIVATE_SET_(q, d2, i, v)
#define KNN_D2_STORAGE
#define KNN_D2_BIND(pm)
#endif
#if KNN_SHARED_HEAP >= 2
#define KNN_IDX_FIELD KNN_SHARED_FIELD_(uint32_t, idx)
#define KNN_IDX(q, i) KNN_SHARED_GET_(q, idx, i)
#define KNN_SET_IDX(q, i, v) KNN_SHARED_SET_(q, idx, i, v)
#define KNN_IDX_STORAGE KNN_SHARED_STORAGE_(uint32_t, idx)
#define KNN_IDX_BIND(pm) KNN_SHARED_BIND_(pm, idx)
#else
#define KNN_IDX_FIELD KNN_PRIVATE_FIELD_(uint32_t, idx)
#define KNN_IDX(q, i) KNN_PRIVATE_GET_(q, idx, i)
#define KNN_SET_IDX(q, i, v) KNN_PRIVATE_SET_(q, idx, i, v)
#define KNN_IDX_STORAGE
#define KNN_IDX_BIND(pm)
#endif
#define KNN_HEAP_STORAGE(pm) KNN_D2_STORAGE KNN_IDX_STORAGE KNN_D2_BIND(pm) KNN_IDX_BIND(pm)

/* A photon map's arrays as the lookups read them, listed once: X(element type, prefix, name), in
   the host's binding order (PhotonMap::bind_lookup expands the same list), the map's info after
   them. The kernel parameters of a map (PHOTON_MAP_PARAMS(g): g_photon_pos, ..., g_info), the
   struct the lookups take (PhotonMapRefs) and the call that fills it (PHOTON_MAP_REFS(g)) are
   expanded from it, so they cannot disagree. */
#define CS_PHOTON_MAP_ARRAYS(X, p)                                                             \
    X(uint4, p, photon_pos)    /* in grid order: position bits, dir_flags (photon.h) */        \
    X(uint32_t, p, photon_flux) /* rgb9e5 (a derived map: what its points carry) */           \
    X(uint32_t, p, cell_start) /* num_cells + 1 entries */                                    \
    X(uint32_t, p, counters)   /* [0]: photons stored (may exceed the capacity) */            \
    X(KdNode, p, kd_nodes)     /* with MAP_KDTREE */

#define CS_PM_FIELD_(T, p, name) CS_GLOBAL const T *name;
#define CS_PM_PARAM_(T, p, name) CS_GLOBAL const T *p##_##name,
#define CS_PM_ARG_(T, p, name) p##_##name,
#define CS_PM_ASSIGN_(T, p, name) m.name = p##_##name;

typedef struct {
    CS_PHOTON_MAP_ARRAYS(CS_PM_FIELD_, unused)
    PhotonMapInfo info;
#if KNN_SHARED_HEAP
    CS_LOCAL float *heap_d2; /* the searching thread's candidates (KNN_HEAP_STORAGE) */
#endif
#if KNN_SHARED_HEAP >= 2
    CS_LOCAL uint32_t *heap_idx;
#endif
} PhotonMapRefs;

/* The parameters of one map in an entry point: CS_KERNEL k(..., PHOTON_MAP_PARAMS(g), ...) */
#define PHOTON_MAP_PARAMS(p) CS_PHOTON_MAP_ARRAYS(CS_PM_PARAM_, p) CS_GLOBAL const PhotonMapInfo *p##_info

CS_INLINE PhotonMapRefs photon_map_refs(PHOTON_MAP_PARAMS(a)) {
    PhotonMapRefs m;
    CS_PHOTON_MAP_ARRAYS(CS_PM_ASSIGN_, a)
    m.info = *a_info;
#if KNN_SHARED_HEAP
    m.heap_d2 = 0; /* a kernel that searches points it at its storage (KNN_HEAP_STORAGE) */
#endif
#if KNN_SHARED_HEAP >= 2
    m.heap_idx = 0;
#endif
    return m;
}
/* Inside an entry point declared with PHOTON_MAP_PARAMS(p): that map's PhotonMapRefs. */
#define PHOTON_MAP_REFS(p) photon_map_refs(CS_PHOTON_MAP_ARRAYS(CS_PM_ARG_, p) p##_info)

/* The search's state. It either collects candidates (d2, and idx unless the estimate will search
   again) or, on the second search of MAP_RESCAN, sums the filtered flux of every photon closer
   than the k-th distance found by the first (sum_r2): the same traversal code visits both.
   Read the candidates through KNN_D2(q, i) and KNN_IDX(q, i). */
typedef struct {
    KNN_D2_FIELD
    KNN_IDX_FIELD
    uint32_t n, k;
    int heap, keep_idx;
    int summing;
    float sum_r2;
    float bound, max_r2; /* the squared distance a candidate must beat (kept, not recomputed) */
    uint64_t sx, sy, sz; /* 64-bit fixed point (FIXED_SCALE) */
} Knn;

CS_INLINE void knn_init(Knn *q, PhotonMapRefs pm, uint32_t k, int heap, float max_r2) {
#if KNN_SHARED_HEAP
    q->d2 = pm.heap_d2;
#endif
#if KNN_SHARED_HEAP >= 2
    q->idx = pm.heap_idx;
#endif
    q->n = 0u;
    q->bound = max_r2;
    q->max_r2 = max_r2;
    q->k = k < (uint32_t)KNN_MAX_K ? k : (uint32_t)KNN_MAX_K;
    if (q->k == 0u) q->k = 1u;
    q->heap = heap;
    q->keep_idx = 1;
    q->summing = 0;
    q->sum_r2 = 0.0f;
    q->sx = 0; q->sy = 0; q->sz = 0;
}
/* The squared distance a candidate must beat: the k-th so far, or the search radius (when
   summing: the k-th distance of the first search). */
CS_INLINE float knn_bound(const Knn *q) { return q->bound; }
CS_INLINE void knn_update_bound(Knn *q) {
    if (q->summing) q->bound = q->sum_r2;
    else if (q->n < q->k) q->bound = q->max_r2;
    else q->bound = q->heap ? KNN_D2(q, 0) : KNN_D2(q, q->n - 1u);
}
/* The block expansion searches each larger cube from scratch. */
CS_INLINE void knn_restart(Knn *q) {
    q->n = 0u;
    knn_update_bound(q);
    q->sx = 0; q->sy = 0; q->sz = 0;
}

/* The heap's arity: each node has KNN_HEAP_ARITY children (i's at D i + 1 .. D i + D), so a
   replacement sinks through log_D k levels; a 4-ary heap halves the levels of a binary one, and
   the four children it compares per level are loaded side by side rather than one after another
   (what a GPU thread, waiting on each load of its heap, spends most of a search on). */
#ifndef KNN_HEAP_ARITY
#define KNN_HEAP_ARITY 4
#endif

CS_INLINE void knn_insert(Knn *q, float d2, uint32_t idx) {
    if (q->heap) {
        const uint32_t D = (uint32_t)KNN_HEAP_ARITY;
        uint32_t i;
        if (q->n < q->k) {
            i = q->n++;
            while (i > 0u) { /* sift up */
                uint32_t p = (i - 1u) / D;
                if (KNN_D2(q, p) >= d2) break;
                KNN_SET_D2(q, i, KNN_D2(q, p));
                if (q->keep_idx) KNN_SET_IDX(q, i, KNN_IDX(q, p));
                i = p;
            }
        } else {
            i = 0u;
            for (;;) { /* replace the root, sift down past every child farther than d2 */
                uint32_t c = D * i + 1u;
                if (c >= q->n) break;
                uint32_t last = c + D < q->n ? c + D : q->n, m = c;
                float dm = KNN_D2(q, c);
                for (uint32_t j = c + 1u; j < last; ++j) {
                    float dj = KNN_D2(q, j);
                    if (dj > dm) { dm = dj; m = j; }
                }
                if (dm <= d2) break;
                KNN_SET_D2(q, i, dm);
                if (q->keep_idx) KNN_SET_IDX(q, i, KNN_IDX(q, m));
                i = m;
            }
        }
        KNN_SET_D2(q, i, d2);
        if (q->keep_idx) KNN_SET_IDX(q, i, idx);
        if (q->n == q->k) q->bound = KNN_D2(q, 0);
        return;
    }
    /* sorted list, nearest first */
    uint32_t m = q->n < q->k ? q->n++ : q->n - 1u;
    while (m > 0u && KNN_D2(q, m - 1u) > d2) {
        KNN_SET_D2(q, m, KNN_D2(q, m - 1u));
        if (q->keep_idx) KNN_SET_IDX(q, m, KNN_IDX(q, m - 1u));
        --m;
    }
    KNN_SET_D2(q, m, d2);
    if (q->keep_idx) KNN_SET_IDX(q, m, idx);
    if (q->n == q->k) q->bound = KNN_D2(q, q->n - 1u);
}

/* The search metric: Euclidean, or with flatten2 > 0 a sphere squashed along the query's normal
   (an offset h off the surface's plane counts as sqrt(1 + flatten2) h), so photons on a wall
   that meets the surface at a corner are not taken for its own (corner bleeding). Never less
   than the Euclidean distance, so every structure's pruning by Euclidean bounds stays exact. */
CS_INLINE float photon_distance2(PhotonMapInfo g, float3 d, float3 n) {
    float d2 = dot(d, d);
    if (g.flatten2 > 0.0f) {
        float h = dot(d, n);
        d2 += g.flatten2 * h * h;
    }
    return d2;
}

/* A photon within the bound (and past the normal filter): a candidate, or a term of the sum. */
CS_INLINE void knn_visit(PhotonMapRefs pm, Knn *q, float d2, uint32_t j) {
    if (!q->summing) {
        knn_insert(q, d2, j);
        return;
    }
    float3 f = unpack_rgb9e5(pm.photon_flux[j]) * photon_filter_weight(pm.info, d2, q->sum_r2);
    q->sx += to_fixed(f.x, FIXED_SCALE);
    q->sy += to_fixed(f.y, FIXED_SCALE);
    q->sz += to_fixed(f.z, FIXED_SCALE);
    ++q->n;
}

/* One photon at a time: batches of photons loaded before any was looked at (more loads in
   flight) made the heap's gather 1.3-1.4 times slower on the GPU (docs/benchmarks.md), where the
   same batches speed up sppm's deposits (ppm_deposit.h). */
CS_INLINE void knn_scan(PhotonMapRefs pm, Knn *q, float3 x, float3 n, uint32_t begin, uint32_t end) {
    int normal_filter = (pm.info.flags & MAP_NORMAL_FILTER) != 0u;
    float bound = knn_bound(q); /* in a register: it changes only when a candidate is taken */
    for (uint32_t j = begin; j < end; ++j) {
        uint4 ph = pm.photon_pos[j];
        float3 d = photon_record_position(ph) - x;
        float d2 = photon_distance2(pm.info, d, n);
        if (d2 >= bound) continue;
        if (normal_filter && dot(unpack_direction_unnormalised(ph.w & 0xffffu), n) <= 0.0f) continue;
        knn_visit(pm, q, d2, j);
        bound = knn_bound(q);
    }
}

/* Distance from x to the slab of cells number c along one axis (0 inside it). */
CS_INLINE float slab_distance(float x, float lo, float cell, int c) {
    float a = lo + (float)c * cell;
    return f_max(f_max(a - x, x - (a + cell)), 0.0f);
}

/* Squared distance from x to cell (cx, cy, cz)'s box. */
CS_INLINE float cell_distance2(PhotonMapInfo g, float3 x, int cx, int cy, int cz) {
    float c = g.lo.w;
    float dx = slab_distance(x.x, g.lo.x, c, cx), dy = slab_distance(x.y, g.lo.y, c, cy), dz = slab_distance(x.z, g.lo.z, c, cz);
    return dx * dx + dy * dy + dz * dz;
}

/* Cells *x0 .. *x1 of a grid row along x, clipped to the grid and trimmed at both ends to those
   whose x distance from the query's x squared is under rest (the bound less the row's squared
   distance in y and z): the cells between the ends are nearer still. 0 when none is left. */
CS_INLINE int grid_row_reach(PhotonMapInfo g, float x, float rest, int *x0, int *x1) {
    float c = g.lo.w, d;
    int a = i_max(*x0, 0), b = i_min(*x1, (int)g.dim_x - 1);
    for (; a <= b; ++a) { d = slab_distance(x, g.lo.x, c, a); if (d * d < rest) break; }
    for (; b >= a; --b) { d = slab_distance(x, g.lo.x, c, b); if (d * d < rest) break; }
    *x0 = a;
    *x1 = b;
    return a <= b;
}

/* Cells x0 .. x1 of the row (y, z) along x, h2 the row's squared distance in y and z: those of
   them within the bound lie next to each other, and so do their photons, scanned as one range. */
CS_INLINE void knn_row(PhotonMapRefs pm, Knn *q, float3 x, float3 n, int x0, int x1, int y, int z, float h2) {
    PhotonMapInfo g = pm.info;
    if (!grid_row_reach(g, x.x, knn_bound(q) - h2, &x0, &x1)) return;
    uint32_t row = grid_cell_index(g, 0, y, z);
    knn_scan(pm, q, x, n, pm.cell_start[row + (uint32_t)x0], pm.cell_start[row + (uint32_t)x1 + 1u]);
}

/* A ring-by-ring search of the uniform grid around x: x's cell; `inner`, x's distance to its own
   cell's faces, so that every point closer than r cells + inner has been seen once rings 0..r
   are searched; and the last ring the map's radius can reach. */
typedef struct {
    int cx, cy, cz, rmax;
    float inner;
} GridRings;

CS_INLINE GridRings grid_rings(PhotonMapInfo g, float3 x) {
    GridRings gr;
    gr.cx = grid_axis_cell(x.x, g.lo.x, g.inv_cell, g.dim_x);
    gr.cy = grid_axis_cell(x.y, g.lo.y, g.inv_cell, g.dim_y);
    gr.cz = grid_axis_cell(x.z, g.lo.z, g.inv_cell, g.dim_z);
    float fx = (x.x - g.lo.x) * g.inv_cell - (float)gr.cx, fy = (x.y - g.lo.y) * g.inv_cell - (float)gr.cy,
          fz = (x.z - g.lo.z) * g.inv_cell - (float)gr.cz;
    gr.inner = f_max(0.0f, f_min(f_min(f_min(fx, 1.0f - fx), f_min(fy, 1.0f - fy)), f_min(fz, 1.0f - fz))) * g.lo.w;
    int dmax = i_max((int)g.dim_x, i_max((int)g.dim_y, (int)g.dim_z));
    gr.rmax = i_min((int)ceil(sqrt(g.max_radius2) * g.inv_cell) + 1, dmax);
    return gr;
}

CS_INLINE void knn_grid(PhotonMapRefs pm, Knn *q, float3 x, float3 n) {
    PhotonMapInfo g = pm.info;
    GridRings gr = grid_rings(g, x);
    int cx = gr.cx, cy = gr.cy, cz = gr.cz, rmax = gr.rmax;
    float inner = gr.inner, c = g.lo.w;
    int block = (g.flags & MAP_EXPAND_BLOCK) != 0u;
    for (int r = 0; r <= rmax; ++r) {
        if (block) knn_restart(q); /* the cube is searched again from scratch */
        /* ring r's cells, in the order z, y, x; a row of cells along x is skipped whole when its
           y and z distances alone reach the bound (every cell in it would be), and cells outside
           the grid are never visited. Inside the ring's faces in y and z a row has only its two
           end cells on the ring. */
        int z0 = i_max(cz - r, 0), z1 = i_min(cz + r, (int)g.dim_z - 1);
        int y0 = i_max(cy - r, 0), y1 = i_min(cy + r, (int)g.dim_y - 1);
        for (int z = z0; z <= z1; ++z) {
            float hz = slab_distance(x.z, g.lo.z, c, z);
            if (hz * hz >= knn_bound(q)) continue;
            for (int y = y0; y <= y1; ++y) {
                float hy = slab_distance(x.y, g.lo.y, c, y);
                float h2 = hy * hy + hz * hz;
                if (h2 >= knn_bound(q)) continue;
                /* the whole row, or (r > 0 here) its two end cells: three inlined copies of
                   the scan, where one loop over one or two ranges would make one; the single
                   copy was 1.6-1.8% slower on the GPU (docs/benchmarks.md) */
                if (block || abs(z - cz) == r || abs(y - cy) == r) {
                    knn_row(pm, q, x, n, cx - r, cx + r, y, z, h2);
                } else {
                    knn_row(pm, q, x, n, cx - r, cx - r, y, z, h2);
                    knn_row(pm, q, x, n, cx + r, cx + r, y, z, h2);
                }
            }
        }
        float reach = (float)r * c + inner;
        if (reach * reach >= knn_bound(q)) break;
    }
}

/* The hash grid's fixed-radius query: the 27 cells around x's cell (cell side r), or the 8 cells
   that the ball of radius r <= cell / 2 can reach (cell side 2r). A bucket may hold photons of
   other cells that hash alike, and two of the queried cells may share a bucket: a photon counts
   only when its own cell is the one being visited, so none is seen twice. */
CS_INLINE void knn_hashgrid(PhotonMapRefs pm, Knn *q, float3 x, float3 n) {
    PhotonMapInfo g = pm.info;
    int span = (g.flags & MAP_HASH_27) ? 3 : 2;
    float fx = (x.x - g.lo.x) * g.inv_cell, fy = (x.y - g.lo.y) * g.inv_cell, fz = (x.z - g.lo.z) * g.inv_cell;
    int bx, by, bz;
    if (span == 3) { bx = (int)floor(fx) - 1; by = (int)floor(fy) - 1; bz = (int)floor(fz) - 1; }
    else { bx = (int)floor(fx - 0.5f); by = (int)floor(fy - 0.5f); bz = (int)floor(fz - 0.5f); }
    int normal_filter = (g.flags & MAP_NORMAL_FILTER) != 0u;
    for (int dz = 0; dz < span; ++dz)
        for (int dy = 0; dy < span; ++dy)
            for (int dx = 0; dx < span; ++dx) {
                int cx = bx + dx, cy = by + dy, cz = bz + dz;
                uint32_t b = hash_bucket(g, cx, cy, cz);
                uint32_t end = pm.cell_start[b + 1u];
                for (uint32_t j = pm.cell_start[b]; j < end; ++j) {
                    uint4 ph = pm.photon_pos[j];
                    float3 p = photon_record_position(ph);
                    if (hash_axis_cell(p.x, g.lo.x, g.inv_cell) != cx || hash_axis_cell(p.y, g.lo.y, g.inv_cell) != cy ||
                        hash_axis_cell(p.z, g.lo.z, g.inv_cell) != cz)
                        continue;
                    float d2 = photon_distance2(g, p - x, n);
                    if (d2 >= knn_bound(q)) continue;
                    if (normal_filter && dot(unpack_direction_unnormalised(ph.w & 0xffffu), n) <= 0.0f) continue;
                    knn_visit(pm, q, d2, j);
                }
            }
}

#define KD_STACK 64
/* The KD-tree: descend to the near child, push the far one with its plane distance when the
   plane is closer than the current bound; with MAP_KD_RANGE_CHECK a popped node is tested again
   against the bound as it is now (it may have shrunk since the push). */
CS_INLINE void knn_kdtree(PhotonMapRefs pm, Knn *q, float3 x, float3 n) {
    uint32_t stack_node[KD_STACK];
    float stack_d2[KD_STACK];
    int top = 0;
    int range_check = (pm.info.flags & MAP_KD_RANGE_CHECK) != 0u;
    uint32_t node = 0u;
    float node_d2 = 0.0f;
    for (;;) {
        if (!range_check || node_d2 < knn_bound(q)) {
            KdNode nd = pm.kd_nodes[node];
            while (nd.axis != KD_LEAF) {
                float delta = f3_get(x, (int)nd.axis) - nd.split;
                uint32_t near_child = delta < 0.0f ? nd.a : nd.b, far_child = delta < 0.0f ? nd.b : nd.a;
                float d2 = delta * delta;
                if (d2 < knn_bound(q) && top < KD_STACK) {
                    stack_node[top] = far_child;
                    stack_d2[top] = d2;
                    ++top;
                }
                nd = pm.kd_nodes[near_child];
            }
            knn_scan(pm, q, x, n, nd.a, nd.b);
        }
        if (top == 0) break;
        --top;
        node = stack_node[top];
        node_d2 = stack_d2[top];
    }
}

/* Visits the structure with q's current state (collecting or summing). */
CS_INLINE void knn_traverse(PhotonMapRefs pm, Knn *q, float3 x, float3 n) {
    if (pm.info.flags & MAP_BRUTE) knn_scan(pm, q, x, n, 0u, point_count(pm.counters, pm.info.capacity));
    else if (pm.info.flags & MAP_KDTREE) knn_kdtree(pm, q, x, n);
    else if (pm.info.flags & MAP_HASHGRID) knn_hashgrid(pm, q, x, n);
    else knn_grid(pm, q, x, n);
}

CS_INLINE void knn_search(PhotonMapRefs pm, Knn *q, float3 x, float3 n) {
    knn_init(q, pm, pm.info.k, (pm.info.flags & MAP_HEAP) != 0u, pm.info.max_radius2);
    q->keep_idx = (pm.info.flags & MAP_RESCAN) == 0u;
    knn_traverse(pm, q, x, n);
}

#endif
