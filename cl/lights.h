/* lights.h - sampling the lights from a shading point: area lights (triangle, sphere, disk,
   sampled uniformly by area, or, where the radiance is a texture, following it), point, spot
   (Mitsuba's linear fall-off) and directional lights.

   A textured area light (Mitsuba's area emitter with a texture as its radiance) emits the texture's
   value at the point's uv. Its points are drawn through a grid over the primitive's sample space
   (the unit square sample_prim_area maps onto the surface uniformly by area): grid_n^2 cells,
   each as likely as the luminance the host integrated over it, floored at 1% of the light's mean
   (host/scene/textured_lights.cpp), a point uniform within its cell. The density of a point is then its cell's probability x grid_n^2 per unit of
   sample space, and that / area per unit area; prim_sample_coords inverts the map, so that a ray
   that hits the light finds the density with which light sampling would have drawn that point
   (the path tracer's MIS weight). */
#ifndef CS_LIGHTS_H
#define CS_LIGHTS_H

#include "features.h"
#include "math.h"
#include "ray.h"
#include "sampling.h"
#include "scene_refs.h"
#include "textures.h"
#include "types.h"

typedef struct {
    float3 wi;        /* unit direction towards the light */
    float3 target;    /* the point to aim the shadow ray at (offset off the light's surface) */
    float3 value;     /* Le cos_l / (pdf_area d^2), or intensity / d^2: the estimate of Li */
    float pdf;        /* solid-angle pdf of wi, for MIS (0 for delta lights) */
    float pdf_area;   /* an area light's: the point's pdf per unit area (the light's choice not included) */
    int infinite;     /* directional: the shadow ray has no end */
    int valid;
} LightSample;

/* A uniform point on an emitting primitive: position, its error bound, unit normal, area, and the
   hit parameters a ray would find there (Hit.u, Hit.v: a triangle's barycentrics b1, b2, a disk's
   (s, t); unused for a sphere). */
CS_INLINE void sample_prim_area(Prim pr, int flags, float u1, float u2, float3 *p, float3 *err, float3 *n, float *area,
                                float *hu, float *hv) {
    int kind = cs_as_int(pr.b.w);
    *hu = *hv = 0.0f;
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
        *hu = x;
        *hv = y;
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
    *hu = b1;
    *hv = b2;
}

/* The inverse of sample_prim_area: the sample-space point (u1, u2) of surface point p (hit
   parameters hu, hv) of a primitive. */
CS_INLINE void prim_sample_coords(Prim pr, float3 p, float hu, float hv, float *u1, float *u2) {
    int kind = cs_as_int(pr.b.w);
    (void)p; (void)kind;
#if CS_FEATURE_ANALYTIC
    if (kind == PRIM_SPHERE) {
        /* sample_uniform_sphere: z = 1 - 2 u1, phi = 2 pi u2 */
        float3 d = normalize(p - f3(pr.a));
        *u1 = f_min(f_max(0.5f * (1.0f - d.z), 0.0f), 1.0f);
        float phi = atan2(d.y, d.x) * (0.5f * CS_INV_PI);
        *u2 = phi < 0.0f ? phi + 1.0f : phi;
        return;
    }
    if (kind == PRIM_DISK) {
        /* Shirley and Chiu's concentric map backwards: the sector tells which of a, b was r */
        float x = hu, y = hv, r = sqrt(x * x + y * y), a, b;
        if (r == 0.0f) { a = b = 0.0f; }
        else if (fabs(x) >= fabs(y)) {
            a = x >= 0.0f ? r : -r;
            b = a * atan(y / x) * (4.0f * CS_INV_PI);
        } else {
            b = y >= 0.0f ? r : -r;
            a = b * (2.0f - atan2(y * (b > 0.0f ? 1.0f : -1.0f), x * (b > 0.0f ? 1.0f : -1.0f)) * (4.0f * CS_INV_PI));
        }
        *u1 = 0.5f * (a + 1.0f);
        *u2 = 0.5f * (b + 1.0f);
        return;
    }
#endif
    /* sample_uniform_triangle: b1 = 1 - sqrt(u1), b2 = u2 sqrt(u1) */
    float s = 1.0f - hu;
    *u1 = s * s;
    *u2 = s > 0.0f ? hv / s : 0.0f;
}

/* A textured light's sampling grid (tables at g: the inclusive cdf over its n rows, then each
   row's inclusive cdf over its n cells; a row is a range of u2, a cell one of u1 in it). */
CS_INLINE float grid_remap(CS_GLOBAL const float *cdf, int i, float u) {
    float lo = i > 0 ? cdf[i - 1] : 0.0f, w = cdf[i] - lo;
    return f_min(w > 0.0f ? (u - lo) / w : 0.5f, 0.99999994f);
}
/* Draws a cell with (u1, u2) and moves them into it, each sample reused inside its row or cell;
   returns the density of the new point per unit of sample space. */
CS_INLINE float light_grid_sample(CS_GLOBAL const float *g, int n, float *u1, float *u2) {
    int y = sample_cdf(g, n, *u2);
    CS_GLOBAL const float *row = g + n + y * n;
    int x = sample_cdf(row, n, *u1);
    float density = cdf_step(g, y) * cdf_step(row, x) * (float)(n * n);
    *u2 = ((float)y + grid_remap(g, y, *u2)) / (float)n;
    *u1 = ((float)x + grid_remap(row, x, *u1)) / (float)n;
    return density;
}
/* The density light_grid_sample gives the sample-space point (u1, u2). */
CS_INLINE float light_grid_density(CS_GLOBAL const float *g, int n, float u1, float u2) {
    int x = (int)(u1 * (float)n), y = (int)(u2 * (float)n);
    x = x < 0 ? 0 : (x >= n ? n - 1 : x);
    y = y < 0 ? 0 : (y >= n ? n - 1 : y);
    return cdf_step(g, y) * cdf_step(g + n + y * n, x) * (float)(n * n);
}

