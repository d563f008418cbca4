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

#include "knn.h"
#include "photon_types.h"

/* Reflected radiance at x (shading normal n on the viewer's side) of a Lambertian surface of
   albedo rho, from the photon map. *found gets the number of photons used. */
CS_INLINE float3 photon_radiance(PhotonMapRefs pm, float3 x, float3 n, float3 rho, uint32_t *found) {
    Knn q;
    if (pm.info.flags & MAP_FIXED_RADIUS) {
        /* a fixed radius (pppm's radius of the pass): the sum of every photon within it, which
           over pi r^2 is the density exactly, no rim to leave out */
        PhotonMapInfo g = pm.info;
        knn_init(&q, 1u, 0, g.max_radius2);
        q.keep_idx = 0;
        q.summing = 1;
        q.sum_r2 = g.max_radius2;
        knn_update_bound(&q);
        knn_traverse(pm, &q, x, n);
        *found = q.n;
        if (!(g.max_radius2 > 0.0f)) return f3s(0.0f);
        const float inv = 1.0f / FIXED_SCALE;
        float3 sum = MAKE_FLOAT3((float)q.sx * inv, (float)q.sy * inv, (float)q.sz * inv);
        float scale = g.flux_scale / (CS_PI * g.max_radius2 * photon_filter_norm(g)) * CS_INV_PI;
        return (g.flags & MAP_FLUX_OUTGOING) ? sum * scale : sum * rho * scale;
    }
    knn_search(pm, &q, x, n);
    *found = q.n;
    if (q.n == 0u) return f3s(0.0f);
    PhotonMapInfo g = pm.info;
    float r2 = q.n == q.k ? knn_bound(&q) : g.max_radius2;
    if (!(r2 > 0.0f)) return f3s(0.0f);
    /* summed in 64-bit fixed point: exact in any order, so the image does not depend on the order
       of photons within a grid cell (atomics decide it) or of the candidates in the heap */
    if (g.flags & MAP_RESCAN) {
        /* every photon closer than the rim photon, or than the radius when fewer than k: the
           first search's candidates less the rim, as the bound excludes d2 == r2 */
        q.summing = 1;
        q.sum_r2 = r2;
        q.n = 0u;
        knn_update_bound(&q);
        knn_traverse(pm, &q, x, n);
    } else {
        /* the rim photon: the heap's root, the sorted list's last */
        uint32_t rim = (q.n == q.k && q.k > 1u) ? (q.heap ? 0u : q.n - 1u) : q.n;
        for (uint32_t i = 0; i < q.n; ++i) {
            if (i == rim) continue;
            float3 f = unpack_rgb9e5(pm.photon_flux[q.idx[i]]) * photon_filter_weight(g, q.d2[i], r2);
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

#endif
