/* trace_path.h - one photon path, from its emission to its end, walked segment by segment, and
   photon_trace, which stores its photons in a photon map's unsorted arrays. */
#ifndef CS_TRACE_PATH_H
#define CS_TRACE_PATH_H

#include "../textures.h"
#include "trace.h"
#include "../bvh.h"
#include "../rng.h"
#include "../scene_refs.h"
#include "../stage.h"

/* A photon path walked segment by segment: photon_walk_start emits it, photon_walk_step traces
   its next segment and hands back the vertex where a photon is to be stored, if any, and the
   caller stores it its own way: a photon map's arrays (photon_trace below) or progressive photon
   mapping's hit points (cl/integrators/progressive.h). The photon tracer knows nothing of where
   its photons go. */
typedef struct {
    float3 p;       /* where */
    float3 wo;      /* towards where the photon came from (at an area light: the light's normal) */
    float3 n;       /* the surface's shading normal (the photon map's normal filter) */
    float3 flux;    /* relative to an emitted photon's (with TRACE_STORE_ABSORBED: / P(absorbed)) */
    float3 diffuse; /* the surface's diffuse reflectance (a map's TRACE_FLUX_OUTGOING) */
    float coat;     /* a plastic's coat transmittance from where the photon came (1: bare): what an
                       estimate of irradiance from the photon weighs it by (the outgoing flux's
                       diffuse already holds it) */
    uint32_t flags; /* PHOTON_BOUNCED, PHOTON_CAUSTIC */
} PhotonVertex;

typedef struct {
    Ray ray;
    float3 flux;
    RngStream rs;
    uint32_t path, depth, rays;
    int specular_only;
    int alive;      /* the next segment is to be traced */
    int stored_any; /* a vertex of this path was handed back (TRACE_RESHOOT asks) */
} PhotonWalk;

#define PHOTON_WALK_NONE 0
#define PHOTON_WALK_EMITTED 1
#define PHOTON_WALK_LIGHT_VERTEX 2 /* emitted, and *light holds the photon where the light emits it */

/* Emits path `path` of the pass in tp with stream rs. With TRACE_LIGHT_VERTEX, an area light's
   photon is also a vertex (ppm's light vertex: its front is the light's normal). */
CS_INLINE int photon_walk_start(SceneRefs sr, PhotonTraceParams tp, CS_GLOBAL const PhotonEmitter *emitters, uint32_t path,
                                RngStream rs, PhotonWalk *w, PhotonVertex *light) {
    w->path = path;
    w->rs = rs;
    w->depth = 0u;
    w->rays = 0u;
    w->specular_only = 1;
    w->stored_any = 0;
    w->alive = 0;
    Surface origin;
    int on_surface;
    if (!emit_photon_vertex(sr, tp, emitters, path, rs, &w->ray, &w->flux, &origin, &on_surface)) return PHOTON_WALK_NONE;
    w->flux *= tp.inv_flux_scale; /* stored relative to an emitted photon's flux */
    w->alive = 1;
    if (!((tp.flags & TRACE_LIGHT_VERTEX) && on_surface)) return PHOTON_WALK_EMITTED;
    light->p = origin.p;
    light->wo = origin.ng;
    light->n = origin.ng;
    light->flux = w->flux;
    light->diffuse = f3s(1.0f);
    light->coat = 1.0f;
    light->flags = 0u;
    w->stored_any = 1;
    return PHOTON_WALK_LIGHT_VERTEX;
}

/* The path's next segment: returns 1 with *v filled where a photon is to be stored; w->alive is 0
   once the path has ended (left the scene, absorbed, max_depth). */
