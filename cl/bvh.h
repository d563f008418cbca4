/* bvh.h - stack-based BVH traversal: closest hit and any hit (shadow rays).
   The BVH is built on the host (host/scene/bvh_build.cpp); a node holds both children's boxes and
   a reference to each child that is either another node or a leaf's primitive range (cl/types.h),
   so a leaf costs no fetch of its own. One loop, one copy of each test: a step either tests the
   two boxes of a node (going on with the nearer child hit, pushing the other) or the primitives
   of a leaf; keeping the loop body small keeps registers low and warps converged. */
#ifndef CS_BVH_H
#define CS_BVH_H

#include "features.h"
#include "intersect.h"
#include "math.h"
#include "ray.h"
#include "scene_refs.h"
#include "types.h"
#if CS_FEATURE_MASKS
#include "masks.h"
#else
typedef struct { int on; } MaskPass; /* masks.h's, when a scene has no masks: none to pass */
#endif

#define BVH_STACK_SIZE 64

CS_INLINE MaskPass mask_pass_none(void) {
    MaskPass mp;
    mp.on = 0;
    return mp;
}

/* Tests one primitive; on a hit closer than r->tmax that the masks let the ray meet (mp), shrinks
   r->tmax and fills hit. */
CS_INLINE int intersect_prim(CS_GLOBAL const Prim *prims, int index, Ray *r, RayPre *pre, Hit *hit, MaskPass mp) {
    Prim pr = prims[index];
    float t, u, v;
#if CS_FEATURE_ANALYTIC
    int kind = cs_as_int(pr.b.w);
    if (kind == PRIM_SPHERE) {
        if (!intersect_sphere(*r, f3(pr.a), pr.b.x, &t)) return 0;
        u = 0.0f; v = 0.0f;
#if CS_FEATURE_MASKS
        if (mp.on && !mask_meets(mp, index, 0u, *r, t, u, v)) {
            /* through the near side: the far side, with a draw of its own (the same ray with tmin
               at the near root finds exactly the far one) */
            Ray far = *r;
            far.tmin = t;
            if (!intersect_sphere(far, f3(pr.a), pr.b.x, &t) || !mask_meets(mp, index, 1u, *r, t, u, v)) return 0;
        }
#endif
    } else if (kind == PRIM_DISK) {
        if (!intersect_disk(*r, f3(pr.a), f3(pr.b), f3(pr.c), &t, &u, &v)) return 0;
    } else
#endif
    {
        if (!intersect_triangle(*r, *pre, f3(pr.a), f3(pr.b), f3(pr.c), &t, &u, &v)) return 0;
    }
#if CS_FEATURE_MASKS
    /* a sphere decided above; a flat primitive is crossed once */
    if (mp.on && !(CS_FEATURE_ANALYTIC && cs_as_int(pr.b.w) == PRIM_SPHERE) && !mask_meets(mp, index, 0u, *r, t, u, v)) return 0;
#else
    (void)mp;
#endif
    r->tmax = t;
    hit->t = t; hit->u = u; hit->v = v; hit->prim = index;
    return 1;
}

/* Decodes a leaf reference (< 0) into its first primitive and count. */
CS_INLINE int bvh_leaf_first(int ref) { return (~ref) >> BVH_LEAF_COUNT_BITS; }
CS_INLINE int bvh_leaf_count(int ref) { return ((~ref) & ((1 << BVH_LEAF_COUNT_BITS) - 1)) + 1; }

/* Fetches node ref and tests its two child boxes against r: the entry distances (CS_INF: missed)
   and the child references. */
CS_INLINE void bvh_test_children(CS_GLOBAL const BvhNode *nodes, int ref, Ray r, RayPre pre,
                                 float *tl, float *tr, int *left, int *right) {
    CS_GLOBAL const BvhNode *n = nodes + ref;
    float4 lmin = n->lmin, lmax = n->lmax, rmin = n->rmin, rmax = n->rmax;
    *tl = intersect_box(r.o, pre.inv_d, f3(lmin), f3(lmax), r.tmin, r.tmax);
    *tr = intersect_box(r.o, pre.inv_d, f3(rmin), f3(rmax), r.tmin, r.tmax);
    *left = cs_as_int(lmin.w);
    *right = cs_as_int(rmin.w);
}

/* One interior step: tests the children of node ref and moves ref to the nearer child entered,
   deferring the other, or pops a deferred child. Returns 0 when nothing is left. */
