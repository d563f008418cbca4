/* trace.h - photon tracing, one thread per photon path: emission from the lights (area, point,
   spot, directional) and the constant environment, Russian roulette over diffuse reflection,
   specular reflection, specular transmission and absorption on the material's average
   reflectances, and storage at surfaces with a diffuse part. Photons go to an unordered array
   (an atomic slot each, bounded by the capacity; overflow is counted, never written); the grid
   build sorts them by cell, and lookups do not depend on the order within a cell. */
#ifndef CS_PHOTON_TRACE_H
#define CS_PHOTON_TRACE_H

#include "photon.h"
#include "photon_types.h"
#include "../envmap.h"
#include "../lights.h"
#include "../materials.h"
#include "../math.h"
#include "../rng.h"
#include "../sampling.h"
#include "../scene_refs.h"
#include "../util/atomics.h"

/* photon dimensions of the rng: emission first, then the bounce blocks of rng.h */
#define DIM_EMIT_POS_U 0u
#define DIM_EMIT_POS_V 1u
#define DIM_EMIT_DIR_U 2u
#define DIM_EMIT_DIR_V 3u

/* The emitter of photon path `path`: the last whose first path is <= path. */
CS_INLINE uint32_t find_emitter(CS_GLOBAL const PhotonEmitter *em, uint32_t n, uint32_t path) {
    uint32_t lo = 0u, hi = n - 1u;
    while (lo < hi) {
        uint32_t mid = (lo + hi + 1u) >> 1;
        if (em[mid].first <= path) lo = mid; else hi = mid - 1u;
    }
    return lo;
}

/* The fixed stratified pattern of "linear deterministic" sampling: the j-th of n points of a
   ceil(sqrt(n))^2 lattice, at cell centres. Biased on purpose (the thesis compares it). */
CS_INLINE void lattice_point(uint32_t j, uint32_t n, float *u, float *v) {
    uint32_t s = (uint32_t)ceil(sqrt((float)(n > 0u ? n : 1u)));
    if (s == 0u) s = 1u;
    *u = ((float)(j % s) + 0.5f) / (float)s;
    *v = ((float)((j / s) % s) + 0.5f) / (float)s;
}

/* A point uniform on the disk of radius r about c perpendicular to unit d. */
CS_INLINE float3 disk_point(float3 c, float3 d, float r, float u1, float u2) {
    float x, y;
    sample_concentric_disk(u1, u2, &x, &y);
    float3 t, b;
    make_basis(d, &t, &b);
    return c + t * (x * r) + b * (y * r);
}

#define DIM_EMIT_TARGET 4u

/* The projection map (Jensen): directions from p aimed at the target spheres, a cone each, the
   cone chosen in proportion to its solid angle and the direction uniform in it, so that the
   direction's pdf is (cones containing it) / (their total solid angle). Returns 0 (the caller
   emits as usual) when p lies inside a target or there is none. *pdf: the solid-angle pdf of d. */
CS_INLINE int projection_direction(PhotonTraceParams tp, float3 p, float u, float du, float dv, float3 *d, float *pdf) {
    float total = 0.0f;
    for (uint32_t i = 0; i < tp.num_targets; ++i) {
        float4 t = tp.targets[i];
        float3 v = f3(t) - p;
        float dist2 = dot(v, v);
        if (dist2 <= t.w * t.w) return 0;
        total += 2.0f * CS_PI * (1.0f - safe_sqrt(1.0f - t.w * t.w / dist2));
    }
    if (!(total > 0.0f)) return 0;
    float pick = u * total, acc = 0.0f;
    for (uint32_t i = 0; i < tp.num_targets; ++i) {
        float4 t = tp.targets[i];
        float3 v = f3(t) - p;
        float dist2 = dot(v, v);
        float cos_max = safe_sqrt(1.0f - t.w * t.w / dist2);
        acc += 2.0f * CS_PI * (1.0f - cos_max);
        if (pick < acc || i + 1u == tp.num_targets) {
            float cos_t = 1.0f - du * (1.0f - cos_max);
            float sin_t = safe_sqrt(1.0f - cos_t * cos_t);
            float phi = 2.0f * CS_PI * dv;
            *d = to_world_frame(MAKE_FLOAT3(sin_t * cos(phi), sin_t * sin(phi), cos_t), v * (1.0f / sqrt(dist2)));
            break;
        }
    }
    uint32_t inside = 0u;
    for (uint32_t i = 0; i < tp.num_targets; ++i) {
        float4 t = tp.targets[i];
        float3 v = f3(t) - p;
        float dist2 = dot(v, v);
        if (dot(*d, v) >= sqrt(dist2) * safe_sqrt(1.0f - t.w * t.w / dist2)) ++inside;
    }
    *pdf = (float)(inside > 0u ? inside : 1u) / total;
    return 1;
}

