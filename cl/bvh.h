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
#include "types.h"

#define BVH_STACK_SIZE 64

/* Tests one primitive; on a hit closer than r->tmax, shrinks r->tmax and fills hit. */
CS_INLINE int intersect_prim(CS_GLOBAL const Prim *prims, int index, Ray *r, RayPre *pre, Hit *hit) {
    Prim pr = prims[index];
    float t, u, v;
#if CS_FEATURE_ANALYTIC
    int kind = cs_as_int(pr.b.w);
    if (kind == PRIM_SPHERE) {
        if (!intersect_sphere(*r, f3(pr.a), pr.b.x, &t)) return 0;
        u = 0.0f; v = 0.0f;
    } else if (kind == PRIM_DISK) {
        if (!intersect_disk(*r, f3(pr.a), f3(pr.b), f3(pr.c), &t, &u, &v)) return 0;
    } else
#endif
    {
        if (!intersect_triangle(*r, *pre, f3(pr.a), f3(pr.b), f3(pr.c), &t, &u, &v)) return 0;
    }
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

/* Closest hit along r (within r.tmin, r.tmax). Returns 1 on a hit. steps, if not null, counts
   node visits (for the BVH heat map). */
CS_INLINE int bvh_closest_hit(CS_GLOBAL const BvhNode *nodes, CS_GLOBAL const Prim *prims, Ray r,
                              Hit *hit, int *steps) {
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
        for (int i = 0; i < count; ++i) found |= intersect_prim(prims, first + i, &r, &pre, hit);
        if (top == 0) break;
        ref = stack[--top];
    }
    if (steps) *steps = visits;
    return found;
}

/* Any hit within (r.tmin, r.tmax): the visibility query of shadow rays. */
CS_INLINE int bvh_any_hit(CS_GLOBAL const BvhNode *nodes, CS_GLOBAL const Prim *prims, Ray r) {
    RayPre pre = ray_precompute(r);
    int stack[BVH_STACK_SIZE];
    int top = 0;
    int ref = 0;
    Hit hit;
    for (;;) {
        if (ref >= 0) {
            if (!bvh_step(nodes, r, pre, &ref, stack, &top)) break;
            continue;
        }
        int first = bvh_leaf_first(ref), count = bvh_leaf_count(ref);
        for (int i = 0; i < count; ++i)
            if (intersect_prim(prims, first + i, &r, &pre, &hit)) return 1;
        if (top == 0) break;
        ref = stack[--top];
    }
    return 0;
}

#endif
