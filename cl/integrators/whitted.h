/* whitted.h - Whitted-style ray tracing: emission seen directly or through specular chains,
   every specular lobe followed (reflection and refraction both), depth-first through an
   explicit stack, and at each diffuse part what the caller asks for (bits of diffuse_mode):
     DIFFUSE_DIRECT      direct light by light sampling (whitted; pm_direct)
     DIFFUSE_HIT_POINTS  the hit point stored for a later stage (pm: the photon map's estimate,
                         direct light included; pm_direct: with DIFFUSE_DIRECT, indirect only)
     DIFFUSE_EMISSION_BY_PHOTONS  no emission where a hit point is stored on an emitter (ppm's
                         light vertices estimate it)
     DIFFUSE_SAMPLE_ROUGH  rough surfaces' lobes about a sampled microfacet normal (sppm: a new
                         one every pass), not their smooth counterparts' 
   The mode is a constant at each call site, so each entry point compiles only its own branch.
   With -DCOMPONENTS (components.h) what the camera ray's own hit adds is kept apart from what is
   seen through specular lobes (depth > 1): each is added only when its component is asked for,
   and a hit point reached through a specular lobe is marked (hit_point_store's `through`). */
#ifndef CS_WHITTED_H
#define CS_WHITTED_H

#include "../textures.h"
#include "components.h"
#include "direct.h"
#include "../bvh.h"
#include "../materials.h"
#include "../photon/hit_point.h"
#include "../ray.h"
#include "../rng.h"
#include "../scene_refs.h"
#include "../types.h"

#define WHITTED_MAX_DEPTH 24
/* Depth-first, each level pushes at most two branches: max_depth + 2 entries always suffice. An
   integrator that knows its max_depth may compile a smaller stack (-DWHITTED_STACK=N); a deeper
   branch than the stack holds is dropped. */
#ifndef WHITTED_STACK
#define WHITTED_STACK (WHITTED_MAX_DEPTH + 2)
#endif

typedef struct {
    Ray ray;
    float3 throughput;
    int depth;      /* path vertices so far, the camera's excluded: a camera ray's hit is 1 */
    uint32_t key;   /* which branch of the specular tree: selects an independent rng stream */
} WhittedEntry;

/* DIFFUSE_DIRECT and DIFFUSE_HIT_POINTS: photon/hit_point.h */

CS_INLINE float3 specular_tree_radiance(SceneRefs sr, SceneInfo info, Ray camera, RngStream rs, uint32_t *rays,
                                        int diffuse_mode, HitPointSink *sink) {
    int max_depth = info.max_depth < 0 ? WHITTED_MAX_DEPTH : i_min(info.max_depth, WHITTED_MAX_DEPTH);
    WhittedEntry stack[WHITTED_STACK];
    int top = 0;
    stack[top].ray = camera;
    stack[top].throughput = f3s(1.0f);
    stack[top].depth = 1;
    stack[top].key = 0u;
    ++top;
    float3 L = f3s(0.0f);
    while (top > 0) {
        WhittedEntry e = stack[--top];
        Hit h;
        ++*rays;
        RngStream brs = e.key == 0u ? rs : rng_branch(rs, e.key);
        if (!scene_closest_hit(sr, e.ray, &h, rng_bounce_key(brs, e.depth, DIM_MASK))) {
#if CS_FEATURE_ENV_LIGHT
            if (COMPONENT_ON(e.depth == 1 ? COMPONENT_DIRECT : COMPONENT_SPECULAR)) L += e.throughput * environment_radiance(sr, info, e.ray.d);
#endif
            continue;
        }
        Surface s = scene_hit_surface(sr, e.ray, h);
        Shape sh = sr.shapes[s.shape];
        float3 wo = -e.ray.d;
        /* the class of what this vertex adds by itself (emission, direct light) */
        uint32_t own = e.depth == 1 ? COMPONENT_DIRECT : COMPONENT_SPECULAR;
        (void)own;
        int emits = 0;
#if CS_FEATURE_AREA_LIGHT
        emits = sh.light_first >= 0 && dot(wo, s.ng) > 0.0f && COMPONENT_ON(own);
#endif
        if (e.depth >= max_depth) {
            if (emits) L += e.throughput * surface_emission(sr, sh, s);
            continue;
        }
        Material m = surface_shade(sr, &s, wo);
        /* DIFFUSE_SAMPLE_ROUGH (sppm's eye pass): a rough surface's lobes about a visible normal
           drawn for this branch; otherwise its smooth counterpart's */
        Scattering sc = (diffuse_mode & DIFFUSE_SAMPLE_ROUGH)
                            ? material_scatter_sampled(m, s, wo, 1, rng_bounce(brs, 0, DIM_MICROFACET_U),
                                                       rng_bounce(brs, 0, DIM_MICROFACET_V))
                            : material_scatter(m, s, wo, 1);
        if (emits && !((diffuse_mode & DIFFUSE_EMISSION_BY_PHOTONS) && !f3_is_black(sc.diffuse)))
            L += e.throughput * surface_emission(sr, sh, s);
        if (!f3_is_black(sc.diffuse)) {
            if ((diffuse_mode & DIFFUSE_DIRECT) && COMPONENT_ON(own)) {
                float3 E = direct_irradiance(sr, info, s, sc.n, brs, e.depth - 1, rays, sc.coat_eta);
                L += e.throughput * sc.diffuse * E * CS_INV_PI;
            }
            if ((diffuse_mode & DIFFUSE_HIT_POINTS) &&
                COMPONENT_ON(e.depth == 1 ? COMPONENT_CAUSTIC | COMPONENT_INDIRECT : COMPONENT_SPECULAR))
                hit_point_store(sink, s, sc.n, e.throughput, sc.diffuse, e.depth > 1, sc.coat_eta);
        }
        if (!COMPONENT_ON(COMPONENT_SPECULAR) && e.depth == 1) continue; /* nothing through the lobes is wanted */
        for (int i = sc.count - 1; i >= 0; --i) {
            float3 t = e.throughput * sc.lobe[i].weight * normal_map_light_term(s, sc.lobe[i].dir);
            if (f3_is_black(t) || top >= WHITTED_STACK) continue;
            stack[top].ray = spawn_ray(s, sc.lobe[i].dir);
            stack[top].throughput = t;
            stack[top].depth = e.depth + 1;
            stack[top].key = e.key * 2u + (uint32_t)i + 1u;
            ++top;
        }
    }
    return L;
}

CS_INLINE float3 whitted_radiance(SceneRefs sr, SceneInfo info, Ray camera, RngStream rs, uint32_t *rays) {
    HitPointSink none;
    none.points = 0;
    return specular_tree_radiance(sr, info, camera, rs, rays, DIFFUSE_DIRECT, &none);
}

#endif
