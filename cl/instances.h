/* instances.h - Mitsuba 3's shapegroup and instance (FEATURE_INSTANCES): a group's primitives are
   stored once, in the group's space, under a BVH of their own; an instance is a transform of
   them. A ray enters an instance in the group's space (bvh.h) and what it hits is carried back
   to the world here: points and derivatives by the transform, normals by its inverse transpose
   (so that a mirroring instance keeps its normals outwards, as Mitsuba's does). */
#ifndef CS_INSTANCES_H
#define CS_INSTANCES_H

#include "math.h"
#include "ray.h"
#include "surface.h"
#include "types.h"

CS_INLINE float3 rows_point(CS_GLOBAL const float4 *m, float3 p) {
    return MAKE_FLOAT3(dot(f3(m[0]), p) + m[0].w, dot(f3(m[1]), p) + m[1].w, dot(f3(m[2]), p) + m[2].w);
}
CS_INLINE float3 rows_vector(CS_GLOBAL const float4 *m, float3 v) {
    return MAKE_FLOAT3(dot(f3(m[0]), v), dot(f3(m[1]), v), dot(f3(m[2]), v));
}
/* |M| v: the bound of M times a vector bounded by v per axis */
CS_INLINE float3 rows_abs(CS_GLOBAL const float4 *m, float3 v) {
    return MAKE_FLOAT3(dot(fabs(f3(m[0])), v), dot(fabs(f3(m[1])), v), dot(fabs(f3(m[2])), v));
}

/* The world ray r in instance inst's group space, its direction made unit (as the sphere test
   wants) and its interval scaled with it; *scale: group units per world unit along the ray. */
CS_INLINE Ray instance_ray(CS_GLOBAL const Instance *inst, Ray r, float *scale) {
    float3 d = rows_vector(inst->to_group, r.d);
    float len = length(d);
    *scale = len;
    return make_ray(rows_point(inst->to_group, r.o), d * (1.0f / len), r.tmin * len, r.tmax * len);
}

/* A world ray's hit h in its primitive's own space: the ray in instance h.inst's group space and
   h.t in its units (both as they were when h.inst < 0). */
CS_INLINE Ray hit_ray_in_own_space(CS_GLOBAL const Instance *instances, Ray r, Hit *h) {
    if (h->inst < 0) return r;
    float scale;
    Ray g = instance_ray(instances + h->inst, r, &scale);
    h->t *= scale;
    return g;
}

/* A surface found in the group's space, in the world's. */
CS_INLINE Surface surface_to_world(CS_GLOBAL const Instance *inst, Surface s) {
    float3 p_group = s.p;
    s.p = rows_point(inst->to_world, p_group);
    /* the bound carried through, plus the rounding of the transform here (a 4-term sum a row:
       gamma(4) (|M| |p| + |t|)), and of the one back into the group that a ray spawned here will
       take: its evaluation (gamma(3)) and the two float matrices not being exact inverses of each
       other (each entry rounded once: gamma(2)), together gamma(5). Without the last two a new ray's origin may land
       behind the surface it leaves, in the group's space, and meet it again. */
    float3 tw = MAKE_FLOAT3(inst->to_world[0].w, inst->to_world[1].w, inst->to_world[2].w);
    float3 tg = MAKE_FLOAT3(inst->to_group[0].w, inst->to_group[1].w, inst->to_group[2].w);
    float3 back = (rows_abs(inst->to_group, fabs(s.p)) + fabs(tg)) * cs_gamma(5);
    s.err = rows_abs(inst->to_world, s.err + back) + (rows_abs(inst->to_world, fabs(p_group)) + fabs(tw)) * cs_gamma(4);
    /* normals by the inverse transpose: the columns of the world-to-group rows */
    float3 c0 = MAKE_FLOAT3(inst->to_group[0].x, inst->to_group[1].x, inst->to_group[2].x);
    float3 c1 = MAKE_FLOAT3(inst->to_group[0].y, inst->to_group[1].y, inst->to_group[2].y);
    float3 c2 = MAKE_FLOAT3(inst->to_group[0].z, inst->to_group[1].z, inst->to_group[2].z);
    s.ng = normalize(MAKE_FLOAT3(dot(c0, s.ng), dot(c1, s.ng), dot(c2, s.ng)));
    s.ns = normalize(MAKE_FLOAT3(dot(c0, s.ns), dot(c1, s.ns), dot(c2, s.ns)));
#if CS_FEATURE_NORMAL_MAPS
    s.ns_unmapped = s.ns;
#endif
#if CS_SURFACE_TANGENTS
    s.dpdu = rows_vector(inst->to_world, s.dpdu);
    s.dpdv = rows_vector(inst->to_world, s.dpdv);
#endif
    return s;
}

#endif