CS_INLINE int bvh_step(CS_GLOBAL const BvhNode *nodes, Ray r, RayPre pre, int *ref, int *stack, int *top) {
    float tl, tr;
    int left, right;
    bvh_test_children(nodes, *ref, r, pre, &tl, &tr, &left, &right);
    if (tl != CS_INF && tr != CS_INF) {
        /* the builder's depth cap keeps top below BVH_STACK_SIZE; the test guards the array */
        if (*top < BVH_STACK_SIZE) stack[(*top)++] = tl <= tr ? right : left;
        *ref = tl <= tr ? left : right;
    } else if (tl != CS_INF) {
        *ref = left;
    } else if (tr != CS_INF) {
        *ref = right;
    } else {
        if (*top == 0) return 0;
        *ref = stack[--(*top)];
    }
    return 1;
}

/* Closest hit along r (within r.tmin, r.tmax) that the masks let the ray meet (mp). Returns 1
   on a hit. steps, if not null, counts node visits (for the BVH heat map). */
CS_INLINE int bvh_closest_hit_masked(CS_GLOBAL const BvhNode *nodes, CS_GLOBAL const Prim *prims, Ray r,
                                     Hit *hit, int *steps, MaskPass mp) {
    RayPre pre = ray_precompute(r);
    int stack[BVH_STACK_SIZE];
    int top = 0;
    int ref = 0;
    int found = 0;
    int visits = 0;
    for (;;) {
        if (ref >= 0) {
            ++visits;
            if (!bvh_step(nodes, r, pre, &ref, stack, &top)) break;
            continue;
        }
        int first = bvh_leaf_first(ref), count = bvh_leaf_count(ref);
        for (int i = 0; i < count; ++i) found |= intersect_prim(prims, first + i, &r, &pre, hit, mp);
        if (top == 0) break;
        ref = stack[--top];
    }
    if (steps) *steps = visits;
    return found;
}

/* Geometry alone: the ray benchmark's query. */
CS_INLINE int bvh_closest_hit(CS_GLOBAL const BvhNode *nodes, CS_GLOBAL const Prim *prims, Ray r, Hit *hit, int *steps) {
    return bvh_closest_hit_masked(nodes, prims, r, hit, steps, mask_pass_none());
}

/* The fraction of light that passes along r within (r.tmin, r.tmax), the query of shadow rays: 0
   at the first opaque surface found, else the product of (1 - opacity) over the masked surfaces
   crossed (mp). A product does not care about order, so the traversal never shrinks r and visits
   every surface on the segment once; without masks it ends at the first hit. */
CS_INLINE float bvh_transmittance(CS_GLOBAL const BvhNode *nodes, CS_GLOBAL const Prim *prims, Ray r, MaskPass mp) {
    RayPre pre = ray_precompute(r);
    int stack[BVH_STACK_SIZE];
    int top = 0;
    int ref = 0;
    float pass = 1.0f;
    Hit hit;
    for (;;) {
        if (ref >= 0) {
            if (!bvh_step(nodes, r, pre, &ref, stack, &top)) break;
            continue;
        }
        int first = bvh_leaf_first(ref), count = bvh_leaf_count(ref);
        for (int i = 0; i < count; ++i) {
            Ray probe = r;
            if (!intersect_prim(prims, first + i, &probe, &pre, &hit, mask_pass_none())) continue;
#if CS_FEATURE_MASKS
            if (mp.on) {
                pass *= mask_transmission(mp, first + i, r, hit);
                if (pass > 0.0f) continue;
            }
#else
            (void)mp;
#endif
            return 0.0f;
        }
        if (top == 0) break;
        ref = stack[--top];
    }
    return pass;
}

/* The queries of the integrators, in a scene with its masks: the closest hit a ray meets (key: the
   ray's random bits for its draws at masked surfaces, rng_key) and what passes along a shadow ray. */
CS_INLINE MaskPass scene_mask_pass(SceneRefs sr, uint32_t key) {
#if CS_FEATURE_MASKS
    return mask_pass(sr, key);
#else
    (void)sr; (void)key;
    return mask_pass_none();
#endif
}
CS_INLINE int scene_closest_hit(SceneRefs sr, Ray r, Hit *hit, uint32_t key) {
    return bvh_closest_hit_masked(sr.nodes, sr.prims, r, hit, 0, scene_mask_pass(sr, key));
}
CS_INLINE float scene_transmittance(SceneRefs sr, Ray r) {
    return bvh_transmittance(sr.nodes, sr.prims, r, scene_mask_pass(sr, 0u));
}

#endif
