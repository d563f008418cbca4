/* sampling.h - warping uniform numbers into the distributions the integrators need. */
#ifndef CS_SAMPLING_H
#define CS_SAMPLING_H

#include "math.h"

/* sin and cos of x within [-pi/4, pi/4], where no argument reduction is needed: the float
   minimax polynomials of the classic libm's (Cephes) kernels, within 1.3 ulp at the 200,001 points tests/test_unit.cpp samples.
   PoCL's sin and cos send every argument through a general reduction routine: with it, the
   concentric map cost the path tracer 11% of its time on two cores. */
CS_INLINE void sincos_quarter(float x, float *s, float *c) {
    float x2 = x * x;
    *s = x + x * x2 * (-1.6666654611e-1f + x2 * (8.3321608736e-3f + x2 * -1.9515295891e-4f));
    *c = 1.0f - 0.5f * x2 + x2 * x2 * (4.166664568298827e-2f + x2 * (-1.388731625493765e-3f + x2 * 2.443315711809948e-5f));
}
/* Shirley-Chiu concentric map of the unit square onto the unit disk. The angle is taken within
   [-pi/4, pi/4] (the other half's pi/2 - theta swaps its cos and sin). */
CS_INLINE void sample_concentric_disk(float u1, float u2, float *x, float *y) {
    float a = 2.0f * u1 - 1.0f, b = 2.0f * u2 - 1.0f;
    if (a == 0.0f && b == 0.0f) { *x = 0.0f; *y = 0.0f; return; }
    int wide = fabs(a) > fabs(b);
    float r = wide ? a : b, c, s;
    sincos_quarter((CS_PI * 0.25f) * (wide ? b / a : a / b), &s, &c);
    *x = r * (wide ? c : s);
    *y = r * (wide ? s : c);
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
