/* estimate.h - radiance from the k nearest photons: L = f_r * sum(w_p * flux_p) / (pi r^2 * norm),
   r the k-th distance (the search radius when fewer than k photons were found). The sum leaves
   out the k-th photon itself, which lies on the disk's rim: for uniformly spread photons
   E[(k - 1) / (pi r_k^2)] is the density exactly, where Jensen's k / (pi r_k^2) is k / (k - 1)
   too high (2% at k = 50; tests/test_render.cpp's area-lit plane showed it). Filters: none
   (w = 1), cone (w = 1 - d / (k_cone r), norm = 1 - 2 / (3 k_cone)) and Gaussian (Jensen's
   w = alpha (1 - (1 - e^(-beta d^2 / 2r^2)) / (1 - e^-beta)), alpha 0.918, beta 1.953). The
   Gaussian's weights average 0.531 over the disk, not 1, so it is normalised by that mean here
   like the cone is (as printed, it would make the estimate 47% dark). */
#ifndef CS_ESTIMATE_H
#define CS_ESTIMATE_H

#define GAUSS_ALPHA 0.918f
#define GAUSS_BETA 1.953f

CS_INLINE float gaussian_filter_mean(void) {
    float eb = exp(-GAUSS_BETA), eb2 = exp(-0.5f * GAUSS_BETA);
    return GAUSS_ALPHA * (1.0f - (1.0f - (2.0f / GAUSS_BETA) * (1.0f - eb2)) / (1.0f - eb));
}

CS_INLINE float photon_filter_weight(PhotonMapInfo g, float d2, float r2) {
    if (g.filter == FILTER_CONE) return f_max(0.0f, 1.0f - sqrt(d2 / r2) / g.cone_k);
    if (g.filter == FILTER_GAUSSIAN)
        return GAUSS_ALPHA * (1.0f - (1.0f - exp(-GAUSS_BETA * d2 / (2.0f * r2))) / (1.0f - exp(-GAUSS_BETA)));
    return 1.0f;
}
CS_INLINE float photon_filter_norm(PhotonMapInfo g) {
    if (g.filter == FILTER_CONE) return 1.0f - 2.0f / (3.0f * g.cone_k);
    if (g.filter == FILTER_GAUSSIAN) return gaussian_filter_mean();
    return 1.0f;
}

/* Reflected radiance at x (shading normal n on the viewer's side) of a Lambertian surface of
   albedo rho, from the photon map. *found gets the number of photons used. */
CS_INLINE float3 photon_radiance(PhotonMapRefs pm, float3 x, float3 n, float3 rho, uint32_t *found) {
    Knn q;
    knn_search(pm, &q, x, n);
    *found = q.n;
    if (q.n == 0u) return f3s(0.0f);
    PhotonMapInfo g = pm.info;
    float r2 = q.n == q.k ? knn_bound(&q, g.max_radius2) : g.max_radius2;
    if (!(r2 > 0.0f)) return f3s(0.0f);
    /* the rim photon: the heap's root, the sorted list's last */
    uint32_t rim = (q.n == q.k && q.k > 1u) ? (q.heap ? 0u : q.n - 1u) : q.n;
    /* summed in 64-bit fixed point: exact in any order, so the image does not depend on the order
       of photons within a grid cell (atomics decide it) or of the candidates in the heap */
    uint64_t sx = 0, sy = 0, sz = 0;
    for (uint32_t i = 0; i < q.n; ++i) {
        if (i == rim) continue;
        Photon ph = pm.photons[q.idx[i]];
        float3 f = unpack_rgb9e5(ph.flux) * photon_filter_weight(g, q.d2[i], r2);
        sx += to_fixed(f.x, FIXED_SCALE);
        sy += to_fixed(f.y, FIXED_SCALE);
        sz += to_fixed(f.z, FIXED_SCALE);
    }
    const float inv_fixed = 1.0f / FIXED_SCALE;
    float3 sum = MAKE_FLOAT3((float)sx * inv_fixed, (float)sy * inv_fixed, (float)sz * inv_fixed);
    float scale = g.flux_scale / (CS_PI * r2 * photon_filter_norm(g)) * CS_INV_PI;
    return (g.flags & MAP_FLUX_OUTGOING) ? sum * scale : sum * rho * scale;
}

#endif
