/* camera.h - the camera integrators' entry points, whitted and path: samples of every pixel
   through the camera (host/render/integrators/camera.cpp), and the BVH heat map of their debug
   view. */
#ifndef CS_INTEGRATORS_CAMERA_H
#define CS_INTEGRATORS_CAMERA_H

#include "path.h"
#include "whitted.h"
#include "../bvh.h"
#include "../camera.h"
#include "../film.h"
#include "../rng.h"
#include "../scene_refs.h"
#include "../stage.h"
#include "../util/atomics.h"

#define INTEGRATOR_WHITTED 0u
#define INTEGRATOR_PATH 1u

/* The loop of every per-pixel-sample integrator: sample_count samples of pixel id from
   sample_begin, each RADIANCE(r, rs) of camera ray r with stream rs; out[id] = (sum of the finite,
   non-negative radiance, number of discarded samples), folded into the film by film_accumulate. */
#define PIXEL_SAMPLES(RADIANCE)                                                                  \
    float3 sum = f3s(0.0f);                                                                      \
    float discarded = 0.0f;                                                                      \
    uint32_t rays = 0;                                                                           \
    for (uint32_t s = sample_begin; s < sample_begin + sample_count; ++s) {                      \
        RngStream rs = rng_stream(seed, id, s);                                                  \
        Ray r = pixel_sample_ray(sc, id, rs);                                                    \
        float3 L = RADIANCE;                                                                     \
        if (radiance_ok(L)) sum += L;                                                        \
        else discarded += 1.0f;                                                                  \
    }                                                                                            \
    out[id] = f4(sum, discarded);                                                                \
    cs_atomic_add_u64(ray_count, (uint64_t)rays)

/* The camera-path tracers wait on instruction fetch and memory, not on registers: capped at 96
   registers a thread, five blocks of 128 threads fit an SM instead of four, and the path tracer
   gains 10-17% on the scenes measured (docs/benchmarks.md, "What textures cost"; Whitted, which
   shares the kernel, is not measured).
   CS_RENDER_CAMERA_REGISTERS=0 lifts the cap, for an A/B on one binary. */
#ifndef CS_RENDER_CAMERA_REGISTERS
#define CS_RENDER_CAMERA_REGISTERS 96
#endif
#if CS_RENDER_CAMERA_REGISTERS > 0
#define RENDER_CAMERA_BOUNDS CS_MAX_REGISTERS(CS_RENDER_CAMERA_REGISTERS)
#else
#define RENDER_CAMERA_BOUNDS
#endif

/* whitted and path. ray_count gets the rays traced. Items: pixels. */
CS_KERNEL RENDER_CAMERA_BOUNDS render_camera(SCENE_PARAMS, CS_GLOBAL float4 *out, CS_GLOBAL uint64_t *ray_count,
                        uint32_t sample_begin, uint32_t sample_count, uint32_t seed, uint32_t integrator,
                        int rr_depth, int envmap_nee, STAGE_RANGE) {
    STAGE_ITEM(id);
    SceneInfo sc = *info;
    SceneRefs sr = SCENE_REFS;
    PIXEL_SAMPLES(integrator == INTEGRATOR_PATH ? path_radiance(sr, sc, r, rs, &rays, sc.max_depth, rr_depth, envmap_nee)
                                                : whitted_radiance(sr, sc, r, rs, &rays));
}

/* BVH heat map: node visits of the camera ray through each pixel centre. */
CS_KERNEL bvh_heatmap(SCENE_PARAMS, CS_GLOBAL float4 *out, STAGE_RANGE) {
    STAGE_ITEM(id);
    SceneInfo sc = *info;
    (void)normals; (void)shapes; (void)materials; (void)lights; (void)light_cdf; (void)light_of_prim;
    uint32_t px = id % (uint32_t)sc.width, py = id / (uint32_t)sc.width;
    Ray r = camera_ray(sc, ((float)px + 0.5f) / (float)sc.width, ((float)py + 0.5f) / (float)sc.height, 0.5f, 0.5f);
    Hit h;
    int steps = 0;
    bvh_closest_hit(nodes, prims, instances, r, &h, &steps);
    out[id] = MAKE_FLOAT4((float)steps, 0.0f, 0.0f, 0.0f);
}

#endif
