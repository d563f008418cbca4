/* ppm_deposit.h - where a photon of progressive photon mapping goes (Hachisuka et al. 2008): to
   every hit point whose current radius holds it, each receiving the photon's flux times its
   Lambertian BRDF (albedo / pi), summed over the pass in 64-bit fixed point (exact in any
   order; ppm_update folds the sums into the hit point's statistics after the pass). The hit
   points are found on the photon-map grid built over them (one implementation, two uses): each
   grid record is a hit point's position with its normal packed where a photon's direction
   would be, and its index (slot * pixels + pixel) where a photon's flux would be. The grid's
   cells are at least as large as the largest first radius, so the 27 cells around a photon hold
   every hit point that can take it; as the radii shrink, the largest radius of the pass (max_r2,
   found by the update on the device) narrows that to the cells the photon's ball reaches, the
   hash grid's 8 likewise, and bounds the KD-tree's descent. `brute` visits every hit point (the
   reference). */
#ifndef CS_PPM_DEPOSIT_H
#define CS_PPM_DEPOSIT_H

#include "../photon/filter.h"
#include "../photon/hit_point.h"
#include "../photon/knn.h"

#define PPM_LOOKUP_GRID 0u
#define PPM_LOOKUP_BRUTE 1u

/* A hit point's grid record (16 bytes: the photon record's layout) is its position and, in .w,
   its packed normal (low 16 bits) and its squared radius (high 16 bits: the float's upper half,
   rounded up, so never below the radius and at most 1/128 above). A photon far from a hit point
   is rejected from the record alone; only the few inside read the index and the exact radius. */
CS_INLINE uint32_t ppm_record_radius_bits(float r2) {
    uint32_t b = cs_as_uint(r2);
    return b >= 0x7f7f0000u ? 0x7f7fu : (b + 0xffffu) >> 16;
}
CS_INLINE float ppm_record_radius2(uint32_t w) { return cs_as_float(w & 0xffff0000u); }

/* Where many photons of a work-group reach the same statistic (a small bright spot, a single hit
   point), their sums meet first in the work-group's shared memory: PPM_WG_SLOTS statistics, each
   slot claimed by the first statistic hashed to it; the rest go to the global sums directly. */
#define PPM_WG_SLOTS 64u
#define PPM_WG_FREE 0xffffffffu

typedef struct {
    PhotonMapRefs hits;               /* the grid over the hit points */
    CS_GLOBAL const HitPoint *points; /* the hit points (their albedo, their weight) */
    CS_GLOBAL const float *radius2;   /* each statistic's current squared radius */
    CS_GLOBAL uint64_t *acc;          /* per statistic: photons, then flux r, g, b (FIXED_SCALE) */
    CS_LOCAL uint32_t *wg_key;        /* the work-group's slots: the statistic, or PPM_WG_FREE */
    CS_LOCAL uint64_t *wg_acc;        /* and its sums, 4 a slot (as acc) */
    float max_r2;                     /* the largest squared radius of any statistic this pass */
    uint32_t lookup;                  /* PPM_LOOKUP_* */
    uint32_t aggregate;               /* 1: through the work-group's slots */
    /* ppm: a statistic per hit point (W applied when the pixel is resolved); sppm (per_pixel): a
       statistic per pixel (index % pixels), its hit points new every pass, W applied here */
    uint32_t per_pixel, pixels;
} PpmRefs;

CS_INLINE void ppm_add(PpmRefs r, uint32_t stat, float3 f) {
    uint64_t fr = to_fixed(f.x, FIXED_SCALE), fg = to_fixed(f.y, FIXED_SCALE), fb = to_fixed(f.z, FIXED_SCALE);
    if (r.aggregate) {
        uint32_t slot = (stat * 2654435761u) >> 26; /* PPM_WG_SLOTS = 2^6 */
        uint32_t key = cs_local_cmpxchg_u32(r.wg_key + slot, PPM_WG_FREE, stat);
        if (key == PPM_WG_FREE || key == stat) {
            CS_LOCAL uint64_t *w = r.wg_acc + 4u * slot;
            cs_local_add_u64(w, (uint64_t)1);
            cs_local_add_u64(w + 1, fr);
            cs_local_add_u64(w + 2, fg);
            cs_local_add_u64(w + 3, fb);
            return;
        }
    }
    CS_GLOBAL uint64_t *a = r.acc + 4u * stat;
    cs_atomic_add_u64(a, (uint64_t)1);
    cs_atomic_add_u64(a + 1, fr);
    cs_atomic_add_u64(a + 2, fg);
    cs_atomic_add_u64(a + 3, fb);
}

