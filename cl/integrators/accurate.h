/* accurate.h - the entry points of accurate photon mapping's final gather, pm_accurate and
   fg1 (host/render/integrators/accurate.cpp): gather rays from every hit point of a pixel, and the
   gather's debug view. */
#ifndef CS_INTEGRATORS_ACCURATE_H
#define CS_INTEGRATORS_ACCURATE_H

#include "../textures.h"
#include "components.h"
#include "../bvh.h"
#include "final_gather.h"
#include "gather_sampling.h"
#include "../film.h"
#include "../photon/hit_point.h"
#include "../photon/knn.h"
#include "../rng.h"
#include "../scene_refs.h"
#include "../stage.h"
#include "../util/atomics.h"

/* pm_accurate and fg1, the gather stage: at each hit point of a pixel, final gathering's
   indirect light (GATHER_MAP: from the precomputed irradiance or the global map; GATHER_DIRECT:
   one path-traced bounce), weighted by the path's throughput (pm_accurate's caustic map is read
   before, by hit_point_estimate). `search` is a constant of each entry point: final_gather runs
   no k-nearest search (precomputed lookups, fg1), final_gather_search does (gather_lookup=estimate,
   importance sampling), so the common kernel carries no candidate heap.
   Items: pixels x chunks, item = chunk x pixels + pixel. With one chunk an item gathers all of
   its pixel's rays and adds them to out[pixel]; with more, chunk c takes rays c x gather_rays /
   chunks onwards at every hit point and writes its share to partial[item], which
   final_gather_sum adds up in chunk order: a GPU gets more, shorter items to spread over its
   cores (a pixel seen through glass has up to max_hit_points_per_pixel hit points), and the
   image is the same every run, the one chunk's up to rounding. */
CS_INLINE void final_gather_pixel(SceneRefs sr, SceneInfo sc, PhotonMapRefs gm, PhotonMapRefs im, CS_GLOBAL const HitPoint *points,
                                  CS_GLOBAL const uint32_t *point_count, CS_GLOBAL float4 *out, CS_GLOBAL float4 *partial,
                                  CS_GLOBAL uint64_t *ray_count, uint32_t item, uint32_t chunks, uint32_t sample, uint32_t seed,
                                  uint32_t gather_rays, uint32_t sampling, uint32_t mode, float min_dist, int search) {
    uint32_t stride = (uint32_t)sc.width * (uint32_t)sc.height;
    uint32_t id = item % stride, chunk = item / stride;
    uint32_t n = point_count[id];
    /* rays j0 .. j1 - 1 of every hit point (gather_rays <= 65536 and chunks <= 64: no overflow) */
    uint32_t j0 = chunk * gather_rays / chunks, j1 = (chunk + 1u) * gather_rays / chunks;
    /* the gather's own stream: independent of the eye pass's dimensions */
    RngStream rs = rng_branch(rng_stream(seed, id, sample), 0x6a7u);
    uint32_t rays = 0;
    float3 L = f3s(0.0f);
    for (uint32_t s = 0; s < n; ++s) {
        HitPoint h = points[s * stride + id];
#if COMPONENTS != COMPONENTS_ALL
        /* a hit point seen through a specular lobe belongs to the specular component whole */
        if (!COMPONENT_ON(COMPONENT_INDIRECT) && !hit_point_through_specular(h)) continue;
#endif
        L += hit_point_weight(h) * final_gather_radiance(sr, sc, gm, im, h, gather_rays, j0, j1, sampling, mode, min_dist,
                                                         rng_branch(rs, s + 1u), &rays, search);
    }
    if (chunks > 1u) partial[item] = f4(L, 0.0f);
    else if (n > 0u) pixel_add(out, id, L);
    if (rays > 0u) cs_atomic_add_u64(ray_count, (uint64_t)rays);
}

#define FINAL_GATHER_PARAMS SCENE_PARAMS, PHOTON_MAP_PARAMS(g), PHOTON_MAP_PARAMS(i), \
    CS_GLOBAL const HitPoint *points, CS_GLOBAL const uint32_t *point_count, \
    CS_GLOBAL float4 *out, CS_GLOBAL float4 *partial, CS_GLOBAL uint64_t *ray_count, uint32_t chunks, uint32_t sample, \
    uint32_t seed, uint32_t gather_rays, uint32_t sampling, uint32_t mode, float min_dist, STAGE_RANGE
/* The maps as the gather reads them: the global map (its search, importance histograms) and the
   precomputed irradiance (info.k = 0 when there is none). */
#define FINAL_GATHER_MAPS \
    PhotonMapRefs gm = PHOTON_MAP_REFS(g), im = PHOTON_MAP_REFS(i)