CS_INLINE int photon_walk_step(SceneRefs sr, PhotonTraceParams tp, PhotonWalk *w, PhotonVertex *v) {
    uint32_t depth = w->depth;
    if (depth >= tp.max_depth) {
        w->alive = 0;
        return 0;
    }
    Hit h;
    ++w->rays;
    if (!scene_closest_hit(sr, w->ray, &h, rng_bounce_key(w->rs, (int)depth, DIM_MASK))) { /* left the scene */
        w->alive = 0;
        return 0;
    }
    Surface s = scene_hit_surface(sr, w->ray, h);
    float3 wo = -w->ray.d;
    Material m = surface_shade(sr, &s, wo);
    w->flux *= normal_map_light_term(s, wo); /* a normal map's term for the light's direction */
    /* rough surfaces sampled (TRACE_SAMPLE_ROUGH: every photon mapper), or their smooth lobes */
    Scattering sc = (tp.flags & TRACE_SAMPLE_ROUGH)
                        ? material_scatter_sampled(m, s, wo, 0, rng_bounce(w->rs, (int)depth, DIM_MICROFACET_U),
                                                   rng_bounce(w->rs, (int)depth, DIM_MICROFACET_V))
                        : material_scatter(m, s, wo, 0);
    Roulette rr = photon_roulette(sc, rng_bounce(w->rs, (int)depth, DIM_BSDF_LOBE),
                                  (tp.flags & TRACE_STORE_ABSORBED) ? PHOTON_ABSORBED_MOST_SURVIVAL : 1.0f);
    int store = 0;
    if (rr.pd > 0.0f) {
        int eligible = (depth > 0u || (tp.flags & TRACE_STORE_DIRECT)) &&
                       (!(tp.flags & TRACE_CAUSTIC_ONLY) || (depth > 0u && w->specular_only));
        if (tp.flags & TRACE_STORE_ABSORBED) eligible = eligible && rr.choice == 2;
        if (eligible) {
            float3 stored = w->flux;
            /* storing only absorbed photons keeps the estimate unbiased when each carries
               1 / P(absorbed) of the flux that arrived */
            if (tp.flags & TRACE_STORE_ABSORBED) stored = stored * (1.0f / (1.0f - rr.total));
#if CS_FEATURE_MASKS
            /* a masked surface meets only the fraction opacity of the photons arriving at it, so
               those it meets stand for all: the density is then the irradiance there, and a camera
               or gather ray that meets the surface (as often) reads it */
            float opacity = mask_opacity_at_hit(sr, w->ray, h);
            if (opacity > 0.0f) stored = stored * (1.0f / opacity); /* 0 only where a lookup again lands past a cut edge */
#endif
            w->stored_any = 1;
            v->p = s.p;
            v->wo = wo;
            v->n = sc.n;
            v->flux = stored * shading_arrival(s, wo);
            v->diffuse = sc.diffuse;
            v->coat = coat_transmittance(sr, sc.coat, sc.n, wo);
            v->flags = (depth > 0u ? PHOTON_BOUNCED : 0u) | (depth > 0u && w->specular_only ? PHOTON_CAUSTIC : 0u);
            store = 1;
        }
    }
    int lattice = (tp.flags & TRACE_LINEAR_SAMPLING) && w->specular_only;
    if (!photon_continue(sr, sc, s, wo, rr, w->rs, depth, lattice, w->path, tp.num_paths, &w->flux, &w->ray, &w->specular_only))
        w->alive = 0;
    w->depth = depth + 1u;
    return store;
}

/* The stream of path `path` of the pass in tp: its first emission, or its attempt-th emission
   again (TRACE_RESHOOT, a stream of its own). */
CS_INLINE RngStream photon_path_stream(PhotonTraceParams tp, uint32_t path, uint32_t attempt) {
    RngStream rs = rng_stream(tp.seed ^ 0x5bd1e995u, path, tp.pass);
    return attempt == 0u ? rs : rng_branch(rs, 0x7e500u + attempt);
}

/* Photon paths [item_offset, item_offset + item_count) of a pass into a photon map.
   counters[0]: photons stored (also past the capacity), counters[1]: photons that did not fit,
   counters[2]: rays traced. A map's paths are never emitted again (TRACE_RESHOOT is ppm's). */
CS_KERNEL photon_trace(SCENE_PARAMS, CS_GLOBAL const PhotonEmitter *emitters, CS_GLOBAL const PhotonTraceParams *params,
                       CS_GLOBAL float4 *points, CS_GLOBAL uint2 *payload, CS_GLOBAL uint32_t *counters, STAGE_RANGE) {
    STAGE_ITEM(path);
    PhotonTraceParams tp = *params;
    if (path >= tp.num_paths) return;
    SceneRefs sr = SCENE_REFS;
    PhotonWalk w;
    PhotonVertex v;
    if (photon_walk_start(sr, tp, emitters, path, photon_path_stream(tp, path, 0u), &w, &v) == PHOTON_WALK_NONE) return;
    while (w.alive)
        if (photon_walk_step(sr, tp, &w, &v))
            store_photon(points, payload, counters, tp.capacity, v.p, (tp.flags & TRACE_FLUX_OUTGOING) ? v.flux * v.diffuse : v.flux * v.coat,
                         v.wo, v.flags, v.n);
    cs_atomic_add_u32(counters + 2, w.rays);
}

#endif