/* emitted: the photon's light vertex, whose density on the light estimates its exitance (pi L_e
   for a Lambertian emitter): weighted 1 / pi, not by the hit point's albedo. */
CS_INLINE void ppm_take(PpmRefs r, uint32_t j, uint4 rec, float3 x, float3 wi, float3 flux, int emitted) {
    float3 d = photon_record_position(rec) - x;
    float d2 = dot(d, d);
    if (d2 >= ppm_record_radius2(rec.w)) return;
    /* from the front of the hit point's surface: a back-lit thin wall's unlit side gets nothing */
    if (dot(unpack_direction_unnormalised(rec.w & 0xffffu), wi) <= 0.0f) return;
    uint32_t idx = r.hits.photon_flux[j];
    uint32_t stat = r.per_pixel ? idx % r.pixels : idx;
    if (d2 >= r.radius2[stat]) return;
    HitPoint h = r.points[idx];
    float3 f = (emitted ? flux : hit_point_albedo(h) * flux) * CS_INV_PI;
    if (r.per_pixel) f = f * hit_point_weight(h);
    ppm_add(r, stat, f);
}

/* Hit points a scan of records loads before it looks at any of them: a photon's search waits on
   each load in turn, and a batch has that many in flight (sppm 7.7% faster on an H100 than one
   at a time, docs/benchmarks.md). Those whose record holds the photon are then taken in order,
   as one at a time would, by one copy of ppm_take, not unrolled: unrolled copies multiply the
   code of every call site (with the k-nearest scan batched and unrolled alike, NVRTC took 80 s
   to compile the program, against 24-34 s). */
#ifndef PPM_DEPOSIT_BATCH
#define PPM_DEPOSIT_BATCH 4
#endif
#if PPM_DEPOSIT_BATCH < 1 || PPM_DEPOSIT_BATCH > 32
#error "PPM_DEPOSIT_BATCH must be 1 to 32 (a bit of a 32-bit mask a record)"
#endif

/* The grid records begin .. end - 1 (hit points next to each other: a row of cells, a leaf). */
CS_INLINE void ppm_take_range(PpmRefs r, uint32_t begin, uint32_t end, float3 x, float3 wi, float3 flux, int emitted) {
    for (uint32_t j = begin; j < end; j += (uint32_t)PPM_DEPOSIT_BATCH) {
        uint4 rec[PPM_DEPOSIT_BATCH];
        uint32_t inside = 0u;
        CS_UNROLL
        for (int b = 0; b < PPM_DEPOSIT_BATCH; ++b) {
            rec[b] = r.hits.photon_pos[j + (uint32_t)b < end ? j + (uint32_t)b : end - 1u];
            float3 d = photon_record_position(rec[b]) - x;
            /* not "<": a NaN distance goes on to ppm_take, as it did one record at a time */
            if (j + (uint32_t)b < end && !(dot(d, d) >= ppm_record_radius2(rec[b].w))) inside |= 1u << b;
        }
        CS_NO_UNROLL
        for (int b = 0; inside != 0u; ++b, inside >>= 1) {
            if (!(inside & 1u)) continue;
            uint4 h = rec[0];
            CS_UNROLL
            for (int c = 1; c < PPM_DEPOSIT_BATCH; ++c) h = b == c ? rec[c] : h; /* rec[b], no array indexed by a variable */
            ppm_take(r, j + (uint32_t)b, h, x, wi, flux, emitted);
        }
    }
}

/* A photon at x arriving from direction wi (towards where it came from; at a light vertex the
   light's normal), flux relative to an emitted photon's. */
