/* eye_pass.h - the eye pass of every photon mapper: a sample of each pixel through the eye's
   specular tree, its diffuse hits kept as hit points for a later stage (the density estimate,
   the final gather, progressive photon mapping's statistics). */
#ifndef CS_EYE_PASS_H
#define CS_EYE_PASS_H

#include "hit_point.h"
#include "../camera.h"
#include "../film.h"
#include "../integrators/whitted.h"
#include "../rng.h"
#include "../scene_refs.h"
#include "../stage.h"
#include "../util/atomics.h"

/* pm and pm_direct, stage 1: one sample of pixel id through the eye's specular tree. out[id]
   gets what ray tracing sees (emission; with DIFFUSE_DIRECT in mode, direct light at the diffuse
   hits) and the number of discarded samples; the diffuse hits go to points, their count to
   point_count[id], the hits that did not fit to dropped. With `append` (ppm's further eye
   samples) the sample adds to what earlier ones left: its hit points go to the `slots` after the
   pixel's point_count[id], its radiance and discarded count add to out[id]. Items: pixels. */
CS_KERNEL eye_hit_points(SCENE_PARAMS, CS_GLOBAL HitPoint *points, CS_GLOBAL uint32_t *point_count,
                         CS_GLOBAL uint32_t *dropped, CS_GLOBAL float4 *out, CS_GLOBAL uint64_t *ray_count,
                         uint32_t sample, uint32_t seed, uint32_t mode, uint32_t slots, uint32_t append, STAGE_RANGE) {
    STAGE_ITEM(id);
    SceneInfo sc = *info;
    SceneRefs sr = SCENE_REFS;
    HitPointSink sink;
    uint32_t first = append ? point_count[id] : 0u;
    sink.points = points + first * (uint32_t)sc.width * (uint32_t)sc.height;
    sink.stride = (uint32_t)sc.width * (uint32_t)sc.height;
    sink.pixel = id;
    sink.slots = slots;
    sink.n = 0u;
    sink.dropped = 0u;
    uint32_t rays = 0;
    RngStream rs = rng_stream(seed, id, sample);
    Ray r = pixel_sample_ray(sc, id, rs);
    /* the mode's constant bits select a compiled variant; DIFFUSE_SAMPLE_ROUGH stays a runtime bit
       (every photon mapper sets it: a smooth-counterpart eye stays one host change away) */
    int rough = (int)(mode & DIFFUSE_SAMPLE_ROUGH);
    uint32_t fixed = mode & ~DIFFUSE_SAMPLE_ROUGH;
    float3 L = fixed == (DIFFUSE_DIRECT | DIFFUSE_HIT_POINTS)
                   ? specular_tree_radiance(sr, sc, r, rs, &rays, DIFFUSE_DIRECT | DIFFUSE_HIT_POINTS | rough, &sink)
               : fixed == (DIFFUSE_HIT_POINTS | DIFFUSE_EMISSION_BY_PHOTONS)
                   ? specular_tree_radiance(sr, sc, r, rs, &rays, DIFFUSE_HIT_POINTS | DIFFUSE_EMISSION_BY_PHOTONS | rough, &sink)
                   : specular_tree_radiance(sr, sc, r, rs, &rays, DIFFUSE_HIT_POINTS | rough, &sink);
    int ok = radiance_ok(L);
    float4 v = pixel_value(L, 0.0f);
    if (append) {
        float4 o = out[id];
        v = MAKE_FLOAT4(o.x + v.x, o.y + v.y, o.z + v.z, o.w + v.w);
    }
    out[id] = v;
    point_count[id] = first + (ok ? sink.n : 0u);
    if (sink.dropped) cs_atomic_add_u32(dropped, sink.dropped);
    cs_atomic_add_u64(ray_count, (uint64_t)rays);
}

#endif