/* The density per unit area with which sampling area light l draws the point p (hit parameters
   hu, hv) of its primitive pr: 1 / area, or through its grid. */
CS_INLINE float area_light_position_pdf(SceneRefs sr, Light l, Prim pr, float3 p, float hu, float hv) {
    float density = 1.0f;
#if CS_FEATURE_TEXTURES
    if (l.grid_offset >= 0) {
        float u1, u2;
        prim_sample_coords(pr, p, hu, hv, &u1, &u2);
        density = light_grid_density(sr.light_cdf + l.grid_offset, l.grid_n, u1, u2);
    }
#else
    (void)sr; (void)pr; (void)p; (void)hu; (void)hv;
#endif
    return l.area > 0.0f ? density / l.area : 0.0f;
}

/* The radiance a shape emits at a surface point with texture coordinates (u, v): its constant,
   or its texture's value there (cl/textures.h). */
CS_INLINE float3 shape_radiance(SceneRefs sr, Shape sh, float u, float v) {
#if CS_FEATURE_TEXTURES
    if (sh.radiance_texture >= 0) { /* a negative texel emits nothing */
        float3 c = texture_eval(sr.textures + sh.radiance_texture, sr.texels, u, v);
        return MAKE_FLOAT3(f_max(c.x, 0.0f), f_max(c.y, 0.0f), f_max(c.z, 0.0f));
    }
#else
    (void)sr; (void)u; (void)v;
#endif
    return f3(sh.radiance);
}
/* What an emitting surface a ray hit sends back along it (s's uv from scene_surface). */
CS_INLINE float3 surface_emission(SceneRefs sr, Shape sh, Surface s) { return shape_radiance(sr, sh, s.u, s.v); }
/* What area light l (a primitive of shape sh) emits at the point q, hit parameters (hu, hv),
   that sample_prim_area drew on it: light sampling's and photon emission's. */
CS_INLINE float3 light_point_radiance(SceneRefs sr, Light l, Shape sh, float3 q, float hu, float hv) {
#if CS_FEATURE_TEXTURES
    if (sh.radiance_texture >= 0) {
        float u, v;
        hit_uv(sr.prims, sr.shapes, sr.uvs, l.prim, q, hu, hv, &u, &v);
        return shape_radiance(sr, sh, u, v);
    }
#else
    (void)sr; (void)l; (void)q; (void)hu; (void)hv;
#endif
    return f3(sh.radiance);
}

/* The probability with which an area light is picked: the step of the inclusive cdf at i. */
CS_INLINE float light_pick_prob(CS_GLOBAL const float *cdf, int i) { return cdf_step(cdf, i); }

/* The solid-angle pdf with which next-event estimation picks point q (normal nq) of the
   primitive that hit h found, shading point p, light selection included. */
CS_INLINE float area_light_pdf(SceneRefs sr, SceneInfo info, Hit h, float3 p, float3 q, float3 nq) {
    int li = sr.light_of_prim[h.prim];
    if (li < 0 || info.num_area_lights == 0) return 0.0f;
    float prob = light_pick_prob(sr.light_cdf, li);
    float3 d = q - p;
    float dist2 = dot(d, d);
    float cos_l = fabs(dot(nq, d)) / sqrt(dist2);
    Light l = sr.lights[li];
    float pdf_area = area_light_position_pdf(sr, l, sr.prims[h.prim], q, h.u, h.v);
    return cos_l > 0.0f ? prob * pdf_area * dist2 / cos_l : 0.0f;
}

/* A point on light `index` seen from p, drawn with (u1, u2): for an area light, its direction,
   solid-angle pdf (the light's choice not included) and radiance / pdf. */
CS_INLINE LightSample sample_light(SceneRefs sr, int index, float3 p, float u1, float u2) {
    LightSample ls;
    ls.valid = 0;
    ls.infinite = 0;
    ls.pdf = 0.0f;
    ls.pdf_area = 0.0f;
    ls.value = f3s(0.0f);
    ls.wi = MAKE_FLOAT3(0.0f, 0.0f, 1.0f);
    ls.target = p;
    Light l = sr.lights[index];
#if CS_FEATURE_AREA_LIGHT
    if (l.type == LIGHT_AREA) {
        Prim pr = sr.prims[l.prim];
        Shape sh = sr.shapes[cs_as_int(pr.a.w)];
        float density = 1.0f; /* per unit of sample space */
#if CS_FEATURE_TEXTURES
        if (l.grid_offset >= 0) density = light_grid_sample(sr.light_cdf + l.grid_offset, l.grid_n, &u1, &u2);
#endif
        float3 q, err, n;
        float area, hu, hv;
        sample_prim_area(pr, sh.flags, u1, u2, &q, &err, &n, &area, &hu, &hv);
        float3 d = q - p;
        float dist2 = dot(d, d);
        if (!(dist2 > 0.0f) || !(area > 0.0f) || !(density > 0.0f)) return ls;
        float dist = sqrt(dist2);
        float3 wi = d * (1.0f / dist);
        float cos_l = -dot(n, wi);
        if (cos_l <= 0.0f) return ls; /* emits from its front side only */
        float3 Le = light_point_radiance(sr, l, sh, q, hu, hv);
        ls.wi = wi;
        ls.target = offset_ray_origin(q, err, n, -wi);
        ls.pdf_area = density / area;
        ls.pdf = dist2 / cos_l * ls.pdf_area;
        ls.value = Le * (1.0f / ls.pdf);
        ls.valid = 1;
        return ls;
    }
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
