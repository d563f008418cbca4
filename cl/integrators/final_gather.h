/* final_gather.h - indirect light at an eye hit point by final gathering (Jensen's accurate photon
   mapping): gather_rays cosine-distributed rays from the hit point; each that meets an emitter or
   leaves the scene adds nothing (direct light is sampled at the hit point itself); one that meets
   a specular or rough surface follows the chain (the diffuse part or one lobe, chosen by their
   albedos at each vertex; a rough lobe about a sampled visible normal) to a diffuse part, where
     GATHER_MAP     the global photon map's radiance estimate is read (pm_accurate; from the
                    precomputed irradiance map when there is one: irradiance.h), or, when the
                    ray's first segment is shorter than min_dist (the corner fix), the direct light
                    there by light sampling;
     GATHER_DIRECT  the direct light there by light sampling (fg1: a one-bounce path tracer).
   With cosine sampling f cos / pdf = albedo, so the indirect radiance is albedo x the mean of what
   the rays bring back. Directions: random; stratified (cell centres of a near-square grid, moved
   by one random toroidal shift per gather); linear (the same cell centres every time: the
   thesis's fixed pattern, biased, for comparison only). */
#ifndef CS_FINAL_GATHER_H
#define CS_FINAL_GATHER_H

#include "../textures.h"
#include "direct.h"
#include "gather_sampling.h"
#include "../bvh.h"
#include "../materials.h"
#include "../photon/hit_point.h"
#include "../photon/irradiance.h"
#include "../photon/knn.h"
#include "../ray.h"
#include "../rng.h"
#include "../scene_refs.h"
#include "../surface.h"
#include "../types.h"

#define GATHER_MAP 0u
#define GATHER_DIRECT 1u

/* GATHER_RANDOM, GATHER_STRATIFIED, GATHER_LINEAR and gather_sample: gather_sampling.h */

/* specular vertices a gather ray follows at most before it gives up */
#define GATHER_MAX_SPECULAR 8

/* The key of gather ray vertex v's draws at masked surfaces (masks.h), from the ray's stream. */
CS_INLINE uint32_t gather_mask_key(RngStream gather_stream, int v) {
    return rng_key(rng_branch(gather_stream, 0x3a5c0u + (uint32_t)v), DIM_MASK);
}
/* The stream of gather ray j of a hit point whose stream is rs. */
CS_INLINE RngStream gather_ray_stream(RngStream rs, uint32_t j) { return rng_branch(rs, 0x10000u + j); }

/* What one gather ray brings back (radiance towards the hit point). */
CS_INLINE float3 gather_ray_radiance(SceneRefs sr, SceneInfo info, PhotonMapRefs gmap, PhotonMapRefs imap, Ray ray,
                                     uint32_t mode, float min_dist, RngStream rs, uint32_t *rays, int search) {
    float3 beta = f3s(1.0f);
    for (int v = 0; v <= GATHER_MAX_SPECULAR; ++v) {
        Hit h;
        ++*rays;
        if (!scene_closest_hit(sr, ray, &h, gather_mask_key(rs, v))) return f3s(0.0f);
        Surface s = scene_hit_surface(sr, ray, h);
        float3 wo = -ray.d;
        Material m = surface_shade(sr, &s, wo);
        /* a rough surface's lobes about a visible normal drawn for this vertex */
        Scattering sc = material_scatter_sampled(m, s, wo, 1, rng_bounce(rs, v, DIM_MICROFACET_U), rng_bounce(rs, v, DIM_MICROFACET_V));
        /* the diffuse part or one lobe, in proportion to their albedos (a plastic has both) */
        float prob;
        int lobe = sc.count == 0 ? -1 : choose_lobe(sc, rng_bounce(rs, v, DIM_BSDF_LOBE), &prob);
        if (sc.count == 0) prob = 1.0f;
        if (lobe == -1) {
            if (f3_is_black(sc.diffuse)) return f3s(0.0f);
            beta *= 1.0f / prob;
            if (mode == GATHER_MAP && !(v == 0 && h.t < min_dist)) {
                if (imap.info.k != 0u) { /* the precomputed irradiance (irradiance.h) */
                    int outgoing = (gmap.info.flags & MAP_FLUX_OUTGOING) != 0u;
                    /* an outgoing flux holds the coat's share from the photons' side, not from wo's */
                    float coat = outgoing ? coat_transmittance(sr, sc.coat, sc.n, wo) : 1.0f;
                    return beta * precomputed_radiance(imap, s.p, sc.n, sc.diffuse, outgoing) * coat;
                }
                if (!search) return f3s(0.0f); /* not compiled: the host runs final_gather_search */
                uint32_t found;
                return beta * photon_radiance(gmap, s.p, sc.n, sc.diffuse, &found);
            }
            RngStream ds = rng_branch(rs, 0x9e37u + (uint32_t)v);
            return beta * sc.diffuse * direct_irradiance(sr, info, s, sc.n, ds, 1, rays, sc.coat) * CS_INV_PI;
        }
        if (lobe < 0 || !(prob > 0.0f)) return f3s(0.0f);
        beta *= sc.lobe[lobe].weight * (normal_map_light_term(s, sc.lobe[lobe].dir) / prob);
        ray = spawn_ray(s, sc.lobe[lobe].dir);
    }
    return f3s(0.0f);
}

