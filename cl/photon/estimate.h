/* estimate.h - radiance from the k nearest photons: L = f_r * sum(w_p * flux_p) / (pi r^2 * norm),
   r the k-th distance (the search radius when fewer than k photons were found), the filters of
   filter.h. The sum leaves
   out the k-th photon itself, which lies on the disk's rim: for uniformly spread photons
   E[(k - 1) / (pi r_k^2)] is the density exactly, where Jensen's k / (pi r_k^2) is k / (k - 1)
   too high (2% at k = 50; tests/test_render.cpp's area-lit plane showed it).
   The sum comes from the candidates' indices, or with MAP_RESCAN from a second search of the
   structure that sums every photon closer than the k-th distance: the first search then keeps
   only distances (half the per-thread state, which is what limits the GPU at large k), and the
   second reads photons the first has just brought into the cache. Both give the same photons
   (the rim excluded), unless another photon lies at exactly the k-th distance. */
#ifndef CS_ESTIMATE_H
#define CS_ESTIMATE_H

#include "hit_point.h"
#include "knn.h"
#include "photon_types.h"
#include "../film.h"
#include "../integrators/components.h"
#include "../types.h"
#include "../util/pixel_tiles.h"

/* Reflected radiance at x (shading normal n on the viewer's side) of a Lambertian surface of
   albedo rho, from the photon map. *found gets the number of photons used. */
CS_INLINE float3 photon_radiance(PhotonMapRefs pm, float3 x, float3 n, float3 rho, uint32_t *found) {
    Knn q;
    PhotonMapInfo g = pm.info;
    int fixed_radius = (g.flags & MAP_FIXED_RADIUS) != 0u;
    float r2 = g.max_radius2;
    if (fixed_radius) {
        /* a fixed radius (pppm's radius of the pass): the sum of every photon within it, which
           over pi r^2 is the density exactly, no rim to leave out */
        knn_init(&q, pm, 1u, 0, r2);
        *found = 0u;
    } else {
        knn_search(pm, &q, x, n);
        *found = q.n;
        if (q.n == 0u) return f3s(0.0f);
        if (q.n == q.k) r2 = knn_bound(&q);
    }
    if (!(r2 > 0.0f)) return f3s(0.0f);
    /* summed in 64-bit fixed point: exact in any order, so the image does not depend on the order
       of photons within a grid cell (atomics decide it) or of the candidates in the heap */
    if (fixed_radius || (g.flags & MAP_RESCAN)) {
        /* every photon closer than the rim photon, or than the radius when fewer than k: the
           first search's candidates less the rim, as the bound excludes d2 == r2. One call site
           of the traversal for both sums (it is inlined: one copy in the kernels) */
        q.keep_idx = 0;
        q.summing = 1;
        q.sum_r2 = r2;
        q.n = 0u;
        knn_update_bound(&q);
        knn_traverse(pm, &q, x, n);
        if (fixed_radius) *found = q.n;
    } else {
        /* the rim photon: the heap's root, the sorted list's last */
        uint32_t rim = (q.n == q.k && q.k > 1u) ? (q.heap ? 0u : q.n - 1u) : q.n;
        for (uint32_t i = 0; i < q.n; ++i) {
            if (i == rim) continue;
            float3 f = unpack_rgb9e5(pm.photon_flux[KNN_IDX(&q, i)]) * photon_filter_weight(g, KNN_D2(&q, i), r2);
            q.sx += to_fixed(f.x, FIXED_SCALE);
            q.sy += to_fixed(f.y, FIXED_SCALE);
            q.sz += to_fixed(f.z, FIXED_SCALE);
        }
    }
    const float inv_fixed = 1.0f / FIXED_SCALE;
    float3 sum = MAKE_FLOAT3((float)q.sx * inv_fixed, (float)q.sy * inv_fixed, (float)q.sz * inv_fixed);
    float scale = g.flux_scale / (CS_PI * r2 * photon_filter_norm(g)) * CS_INV_PI;
    return (g.flags & MAP_FLUX_OUTGOING) ? sum * scale : sum * rho * scale;
}

/* pm and pm_direct, stage 2 (and pm_accurate's caustic map): the photon map's radiance estimate
   at each hit point of pixel id, weighted by the path's throughput and added to out[id]. Items:
   pixels; a launch takes the hit points slot_begin .. slot_end - 1 of each pixel, so that the
   few pixels behind glass, with several hit points, do not hold the rest of their warps (the
   host launches the first slots one by one). A warp's pixels are a tile of the image
   (util/pixel_tiles.h). */
CS_KERNEL hit_point_estimate(
                             CS_GLOBAL const SceneInfo *info, PHOTON_MAP_PARAMS(m), CS_GLOBAL const HitPoint *points, CS_GLOBAL const uint32_t *point_count,
                             CS_GLOBAL float4 *out, uint32_t slot_begin, uint32_t slot_end, STAGE_RANGE) {
    STAGE_ITEM(item);
    SceneInfo sc = *info;
    uint32_t id = tiled_pixel(item, (uint32_t)sc.width, (uint32_t)sc.height);
    uint32_t n = point_count[id] < slot_end ? point_count[id] : slot_end;
    if (n <= slot_begin) return;
    /* the pixel's one sample (the eye pass wrote it), discarded by an earlier slot's launch,
       stays discarded */
    if (slot_begin > 0u && out[id].w != 0.0f) return;
    uint32_t stride = (uint32_t)sc.width * (uint32_t)sc.height;
    PhotonMapRefs pm = PHOTON_MAP_REFS(m);
    KNN_HEAP_STORAGE(pm)
    float3 L = f3s(0.0f);
    for (uint32_t s = slot_begin; s < n; ++s) {
        HitPoint h = points[s * stride + id];
#if COMPONENTS != COMPONENTS_ALL
        /* pm_accurate's caustic map: a hit point of the camera ray's own hit is its caustic part */
        if (!COMPONENT_ON(COMPONENT_CAUSTIC) && !hit_point_through_specular(h)) continue;
#endif
        uint32_t found;
        L += hit_point_weight(h) * photon_radiance(pm, hit_point_position(h), hit_point_normal(h), hit_point_albedo(h), &found);
    }
    pixel_add(out, id, L);
}

/* kNN probe for the tests: the k nearest photons of each query (normal in normals[i]); out_d2
   gets their squared distances (in heap or list order, KNN_MAX_K per query), out_n how many. */
CS_KERNEL knn_probe(PHOTON_MAP_PARAMS(m), CS_GLOBAL const float4 *queries, CS_GLOBAL const float4 *normals,
                    CS_GLOBAL float *out_d2, CS_GLOBAL uint32_t *out_n, STAGE_RANGE) {
    STAGE_ITEM(i);
    PhotonMapRefs pm = PHOTON_MAP_REFS(m);
    KNN_HEAP_STORAGE(pm)
    Knn q;
    knn_search(pm, &q, f3(queries[i]), f3(normals[i]));
    for (uint32_t j = 0; j < q.n; ++j) out_d2[i * (uint32_t)KNN_MAX_K + j] = KNN_D2(&q, j);
    out_n[i] = q.n;
}

#endif