CS_INLINE void ppm_deposit(PpmRefs r, float3 x, float3 wi, float3 flux, int emitted) {
    PhotonMapInfo g = r.hits.info;
    if (r.lookup == PPM_LOOKUP_BRUTE) {
        uint32_t n = point_count(r.hits.counters, g.capacity);
        ppm_take_range(r, 0u, n, x, wi, flux, emitted);
        return;
    }
    if (g.flags & MAP_KDTREE) {
        /* the KD-tree over the hit points: every leaf whose box may lie within the largest
           radius (max_r2) of x */
        uint32_t stack[KD_STACK];
        int top = 0;
        uint32_t node = 0u;
        for (;;) {
            KdNode nd = r.hits.kd_nodes[node];
            while (nd.axis != KD_LEAF) {
                float delta = f3_get(x, (int)nd.axis) - nd.split;
                uint32_t near_child = delta < 0.0f ? nd.a : nd.b, far_child = delta < 0.0f ? nd.b : nd.a;
                if (delta * delta < r.max_r2 && top < KD_STACK) stack[top++] = far_child;
                nd = r.hits.kd_nodes[near_child];
            }
            ppm_take_range(r, nd.a, nd.b, x, wi, flux, emitted);
            if (top == 0) break;
            node = stack[--top];
        }
        return;
    }
    /* the cells the ball of the largest radius around x reaches, per axis (a hit point within it
       is in one of them: its cell is the floor of its own coordinate, at most rr cells away) */
    float rr = sqrt(r.max_r2) * g.inv_cell * 1.0001f;
    float fx = (x.x - g.lo.x) * g.inv_cell, fy = (x.y - g.lo.y) * g.inv_cell, fz = (x.z - g.lo.z) * g.inv_cell;
    int x0 = (int)floor(fx - rr), x1 = (int)floor(fx + rr), y0 = (int)floor(fy - rr), y1 = (int)floor(fy + rr);
    int z0 = (int)floor(fz - rr), z1 = (int)floor(fz + rr);
    if (g.flags & MAP_HASHGRID) {
        /* cells of at least twice the largest radius: 8 at most; a bucket may hold other cells'
           hit points (skipped), each hit point is seen once */
        for (int hz = z0; hz <= z1; ++hz)
            for (int hy = y0; hy <= y1; ++hy)
                for (int hx = x0; hx <= x1; ++hx) {
                    uint32_t b = hash_bucket(g, hx, hy, hz);
                    uint32_t end = r.hits.cell_start[b + 1u];
                    for (uint32_t j = r.hits.cell_start[b]; j < end; ++j) {
                        uint4 rec = r.hits.photon_pos[j];
                        float3 p = photon_record_position(rec);
                        if (hash_axis_cell(p.x, g.lo.x, g.inv_cell) != hx || hash_axis_cell(p.y, g.lo.y, g.inv_cell) != hy ||
                            hash_axis_cell(p.z, g.lo.z, g.inv_cell) != hz)
                            continue;
                        ppm_take(r, j, rec, x, wi, flux, emitted);
                    }
                }
        return;
    }
    /* the grid clamps points outside it into its edge cells: clamping the range the same way
       keeps every such hit point in it */
    x0 = i_max(0, i_min(x0, (int)g.dim_x - 1)); x1 = i_max(0, i_min(x1, (int)g.dim_x - 1));
    y0 = i_max(0, i_min(y0, (int)g.dim_y - 1)); y1 = i_max(0, i_min(y1, (int)g.dim_y - 1));
    z0 = i_max(0, i_min(z0, (int)g.dim_z - 1)); z1 = i_max(0, i_min(z1, (int)g.dim_z - 1));
    /* a row of cells along x holds its hit points next to each other: one range per row */
    for (int az = z0; az <= z1; ++az)
        for (int ay = y0; ay <= y1; ++ay) {
            uint32_t row = grid_cell_index(g, 0, ay, az);
            ppm_take_range(r, r.hits.cell_start[row + (uint32_t)x0], r.hits.cell_start[row + (uint32_t)x1 + 1u], x, wi, flux, emitted);
        }
}

#endif
