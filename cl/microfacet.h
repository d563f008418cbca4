/* microfacet.h - the microfacet distributions of roughconductor and roughdielectric, as Mitsuba 3
   defines them: GGX (Trowbridge-Reitz) and Beckmann, with roughness alpha_u along the shading
   frame's first tangent and alpha_v along the second (isotropic when they are equal); the
   separable Smith shadowing G(wi, wo) = G1(wi) G1(wo); and sampling of the visible normals, so that
   a sampled reflection carries F G1(wi) alone. Vectors are in the microfacet frame (x the first
   tangent, z = n, the side of the viewer) unless said otherwise.

   Beckmann's G1 is Smith's exact one (with erfc); Mitsuba evaluates a rational approximation of
   it, within 0.35%, and samples the exact visible normals, so its sampled weight and its
   evaluation differ by that much. Here the sampler (microfacet_sample_visible), the density
   (microfacet_visible_pdf) and the evaluation agree to float precision, which the chi-square
   tests check. */
#ifndef CS_MICROFACET_H
#define CS_MICROFACET_H

#include "features.h"
#include "math.h"
#include "types.h"

typedef struct {
    float ax, ay; /* alpha_u, alpha_v */
    int type;     /* MICROFACET_GGX or MICROFACET_BECKMANN (types.h) */
} Microfacet;

CS_INLINE Microfacet make_microfacet(int type, float ax, float ay) {
    Microfacet f;
    f.ax = ax;
    f.ay = ay;
    f.type = type;
    return f;
}

/* D(m): the density of microfacet normals m (|m| = 1) per unit projected area. */
CS_INLINE float microfacet_d(float3 m, Microfacet f) {
    if (m.z <= 0.0f) return 0.0f;
    float x = m.x / f.ax, y = m.y / f.ay, z2 = m.z * m.z;
#if CS_FEATURE_BECKMANN
    if (f.type == MICROFACET_BECKMANN) {
        float e = (x * x + y * y) / z2;
        return e < 80.0f ? exp(-e) / (CS_PI * f.ax * f.ay * z2 * z2) : 0.0f; /* no 0 / 0 at grazing m */
    }
#endif
    float t = x * x + y * y + z2;
    return 1.0f / (CS_PI * f.ax * f.ay * t * t);
}

/* Smith's G1 for direction v seen on microfacet m (0 where v is behind m or behind the surface). */
CS_INLINE float microfacet_g1(float3 v, float3 m, Microfacet f) {
    if (dot(v, m) * v.z <= 0.0f) return 0.0f;
    float xy = f.ax * f.ax * v.x * v.x + f.ay * f.ay * v.y * v.y;
    if (!(xy > 0.0f)) return 1.0f;
    float a2tan2 = xy / (v.z * v.z); /* (alpha tan theta)^2, alpha the roughness along v */
#if CS_FEATURE_BECKMANN
    if (f.type == MICROFACET_BECKMANN) {
        /* Lambda(a) = (exp(-a^2) / (a sqrt(pi)) - erfc(a)) / 2, a = 1 / (alpha tan theta) */
        float a = 1.0f / sqrt(a2tan2);
        if (a > 6.0f) return 1.0f;
        float lambda = 0.5f * (exp(-a * a) / (a * 1.7724538509f) - erfc(a));
        return 1.0f / (1.0f + f_max(lambda, 0.0f));
    }
#endif
    return 2.0f / (1.0f + sqrt(1.0f + a2tan2));
}

#if CS_FEATURE_BECKMANN
/* erf^-1(y) to about 2e-3 (Winitzki's closed form): the start of the Newton iteration below. */
CS_INLINE float erfinv_guess(float y) {
    float w = log(f_max(1.0f - y * y, 1e-30f));
    float t = 4.3307467508f + 0.5f * w; /* 2 / (pi a) + ln(1 - y^2) / 2, a = 0.147 */
    float r = sqrt(f_max(sqrt(f_max(t * t - w * 6.8027210884f, 0.0f)) - t, 0.0f));
    return y < 0.0f ? -r : r;
}

/* The slopes (x, y) of the Beckmann microfacets of roughness 1 seen from a direction theta from
   the normal in the xz plane (cot_theta = cot theta >= 0), a facet (-x, -y, 1) being visible in
   proportion to max(0, cot_theta - x) times the slopes' density exp(-x^2 - y^2) / pi. The two are
   independent: y is Gaussian, x has the CDF
   F(x) = [c sqrt(pi)/2 erfc(-x) + exp(-x^2)/2] / [c sqrt(pi)/2 erfc(-c) + exp(-c^2)/2]
   on x < c = cot_theta, inverted by Newton's method kept inside a shrinking bracket. Both are
   solved through erfc, which keeps its relative precision in the tails (1 + erf x, or erf y
   against 2 u - 1, would be rounding alone there, and backends' erf differ by ulps); the samples
   are kept 1e-6 off 0 and 1, as Mitsuba keeps them. */
