/* microfacet.h - the GGX (Trowbridge-Reitz) microfacet distribution of roughconductor and
   roughdielectric, isotropic, as Mitsuba 3 has it: the separable Smith shadowing G(wi, wo) =
   G1(wi) G1(wo), and sampling of the visible normals (Heitz 2018), so that a sampled reflection
   carries F G1(wi) alone. Vectors are in the frame of the shading normal (z = n, the side of the
   viewer) unless said otherwise. */
#ifndef CS_MICROFACET_H
#define CS_MICROFACET_H

#include "math.h"

/* D(m): the density of microfacet normals m (|m| = 1) per unit projected area. */
CS_INLINE float ggx_d(float3 m, float alpha) {
    if (m.z <= 0.0f) return 0.0f;
    float a2 = alpha * alpha;
    float t = m.z * m.z * (a2 - 1.0f) + 1.0f;
    return a2 / (CS_PI * t * t);
}

/* Smith's G1 for direction v seen on microfacet m (0 where v is behind m or behind the surface). */
CS_INLINE float ggx_g1(float3 v, float3 m, float alpha) {
    if (dot(v, m) * v.z <= 0.0f) return 0.0f;
    float c2 = v.z * v.z;
    if (c2 >= 1.0f) return 1.0f;
    float tan2 = (1.0f - c2) / c2;
    return 2.0f / (1.0f + sqrt(1.0f + alpha * alpha * tan2));
}

/* A microfacet normal visible from v (v.z > 0), with density G1(v) max(0, v.m) D(m) / v.z. */
CS_INLINE float3 ggx_sample_visible(float3 v, float alpha, float u1, float u2) {
    float3 vh = normalize(MAKE_FLOAT3(alpha * v.x, alpha * v.y, v.z));
    float len2 = vh.x * vh.x + vh.y * vh.y;
    float3 t1 = len2 > 0.0f ? MAKE_FLOAT3(-vh.y, vh.x, 0.0f) * (1.0f / sqrt(len2)) : MAKE_FLOAT3(1.0f, 0.0f, 0.0f);
    float3 t2 = cross(vh, t1);
    float r = sqrt(u1), phi = 2.0f * CS_PI * u2;
    float p1 = r * cos(phi), p2 = r * sin(phi);
    float s = 0.5f * (1.0f + vh.z);
    p2 = (1.0f - s) * sqrt(f_max(0.0f, 1.0f - p1 * p1)) + s * p2;
    float3 nh = t1 * p1 + t2 * p2 + vh * sqrt(f_max(0.0f, 1.0f - p1 * p1 - p2 * p2));
    return normalize(MAKE_FLOAT3(alpha * nh.x, alpha * nh.y, f_max(1e-6f, nh.z)));
}

/* The visible-normal density of m seen from v, as ggx_sample_visible draws it. */
CS_INLINE float ggx_visible_pdf(float3 v, float3 m, float alpha) {
    if (v.z <= 0.0f) return 0.0f;
    return ggx_g1(v, m, alpha) * f_max(0.0f, dot(v, m)) * ggx_d(m, alpha) / v.z;
}

/* World to the frame of n (t, b from make_basis) and back. */
CS_INLINE float3 to_local_frame(float3 w, float3 n) {
    float3 t, b;
    make_basis(n, &t, &b);
    return MAKE_FLOAT3(dot(w, t), dot(w, b), dot(w, n));
}

#endif