/* Candidate i's weight in the importance histogram (its flux, with weighted times 1 - d / r) and
   its cell; -1 for a photon from below the surface, which the histogram leaves out. */
CS_INLINE float gather_photon_weight(PhotonMapRefs gmap, Knn *q, uint32_t i, float3 t, float3 b, float3 n, int weighted, float r2,
                                     int *cell) {
    uint4 rec = gmap.photon_pos[KNN_IDX(q, i)];
    float3 d = unpack_direction(rec.w & 0xffffu);
    float3 l = MAKE_FLOAT3(dot(d, t), dot(d, b), dot(d, n));
    if (l.z <= 0.0f) return -1.0f; /* from below the surface: not in the histogram */
    *cell = gather_cell_of_local(l);
    float w = f3_luminance(unpack_rgb9e5(gmap.photon_flux[KNN_IDX(q, i)]));
    if (weighted && r2 > 0.0f) w *= f_max(0.0f, 1.0f - sqrt(KNN_D2(q, i) / r2));
    return w;
}
/* The importance histogram of hit point hp: the global map's k nearest photons' incoming
   directions, by weight, in the cells of gather_sampling.h. The candidates come in the order the
   heap holds them, which follows the photons' order within a grid cell (atomics decide it), so
   the weights are summed as whole numbers: each scaled so that all of them together stay under
   2^24 and rounded down, every partial sum of floats is exact and the histogram the same in any
   order (up to photons at exactly the k-th distance, which the search takes first come). That
   takes two passes over the candidates, the first for the largest weight; a histogram is built
   once a hit point, not once a gather ray. */
CS_INLINE float gather_histogram(PhotonMapRefs gmap, HitPoint hp, int weighted, float *cell_w) {
    for (int c = 0; c < GI_CELLS; ++c) cell_w[c] = 0.0f;
    float3 n = hit_point_normal(hp);
    Knn q;
    knn_init(&q, gmap, gmap.info.k, (gmap.info.flags & MAP_HEAP) != 0u, gmap.info.max_radius2);
    q.keep_idx = 1; /* the photons themselves are wanted, whatever the estimate does */
    knn_traverse(gmap, &q, hit_point_position(hp), n);
    float r2 = q.n == q.k ? knn_bound(&q) : gmap.info.max_radius2;
    float3 t, b;
    make_basis(n, &t, &b);
    float w_max = 0.0f;
    uint32_t counted = 0u;
    int cell;
    for (uint32_t i = 0; i < q.n; ++i) {
        float w = gather_photon_weight(gmap, &q, i, t, b, n, weighted, r2, &cell);
        if (w < 0.0f) continue;
        w_max = f_max(w_max, w);
        ++counted;
    }
    if (!(w_max > 0.0f)) return 0.0f;
    /* the terms' sum under 2^24; the margin covers the rounding of scale and of w * scale */
    float scale = 16777216.0f / (w_max * (float)counted) * 0.99999f;
    float total = 0.0f;
    for (uint32_t i = 0; i < q.n; ++i) {
        float w = gather_photon_weight(gmap, &q, i, t, b, n, weighted, r2, &cell);
        if (w < 0.0f) continue;
        float units = floor(w * scale);
        cell_w[cell] += units;
        total += units;
    }
    return total;
}

