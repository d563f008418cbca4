/* film.h - the film on the device: per pixel the sum of radiance in double and the number of
   samples kept (non-finite samples are discarded and left out of the mean). Integrators that
   estimate per pixel write a launch's float sums (r, g, b, discarded) and film_accumulate folds
   them in, so the image stays on the device until one is wanted. Adding float sums into double
   in launch order is exactly what the host fold did, so the image is the same bit for bit. */
#ifndef CS_FILM_H
#define CS_FILM_H

#include "math.h"
#include "stage.h"

/* A pixel's radiance is kept when finite and non-negative; otherwise it is a discarded sample. */
CS_INLINE int radiance_ok(float3 L) { return f3_is_finite(L) && L.x >= 0.0f && L.y >= 0.0f && L.z >= 0.0f; }
/* What a per-pixel stage writes: (L, w), or (0, 1) for a discarded sample (the film counts w). */
CS_INLINE float4 pixel_value(float3 L, float w) { return radiance_ok(L) ? f4(L, w) : f4(f3s(0.0f), 1.0f); }
/* Adds L to what an earlier stage wrote for the pixel (its discarded count kept). */
CS_INLINE void pixel_add(CS_GLOBAL float4 *out, uint32_t id, float3 L) {
    float4 o = out[id];
    out[id] = radiance_ok(L) ? f4(f3(o) + L, o.w) : f4(f3s(0.0f), 1.0f);
}

#if CS_HAS_FP64
CS_KERNEL film_accumulate(CS_GLOBAL double *film, CS_GLOBAL uint32_t *kept, CS_GLOBAL const float4 *sums,
                          uint32_t samples, STAGE_RANGE) {
    STAGE_ITEM(i);
    float4 s = sums[i];
    film[3u * i] += (double)s.x;
    film[3u * i + 1u] += (double)s.y;
    film[3u * i + 2u] += (double)s.z;
    kept[i] += samples - (uint32_t)s.w;
}
#endif

#endif
