/* surface.h - what a ray hit: position with its error bound, normals, shape and material. */
#ifndef CS_SURFACE_H
#define CS_SURFACE_H

#include "features.h"
#include "math.h"
#include "ray.h"
#include "types.h"

typedef struct {
    float3 p;      /* hit position, recomputed from the surface parameters, not o + t d */
    float3 err;    /* absolute error bound of p per axis */
    float3 ng;     /* geometric normal (unit), pointing to the shape's outside/front side */
    float3 ns;     /* shading normal (unit): on the same side as ng as surface_from_hit makes it; a
                      normal or bump map (surface_shade) may tilt it past ng's horizon */
    int shape;
    int prim_id;   /* id in load order */
    float u, v;    /* texture coordinates as Mitsuba 3 defines them: surface_from_hit gives a
                      triangle's barycentric ones and a disk's; scene_surface a mesh's stored
                      ones and a sphere's */
#if CS_SURFACE_TANGENTS
    float3 dpdu, dpdv; /* the surface's derivatives along u and v (not unit; Mitsuba's dp/du and
                          dp/dv): a normal map's x axis, a bump map's surface, an anisotropic
                          material's first tangent; zero where the uvs span no area (any frame
                          is picked then) */
#endif
#if CS_FEATURE_NORMAL_MAPS
    float3 ns_unmapped;    /* the shading normal before a normal map replaced ns (= ns without one) */
    float shadow_a2; /* the normal map's shadowing term's alpha^2, 0 for none (normal_map_light_term) */
#endif
} Surface;

/* The normal-map fields of a Surface that no map has touched (its normals ng and ns set): what
   normal_map_light_term reads. Every Surface is made so (surface_from_hit, and by hand). */
CS_INLINE void surface_unmapped(Surface *s) {
#if CS_SURFACE_TANGENTS
    s->dpdu = s->dpdv = f3s(0.0f);
#endif
#if CS_FEATURE_NORMAL_MAPS
    s->ns_unmapped = s->ns;
    s->shadow_a2 = 0.0f;
#else
    (void)s;
#endif
}

/* Mitsuba's disk's texture coordinates at c + s U + t V: u the radius, v the angle from the
   object's +x, over 2 pi, in [0, 1) */
CS_INLINE void disk_uv(float s, float t, float *u, float *v) {
    *u = sqrt(s * s + t * t);
    *v = atan2(t, s) * (0.5f * CS_INV_PI);
    if (*v < 0.0f) *v += 1.0f;
}

/* Mitsuba's sphere's texture coordinates of direction d from its centre in its object frame
   (PrimUVs: x and y axes, and whether to_world mirrors): u = phi / 2 pi from +x towards +y, v =
   theta / pi from +z. */
CS_INLINE void sphere_uv(PrimUVs frame, float3 d, float *u, float *v) {
    float3 X = f3(frame.uv01), Y = f3(frame.uv2), Z = cross(X, Y) * frame.uv01.w;
    float x = dot(d, X), y = dot(d, Y), z = dot(d, Z), len = sqrt(x * x + y * y + z * z);
    float phi = atan2(y, x);
    if (phi < 0.0f) phi += 2.0f * CS_PI;
    *u = phi * (0.5f * CS_INV_PI);
    *v = len > 0.0f ? acos(fmin(1.0f, fmax(-1.0f, z / len))) * CS_INV_PI : 0.0f;
}