/* Emits photon path `path`: its first ray and flux. Returns 0 when the emitter emits nothing.
   *on_surface gets 1 for an area light, and *origin its surface point (the light tracer connects
   it to the camera: area lights are seen, point lights are not). */
CS_INLINE int emit_photon_vertex(SceneRefs sr, PhotonTraceParams tp, CS_GLOBAL const PhotonEmitter *emitters,
                                 uint32_t path, RngStream rs, Ray *ray, float3 *flux, Surface *origin, int *on_surface) {
    *on_surface = 0;
    uint32_t e = find_emitter(emitters, tp.num_emitters, path);
    PhotonEmitter em = emitters[e];
    uint32_t next = e + 1u < tp.num_emitters ? emitters[e + 1u].first : tp.num_paths;
    float du = rng_uniform(rs, DIM_EMIT_DIR_U), dv = rng_uniform(rs, DIM_EMIT_DIR_V);
    if (tp.flags & TRACE_LINEAR_SAMPLING) lattice_point(path - em.first, next - em.first, &du, &dv);
    float pu = rng_uniform(rs, DIM_EMIT_POS_U), pv = rng_uniform(rs, DIM_EMIT_POS_V);
    *flux = f3(em.flux);
    float3 c = f3(tp.scene_centre);
    float R = tp.scene_centre.w;
    if (em.light < 0) {
#if CS_FEATURE_ENV_LIGHT
        /* the environment: a direction uniform on the sphere (a constant) or by the map's tables
           (its photon's flux: the host's pi R^2 / paths times radiance over density), from a
           disk covering the scene */
        float3 d = -sample_uniform_sphere(du, dv);
#if CS_FEATURE_ENVMAP
        if (sr.info->env_texture >= 0) {
            float3 wi, radiance;
            float pdf;
            if (!envmap_sample(sr, *sr.info, du, dv, &wi, &pdf, &radiance)) return 0;
            d = -wi;
            *flux = *flux * radiance * (1.0f / pdf);
        }
#endif
        float3 o = disk_point(c - d * R, d, R, pu, pv);
        *ray = make_ray(o, d, 0.0f, CS_INF);
        return 1;
#else
        return 0;
#endif
    }
    Light l = sr.lights[em.light];
#if CS_FEATURE_AREA_LIGHT
    if (l.type == LIGHT_AREA) {
        Prim pr = sr.prims[l.prim];
        Shape sh = sr.shapes[cs_as_int(pr.a.w)];
        float3 p, err, n;
        float area, hu, hv;
#if CS_FEATURE_TEXTURES
        /* a textured light: a point by its grid, and the photon's flux = the radiance there over
           the point's density per unit of sample space (the host's flux is pi area / paths) */
        float density = l.grid_offset >= 0 ? light_grid_sample(sr.light_cdf + l.grid_offset, l.grid_n, &pu, &pv) : 1.0f;
#endif
        sample_prim_area(pr, sh.flags, pu, pv, &p, &err, &n, &area, &hu, &hv);
#if CS_FEATURE_TEXTURES
        if (sh.radiance_texture >= 0) {
            if (!(density > 0.0f)) return 0;
            *flux = *flux * light_point_radiance(sr, l, sh, p, hu, hv) * (1.0f / density);
        }
#else
        (void)hu; (void)hv;
#endif
        float3 d = to_world_frame(sample_cosine_hemisphere(du, dv), n);
        float pdf;
        if ((tp.flags & TRACE_PROJECTION) && projection_direction(tp, p, rng_uniform(rs, DIM_EMIT_TARGET), du, dv, &d, &pdf)) {
            /* the cosine-weighted emission's pdf (cos / pi) over the projection's */
            float c = dot(d, n);
            if (!(c > 0.0f)) return 0;
            *flux = *flux * (c * CS_INV_PI / pdf);
        }
        *ray = make_ray(offset_ray_origin(p, err, n, d), d, 0.0f, CS_INF);
        origin->p = p; origin->err = err; origin->ng = n; origin->ns = n;
        origin->shape = cs_as_int(pr.a.w); origin->prim_id = cs_as_int(pr.c.w);
        origin->u = 0.0f; origin->v = 0.0f;
        surface_unmapped(origin);
        *on_surface = 1;
        return 1;
    }
#endif
#if CS_FEATURE_DELTA_LIGHT
    if (l.type == LIGHT_DIRECTIONAL) {
        float3 d = f3(l.axis);
        *ray = make_ray(disk_point(c - d * R, d, R, pu, pv), d, 0.0f, CS_INF);
        return 1;
    }
    if (l.type == LIGHT_POINT) {
        float3 d = sample_uniform_sphere(du, dv);
        float pdf;
        if ((tp.flags & TRACE_PROJECTION) &&
            projection_direction(tp, f3(l.position), rng_uniform(rs, DIM_EMIT_TARGET), du, dv, &d, &pdf))
            *flux = *flux * (1.0f / (4.0f * CS_PI * pdf));
        *ray = make_ray(f3(l.position), d, 0.0f, CS_INF);
        return 1;
    }
    if (l.type == LIGHT_SPOT) {
        /* uniform in the cone; the emitter's flux assumes no fall-off, which scales it here */
        float cos_max = l.params.x;
        float cos_t = 1.0f - du * (1.0f - cos_max);
        float sin_t = safe_sqrt(1.0f - cos_t * cos_t);
        float phi = 2.0f * CS_PI * dv;
        float3 d = to_world_frame(MAKE_FLOAT3(sin_t * cos(phi), sin_t * sin(phi), cos_t), f3(l.axis));
        float pdf;
        if ((tp.flags & TRACE_PROJECTION) &&
            projection_direction(tp, f3(l.position), rng_uniform(rs, DIM_EMIT_TARGET), du, dv, &d, &pdf)) {
            /* the uniform cone's pdf over the projection's; nothing outside the cone */
            cos_t = dot(d, f3(l.axis));
            if (!(cos_t >= cos_max)) return 0;
            *flux = *flux * (1.0f / (2.0f * CS_PI * (1.0f - cos_max) * pdf));
        }
        float theta = acos(f_min(cos_t, 1.0f));
        float cutoff = l.params.y, beam = l.params.z;
        float falloff = theta > beam ? (cutoff - theta) / (cutoff - beam) : 1.0f;
        *flux = *flux * f_max(falloff, 0.0f);
        *ray = make_ray(f3(l.position), d, 0.0f, CS_INF);
        return 1;
    }
#endif
    return 0;
}