/* Gather ray j of hit point hp (normal n): its direction in the world, and its pdf over the
   cosine pdf's (f cos / pdf = albedo / ratio). 0 when the direction falls below the geometric
   surface (it adds nothing). */
CS_INLINE int gather_direction(HitPoint hp, float3 n, uint32_t j, uint32_t gather_rays, uint32_t sampling,
                               const float *cell_w, float total, RngStream rs, float3 *wi, float *ratio) {
    float3 lv;
    *ratio = 1.0f;
    if (sampling == GATHER_IMPORTANCE || sampling == GATHER_IMPORTANCE_WEIGHTED) {
        RngStream us = rng_branch(rs, 0x20000u + j);
        float a, b;
        gather_importance_sample(cell_w, total, rng_uniform(us, 0u), rng_uniform(us, 1u), rng_uniform(us, 2u),
                                 rng_uniform(us, 3u), &a, &b, ratio);
        lv = gather_square_to_local(a, b);
    } else {
        float u1, u2;
        gather_sample(j, gather_rays, sampling, rs, &u1, &u2);
        lv = sample_cosine_hemisphere(u1, u2);
    }
    *wi = to_world_frame(lv, n);
    float3 ng = f3(hp.ng_err);
    float side = dot(n, ng) >= 0.0f ? 1.0f : -1.0f;
    return side * dot(ng, *wi) > 0.0f && lv.z > 0.0f;
}

/* The share of rays j0 <= j < j1 of hit point hp's gather_rays in its indirect radiance (the
   albedo applied): the whole of it for 0 .. gather_rays. */
CS_INLINE float3 final_gather_radiance(SceneRefs sr, SceneInfo info, PhotonMapRefs gmap, PhotonMapRefs imap, HitPoint hp,
                                       uint32_t gather_rays, uint32_t j0, uint32_t j1,
                                       uint32_t sampling, uint32_t mode, float min_dist, RngStream rs, uint32_t *rays,
                                       int search) {
    float3 n = hit_point_normal(hp);
    float coat = hit_point_coat(hp);
    float3 sum = f3s(0.0f);
    /* importance sampling reads the k nearest photons: only where the kernel searches */
    int importance = search && (sampling == GATHER_IMPORTANCE || sampling == GATHER_IMPORTANCE_WEIGHTED);
    float cell_w[GI_CELLS];
    float total = importance ? gather_histogram(gmap, hp, sampling == GATHER_IMPORTANCE_WEIGHTED, cell_w) : 0.0f;
    uint32_t pattern = importance || sampling < GATHER_IMPORTANCE ? sampling : GATHER_RANDOM;
    for (uint32_t j = j0; j < j1; ++j) {
        float3 wi;
        float ratio;
        if (!gather_direction(hp, n, j, gather_rays, pattern, cell_w, total, rs, &wi, &ratio)) continue;
        RngStream gs = gather_ray_stream(rs, j);
        sum += gather_ray_radiance(sr, info, gmap, imap, hit_point_ray(hp, wi), mode, min_dist, gs, rays, search) *
               (coat_transmittance(sr, coat, n, wi) / ratio);
    }
    return hit_point_albedo(hp) * sum * (1.0f / (float)(gather_rays > 0u ? gather_rays : 1u));
}

#endif
