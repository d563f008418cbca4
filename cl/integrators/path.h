/* path.h - the unbiased reference: a path tracer with next-event estimation and multiple
   importance sampling (power heuristic) between light sampling and BSDF sampling for area
   lights and for an environment map (envmap_nee: its tables, cl/envmap.h; 0 leaves it to BSDF
   sampling alone), light sampling alone for point/spot/directional lights, BSDF sampling alone for
   the constant environment (the cosine lobe is its ideal sampler), Russian roulette after
   rr_depth.
   With -DCOMPONENTS (components.h) only the paths of the chosen components add: the path's
   phase says what its vertices were so far (path_emission_class, path_nee_class). */
#ifndef CS_PATH_H
#define CS_PATH_H

#include "../textures.h"
#include "components.h"
#include "direct.h"
#include "../bvh.h"
#include "../envmap.h"
#include "../lights.h"
#include "../materials.h"
#include "../ray.h"
#include "../rng.h"
#include "../scene_refs.h"
#include "../surface.h"
#include "../types.h"

/* The phase of a path, for COMPONENTS: nothing scattered yet; the first vertex (x) scattered
   diffusely and only specular vertices since; x diffuse and another diffuse vertex since; x
   specular. */
#define PATH_AT_X 0
#define PATH_X_DIFFUSE 1
#define PATH_X_DIFFUSE_MORE 2
#define PATH_X_SPECULAR 3

/* The component of light that the ray into vertex `depth` finds (emission, environment). */
CS_INLINE uint32_t path_emission_class(int phase, int depth) {
    if (phase == PATH_AT_X) return COMPONENT_DIRECT;
    if (phase == PATH_X_SPECULAR) return COMPONENT_SPECULAR;
    if (phase == PATH_X_DIFFUSE_MORE) return COMPONENT_INDIRECT;
    return depth == 2 ? COMPONENT_DIRECT : COMPONENT_CAUSTIC; /* x's own BSDF sample, or through S+ */
}
/* The component of next-event estimation at the current vertex. */
CS_INLINE uint32_t path_nee_class(int phase) {
    return phase == PATH_AT_X ? COMPONENT_DIRECT : phase == PATH_X_SPECULAR ? COMPONENT_SPECULAR : COMPONENT_INDIRECT;
}
CS_INLINE int path_next_phase(int phase, int diffuse) {
    if (phase == PATH_AT_X) return diffuse ? PATH_X_DIFFUSE : PATH_X_SPECULAR;
    if (phase == PATH_X_DIFFUSE && diffuse) return PATH_X_DIFFUSE_MORE;
    return phase;
}


/* max_depth < 0: unlimited; rr_depth: the first depth at which Russian roulette may stop a path.
   CS_TEST_NAN_PERIOD > 0 (a define of the tests alone): every sample whose stream key is a
   multiple of it gets a NaN throughput, which the caller must discard and count. */
#ifndef CS_TEST_NAN_PERIOD
#define CS_TEST_NAN_PERIOD 0
#endif

