/* ptracer.h - the light tracer (Mitsuba 3's ptracer): photon paths from the lights, each
   non-specular vertex and the area light's own vertex connected to the camera through a shadow
   ray and splatted onto the film. Unbiased, and it sees what the path tracer cannot: caustics
   of point and spot lights (L S+ D E paths). The film is 64-bit fixed point, so the splats of
   every thread add up exactly and in any order (same seed, same image).

   Importance of a pinhole or thin lens (pbrt-v4's PerspectiveCamera::SampleWi): with A the film's
   area at unit distance, a vertex at distance d whose direction makes angle theta with the
   optical axis contributes flux * f * |cos_x| / (A cos^3(theta) d^2) to the image (the lens area
   cancels for the thin lens), times the number of pixels for the pixel it lands in. */
#ifndef CS_PTRACER_H
#define CS_PTRACER_H

#include "../textures.h"
#include "../bvh.h"
#include "../math.h"
#include "../photon/photon_types.h"
#include "../photon/trace.h"
#include "../rng.h"
#include "../scene_refs.h"
#include "../stage.h"
#include "../surface.h"
#include "../types.h"
#include "../util/atomics.h"

#define DIM_PT_LENS_U 12u
#define DIM_PT_LENS_V 13u

typedef struct {
    int valid;
    uint32_t pixel;
    float3 lens;     /* the camera point to connect to */
    float weight;    /* pixels / (A cos^3 d^2) */
    float3 wc;       /* unit direction from the vertex to the lens point */
} CameraConnection;

CS_INLINE CameraConnection connect_camera(SceneInfo sc, float3 x, float lu, float lv) {
    CameraConnection cc;
    cc.valid = 0;
    float3 left = f3(sc.cam_left), up = f3(sc.cam_up), fwd = f3(sc.cam_forward);
    float lx = 0.0f, ly = 0.0f;
#if CS_FEATURE_THINLENS
    if (sc.cam_params2.y != 0.0f) {
        sample_concentric_disk(lu, lv, &lx, &ly);
        lx *= sc.cam_params.w;
        ly *= sc.cam_params.w;
    }
#else
    (void)lu; (void)lv;
#endif
    cc.lens = f3(sc.cam_origin) + left * lx + up * ly;
    float3 v = x - cc.lens;
    float a = dot(v, left), b = dot(v, up), c = dot(v, fwd);
    if (!(c > 0.0f)) return cc;
    float tx = sc.cam_params.x, ty = sc.cam_params.y;
    float fa = a / c, fb = b / c;  /* the pinhole's film direction */
#if CS_FEATURE_THINLENS
    if (sc.cam_params2.y != 0.0f) {
        /* where the ray from the lens point through x meets the plane in focus, seen from the
           lens centre: the film position that ray belongs to */
        float focus = sc.cam_params2.x;
        float t = focus / c;
        fa = (lx + a * t) / focus;
        fb = (ly + b * t) / focus;
    }
#endif
    float fx = 0.5f * (1.0f - fa / tx), fy = 0.5f * (1.0f - fb / ty);
    if (!(fx >= 0.0f && fx < 1.0f && fy >= 0.0f && fy < 1.0f)) return cc;
    float d2 = dot(v, v);
    float dist = sqrt(d2);
    float cos_t = c / dist;
    if (c < sc.cam_params.z || c > sc.cam_params2.z) return cc; /* outside the clip planes */
    uint32_t px = (uint32_t)(fx * (float)sc.width), py = (uint32_t)(fy * (float)sc.height);
    if (px >= (uint32_t)sc.width) px = (uint32_t)sc.width - 1u;
    if (py >= (uint32_t)sc.height) py = (uint32_t)sc.height - 1u;
    cc.pixel = py * (uint32_t)sc.width + px;
    cc.weight = (float)(sc.width * sc.height) / (4.0f * tx * ty * cos_t * cos_t * cos_t * d2);
    cc.wc = v * (-1.0f / dist);
    cc.valid = 1;
    return cc;
}

