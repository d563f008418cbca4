/* lights.h - sampling the lights from a shading point: area lights (triangle, sphere, disk,
   sampled uniformly by area), point, spot (Mitsuba's linear fall-off) and directional lights. */
#ifndef CS_LIGHTS_H
#define CS_LIGHTS_H

#include "features.h"
#include "math.h"
#include "ray.h"
#include "sampling.h"
#include "types.h"

typedef struct {
    float3 wi;        /* unit direction towards the light */
    float3 target;    /* the point to aim the shadow ray at (offset off the light's surface) */
    float3 value;     /* Le cos_l / (pdf_area d^2), or intensity / d^2: the estimate of Li */
    float pdf;        /* solid-angle pdf of wi, for MIS (0 for delta lights) */
    int infinite;     /* directional: the shadow ray has no end */
    int valid;
} LightSample;

/* A uniform point on an emitting primitive: position, its error bound, unit normal, area. */
CS_INLINE void sample_prim_area(Prim pr, int flags, float u1, float u2,
                                float3 *p, float3 *err, float3 *n, float *area) {
    int kind = cs_as_int(pr.b.w);
#if CS_FEATURE_ANALYTIC
    if (kind == PRIM_SPHERE) {
        float3 c = f3(pr.a);
        float radius = pr.b.x;
        float3 dir = sample_uniform_sphere(u1, u2);
        float3 lv = dir * radius;
        *p = c + lv;
        *err = fabs(lv) * cs_gamma(5) + fabs(*p) * cs_gamma(2);
        *n = (flags & SHAPE_FLIP_NORMALS) ? -dir : dir;
        *area = 4.0f * CS_PI * radius * radius;
        return;
    }
    if (kind == PRIM_DISK) {
        float3 c = f3(pr.a), U = f3(pr.b), V = f3(pr.c);
        float x, y;
        sample_concentric_disk(u1, u2, &x, &y);
        float3 su = U * x, sv = V * y;
        *p = c + su + sv;
        *err = (fabs(c) + fabs(su) + fabs(sv)) * cs_gamma(4);
        float3 cr = cross(U, V);
        *area = CS_PI * length(cr);
        *n = normalize(cr);
        if (flags & SHAPE_FLIP_NORMALS) *n = -*n;
        return;
    }
#endif
    (void)kind;
    float3 v0 = f3(pr.a), v1 = f3(pr.b), v2 = f3(pr.c);
    float b1, b2;
    sample_uniform_triangle(u1, u2, &b1, &b2);
    float b0 = 1.0f - b1 - b2;
    float3 p0 = v0 * b0, p1 = v1 * b1, p2 = v2 * b2;
    *p = p0 + p1 + p2;
    *err = (fabs(p0) + fabs(p1) + fabs(p2)) * cs_gamma(7);
    float3 cr = cross(v1 - v0, v2 - v0);
    *area = 0.5f * length(cr);
    *n = normalize(cr);
}

/* The probability with which an area light is picked: the step of the inclusive cdf at i. */
CS_INLINE float light_pick_prob(CS_GLOBAL const float *cdf, int i) { return cdf[i] - (i > 0 ? cdf[i - 1] : 0.0f); }

CS_INLINE LightSample sample_light(CS_GLOBAL const Light *lights, CS_GLOBAL const Prim *prims,
                                   CS_GLOBAL const Shape *shapes, int index, float3 p, float u1, float u2) {
    LightSample ls;
    ls.valid = 0;
    ls.infinite = 0;
    ls.pdf = 0.0f;
    ls.value = f3s(0.0f);
    ls.wi = MAKE_FLOAT3(0.0f, 0.0f, 1.0f);
    ls.target = p;
    Light l = lights[index];
#if CS_FEATURE_AREA_LIGHT
    if (l.type == LIGHT_AREA) {
        Prim pr = prims[l.prim];
        Shape sh = shapes[cs_as_int(pr.a.w)];
        float3 q, err, n;
        float area;
        sample_prim_area(pr, sh.flags, u1, u2, &q, &err, &n, &area);
        float3 d = q - p;
        float dist2 = dot(d, d);
        if (!(dist2 > 0.0f) || !(area > 0.0f)) return ls;
        float dist = sqrt(dist2);
        float3 wi = d * (1.0f / dist);
        float cos_l = -dot(n, wi);
        if (cos_l <= 0.0f) return ls; /* emits from its front side only */
        ls.wi = wi;
        ls.target = offset_ray_origin(q, err, n, -wi);
        ls.pdf = dist2 / (cos_l * area);
        ls.value = f3(l.intensity) * (1.0f / ls.pdf);
        ls.valid = 1;
        return ls;
    }
#else
    (void)prims; (void)shapes;
#endif
#if CS_FEATURE_DELTA_LIGHT
    if (l.type == LIGHT_DIRECTIONAL) {
        ls.wi = -f3(l.axis);
        ls.value = f3(l.intensity);
        ls.infinite = 1;
        ls.valid = 1;
        return ls;
    }
    {
        float3 d = f3(l.position) - p;
        float dist2 = dot(d, d);
        if (!(dist2 > 0.0f)) return ls;
        float3 wi = d * (1.0f / sqrt(dist2));
        float falloff = 1.0f;
        if (l.type == LIGHT_SPOT) {
            float cos_theta = -dot(wi, f3(l.axis));
            if (cos_theta <= l.params.x) return ls;
            float theta = acos(f_min(cos_theta, 1.0f));
            float cutoff = l.params.y, beam = l.params.z;
            if (theta > beam) falloff = (cutoff - theta) / (cutoff - beam);
        }
        ls.wi = wi;
        ls.target = f3(l.position);
        ls.value = f3(l.intensity) * (falloff / dist2);
        ls.valid = 1;
        return ls;
    }
#else
    return ls;
#endif
}

#endif
