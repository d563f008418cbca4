/* sampling.h - warping uniform numbers into the distributions the integrators need. */
#ifndef CS_SAMPLING_H
#define CS_SAMPLING_H

#include "math.h"

/* Shirley-Chiu concentric map of the unit square onto the unit disk. */
CS_INLINE void sample_concentric_disk(float u1, float u2, float *x, float *y) {
    float a = 2.0f * u1 - 1.0f, b = 2.0f * u2 - 1.0f;
    if (a == 0.0f && b == 0.0f) { *x = 0.0f; *y = 0.0f; return; }
    float r, phi;
    if (fabs(a) > fabs(b)) { r = a; phi = (CS_PI * 0.25f) * (b / a); }
    else { r = b; phi = CS_PI * 0.5f - (CS_PI * 0.25f) * (a / b); }
    *x = r * cos(phi);
    *y = r * sin(phi);
}
/* Cosine-weighted direction about +z; pdf = cos(theta) / pi. */
CS_INLINE float3 sample_cosine_hemisphere(float u1, float u2) {
    float x, y;
    sample_concentric_disk(u1, u2, &x, &y);
    float z = safe_sqrt(1.0f - x * x - y * y);
    return MAKE_FLOAT3(x, y, z);
}
CS_INLINE float cosine_hemisphere_pdf(float cos_theta) { return cos_theta > 0.0f ? cos_theta * CS_INV_PI : 0.0f; }
/* Uniform direction on the unit sphere; pdf = 1 / (4 pi). */
CS_INLINE float3 sample_uniform_sphere(float u1, float u2) {
    float z = 1.0f - 2.0f * u1;
    float r = safe_sqrt(1.0f - z * z);
    float phi = 2.0f * CS_PI * u2;
    return MAKE_FLOAT3(r * cos(phi), r * sin(phi), z);
}
/* Uniform barycentrics on a triangle (b1, b2; b0 = 1 - b1 - b2). */
CS_INLINE void sample_uniform_triangle(float u1, float u2, float *b1, float *b2) {
    float su = sqrt(u1);
    *b1 = 1.0f - su;
    *b2 = u2 * su;
}
/* The probability of entry i of an inclusive cdf: its step. */
CS_INLINE float cdf_step(CS_GLOBAL const float *cdf, int i) { return cdf[i] - (i > 0 ? cdf[i - 1] : 0.0f); }
/* Index of the first cdf entry above u (cdf is inclusive, cdf[n-1] = 1). */
CS_INLINE int sample_cdf(CS_GLOBAL const float *cdf, int n, float u) {
    int lo = 0, hi = n - 1;
    while (lo < hi) {
        int mid = (lo + hi) >> 1;
        if (cdf[mid] > u) hi = mid; else lo = mid + 1;
    }
    return lo;
}

#endif