CS_INLINE void beckmann_visible_slopes(float cot_theta, float u1, float u2, float *sx, float *sy) {
    const float half_sqrt_pi = 0.8862269255f;
    u1 = f_min(f_max(u1, 1e-6f), 1.0f - 1e-6f);
    u2 = f_min(f_max(u2, 1e-6f), 1.0f - 1e-6f);
    /* y: the Gaussian's quantile, erfc(|y|) = p = 2 min(u2, 1 - u2), two Newton steps */
    float p = 2.0f * f_min(u2, 1.0f - u2);
    float ay = fabs(erfinv_guess(1.0f - p));
    for (int i = 0; i < 2; ++i) ay = f_max(ay + (erfc(ay) - p) * half_sqrt_pi * exp(ay * ay), 0.0f);
    *sy = u2 < 0.5f ? -ay : ay;
    float c = f_min(cot_theta, 1e6f);
    float inv_norm = 1.0f / (c * half_sqrt_pi * erfc(-c) + 0.5f * exp(-c * c));
    float lo = -6.0f, hi = f_min(c, 6.0f);
    float x = f_min(f_max(erfinv_guess(2.0f * u1 - 1.0f), lo), hi);
    for (int i = 0; i < 24; ++i) {
        float e = exp(-x * x);
        float g = (c * half_sqrt_pi * erfc(-x) + 0.5f * e) * inv_norm - u1;
        if (g > 0.0f) hi = x; else lo = x;
        float density = (c - x) * e * inv_norm;
        float next = density > 0.0f ? x - g / density : 0.5f * (lo + hi);
        if (!(next > lo && next < hi)) next = 0.5f * (lo + hi);
        if (fabs(next - x) < 1e-6f * f_max(1.0f, fabs(x))) { x = next; break; }
        x = next;
    }
    *sx = x;
}
#endif

/* A microfacet normal visible from v (v.z > 0), with density G1(v) max(0, v.m) D(m) / v.z. Both
   distributions are stretched to roughness 1 along v (Heitz 2018 for GGX; Heitz and d'Eon 2014's
   slopes for Beckmann). */
CS_INLINE float3 microfacet_sample_visible(float3 v, Microfacet f, float u1, float u2) {
    float3 vh = normalize(MAKE_FLOAT3(f.ax * v.x, f.ay * v.y, v.z));
#if CS_FEATURE_BECKMANN
    if (f.type == MICROFACET_BECKMANN) {
        float sin_t = sqrt(vh.x * vh.x + vh.y * vh.y);
        float cos_phi = sin_t > 0.0f ? vh.x / sin_t : 1.0f, sin_phi = sin_t > 0.0f ? vh.y / sin_t : 0.0f;
        float sx, sy;
        beckmann_visible_slopes(sin_t > 0.0f ? vh.z / sin_t : 1e6f, u1, u2, &sx, &sy);
        /* the slopes turned to v's azimuth, then unstretched */
        float rx = cos_phi * sx - sin_phi * sy, ry = sin_phi * sx + cos_phi * sy;
        return normalize(MAKE_FLOAT3(-f.ax * rx, -f.ay * ry, 1.0f));
    }
#endif
    float len2 = vh.x * vh.x + vh.y * vh.y;
    float3 t1 = len2 > 0.0f ? MAKE_FLOAT3(-vh.y, vh.x, 0.0f) * (1.0f / sqrt(len2)) : MAKE_FLOAT3(1.0f, 0.0f, 0.0f);
    float3 t2 = cross(vh, t1);
    float r = sqrt(u1), phi = 2.0f * CS_PI * u2;
    float p1 = r * cos(phi), p2 = r * sin(phi);
    float s = 0.5f * (1.0f + vh.z);
    p2 = (1.0f - s) * sqrt(f_max(0.0f, 1.0f - p1 * p1)) + s * p2;
    float3 nh = t1 * p1 + t2 * p2 + vh * sqrt(f_max(0.0f, 1.0f - p1 * p1 - p2 * p2));
    return normalize(MAKE_FLOAT3(f.ax * nh.x, f.ay * nh.y, f_max(1e-6f, nh.z)));
}

/* The visible-normal density of m seen from v, as microfacet_sample_visible draws it. */
CS_INLINE float microfacet_visible_pdf(float3 v, float3 m, Microfacet f) {
    if (v.z <= 0.0f) return 0.0f;
    return microfacet_g1(v, m, f) * f_max(0.0f, dot(v, m)) * microfacet_d(m, f) / v.z;
}

/* A local frame (t, b, n): world to it and back. */
typedef struct {
    float3 t, b, n;
} Frame;

CS_INLINE float3 to_frame(Frame fr, float3 w) { return MAKE_FLOAT3(dot(w, fr.t), dot(w, fr.b), dot(w, fr.n)); }
CS_INLINE float3 from_frame(Frame fr, float3 l) { return fr.t * l.x + fr.b * l.y + fr.n * l.z; }

/* The frame of normal n whose first axis is the part of `tangent` across n (Mitsuba's shading
   frame, tangent its dp/du), or any frame of n where that part vanishes. */
CS_INLINE Frame tangent_frame(float3 n, float3 tangent) {
    Frame fr;
    fr.n = n;
    float3 t = tangent - n * dot(n, tangent);
    float lt2 = dot(t, t), l2 = dot(tangent, tangent);
    /* a part across n of at least 1e-4 of the tangent's length, or float rounding decides it */
    if (l2 > 0.0f && l2 < 1e30f && lt2 > 1e-8f * l2) {
        fr.t = t * (1.0f / sqrt(lt2));
        fr.b = cross(n, fr.t);
    } else {
        make_basis(n, &fr.t, &fr.b);
    }
    return fr;
}

#endif
