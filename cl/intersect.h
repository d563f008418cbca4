/* intersect.h - ray/box, watertight ray/triangle (Woop, Benthin, Wald, JCGT 2013), and robust
   ray/sphere and ray/disk tests. */
#ifndef CS_INTERSECT_H
#define CS_INTERSECT_H

#include "math.h"
#include "ray.h"

/* Per-ray constants of the watertight test: the axis permutation and the shear. */
typedef struct {
    int kx, ky, kz;
    float sx, sy, sz;
    float3 inv_d;
} RayPre;

CS_ALWAYS_INLINE RayPre ray_precompute(Ray r) {
    RayPre p;
    float3 ad = fabs(r.d);
    p.kz = (ad.x > ad.y) ? (ad.x > ad.z ? 0 : 2) : (ad.y > ad.z ? 1 : 2);
    p.kx = p.kz == 2 ? 0 : p.kz + 1;
    p.ky = p.kx == 2 ? 0 : p.kx + 1;
    float dz = f3_get(r.d, p.kz);
    if (dz < 0.0f) { int t = p.kx; p.kx = p.ky; p.ky = t; }
    p.sx = f3_get(r.d, p.kx) / dz;
    p.sy = f3_get(r.d, p.ky) / dz;
    p.sz = 1.0f / dz;
    p.inv_d = MAKE_FLOAT3(1.0f / r.d.x, 1.0f / r.d.y, 1.0f / r.d.z);
    return p;
}

/* Slab test. The far distance is enlarged by 1 + 2 gamma(3) so that rounding never lets a ray
   slip past a box it grazes (Ize, "Robust BVH Ray Traversal", JCGT 2013). Returns the entry
   distance, or CS_INF for a miss. */
CS_ALWAYS_INLINE float intersect_box(float3 o, float3 inv_d, float3 bmin, float3 bmax, float tmin, float tmax) {
    float3 t0 = (bmin - o) * inv_d;
    float3 t1 = (bmax - o) * inv_d;
    /* per axis IEEE fmin/fmax, which drop a NaN operand: 0 * inf where the ray does not move
       along an axis and its origin lies on a box's plane. A box is never flat (bvh_build rounds
       it outwards), so at most one of t0, t1 per axis is NaN and tn, tf are NaN-free: the
       minimum and maximum over the axes then need no NaN check (cs_box_min, cs_box_max) */
    float3 tn = fmin(t0, t1), tf = fmax(t0, t1);
    float enter = cs_box_max(cs_box_max(tn.x, tn.y), cs_box_max(tn.z, tmin));
    float leave = cs_box_min(cs_box_min(tf.x, tf.y), cs_box_min(tf.z, tmax)) * (1.0f + 2.0f * cs_gamma(3));
    return enter <= leave ? enter : CS_INF;
}

/* Watertight triangle test. On a hit inside (tmin, tmax) returns 1 and the distance and the
   barycentrics of v1 and v2. Edges are evaluated without fused multiply-add (cs_fmul_rn), so
   the edge function of a shared edge is bit-for-bit the negation of its neighbour's and no ray
   passes between two triangles. */
