/* direct.h - direct illumination at a diffuse point: one area-light sample chosen by power,
   every point/spot/directional light, and one sample of the environment (cosine-weighted for the
   constant emitter, by its tables for an envmap). */
#ifndef CS_DIRECT_H
#define CS_DIRECT_H

#include "../bvh.h"
#include "../envmap.h"
#include "../lights.h"
#include "../materials.h"
#include "../rng.h"
#include "../scene_refs.h"
#include "../surface.h"
#include "../types.h"

/* The power heuristic's weight of a sample of density a against another strategy's b. */
CS_INLINE float power_heuristic(float a, float b) {
    float a2 = a * a, b2 = b * b;
    return a2 + b2 > 0.0f ? a2 / (a2 + b2) : 0.0f;
}

/* What passes from s to the light sample: 1 in the open, 0 behind an opaque surface, the
   product of (1 - opacity) through masks (scene_transmittance). */
CS_INLINE float light_transmittance(SceneRefs sr, Surface s, LightSample ls) {
    if (ls.infinite) return scene_transmittance(sr, spawn_ray(s, ls.wi));
    float dist;
    return scene_transmittance(sr, spawn_ray_to(s, ls.target, &dist));
}

/* Adds weight * (the irradiance from every visible point, spot and directional light at s, about
   n) to acc: the one loop over delta lights of every integrator. side: the geometric side of s
   the light must be on; coat: a plastic's coat (Scattering.coat), each light's
   irradiance then weighed by the coat's transmittance towards it. */
CS_INLINE float3 add_delta_lights(SceneRefs sr, SceneInfo info, Surface s, float3 n, float side, float3 weight,
                                  float3 acc, uint32_t *rays, float coat) {
#if CS_FEATURE_DELTA_LIGHT
    for (int j = info.num_area_lights; j < info.num_lights; ++j) {
        LightSample ls = sample_light(sr, j, s.p, 0.0f, 0.0f);
        float c = dot(n, ls.wi);
        if (ls.valid && c > 0.0f && side * dot(s.ng, ls.wi) > 0.0f) {
            ++*rays;
            float pass = light_transmittance(sr, s, ls);
            if (pass > 0.0f) acc += weight * ls.value * (c * pass * normal_map_light_term(s, ls.wi) * coat_transmittance(sr, coat, n, ls.wi));
        }
    }
#else
    (void)sr; (void)info; (void)s; (void)n; (void)side; (void)weight; (void)rays; (void)coat;
#endif
    return acc;
}

#if CS_FEATURE_AREA_LIGHT
/* Light sampling at p: one area light chosen by power (*prob the choice's probability) and a
   point on it, with bounce b's dimensions. */
CS_ALWAYS_INLINE LightSample sample_one_area_light(SceneRefs sr, SceneInfo info, float3 p, RngStream rs, int b, float *prob) {
    int i = sample_cdf(sr.light_cdf, info.num_area_lights, rng_bounce(rs, b, DIM_LIGHT_SELECT));
    *prob = light_pick_prob(sr.light_cdf, i);
    return sample_light(sr, i, p, rng_bounce(rs, b, DIM_LIGHT_U), rng_bounce(rs, b, DIM_LIGHT_V));
}
#endif

/* Returns the estimate of the integral of Li cos(theta) over the hemisphere about n, each
   direction's light weighed by a plastic's coat transmittance (coat 0: a bare surface). */
CS_INLINE float3 direct_irradiance(SceneRefs sr, SceneInfo info, Surface s, float3 n, RngStream rs, int bounce,
                                   uint32_t *rays, float coat) {
    float3 sum = f3s(0.0f);
    float side = dot(n, s.ng) >= 0.0f ? 1.0f : -1.0f; /* geometric side the light must be on */
#if CS_FEATURE_AREA_LIGHT
    if (info.num_area_lights > 0) {
        float prob;
        LightSample ls = sample_one_area_light(sr, info, s.p, rs, bounce, &prob);
        float c = dot(n, ls.wi);
        if (ls.valid && prob > 0.0f && c > 0.0f && side * dot(s.ng, ls.wi) > 0.0f) {
            ++*rays;
            float pass = light_transmittance(sr, s, ls);
            if (pass > 0.0f) sum += ls.value * (c * pass / prob * normal_map_light_term(s, ls.wi) * coat_transmittance(sr, coat, n, ls.wi));
        }
    }
#endif
    sum = add_delta_lights(sr, info, s, n, side, f3s(1.0f), sum, rays, coat);
#if CS_FEATURE_ENV_LIGHT
    if (!f3_is_black(f3(info.env_radiance))) {
        float eu = rng_bounce(rs, bounce, DIM_ENV_U), ev = rng_bounce(rs, bounce, DIM_ENV_V);
        /* a constant: one cosine-weighted direction (its ideal sampler), irradiance pi L pass */
        float3 wi = to_world_frame(sample_cosine_hemisphere(eu, ev), n);
        float3 weight = f3(info.env_radiance) * CS_PI;
#if CS_FEATURE_ENVMAP
        /* a map: one direction by its tables, L cos / pdf */
        if (info.env_texture >= 0) {
            float pdf = 1.0f;
            float3 radiance = f3s(0.0f);
            if (!envmap_sample(sr, info, eu, ev, &wi, &pdf, &radiance)) { wi = -n; pdf = 1.0f; radiance = f3s(0.0f); }
            weight = radiance * (f_max(dot(n, wi), 0.0f) / pdf);
        }
#endif
        if (side * dot(s.ng, wi) > 0.0f && dot(n, wi) > 0.0f) {
            Ray r = spawn_ray(s, wi);
            ++*rays;
            float pass = scene_transmittance(sr, r);
            if (pass > 0.0f) sum += weight * (pass * normal_map_light_term(s, wi) * coat_transmittance(sr, coat, n, wi));
        }
    }
#endif
    return sum;
}