CS_INLINE int emit_photon(SceneRefs sr, PhotonTraceParams tp, CS_GLOBAL const PhotonEmitter *emitters, uint32_t path,
                          RngStream rs, Ray *ray, float3 *flux) {
    Surface origin;
    int on_surface;
    return emit_photon_vertex(sr, tp, emitters, path, rs, ray, flux, &origin, &on_surface);
}

CS_INLINE float f3_average(float3 v) { return (v.x + v.y + v.z) * (1.0f / 3.0f); }

/* Writes one photon, or counts it as overflow. points: xyz, and in w the surface's shading
   normal on the photon's side, packed like a direction (the precomputed irradiance reads it:
   irradiance.h). */
CS_INLINE void store_photon(CS_GLOBAL float4 *points, CS_GLOBAL uint2 *payload, CS_GLOBAL uint32_t *counters,
                            uint32_t capacity, float3 p, float3 flux, float3 wi, uint32_t flags, float3 n) {
    uint32_t slot = atomic_inc_u32(counters);
    if (slot >= capacity) {
        atomic_inc_u32(counters + 1);
        return;
    }
    points[slot] = MAKE_FLOAT4(p.x, p.y, p.z, cs_as_float(pack_direction(n)));
    uint2 pl;
    pl.x = pack_rgb9e5(flux);
    pl.y = pack_direction(wi) | flags;
    payload[slot] = pl;
}