CS_INLINE float3 path_radiance(SceneRefs sr, SceneInfo info, Ray ray, RngStream rs, uint32_t *rays,
                               int max_depth, int rr_depth, int envmap_nee) {
    float3 L = f3s(0.0f), beta = f3s(1.0f);
    /* the product of (eta_t / eta_i)^2 over the refractions so far: radiance is scaled down
       entering glass and back up leaving it, and Russian roulette on beta alone would end
       paths inside glass that carry their full weight out (Mitsuba's rule: throughput x eta^2) */
    float eta2 = 1.0f;
    int specular = 1;
    int phase = PATH_AT_X;
    (void)phase;
    float prev_pdf = 0.0f;
    float3 prev_p = ray.o;
    for (int depth = 1;; ++depth) {
        Hit h;
        ++*rays;
        if (!scene_closest_hit(sr, ray, &h, rng_bounce_key(rs, depth, DIM_MASK))) {
#if CS_FEATURE_ENV_LIGHT
            if (COMPONENT_ON(path_emission_class(phase, depth))) {
                float3 radiance;
#if CS_FEATURE_ENVMAP
                /* a map found by a BSDF sample, weighed against its own sampling */
                if (envmap_nee && info.env_texture >= 0 && !specular) {
                    float light_pdf;
                    radiance = envmap_eval_pdf(sr, info, ray.d, &light_pdf) * power_heuristic(prev_pdf, light_pdf);
                } else
#endif
                radiance = environment_radiance(sr, info, ray.d);
                L += beta * radiance;
            }
#endif
            break;
        }
        Surface s = scene_hit_surface(sr, ray, h);
        Shape sh = sr.shapes[s.shape];
        float3 wo = -ray.d;
#if CS_FEATURE_AREA_LIGHT
        if (sh.light_first >= 0 && dot(wo, s.ng) > 0.0f && COMPONENT_ON(path_emission_class(phase, depth))) {
            float w = specular ? 1.0f : power_heuristic(prev_pdf, area_light_pdf(sr, info, h, prev_p, s.p, s.ng));
            L += beta * surface_emission(sr, sh, s) * w;
        }
#endif
        if (max_depth >= 0 && depth >= max_depth) break;
        int b = depth - 1;
        Material m = surface_shade(sr, &s, wo);
        /* a rough surface's lobes about a sampled visible normal; its lights sampled too, each
           kind of sample weighted against the other (rough_direct_light, and prev_pdf below) */
        Scattering sc = material_scatter_sampled(m, s, wo, 1, rng_bounce(rs, b, DIM_MICROFACET_U), rng_bounce(rs, b, DIM_MICROFACET_V));
        int rough = 0;
        (void)rough;
#if CS_FEATURE_ROUGH
        rough = material_is_rough(m);
        /* of the class of the light its lobes would find (the next vertex's emission) */
        if (rough && COMPONENT_ON(path_emission_class(path_next_phase(phase, 0), depth + 1)))
            L += beta * rough_direct_light(sr, info, s, m, sc.n, dot(wo, s.ng) > 0.0f, wo, rs, b, rays, envmap_nee, LOBES_AND_DIFFUSE_CHOSEN, 1);
#endif
        float pd = f3_luminance(sc.diffuse);
        float total = pd;
        for (int i = 0; i < sc.count; ++i) total += f3_luminance(sc.lobe[i].weight);
        if (!(total > 0.0f)) break;
        float sel_d = pd / total;
        float side = dot(sc.n, s.ng) >= 0.0f ? 1.0f : -1.0f;
        if (pd > 0.0f && COMPONENT_ON(path_nee_class(phase))) {
            float3 f = sc.diffuse * CS_INV_PI;
#if CS_FEATURE_AREA_LIGHT
            if (info.num_area_lights > 0) {
                float prob;
                LightSample ls = sample_one_area_light(sr, info, s.p, rs, b, &prob);
                float c = dot(sc.n, ls.wi);
                if (ls.valid && prob > 0.0f && c > 0.0f && side * dot(s.ng, ls.wi) > 0.0f) {
                    ++*rays;
                    float pass = light_transmittance(sr, s, ls);
                    if (pass > 0.0f) {
                        float w = power_heuristic(prob * ls.pdf, sel_d * c * CS_INV_PI);
                        L += beta * f * ls.value * (c * w * pass / prob * normal_map_light_term(s, ls.wi) * coat_transmittance(sr, sc.coat, sc.n, ls.wi));
                    }
                }
            }
#endif
            L = add_delta_lights(sr, info, s, sc.n, side, beta * f, L, rays, sc.coat);
#if CS_FEATURE_ENVMAP
            if (envmap_nee && info.env_texture >= 0) {
                float3 wi;
                float light_pdf;
                float3 radiance = envmap_nee_sample(sr, info, s, sc.n, rs, b, &wi, &light_pdf);
                float c = dot(sc.n, wi);
                if (c > 0.0f && !f3_is_black(radiance)) {
                    ++*rays;
                    float pass = scene_transmittance(sr, spawn_ray(s, wi));
                    if (pass > 0.0f) {
                        float w = power_heuristic(light_pdf, sel_d * c * CS_INV_PI);
                        L += beta * f * radiance * (c * w * pass / light_pdf * normal_map_light_term(s, wi) * coat_transmittance(sr, sc.coat, sc.n, wi));
                    }
                }
            }
#endif
        }
        /* choose one lobe in proportion to its albedo */
        float lobe_prob;
        int lobe = choose_lobe(sc, rng_bounce(rs, b, DIM_BSDF_LOBE), &lobe_prob);
        float3 wi;
        if (lobe == -1) {
            float3 lv = sample_cosine_hemisphere(rng_bounce(rs, b, DIM_BSDF_U), rng_bounce(rs, b, DIM_BSDF_V));
            wi = to_world_frame(lv, sc.n);
            if (side * dot(s.ng, wi) <= 0.0f || lv.z <= 0.0f) break;
            beta *= sc.diffuse * (normal_map_light_term(s, wi) * coat_transmittance(sr, sc.coat, sc.n, wi) / sel_d);
            prev_pdf = sel_d * lv.z * CS_INV_PI;
            specular = 0;
            phase = path_next_phase(phase, 1);
        } else {
            wi = sc.lobe[lobe].dir;
            beta *= sc.lobe[lobe].weight * (1.0f / lobe_prob);
            beta *= normal_map_light_term(s, wi);
            eta2 *= sc.lobe[lobe].eta2;
            specular = 1;
#if CS_FEATURE_ROUGH
            if (rough) {
                /* a lobe of a rough surface: the light it finds is weighed against light sampling */
                prev_pdf = material_pdf_rough(m, s, sc.n, dot(wo, s.ng) > 0.0f, wo, wi, 1);
                specular = !(prev_pdf > 0.0f);
            }
#endif
            phase = path_next_phase(phase, 0);
        }
#if CS_TEST_NAN_PERIOD > 0
        if (depth == 1 && rs.key % (uint32_t)CS_TEST_NAN_PERIOD == 0u) beta *= cs_as_float(0x7fc00000u);
#endif
        if (!f3_is_finite(beta)) return beta;
        prev_p = s.p;
        ray = spawn_ray(s, wi);
        if (depth >= rr_depth) {
            float q = f_min(f3_max_component(beta) * eta2, 0.95f);
            if (rng_bounce(rs, b, DIM_RR) >= q) break;
            beta *= 1.0f / q;
        }
    }
    return L;
}

#endif