#if CS_FEATURE_ENVMAP
/* One direction towards the environment map drawn by its tables for next-event estimation, its
   density in *pdf: the radiance along it, 0 where the draw failed or where the geometric and
   shading normals disagree about the side it lies on (the shadow ray is the caller's). */
CS_INLINE float3 envmap_nee_sample(SceneRefs sr, SceneInfo info, Surface s, float3 n, RngStream rs, int b, float3 *wi, float *pdf) {
    float3 radiance;
    *wi = n;
    *pdf = 1.0f;
    if (!envmap_sample(sr, info, rng_bounce(rs, b, DIM_ENV_U), rng_bounce(rs, b, DIM_ENV_V), wi, pdf, &radiance)) return f3s(0.0f);
    if (dot(*wi, n) * dot(*wi, s.ng) * dot(n, s.ng) <= 0.0f) return f3s(0.0f);
    return radiance;
}
#endif

#if CS_FEATURE_ROUGH
/* Light sampling at a rough surface's lobes (n the shading normal on the viewer's side wo, front
   that side's being the outside): one area light and the environment map (where envmap_nee),
   weighted against the BSDF's own sampling by the power heuristic, and every delta light (which
   only light sampling can find). lobe_choice: how the caller samples the lobes, what the BSDF's
   density includes (LOBES_* of materials.h). area_nee 0 leaves the area lights to the lobes (the
   eye of ppm with light_vertex, whose photons estimate what the emitters give). */
CS_INLINE float3 rough_direct_light(SceneRefs sr, SceneInfo info, Surface s, Material m, float3 n, int front, float3 wo,
                                    RngStream rs, int b, uint32_t *rays, int envmap_nee, int lobe_choice, int area_nee) {
    float3 L = f3s(0.0f);
#if CS_FEATURE_ENVMAP
    if (envmap_nee && info.env_texture >= 0) {
        float3 wi;
        float light_pdf, bsdf_pdf;
        float3 radiance = envmap_nee_sample(sr, info, s, n, rs, b, &wi, &light_pdf);
        float3 fc = f3_is_black(radiance) ? f3s(0.0f) : material_eval_pdf_rough_lobes(m, s, n, front, wo, wi, 1, lobe_choice, &bsdf_pdf);
        if (!f3_is_black(fc)) {
            ++*rays;
            float pass = scene_transmittance(sr, spawn_ray(s, wi));
            if (pass > 0.0f) L += fc * radiance * (power_heuristic(light_pdf, bsdf_pdf) * pass / light_pdf * normal_map_light_term(s, wi));
        }
    }
#else
    (void)envmap_nee;
#endif
#if CS_FEATURE_AREA_LIGHT
    if (area_nee && info.num_area_lights > 0) {
        float prob;
        LightSample ls = sample_one_area_light(sr, info, s.p, rs, b, &prob);
        /* the shading and geometric normals must agree about the light's side */
        if (ls.valid && prob > 0.0f && dot(ls.wi, n) * dot(ls.wi, s.ng) * dot(n, s.ng) > 0.0f) {
            float bsdf_pdf;
            float3 fc = material_eval_pdf_rough_lobes(m, s, n, front, wo, ls.wi, 1, lobe_choice, &bsdf_pdf);
            if (!f3_is_black(fc)) {
                ++*rays;
                float pass = light_transmittance(sr, s, ls);
                if (pass > 0.0f) {
                    float w = power_heuristic(prob * ls.pdf, bsdf_pdf);
                    L += fc * ls.value * (w * pass / prob * normal_map_light_term(s, ls.wi));
                }
            }
        }
    }
#endif
#if CS_FEATURE_DELTA_LIGHT
    for (int j = info.num_area_lights; j < info.num_lights; ++j) {
        LightSample ls = sample_light(sr, j, s.p, 0.0f, 0.0f);
        if (!ls.valid || dot(ls.wi, n) * dot(ls.wi, s.ng) * dot(n, s.ng) <= 0.0f) continue;
        float3 fc = material_eval_rough(m, s, n, front, wo, ls.wi, 1);
        if (f3_is_black(fc)) continue;
        ++*rays;
        float pass = light_transmittance(sr, s, ls);
        if (pass > 0.0f) L += fc * ls.value * (pass * normal_map_light_term(s, ls.wi));
    }
#endif
    return L;
}
#endif

#endif
