/* hit_point.h - the diffuse hits of the eye's specular tree, written by one stage (eye_hit_points)
   and read by the next (the photon map's density estimate; final gather and the progressive
   methods read the same records). Splitting the frame there keeps the eye's specular stack and
   the kNN's candidate heap out of one kernel: each stage gets the registers it needs and the
   estimate runs at several times the occupancy.
   A pixel sample has up to `slots` hit points, slot s of pixel i at index s * stride + i (slot 0
   of every pixel contiguous: most pixels have just one). When a glass pixel has more diffuse hits
   than slots, the ones of least weight are dropped and counted. */
#ifndef CS_HIT_POINT_H
#define CS_HIT_POINT_H

#include "../features.h"
#include "../math.h"
#include "../ray.h"
#include "../surface.h"
#include "../types.h"

/* What the eye's specular tree does at a diffuse hit (cl/integrators/whitted.h; bits): sample
   direct light, store a hit point. The host passes them to eye_hit_points. */
#define DIFFUSE_DIRECT 1u
#define DIFFUSE_HIT_POINTS 2u
/* with DIFFUSE_HIT_POINTS: an emitter's radiance is left out where a hit point is stored on it,
   the photons' own light vertices bringing it instead (ppm's light_vertex=on) */
#define DIFFUSE_EMISSION_BY_PHOTONS 4u
/* rough surfaces sampled (a runtime bit; every photon mapper's eye sets it, whitted does not) */
#define DIFFUSE_SAMPLE_ROUGH 8u

/* 64 bytes: position, shading normal (on the viewer's side; its length is 1 + a plastic's coat
   code, 1 on a bare surface: the final gather weighs each direction by the coat), the path's throughput, the
   surface's diffuse albedo split over the three w components, and the geometric normal with the
   position's largest rounding error, so that a later stage can spawn rays from it (final gather);
   the error's sign bit marks a hit point seen through a specular lobe of the camera ray's hit
   (components.h), which only a render of one component asks about. */
typedef struct {
    float4 p_rho_r;
    float4 n_rho_g;
    float4 w_rho_b;
    float4 ng_err;
} HitPoint;

CS_INLINE float3 hit_point_position(HitPoint h) { return f3(h.p_rho_r); }
/* (the estimates read it at every hit point of every frame: without plastic, stored unit) */
CS_INLINE float3 hit_point_normal(HitPoint h) {
#if CS_COATED
    return normalize(f3(h.n_rho_g));
#else
    return f3(h.n_rho_g);
#endif
}
/* the coat of a plastic's hit point (Scattering.coat), 0 for a bare surface: a bare surface's
   normal is unit up to rounding (1 + an ulp or two, more through a fast rsqrt), a coated one's
   (plastic, principled) 1 + coat with a coat of at least 0.5 (the loader refuses a smaller eta),
   so the two never meet; a rough coat's table index comes back within rounding (coat_transmittance rounds it) */
CS_INLINE float hit_point_coat(HitPoint h) {
#if CS_COATED
    float len = length(f3(h.n_rho_g));
    return len > 1.25f ? len - 1.0f : 0.0f;
#else
    (void)h;
    return 0.0f;
#endif
}
CS_INLINE float3 hit_point_weight(HitPoint h) { return f3(h.w_rho_b); }
CS_INLINE float3 hit_point_albedo(HitPoint h) { return MAKE_FLOAT3(h.p_rho_r.w, h.n_rho_g.w, h.w_rho_b.w); }
/* A ray leaving the hit point in direction dir, its origin outside the rounding-error box. */
/* Reached through a specular lobe of the camera ray's hit (COMPONENT_SPECULAR). */
CS_INLINE int hit_point_through_specular(HitPoint h) { return (cs_as_uint(h.ng_err.w) >> 31) != 0u; }
CS_INLINE Ray hit_point_ray(HitPoint h, float3 dir) {
    float3 o = offset_ray_origin(hit_point_position(h), f3s(fabs(h.ng_err.w)), f3(h.ng_err), dir);
    return make_ray(o, dir, 0.0f, CS_INF);
}

/* Where one pixel sample's hit points go. */
typedef struct {
    CS_GLOBAL HitPoint *points; /* null: nothing is stored (whitted) */
    uint32_t stride, pixel, slots;
    uint32_t n, dropped;
} HitPointSink;

CS_INLINE float hit_point_importance(float3 w, float3 rho) { return f3_luminance(w * rho); }

CS_INLINE void hit_point_store(HitPointSink *sink, Surface s, float3 n, float3 w, float3 rho, int through, float coat) {
    HitPoint h;
    h.p_rho_r = f4(s.p, rho.x);
    h.n_rho_g = f4(n * (1.0f + coat), rho.y);
    h.w_rho_b = f4(w, rho.z);
    float err = f_max(s.err.x, f_max(s.err.y, s.err.z));
    h.ng_err = f4(s.ng, through ? -err : err);
    if (sink->n < sink->slots) {
        sink->points[sink->n * sink->stride + sink->pixel] = h;
        ++sink->n;
        return;
    }
    /* full: the new one replaces the slot of least importance if it matters more */
    ++sink->dropped;
    uint32_t least = 0u;
    float least_imp = CS_INF;
    for (uint32_t s = 0; s < sink->n; ++s) {
        HitPoint o = sink->points[s * sink->stride + sink->pixel];
        float imp = hit_point_importance(hit_point_weight(o), hit_point_albedo(o));
        if (imp < least_imp) { least_imp = imp; least = s; }
    }
    if (hit_point_importance(w, rho) > least_imp) sink->points[least * sink->stride + sink->pixel] = h;
}

#endif