CS_ALWAYS_INLINE int intersect_triangle(Ray r, RayPre p, float3 v0, float3 v1, float3 v2,
                                 float *t_out, float *b1_out, float *b2_out) {
    float3 a = v0 - r.o, b = v1 - r.o, c = v2 - r.o;
    float az = f3_get(a, p.kz), bz = f3_get(b, p.kz), cz = f3_get(c, p.kz);
    float ax = f3_get(a, p.kx) - p.sx * az, ay = f3_get(a, p.ky) - p.sy * az;
    float bx = f3_get(b, p.kx) - p.sx * bz, by = f3_get(b, p.ky) - p.sy * bz;
    float cx = f3_get(c, p.kx) - p.sx * cz, cy = f3_get(c, p.ky) - p.sy * cz;
    float u = cs_fmul_rn(cx, by) - cs_fmul_rn(cy, bx);
    float v = cs_fmul_rn(ax, cy) - cs_fmul_rn(ay, cx);
    float w = cs_fmul_rn(bx, ay) - cs_fmul_rn(by, ax);
    if ((u < 0.0f || v < 0.0f || w < 0.0f) && (u > 0.0f || v > 0.0f || w > 0.0f)) return 0;
    float det = u + v + w;
    if (det == 0.0f) return 0;
    float t_scaled = (u * az + v * bz + w * cz) * p.sz;
    float abs_det = fabs(det);
    float ts = det < 0.0f ? -t_scaled : t_scaled;
    if (ts <= r.tmin * abs_det || ts > r.tmax * abs_det) return 0;
    float inv = 1.0f / det;
    float t = t_scaled * inv;
    /* a conservative bound on the rounding error of t (pbrt-v3 3.9.6): a hit closer than that may
       be the ray's own surface, e.g. when its origin lies exactly in the triangle's plane */
    float max_zt = f_max(fabs(az), f_max(fabs(bz), fabs(cz))) * fabs(p.sz);
    float max_xt = f_max(fabs(ax), f_max(fabs(bx), fabs(cx)));
    float max_yt = f_max(fabs(ay), f_max(fabs(by), fabs(cy)));
    float delta_x = cs_gamma(5) * (max_xt + max_zt), delta_y = cs_gamma(5) * (max_yt + max_zt);
    float delta_z = cs_gamma(3) * max_zt;
    float delta_e = 2.0f * (cs_gamma(2) * max_xt * max_yt + delta_y * max_xt + delta_x * max_yt);
    float max_e = f_max(fabs(u), f_max(fabs(v), fabs(w)));
    float delta_t = 3.0f * (cs_gamma(3) * max_e * max_zt + delta_e * max_zt + delta_z * max_e) * fabs(inv);
    if (t <= delta_t) return 0;
    *t_out = t;
    *b1_out = v * inv;
    *b2_out = w * inv;
    return 1;
}

/* Ray/sphere with the discriminant computed as r^2 - |f - (f.d) d|^2, which keeps its precision
   when the sphere is small or far away (Haines et al., Ray Tracing Gems ch. 7). r.d is unit. */
CS_ALWAYS_INLINE int intersect_sphere(Ray r, float3 centre, float radius, float *t_out) {
    float3 f = r.o - centre;
    float b = dot(f, r.d);
    float3 l = f - r.d * b;
    float disc = radius * radius - dot(l, l);
    if (disc < 0.0f) return 0;
    float q = -b - (b >= 0.0f ? sqrt(disc) : -sqrt(disc));
    float c = dot(f, f) - radius * radius;
    float t0 = q != 0.0f ? c / q : 0.0f, t1 = q;
    if (t0 > t1) { float t = t0; t0 = t1; t1 = t; }
    if (t0 > r.tmin && t0 <= r.tmax) { *t_out = t0; return 1; }
    if (t1 > r.tmin && t1 <= r.tmax) { *t_out = t1; return 1; }
    return 0;
}

/* The disk centre + s U + t V (s^2 + t^2 <= 1). Returns (s, t) of the hit. */
CS_ALWAYS_INLINE int intersect_disk(Ray r, float3 centre, float3 U, float3 V, float *t_out, float *s_out, float *q_out) {
    float3 n = cross(U, V);
    float denom = dot(r.d, n);
    if (denom == 0.0f) return 0;
    float3 co = centre - r.o;
    float t = dot(co, n) / denom;
    if (!(t > r.tmin && t <= r.tmax)) return 0;
    /* as for triangles: a hit within the rounding error of t is the ray's own surface */
    if (t <= cs_gamma(5) * dot(fabs(co), fabs(n)) / fabs(denom)) return 0;
    float3 q = r.o + r.d * t - centre;
    float nn = dot(n, n);
    float s = dot(cross(q, V), n) / nn;
    float w = dot(cross(U, q), n) / nn;
    if (s * s + w * w > 1.0f) return 0;
    *t_out = t; *s_out = s; *q_out = w;
    return 1;
}

#endif
