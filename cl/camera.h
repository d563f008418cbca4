/* camera.h - Mitsuba's perspective and thin-lens sensors: the camera looks along +z of its
   frame, +x is the image's left and +y its top. */
#ifndef CS_CAMERA_H
#define CS_CAMERA_H

#include "features.h"
#include "math.h"
#include "ray.h"
#include "rng.h"
#include "sampling.h"
#include "types.h"

/* (fx, fy) in [0,1)^2: film position (0,0) = top left; (lu, lw): lens sample. */
CS_INLINE Ray camera_ray(SceneInfo sc, float fx, float fy, float lu, float lw) {
    float3 lv = MAKE_FLOAT3((1.0f - 2.0f * fx) * sc.cam_params.x, (1.0f - 2.0f * fy) * sc.cam_params.y, 1.0f);
    float3 origin = f3s(0.0f);
#if CS_FEATURE_THINLENS
    if (sc.cam_params2.y != 0.0f) {
        float focus = sc.cam_params2.x;
        float3 focus_point = lv * focus;
        float lx, ly;
        sample_concentric_disk(lu, lw, &lx, &ly);
        origin = MAKE_FLOAT3(lx * sc.cam_params.w, ly * sc.cam_params.w, 0.0f);
        lv = focus_point - origin;
    }
#else
    (void)lu; (void)lw;
#endif
    float3 dl = normalize(lv);
    float3 d = f3(sc.cam_left) * dl.x + f3(sc.cam_up) * dl.y + f3(sc.cam_forward) * dl.z;
    float3 o = f3(sc.cam_origin) + f3(sc.cam_left) * origin.x + f3(sc.cam_up) * origin.y;
    /* the clip planes are at camera-space z = near_clip and z = far_clip */
    float tmin = sc.cam_params.z / dl.z;
    return make_ray(o, normalize(d), tmin, sc.cam_params2.z / dl.z);
}

/* The camera ray of one pixel sample: jittered film position, lens sample. */
CS_INLINE Ray pixel_sample_ray(SceneInfo sc, uint32_t pixel, RngStream rs) {
    uint32_t px = pixel % (uint32_t)sc.width, py = pixel / (uint32_t)sc.width;
    float fx = ((float)px + rng_uniform(rs, DIM_PIXEL_X)) / (float)sc.width;
    float fy = ((float)py + rng_uniform(rs, DIM_PIXEL_Y)) / (float)sc.height;
    return camera_ray(sc, fx, fy, rng_uniform(rs, DIM_LENS_U), rng_uniform(rs, DIM_LENS_V));
}

#endif