/* Adds value (radiance) to a pixel of the fixed-point film; non-finite values are counted. */
CS_INLINE void splat(CS_GLOBAL uint64_t *film, CS_GLOBAL uint32_t *counters, uint32_t pixel, float3 value) {
    if (!f3_is_finite(value) || value.x < 0.0f || value.y < 0.0f || value.z < 0.0f) {
        atomic_inc_u32(counters + 2);
        return;
    }
    /* 2^31 units at most per splat keep the 2^32-scaled integer below 2^63 */
    value = fmin(value, f3s(2147483648.0f));
    if (value.x > 0.0f) atomic_add_u64(film + 3u * pixel, to_fixed(value.x, FIXED_SCALE));
    if (value.y > 0.0f) atomic_add_u64(film + 3u * pixel + 1u, to_fixed(value.y, FIXED_SCALE));
    if (value.z > 0.0f) atomic_add_u64(film + 3u * pixel + 2u, to_fixed(value.z, FIXED_SCALE));
}

/* The splat of vertex s (shading normal n on the side the light came from, f the BSDF value
   towards the camera, flux the path's flux) if the camera sees it. wl: towards where the light
   came from (the shading normal's adjoint correction), or zero at the light itself. */
CS_INLINE void connect_and_splat(SceneRefs sr, SceneInfo sc, Surface s, float3 n, float3 f, float coat, float3 wl, float3 flux,
                                 RngStream rs, uint32_t depth, CS_GLOBAL uint64_t *film, CS_GLOBAL uint32_t *counters, uint32_t *rays) {
    CameraConnection cc = connect_camera(sc, s.p, rng_bounce(rs, (int)depth, DIM_PT_LENS_U), rng_bounce(rs, (int)depth, DIM_PT_LENS_V));
    if (!cc.valid) return;
    float cos_x = dot(n, cc.wc);
    float side = dot(n, s.ng) >= 0.0f ? 1.0f : -1.0f;
    if (cos_x <= 0.0f || side * dot(s.ng, cc.wc) <= 0.0f) return;
    float dist;
    Ray r = spawn_ray_to(s, cc.lens, &dist);
    ++*rays;
    float pass = scene_transmittance(sr, r);
    if (!(pass > 0.0f)) return;
    float adjoint = dot(wl, wl) > 0.0f ? shading_adjoint(s, wl, cc.wc) : 1.0f;
    splat(film, counters, cc.pixel, flux * f * (cos_x * cc.weight * adjoint * pass * coat_transmittance(sr, coat, n, cc.wc)));
}

#if CS_FEATURE_ROUGH
/* A rough surface's splat: the camera on either side (reflection or refraction towards it), the
   BSDF times the cosine towards the camera from material_eval_rough (importance: no eta^2). wi:
   towards where the light came from; n the shading normal on its side. */
CS_INLINE void connect_rough_and_splat(SceneRefs sr, SceneInfo sc, Surface s, Material m, float3 n, float3 wi, float3 flux,
                                       RngStream rs, uint32_t depth, CS_GLOBAL uint64_t *film, CS_GLOBAL uint32_t *counters,
                                       uint32_t *rays) {
    CameraConnection cc = connect_camera(sc, s.p, rng_bounce(rs, (int)depth, DIM_PT_LENS_U), rng_bounce(rs, (int)depth, DIM_PT_LENS_V));
    if (!cc.valid) return;
    /* the shading and geometric sides must agree about where the camera is */
    if (dot(n, cc.wc) * dot(s.ng, cc.wc) * dot(n, s.ng) <= 0.0f) return;
    float3 fc = material_eval_rough(m, s, n, dot(wi, s.ng) > 0.0f, wi, cc.wc, 0);
    if (f3_is_black(fc)) return;
    float dist;
    Ray r = spawn_ray_to(s, cc.lens, &dist);
    ++*rays;
    float pass = scene_transmittance(sr, r);
    if (!(pass > 0.0f)) return;
    splat(film, counters, cc.pixel, flux * fc * (cc.weight * shading_adjoint(s, wi, cc.wc) * pass));
}
#endif