CS_INLINE Surface surface_from_hit(CS_GLOBAL const Prim *prims, CS_GLOBAL const Shape *shapes,
                                   CS_GLOBAL const PrimNormals *normals, Ray r, Hit h) {
    Surface s;
    Prim pr = prims[h.prim];
    s.shape = cs_as_int(pr.a.w);
    s.prim_id = cs_as_int(pr.c.w);
    Shape sh = shapes[s.shape];
    int kind = cs_as_int(pr.b.w);
#if CS_FEATURE_ANALYTIC
    if (kind == PRIM_SPHERE) {
        float3 c = f3(pr.a);
        float radius = pr.b.x;
        float3 lv = r.o + r.d * h.t - c;
        /* re-project onto the sphere: the error is then a few ulps of the local position */
        float len = length(lv);
        lv = len > 0.0f ? lv * (radius / len) : MAKE_FLOAT3(0.0f, 0.0f, radius);
        s.p = c + lv;
        s.err = fabs(lv) * cs_gamma(5) + fabs(s.p) * cs_gamma(2);
        s.ng = lv * (1.0f / radius);
        s.ng = normalize(s.ng);
        /* scene_surface gives the uv, in the sphere's object frame */
        s.u = 0.0f;
        s.v = 0.0f;
        if (sh.flags & SHAPE_FLIP_NORMALS) s.ng = -s.ng;
        s.ns = s.ng;
        surface_unmapped(&s); /* scene_surface: dp/du and dp/dv from the sphere's object frame */
        return s;
    }
    if (kind == PRIM_DISK) {
        float3 c = f3(pr.a), U = f3(pr.b), V = f3(pr.c);
        float3 su = U * h.u, sv = V * h.v;
        s.p = c + su + sv;
        s.err = (fabs(c) + fabs(su) + fabs(sv)) * cs_gamma(4);
        s.ng = normalize(cross(U, V));
        disk_uv(h.u, h.v, &s.u, &s.v);
        if (sh.flags & SHAPE_FLIP_NORMALS) s.ng = -s.ng;
        s.ns = s.ng;
        surface_unmapped(&s);
#if CS_SURFACE_TANGENTS
        /* Mitsuba's disk: u the radius, v the angle; dp/du and dp/dv the object's radial and
           tangential unit directions (cos phi, sin phi, 0) and (-sin phi, cos phi, 0) mapped by
           to_world */
        s.dpdu = s.u > 0.0f ? (su + sv) * (1.0f / s.u) : U;
        s.dpdv = s.u > 0.0f ? (V * h.u - U * h.v) * (1.0f / s.u) : V;
#endif
        return s;
    }
#endif
    (void)kind;
    float3 v0 = f3(pr.a), v1 = f3(pr.b), v2 = f3(pr.c);
    float b1 = h.u, b2 = h.v, b0 = 1.0f - b1 - b2;
    /* relative to v0: the products are small, so far from the origin the only large rounding is
       the final addition (pbrt's b0 v0 + b1 v1 + b2 v2 is bounded by gamma(7) |v| instead) */
    float3 q1 = (v1 - v0) * b1, q2 = (v2 - v0) * b2;
    s.p = v0 + (q1 + q2);
    s.err = fabs(s.p) * cs_gamma(2) + (fabs(q1) + fabs(q2)) * cs_gamma(5);
    s.ng = normalize(cross(v1 - v0, v2 - v0));
    s.ns = s.ng;
    s.u = b1;  /* a mesh without texture coordinates: barycentric, as in Mitsuba */
    s.v = b2;
#if CS_FEATURE_VERTEX_NORMALS
    if (sh.flags & SHAPE_VERTEX_NORMALS) {
        PrimNormals pn = normals[s.prim_id];
        float3 n = f3(pn.n0) * b0 + f3(pn.n1) * b1 + f3(pn.n2) * b2;
        float ln = length(n);
        if (ln > 0.0f) {
            n = n * (1.0f / ln);
            s.ns = dot(n, s.ng) < 0.0f ? -n : n;
        }
    }
#else
    (void)normals;
#endif
    surface_unmapped(&s);
#if CS_SURFACE_TANGENTS
    s.dpdu = v1 - v0; /* barycentric uvs: u along the first edge; scene_surface: from stored uvs */
    s.dpdv = v2 - v0;
#endif
    return s;
}

#if CS_FEATURE_TEXTURES
/* The texture coordinates, as Mitsuba 3 defines them, where primitive `index` is hit at p with
   parameters (b1, b2) (a triangle's barycentrics, a disk's (s, t)): a mesh's stored ones, else
   the barycentric (b1, b2); a sphere's angles in its object frame; a disk's radius and angle.
   scene_surface's, and all a mask's opacity needs (masks.h). */
CS_INLINE void hit_uv(CS_GLOBAL const Prim *prims, CS_GLOBAL const Shape *shapes, CS_GLOBAL const PrimUVs *uvs, int index,
                      float3 p, float b1, float b2, float *u, float *v) {
    Prim pr = prims[index];
    int stored = shapes[cs_as_int(pr.a.w)].flags & SHAPE_UVS;
    *u = b1;
    *v = b2;
#if CS_FEATURE_ANALYTIC
    int kind = cs_as_int(pr.b.w);
    if (kind == PRIM_DISK) {
        disk_uv(b1, b2, u, v);
        return;
    }
    if (kind == PRIM_SPHERE) {
        *u = *v = 0.0f;
        if (stored) sphere_uv(uvs[cs_as_int(pr.c.w)], p - f3(pr.a), u, v);
        return;
    }
#endif
    if (stored) {
        PrimUVs t = uvs[cs_as_int(pr.c.w)];
        float b0 = 1.0f - b1 - b2;
        *u = t.uv01.x * b0 + t.uv01.z * b1 + t.uv2.x * b2;
        *v = t.uv01.y * b0 + t.uv01.w * b1 + t.uv2.y * b2;
    }
}
#endif

/* What a ray of the scene hit, with the texture coordinates a mesh stores (PrimUVs) and a sphere's
   in its object frame. */
