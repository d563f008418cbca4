/* irradiance.h - precomputed irradiance (Christensen 1999, "Faster photon map global
   illumination"): the radiance estimate of the global map is computed once per frame at every
   stride-th stored photon (1 in stride, chosen by a hash of the position), for a white Lambertian
   surface there, and kept with the surface's
   normal in a map of its own. A final-gather ray then reads the nearest such point on its side
   of the surface (the normal filter, the stored normal standing in for the photon's direction)
   instead of running a k-nearest search of its own: one k = 50 search per stride photons
   instead of one per gather ray. The nearest point's value is constant over its Voronoi cell, a
   blur that the gather's many rays average away. */
#ifndef CS_IRRADIANCE_H
#define CS_IRRADIANCE_H

/* Whether the photon at p is one of the 1-in-stride whose irradiance is precomputed: chosen by a
   hash of its position, not by its slot, which the trace's atomics make differ from run to run
   (the same seed must give the same image). */
CS_INLINE int irradiance_chosen(float3 p, uint32_t stride) {
    uint32_t h = rng_hash(cs_as_uint(p.x) ^ rng_hash(cs_as_uint(p.y) ^ rng_hash(cs_as_uint(p.z))));
    return stride <= 1u || h % stride == 0u;
}

/* Items: the global map's stored photons. g_points: its unsorted points (w: the packed normal,
   trace.h). The chosen ones go to points/payload (x: radiance / the irradiance map's flux_scale
   in rgb9e5; y: the packed normal), their count to counters[0]. */
CS_KERNEL photon_irradiance(CS_GLOBAL const uint4 *g_pos, CS_GLOBAL const uint32_t *g_flux, CS_GLOBAL const uint32_t *g_cells,
                            CS_GLOBAL const uint32_t *g_counters, CS_GLOBAL const KdNode *g_kd, CS_GLOBAL const PhotonMapInfo *g_info,
                            CS_GLOBAL const float4 *g_points, CS_GLOBAL float4 *points, CS_GLOBAL uint2 *payload,
                            CS_GLOBAL uint32_t *counters, uint32_t stride, uint32_t capacity, float inv_scale, STAGE_RANGE) {
    STAGE_ITEM(i);
    PhotonMapRefs gm;
    gm.photon_pos = g_pos; gm.photon_flux = g_flux; gm.cell_start = g_cells; gm.counters = g_counters; gm.kd_nodes = g_kd;
    gm.info = *g_info;
    if (i >= point_count(g_counters, gm.info.capacity)) return;
    float4 p = g_points[i];
    if (!irradiance_chosen(f3(p), stride)) return;
    uint32_t nbits = cs_as_uint(p.w) & 0xffffu;
    float3 n = unpack_direction(nbits);
    uint32_t found;
    /* for albedo 1; with MAP_FLUX_OUTGOING the stored flux has the albedo in it already */
    float3 L = photon_radiance(gm, f3(p), n, f3s(1.0f), &found) * inv_scale;
    uint32_t slot = atomic_inc_u32(counters);
    if (slot >= capacity) {
        atomic_inc_u32(counters + 1);
        return;
    }
    points[slot] = MAKE_FLOAT4(p.x, p.y, p.z, 0.0f);
    uint2 pl;
    pl.x = pack_rgb9e5(L);
    pl.y = nbits;
    payload[slot] = pl;
}

/* Radiance of a Lambertian surface of albedo rho at x (normal n on the viewer's side): the mean
   of the k nearest precomputed points on that side (k of the irradiance map). */
CS_INLINE float3 precomputed_radiance(PhotonMapRefs im, float3 x, float3 n, float3 rho, int flux_outgoing) {
    Knn q;
    knn_init(&q, im.info.k, 1, im.info.max_radius2);
    knn_traverse(im, &q, x, n);
    if (q.n == 0u) return f3s(0.0f);
    /* in fixed point: the heap's order, which depends on the order within a cell, must not
       change the sum's rounding */
    for (uint32_t i = 0; i < q.n; ++i) {
        float3 f = unpack_rgb9e5(im.photon_flux[q.idx[i]]);
        q.sx += to_fixed(f.x, FIXED_SCALE);
        q.sy += to_fixed(f.y, FIXED_SCALE);
        q.sz += to_fixed(f.z, FIXED_SCALE);
    }
    const float inv_fixed = 1.0f / FIXED_SCALE;
    float3 sum = MAKE_FLOAT3((float)q.sx * inv_fixed, (float)q.sy * inv_fixed, (float)q.sz * inv_fixed);
    float3 L = sum * (im.info.flux_scale / (float)q.n);
    return flux_outgoing ? L : L * rho;
}

#endif
