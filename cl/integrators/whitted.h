/* whitted.h - Whitted-style ray tracing: emission seen directly or through specular chains,
   every specular lobe followed (reflection and refraction both; at a sampled rough surface one
   lobe, chosen by weight), depth-first through an
   explicit stack, and at each diffuse part what the caller asks for (bits of diffuse_mode):
     DIFFUSE_DIRECT      direct light by light sampling (whitted; pm_direct)
     DIFFUSE_HIT_POINTS  the hit point stored for a later stage (pm: the photon map's estimate,
                         direct light included; pm_direct: with DIFFUSE_DIRECT, indirect only)
     DIFFUSE_EMISSION_BY_PHOTONS  no emission where a hit point is stored on an emitter (ppm's
                         light vertices estimate it)
     DIFFUSE_SAMPLE_ROUGH  rough surfaces' lobes about a sampled microfacet normal (every
                         photon mapper: a new one every eye sample), not their smooth
                         counterparts' (whitted, by design); the lights are then sampled at the
                         rough lobes too (rough_direct_light), and the light a lobe's ray finds is
                         weighed against that by the power heuristic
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
#if CS_FEATURE_ROUGH
    float lobe_pdf; /* the density of the ray's direction among its rough lobe's samples, where the
                       lights were sampled there too; 0 for a camera ray or a smooth lobe */
#endif
} WhittedEntry;
/* (a field only where rough materials are compiled in: the stack is every eye thread's largest
   private array) */
#if CS_FEATURE_ROUGH
#define WHITTED_LOBE_PDF(e) ((e).lobe_pdf)
#else
#define WHITTED_LOBE_PDF(e) 0.0f
#endif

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
#if CS_FEATURE_ROUGH
    stack[top].lobe_pdf = 0.0f;
#endif
    ++top;
    float3 L = f3s(0.0f);
    while (top > 0) {
        WhittedEntry e = stack[--top];
        Hit h;
        ++*rays;
        RngStream brs = e.key == 0u ? rs : rng_branch(rs, e.key);
        if (!scene_closest_hit(sr, e.ray, &h, rng_bounce_key(brs, e.depth, DIM_MASK))) {
#if CS_FEATURE_ENV_LIGHT
            if (COMPONENT_ON(e.depth == 1 ? COMPONENT_DIRECT : COMPONENT_SPECULAR)) {
                float3 radiance;
#if CS_FEATURE_ENVMAP
                /* a map found by a rough lobe, which sampled it too */
                if (WHITTED_LOBE_PDF(e) > 0.0f && info.env_texture >= 0) {
                    float light_pdf;
                    radiance = envmap_eval_pdf(sr, info, e.ray.d, &light_pdf) * power_heuristic(WHITTED_LOBE_PDF(e), light_pdf);
                } else
#endif
                radiance = environment_radiance(sr, info, e.ray.d);
                L += e.throughput * radiance;
            }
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
        float3 emitted = f3s(0.0f);
#if CS_FEATURE_AREA_LIGHT
        emits = sh.light_first >= 0 && dot(wo, s.ng) > 0.0f && COMPONENT_ON(own);
        if (emits) {
            /* found by a rough lobe, which sampled the lights too: weighed against that (not
               where photons bring the emitters' light: the lobe's vertex left them alone) */
            float w = WHITTED_LOBE_PDF(e) > 0.0f && !(diffuse_mode & DIFFUSE_EMISSION_BY_PHOTONS)
                          ? power_heuristic(WHITTED_LOBE_PDF(e), area_light_pdf(sr, info, h, e.ray.o, s.p, s.ng))
                          : 1.0f;
            emitted = e.throughput * surface_emission(sr, sh, s) * w;
        }
#endif
        if (e.depth >= max_depth) {
            L += emitted;
            continue;
        }
        Material m = surface_shade(sr, &s, wo);
        /* DIFFUSE_SAMPLE_ROUGH (the photon mappers' eye): a rough surface's lobes about a visible normal
           drawn for this branch; otherwise its smooth counterpart's */
        Scattering sc = (diffuse_mode & DIFFUSE_SAMPLE_ROUGH)
                            ? material_scatter_sampled(m, s, wo, 1, rng_bounce(brs, 0, DIM_MICROFACET_U),
                                                       rng_bounce(brs, 0, DIM_MICROFACET_V))
                            : material_scatter(m, s, wo, 1);
        if (emits && !((diffuse_mode & DIFFUSE_EMISSION_BY_PHOTONS) && !f3_is_black(sc.diffuse))) L += emitted;
        if (!f3_is_black(sc.diffuse)) {
            if ((diffuse_mode & DIFFUSE_DIRECT) && COMPONENT_ON(own)) {
                float3 E = direct_irradiance(sr, info, s, sc.n, brs, e.depth - 1, rays, sc.coat);
                L += e.throughput * sc.diffuse * E * CS_INV_PI;
            }
            if ((diffuse_mode & DIFFUSE_HIT_POINTS) &&
                COMPONENT_ON(e.depth == 1 ? COMPONENT_CAUSTIC | COMPONENT_INDIRECT : COMPONENT_SPECULAR))
                hit_point_store(sink, s, sc.n, e.throughput, sc.diffuse, e.depth > 1, sc.coat);
        }
        if (!COMPONENT_ON(COMPONENT_SPECULAR) && e.depth == 1) continue; /* nothing through the lobes is wanted */
        int front = dot(wo, s.ng) > 0.0f;
        int rough = 0;
        (void)front; (void)rough;
#if CS_FEATURE_ROUGH
        /* the lights through a sampled rough lobe: light sampling, weighed against the lobe */
        rough = (diffuse_mode & DIFFUSE_SAMPLE_ROUGH) && material_is_rough(m);
        if (rough)
            L += e.throughput * rough_direct_light(sr, info, s, m, sc.n, front, wo, brs, e.depth - 1, rays, 1, LOBES_CHOSEN,
                                                   !(diffuse_mode & DIFFUSE_EMISSION_BY_PHOTONS));
#endif
        /* a rough surface's lobes are a sample already: one of them is followed, chosen in
           proportion to its weight, so that the tree does not branch there (every branch ends
           in hit points, of which a pixel keeps few) */
        int first = 0, last = sc.count - 1;
        float keep = 1.0f;
        if (rough && sc.count == 2) {
            float w0 = f3_luminance(sc.lobe[0].weight), w1 = f3_luminance(sc.lobe[1].weight);
            if (!(w0 + w1 > 0.0f)) continue;
            first = last = rng_bounce(brs, 0, DIM_BSDF_LOBE) * (w0 + w1) < w0 ? 0 : 1;
            keep = (w0 + w1) / (first == 0 ? w0 : w1);
        }
        for (int i = last; i >= first; --i) {
            float3 t = e.throughput * sc.lobe[i].weight * (keep * normal_map_light_term(s, sc.lobe[i].dir));
            if (f3_is_black(t) || top >= WHITTED_STACK) continue;
            stack[top].ray = spawn_ray(s, sc.lobe[i].dir);
            stack[top].throughput = t;
            stack[top].depth = e.depth + 1;
            stack[top].key = e.key * 2u + (uint32_t)i + 1u;
#if CS_FEATURE_ROUGH
            stack[top].lobe_pdf = rough ? material_lobe_pdf_rough(m, s, sc.n, front, wo, sc.lobe[i].dir) : 0.0f;
#endif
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