CS_INLINE Surface scene_surface(CS_GLOBAL const Prim *prims, CS_GLOBAL const Shape *shapes, CS_GLOBAL const PrimNormals *normals,
                                CS_GLOBAL const PrimUVs *uvs, Ray r, Hit h) {
    Surface s = surface_from_hit(prims, shapes, normals, r, h);
#if CS_FEATURE_TEXTURES
    hit_uv(prims, shapes, uvs, h.prim, s.p, h.u, h.v, &s.u, &s.v);
#if CS_SURFACE_TANGENTS
    int kind = cs_as_int(prims[h.prim].b.w);
    if (kind == PRIM_TRIANGLE && (shapes[s.shape].flags & SHAPE_UVS)) {
        /* Mitsuba's dp/du from the triangle's uv differences; a triangle whose uvs span no area
           falls back to an arbitrary tangent (zero here: textures.h and
           microfacet.h's tangent_frame pick one) */
        PrimUVs t = uvs[s.prim_id];
        Prim pr = prims[h.prim];
        float3 dp0 = f3(pr.b) - f3(pr.a), dp1 = f3(pr.c) - f3(pr.a);
        float du0 = t.uv01.z - t.uv01.x, dv0 = t.uv01.w - t.uv01.y;
        float du1 = t.uv2.x - t.uv01.x, dv1 = t.uv2.y - t.uv01.y;
        float det = du0 * dv1 - dv0 * du1;
        s.dpdu = det != 0.0f ? (dp0 * dv1 - dp1 * dv0) * (1.0f / det) : f3s(0.0f);
        s.dpdv = det != 0.0f ? (dp1 * du0 - dp0 * du1) * (1.0f / det) : f3s(0.0f);
    }
#if CS_FEATURE_ANALYTIC
    if (kind == PRIM_SPHERE && (shapes[s.shape].flags & SHAPE_UVS)) {
        /* Mitsuba's sphere's derivatives along its (phi, theta) in its object frame: zero at the poles */
        PrimUVs t = uvs[s.prim_id];
        float3 X = f3(t.uv01), Y = f3(t.uv2), Z = cross(X, Y) * t.uv01.w;
        float3 d = s.p - f3(prims[h.prim].a);
        float x = dot(d, X), y = dot(d, Y), z = dot(d, Z), len = sqrt(x * x + y * y + z * z);
        s.dpdu = (Y * x - X * y) * (2.0f * CS_PI);
        float rd = sqrt(x * x + y * y);
        s.dpdv = rd > 0.0f ? (X * (z * x / rd) + Y * (z * y / rd) - Z * rd) * CS_PI : X * (CS_PI * len);
    }
#endif
#endif
#else
    (void)uvs;
#endif
    return s;
}

/* What a normal map does to light arriving along l (towards the light) at s, beside its new
   normal: nothing unless l is on the same side of the normal before and after (Mitsuba's
   test), and then Estevez et al.'s shadowing term (Ray Tracing Gems, 2019)
   G = 2 / (1 + sqrt(1 + alpha^2 tan^2 theta_l)), theta_l l's angle to the normal before. It
   multiplies the BSDF for the light's direction alone: every integrator applies it to the
   direction light comes from (a camera path's light sample or sampled direction; a photon's or
   light path's arrival), so that light and camera paths see one BSDF. */
CS_INLINE float normal_map_light_term(Surface s, float3 l) {
#if CS_FEATURE_NORMAL_MAPS
    float c0 = dot(l, s.ns_unmapped);
    if (c0 * dot(l, s.ns) <= 0.0f) return 0.0f;
    if (!(s.shadow_a2 > 0.0f)) return 1.0f;
    float z2 = c0 * c0;
    float tan2 = f_max(1.0f - z2, 0.0f) / z2;
    return 2.0f / (1.0f + sqrt(1.0f + s.shadow_a2 * tan2));
#else
    (void)s; (void)l;
    return 1.0f;
#endif
}

/* Shading normals (interpolated or normal-mapped) in light paths: the flux per unit of geometric
   area that arrives along l (towards the light) lights the surface by |l.ns| / |l.ng| of it
   (shading_arrival), and Veach's adjoint BSDF carries light from l out along w with
   |l.ns| |w.ng| / (|l.ng| |w.ns|) on top of the BSDF (shading_adjoint). 1 without such normals. */
#define CS_SHADING_NORMALS (CS_FEATURE_VERTEX_NORMALS || CS_FEATURE_NORMAL_MAPS)
CS_INLINE float shading_arrival(Surface s, float3 l) {
#if CS_SHADING_NORMALS
    float den = fabs(dot(l, s.ng));
    return den > 0.0f ? fabs(dot(l, s.ns)) / den : 0.0f;
#else
    (void)s; (void)l;
    return 1.0f;
#endif
}
CS_INLINE float shading_adjoint(Surface s, float3 l, float3 w) {
#if CS_SHADING_NORMALS
    float num = fabs(dot(l, s.ns)) * fabs(dot(w, s.ng));
    float den = fabs(dot(l, s.ng)) * fabs(dot(w, s.ns));
    return den > 0.0f ? num / den : 1.0f;
#else
    (void)s; (void)l; (void)w;
    return 1.0f;
#endif
}

CS_INLINE Ray spawn_ray(Surface s, float3 dir) {
    return make_ray(offset_ray_origin(s.p, s.err, s.ng, dir), dir, 0.0f, CS_INF);
}

/* A shadow ray from s towards the point target (already offset off its own surface). */
CS_INLINE Ray spawn_ray_to(Surface s, float3 target, float *dist) {
    float3 d = target - s.p;
    float3 o = offset_ray_origin(s.p, s.err, s.ng, d);
    float3 dd = target - o;
    float len = length(dd);
    *dist = len;
    return make_ray(o, dd * (1.0f / len), 0.0f, len * (1.0f - SHADOW_EPSILON));
}

#endif
