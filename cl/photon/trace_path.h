/* trace_path.h - one photon path, from its emission to its end, and where its photons go: a
   photon map's unsorted arrays (photon_trace) or progressive photon mapping's hit points
   (ppm_photons, cl/progressive/ppm.h). The sink's kind is a constant at each call site, so each
   entry point compiles only its own branch. */
#ifndef CS_TRACE_PATH_H
#define CS_TRACE_PATH_H

#include "knn.h"
#include "trace.h"
#include "../bvh.h"
#include "../progressive/ppm_deposit.h"
#include "../rng.h"
#include "../scene_refs.h"

#define PHOTON_SINK_MAP 0
#define PHOTON_SINK_HIT_POINTS 1

typedef struct {
    int kind;
    CS_GLOBAL float4 *points; /* PHOTON_SINK_MAP */
    CS_GLOBAL uint2 *payload;
    CS_GLOBAL uint32_t *counters;
    PpmRefs ppm;              /* PHOTON_SINK_HIT_POINTS */
} PhotonSink;

/* Photon path `path` of the pass in tp, emitted with stream rs; returns the rays it traced and
   in *stored_any whether any of its photons went to the sink. */
CS_INLINE uint32_t photon_trace_one(SceneRefs sr, PhotonTraceParams tp, CS_GLOBAL const PhotonEmitter *emitters, uint32_t path,
                                    RngStream rs, PhotonSink sink, int *stored_any) {
    *stored_any = 0;
    Ray ray;
    float3 flux;
    Surface origin;
    int on_surface;
    if (!emit_photon_vertex(sr, tp, emitters, path, rs, &ray, &flux, &origin, &on_surface)) return 0u;
    flux *= tp.inv_flux_scale; /* stored relative to an emitted photon's flux */
    /* ppm's light vertex: the photon where an area light emits it (its front: the light's normal) */
    if (sink.kind == PHOTON_SINK_HIT_POINTS && (tp.flags & TRACE_LIGHT_VERTEX) && on_surface) {
        ppm_deposit(sink.ppm, origin.p, origin.ng, flux, 1);
        *stored_any = 1;
    }
    int specular_only = 1;
    uint32_t rays = 0u;
    for (uint32_t depth = 0u; depth < tp.max_depth; ++depth) {
        Hit h;
        ++rays;
        if (!bvh_closest_hit(sr.nodes, sr.prims, ray, &h, 0)) break; /* left the scene */
        Surface s = surface_from_hit(sr.prims, sr.shapes, sr.normals, ray, h);
        Material m = sr.materials[sr.shapes[s.shape].material];
        float3 wo = -ray.d;
        /* sppm samples rough surfaces (TRACE_SAMPLE_ROUGH); the pm family takes their smooth lobes */
        Scattering sc = (tp.flags & TRACE_SAMPLE_ROUGH)
                            ? material_scatter_sampled(m, s, wo, 0, rng_bounce(rs, (int)depth, DIM_MICROFACET_U),
                                                       rng_bounce(rs, (int)depth, DIM_MICROFACET_V))
                            : material_scatter(m, s, wo, 0);
        Roulette rr = photon_roulette(sc, rng_bounce(rs, (int)depth, DIM_BSDF_LOBE));
        if (rr.pd > 0.0f) {
            int eligible = (depth > 0u || (tp.flags & TRACE_STORE_DIRECT)) &&
                           (!(tp.flags & TRACE_CAUSTIC_ONLY) || (depth > 0u && specular_only));
            if (tp.flags & TRACE_STORE_ABSORBED) eligible = eligible && rr.choice == 2;
            if (eligible) {
                float3 stored = flux;
                /* storing only absorbed photons keeps the estimate unbiased when each carries
                   1 / P(absorbed) of the flux that arrived */
                if (tp.flags & TRACE_STORE_ABSORBED) stored = stored * (1.0f / (1.0f - rr.total));
                *stored_any = 1;
                if (sink.kind == PHOTON_SINK_HIT_POINTS) {
                    ppm_deposit(sink.ppm, s.p, wo, stored, 0);
                } else {
                    if (tp.flags & TRACE_FLUX_OUTGOING) stored = stored * sc.diffuse;
                    uint32_t flags = (depth > 0u ? PHOTON_BOUNCED : 0u) | (depth > 0u && specular_only ? PHOTON_CAUSTIC : 0u);
                    store_photon(sink.points, sink.payload, sink.counters, tp.capacity, s.p, stored, wo, flags, sc.n);
                }
            }
        }
        int lattice = (tp.flags & TRACE_LINEAR_SAMPLING) && specular_only;
        if (!photon_continue(sc, s, wo, rr, rs, depth, lattice, path, tp.num_paths, &flux, &ray, &specular_only)) break;
    }
    return rays;
}

/* Photon path `path` of the pass in tp; returns the rays it traced. With TRACE_RESHOOT a path
   that stores nothing (absorbed or gone before any diffuse surface) is emitted again, from the
   same emitter with a stream of its own, up to PHOTON_MAX_RESHOOTS times; *reshot counts the
   extra emissions (the estimate divides by every path emitted). */
CS_INLINE uint32_t photon_trace_path(SceneRefs sr, PhotonTraceParams tp, CS_GLOBAL const PhotonEmitter *emitters, uint32_t path,
                                     PhotonSink sink, uint32_t *reshot) {
    RngStream rs = rng_stream(tp.seed ^ 0x5bd1e995u, path, tp.pass);
    int stored;
    uint32_t rays = photon_trace_one(sr, tp, emitters, path, rs, sink, &stored);
    *reshot = 0u;
    if (tp.flags & TRACE_RESHOOT)
        for (uint32_t a = 1u; !stored && a <= (uint32_t)PHOTON_MAX_RESHOOTS; ++a) {
            rays += photon_trace_one(sr, tp, emitters, path, rng_branch(rs, 0x7e500u + a), sink, &stored);
            ++*reshot;
        }
    return rays;
}

/* Photon paths [item_offset, item_offset + item_count) of a pass into a photon map.
   counters[0]: photons stored (also past the capacity), counters[1]: photons that did not fit,
   counters[2]: rays traced. */
CS_KERNEL photon_trace(SCENE_PARAMS, CS_GLOBAL const PhotonEmitter *emitters, CS_GLOBAL const PhotonTraceParams *params,
                       CS_GLOBAL float4 *points, CS_GLOBAL uint2 *payload, CS_GLOBAL uint32_t *counters, STAGE_RANGE) {
    STAGE_ITEM(path);
    PhotonTraceParams tp = *params;
    if (path >= tp.num_paths) return;
    PhotonSink sink;
    sink.kind = PHOTON_SINK_MAP;
    sink.points = points;
    sink.payload = payload;
    sink.counters = counters;
    uint32_t reshot;
    uint32_t rays = photon_trace_path(SCENE_REFS, tp, emitters, path, sink, &reshot);
    cs_atomic_add_u32(counters + 2, rays);
}

#endif