CS_KERNEL final_gather(FINAL_GATHER_PARAMS) {
    STAGE_ITEM(item);
    FINAL_GATHER_MAPS;
    final_gather_pixel(SCENE_REFS, *info, gm, im, points, point_count, out, partial, ray_count, item, chunks, sample, seed,
                       gather_rays, sampling, mode, min_dist, 0);
}

CS_KERNEL final_gather_search(FINAL_GATHER_PARAMS) {
    STAGE_ITEM(item);
    FINAL_GATHER_MAPS;
    KNN_HEAP_STORAGE(gm)
    final_gather_pixel(SCENE_REFS, *info, gm, im, points, point_count, out, partial, ray_count, item, chunks, sample, seed,
                       gather_rays, sampling, mode, min_dist, 1);
}

/* The chunks' shares of pixel id's gather (final_gather with chunks > 1) added to out[id], in
   chunk order. Items: pixels. */
CS_KERNEL final_gather_sum(CS_GLOBAL const float4 *partial, CS_GLOBAL float4 *out, uint32_t pixels, uint32_t chunks,
                           STAGE_RANGE) {
    STAGE_ITEM(id);
    float3 L = f3s(0.0f);
    for (uint32_t c = 0; c < chunks; ++c) L += f3(partial[c * pixels + id]);
    pixel_add(out, id, L);
}

/* What a gather ray of the debug view met first. */
#define GATHER_SEEN_NOTHING 0.0f
#define GATHER_SEEN_EMITTER 1.0f
#define GATHER_SEEN_DIFFUSE 2.0f
#define GATHER_SEEN_SPECULAR 3.0f

/* pm_accurate's and fg1's gather view: the gather rays of pixel `pixel`'s first hit point in
   sample `sample`, drawn as final_gather drew them (the same stream and directions). seg[2j]:
   ray j's origin (w 1: the ray exists), seg[2j + 1]: where it first hit (or a scene's length
   away), w: GATHER_SEEN_*. Items: 1. */
CS_KERNEL gather_debug_rays(SCENE_PARAMS, PHOTON_MAP_PARAMS(g), CS_GLOBAL const HitPoint *points,
                            CS_GLOBAL const uint32_t *point_count, CS_GLOBAL float4 *seg, uint32_t pixel, uint32_t sample,
                            uint32_t seed, uint32_t gather_rays, uint32_t sampling, STAGE_RANGE) {
    STAGE_ITEM(id);
    if (id != 0u) return;
    SceneInfo sc = *info;
    SceneRefs sr = SCENE_REFS;
    for (uint32_t j = 0; j < gather_rays; ++j) seg[2u * j] = f4(f3s(0.0f), 0.0f);
    if (point_count[pixel] == 0u) return;
    PhotonMapRefs gm = PHOTON_MAP_REFS(g);
    KNN_HEAP_STORAGE(gm)
    HitPoint h = points[pixel];
    RngStream rs = rng_branch(rng_branch(rng_stream(seed, pixel, sample), 0x6a7u), 1u);
    float3 n = hit_point_normal(h);
    int importance = sampling == GATHER_IMPORTANCE || sampling == GATHER_IMPORTANCE_WEIGHTED;
    float cell_w[GI_CELLS];
    float total = importance ? gather_histogram(gm, h, sampling == GATHER_IMPORTANCE_WEIGHTED, cell_w) : 0.0f;
    float3 lo = f3(sc.bounds_min), hi = f3(sc.bounds_max);
    float far = length(hi - lo);
    for (uint32_t j = 0; j < gather_rays; ++j) {
        float3 wi;
        float ratio;
        if (!gather_direction(h, n, j, gather_rays, sampling, cell_w, total, rs, &wi, &ratio)) continue;
        Ray r = hit_point_ray(h, wi);
        Hit hit;
        float3 end = r.o + wi * far;
        float seen = GATHER_SEEN_NOTHING;
        /* the first vertex's draws at masks as the render's gather ray takes them */
        if (scene_closest_hit(sr, r, &hit, gather_mask_key(gather_ray_stream(rs, j), 0))) {
            Surface s = scene_hit_surface(sr, r, hit);
            Shape shp = sr.shapes[s.shape];
            Scattering scat = material_scatter(surface_shade(sr, &s, -wi), s, -wi, 1);
            end = s.p;
            seen = shp.light_first >= 0 ? GATHER_SEEN_EMITTER
                 : !f3_is_black(scat.diffuse) ? GATHER_SEEN_DIFFUSE : GATHER_SEEN_SPECULAR;
        }
        seg[2u * j] = f4(r.o, 1.0f);
        seg[2u * j + 1u] = f4(end, seen);
    }
}

#endif
