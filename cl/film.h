/* film.h - the film on the device: per pixel the sum of radiance in double and the number of
   samples kept (non-finite samples are discarded and left out of the mean). Integrators that
   estimate per pixel write a launch's float sums (r, g, b, discarded) and film_accumulate folds
   them in, so the image stays on the device until one is wanted. Adding float sums into double
   in launch order is exactly what the host fold did, so the image is the same bit for bit. */
#ifndef CS_FILM_H
#define CS_FILM_H

#include "math.h"
#include "stage.h"
#include "util/atomics.h"

/* A pixel's radiance is kept when finite and non-negative; otherwise it is a discarded sample. */
CS_INLINE int radiance_ok(float3 L) { return f3_is_finite(L) && L.x >= 0.0f && L.y >= 0.0f && L.z >= 0.0f; }
/* What a per-pixel stage writes: (L, w), or (0, 1) for a discarded sample (the film counts w). */
CS_INLINE float4 pixel_value(float3 L, float w) { return radiance_ok(L) ? f4(L, w) : f4(f3s(0.0f), 1.0f); }
/* Adds L to what an earlier stage wrote for the pixel (its discarded count kept). */
CS_INLINE void pixel_add(CS_GLOBAL float4 *out, uint32_t id, float3 L) {
    float4 o = out[id];
    out[id] = radiance_ok(L) ? f4(f3(o) + L, o.w) : f4(f3s(0.0f), 1.0f);
}

/* A render over several devices (host/render/unit_render.h) keeps each worker's finished units
   here in fixed point: a value v as round(v 2^32) in an unsigned 64-bit sum (the light tracer's
   FIXED_SCALE). A sum that would pass 2^64 - 1 is held there, and counted in saturated[0] when it
   gets there. */
CS_INLINE void fixed_add_held(CS_GLOBAL uint64_t *sum, uint64_t v, CS_GLOBAL uint32_t *saturated) {
    uint64_t old = *sum, s = old + v;
    if (s < v) s = ~(uint64_t)0;
    if (s == ~(uint64_t)0 && old != ~(uint64_t)0) atomic_inc_u32(saturated);  /* once, as it gets there */
    *sum = s;
}

/* A light-tracing unit's film (already fixed point) into the worker's. */
CS_KERNEL film_add_fixed(CS_GLOBAL uint64_t *fixed, CS_GLOBAL uint32_t *saturated, CS_GLOBAL const uint64_t *unit, STAGE_RANGE) {
    STAGE_ITEM(i);
    fixed_add_held(&fixed[i], unit[i], saturated);
}

#if CS_HAS_FP64
/* A per-pixel unit's film (film_accumulate's sums, each >= 0) and kept samples into the worker's. */
CS_KERNEL film_fold_fixed(CS_GLOBAL uint64_t *fixed, CS_GLOBAL uint32_t *kept_total, CS_GLOBAL uint32_t *saturated,
                          CS_GLOBAL const double *film, CS_GLOBAL const uint32_t *kept, STAGE_RANGE) {
    STAGE_ITEM(i);
    for (uint32_t c = 0u; c < 3u; ++c) {
        double x = film[3u * i + c] * 4294967296.0 + 0.5;
        uint64_t v = (uint64_t)0;
        if (x >= 18446744073709551616.0) {
            v = ~(uint64_t)0; /* the sum reaches the limit */
        } else if (x >= 1.0) {
            v = (uint64_t)x;
        }
        fixed_add_held(&fixed[3u * i + c], v, saturated);
    }
    kept_total[i] += kept[i];
}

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