/* Russian roulette at a photon's hit on the average reflectances: diffuse reflection (choice -1),
   specular lobe 0 or 1, or absorption (2), with their probabilities; their sum at most `most`.
   A sampled lobe's weight (a rough lobe's, principled's rest) is a random variable that can
   reach 1 and more, where nothing is absorbed: storing only absorbed photons (TRACE_STORE_ABSORBED,
   flux / P(absorbed)) is unbiased only if P(absorbed) > 0 at every sample, so it passes a most
   below 1 (PHOTON_ABSORBED_MOST_SURVIVAL). */
typedef struct {
    int choice;
    float pd, p0, p1, total;
} Roulette;

#define PHOTON_ABSORBED_MOST_SURVIVAL 0.95f

CS_INLINE Roulette photon_roulette(Scattering sc, float u, float most) {
    Roulette r;
    r.pd = f3_average(sc.diffuse);
    r.p0 = sc.count > 0 ? f3_average(sc.lobe[0].weight) : 0.0f;
    r.p1 = sc.count > 1 ? f3_average(sc.lobe[1].weight) : 0.0f;
    r.total = r.pd + r.p0 + r.p1;
    if (r.total > most) { /* (x / total) * most: with most 1, exactly the division */
        r.pd = r.pd / r.total * most; r.p0 = r.p0 / r.total * most; r.p1 = r.p1 / r.total * most; r.total = most;
    }
    r.choice = u < r.pd ? -1 : (u < r.pd + r.p0 ? 0 : (u < r.total ? 1 : 2));
    return r;
}

/* Follows the roulette's choice: the next ray and the flux rescaled by reflectance / probability
   per channel (so the estimate stays unbiased), with Veach's adjoint correction for shading
   normals. Returns 0 when the path ends. lattice: use the fixed pattern (j of n) for a diffuse
   bounce. */
CS_INLINE int photon_continue(SceneRefs sr, Scattering sc, Surface s, float3 wo, Roulette rr, RngStream rs, uint32_t depth, int lattice,
                              uint32_t j, uint32_t n, float3 *flux, Ray *ray, int *specular_only) {
    if (rr.choice == 2) return 0;
    float3 wi;
    if (rr.choice == -1) {
        float bu = rng_bounce(rs, (int)depth, DIM_BSDF_U), bv = rng_bounce(rs, (int)depth, DIM_BSDF_V);
        if (lattice) lattice_point(j, n, &bu, &bv);
        float3 lv = sample_cosine_hemisphere(bu, bv);
        wi = to_world_frame(lv, sc.n);
        float side = dot(sc.n, s.ng) >= 0.0f ? 1.0f : -1.0f;
        if (side * dot(s.ng, wi) <= 0.0f || lv.z <= 0.0f) return 0;
        *flux = *flux * sc.diffuse * (coat_transmittance(sr, sc.coat, sc.n, wi) / rr.pd);
        *specular_only = 0;
    } else {
        wi = sc.lobe[rr.choice].dir;
        *flux = *flux * sc.lobe[rr.choice].weight * (1.0f / (rr.choice == 0 ? rr.p0 : rr.p1));
    }
    *flux = *flux * shading_adjoint(s, wo, wi);
    if (!f3_is_finite(*flux) || f3_is_black(*flux)) return 0;
    *ray = spawn_ray(s, wi);
    return 1;
}

#endif