/* A pass's splats, gathered in a fixed-point film of their own, added to the film and cleared for
   the next pass: a pass cut short (a stop between its launches) leaves the film as the whole
   passes made it. Items: the film's values, three a pixel. */
CS_KERNEL light_film_fold(CS_GLOBAL uint64_t *film, CS_GLOBAL uint64_t *pass_film, STAGE_RANGE) {
    STAGE_ITEM(i);
    film[i] += pass_film[i];
    pass_film[i] = (uint64_t)0;
}

/* Light paths [item_offset, item_offset + item_count) of pass `pass`. counters[0..1]: rays traced
   (one 64-bit count), counters[2]: discarded (non-finite) splats. */
CS_KERNEL light_trace(SCENE_PARAMS, CS_GLOBAL const PhotonEmitter *emitters, CS_GLOBAL const PhotonTraceParams *params,
                      CS_GLOBAL uint64_t *film, CS_GLOBAL uint32_t *counters, uint32_t pass, STAGE_RANGE) {
    STAGE_ITEM(path);
    SceneRefs sr = SCENE_REFS;
    SceneInfo sc = *info;
    PhotonTraceParams tp = *params;
    if (path >= tp.num_paths) return;
    RngStream rs = rng_stream(tp.seed ^ 0x2545f491u, path, pass);
    Ray ray;
    float3 flux;
    Surface origin;
    int on_surface;
    uint32_t rays = 0u;
    if (!emit_photon_vertex(sr, tp, emitters, path, rs, &ray, &flux, &origin, &on_surface)) return;
#if CS_FEATURE_AREA_LIGHT
    /* the light seen directly: its emission is Lambertian, flux / pi per unit projected area */
    if (on_surface) connect_and_splat(sr, sc, origin, origin.ng, f3s(CS_INV_PI), 0.0f, f3s(0.0f), flux, rs, 63u, film, counters, &rays);
#endif
    int specular_only = 1;
    int max_depth = sc.max_depth;
    for (uint32_t depth = 0u; depth < tp.max_depth; ++depth) {
        Hit h;
        ++rays;
        if (!scene_closest_hit(sr, ray, &h, rng_bounce_key(rs, (int)depth, DIM_MASK))) break;
        Surface s = scene_hit_surface(sr, ray, h);
        float3 wo = -ray.d;
        Material m = surface_shade(sr, &s, wo);
        flux *= normal_map_light_term(s, wo); /* a normal map's term for the light's direction */
        Scattering scat = material_scatter_sampled(m, s, wo, 0, rng_bounce(rs, (int)depth, DIM_MICROFACET_U),
                                                   rng_bounce(rs, (int)depth, DIM_MICROFACET_V));
        /* path vertices so far, the camera's included, as the path tracer's max_depth counts them */
        if (max_depth >= 0 && (int)depth + 2 > max_depth) break;
        if (!f3_is_black(scat.diffuse))
            connect_and_splat(sr, sc, s, scat.n, scat.diffuse * CS_INV_PI, scat.coat, wo, flux, rs, depth, film, counters, &rays);
#if CS_FEATURE_ROUGH
        if (material_is_rough(m))
            connect_rough_and_splat(sr, sc, s, m, scat.n, wo, flux, rs, depth, film, counters, &rays);
#endif
        Roulette rr = photon_roulette(scat, rng_bounce(rs, (int)depth, DIM_BSDF_LOBE), 1.0f);
        if (!photon_continue(sr, scat, s, wo, rr, rs, depth, 0, 0u, 1u, &flux, &ray, &specular_only)) break;
    }
    atomic_add_u64((CS_GLOBAL uint64_t *)counters, (uint64_t)rays);
}

#endif
