/* bvh.h - stack-based BVH traversal: closest hit and any hit (shadow rays).
   The BVH is built on the host (host/scene/bvh_build.cpp); a node holds both children's boxes and
   a reference to each child that is either another node or a leaf's primitive range (cl/types.h),
   so a leaf costs no fetch of its own. One loop, one copy of each test: a step either tests the
   two boxes of a node (going on with the nearer child hit, pushing the other) or the primitives
   of a leaf; keeping the loop body small keeps registers low and warps converged. */
#ifndef CS_BVH_H
#define CS_BVH_H

#define BVH_STACK_SIZE 64

/* CS_BVH_LDG: fetch nodes and primitives through the read-only data path (CUDA's __ldg). */
#ifndef CS_BVH_LDG
#define CS_BVH_LDG 1
#endif
#if CS_BVH_LDG
#define bvh_load4(p) cs_ldg4(p)
#else
#define bvh_load4(p) (*(p))
#endif

/* Tests one primitive; on a hit closer than r->tmax, shrinks r->tmax and fills hit. */
CS_INLINE int intersect_prim(CS_GLOBAL const Prim *prims, int index, Ray *r, RayPre *pre, Hit *hit) {
    float4 pa = bvh_load4(&prims[index].a), pb = bvh_load4(&prims[index].b), pc = bvh_load4(&prims[index].c);
    float t, u, v;
#if CS_FEATURE_ANALYTIC
    int kind = cs_as_int(pb.w);
    if (kind == PRIM_SPHERE) {
        if (!intersect_sphere(*r, f3(pa), pb.x, &t)) return 0;
        u = 0.0f; v = 0.0f;
    } else if (kind == PRIM_DISK) {
        if (!intersect_disk(*r, f3(pa), f3(pb), f3(pc), &t, &u, &v)) return 0;
    } else
#endif
    {
        if (!intersect_triangle(*r, *pre, f3(pa), f3(pb), f3(pc), &t, &u, &v)) return 0;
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
    float4 lmin = bvh_load4(&n->lmin), lmax = bvh_load4(&n->lmax);
    float4 rmin = bvh_load4(&n->rmin), rmax = bvh_load4(&n->rmax);
    *tl = intersect_box(r.o, pre.inv_d, f3(lmin), f3(lmax), r.tmin, r.tmax);
    *tr = intersect_box(r.o, pre.inv_d, f3(rmin), f3(rmax), r.tmin, r.tmax);
    *left = cs_as_int(lmin.w);
    *right = cs_as_int(rmin.w);
}

/* CS_BVH_CULL: a deferred child is kept with its entry distance and skipped when popped beyond the
   closest hit found since (an int2 entry: one 64-bit local store and load, as a bare index costs). */
#ifndef CS_BVH_CULL
#define CS_BVH_CULL 1
#endif

/* Closest hit along r (within r.tmin, r.tmax). Returns 1 on a hit. steps, if not null, counts
   node visits (for the BVH heat map). */
CS_INLINE int bvh_closest_hit(CS_GLOBAL const BvhNode *nodes, CS_GLOBAL const Prim *prims, Ray r,
                              Hit *hit, int *steps) {
    RayPre pre = ray_precompute(r);
    int2 stack[BVH_STACK_SIZE]; /* x: child reference, y: entry distance (float bits) */
    int top = 0;
    int ref = 0;
    int found = 0;
    int visits = 0;
    for (;;) {
        if (ref < 0) {
            int first = bvh_leaf_first(ref), count = bvh_leaf_count(ref);
            for (int i = 0; i < count; ++i) found |= intersect_prim(prims, first + i, &r, &pre, hit);
        } else {
            float tl, tr;
            int left, right;
            bvh_test_children(nodes, ref, r, pre, &tl, &tr, &left, &right);
            ++visits;
            if (tl != CS_INF && tr != CS_INF) {
                /* the builder's depth cap keeps top below BVH_STACK_SIZE; the test guards the array */
                if (top < BVH_STACK_SIZE)
                    stack[top++] = tl <= tr ? MAKE_INT2(right, cs_as_int(tr)) : MAKE_INT2(left, cs_as_int(tl));
                ref = tl <= tr ? left : right;
                continue;
            }
            if (tl != CS_INF) { ref = left; continue; }
            if (tr != CS_INF) { ref = right; continue; }
        }
        /* pop the nearest deferred child that can still hold a closer hit */
        ref = 0;
        while (top > 0) {
            int2 e = stack[--top];
#if CS_BVH_CULL
            /* the slack of intersect_box's exit test, so culling never drops what it would enter */
            if (cs_as_float(e.y) > r.tmax * (1.0f + 2.0f * cs_gamma(3))) continue;
#endif
            ref = e.x;
            break;
        }
        if (ref == 0) break;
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
        if (ref < 0) {
            int first = bvh_leaf_first(ref), count = bvh_leaf_count(ref);
            for (int i = 0; i < count; ++i)
                if (intersect_prim(prims, first + i, &r, &pre, &hit)) return 1;
            if (top == 0) break;
            ref = stack[--top];
            continue;
        }
        float tl, tr;
        int left, right;
        bvh_test_children(nodes, ref, r, pre, &tl, &tr, &left, &right);
        if (tl != CS_INF && tr != CS_INF) {
            if (top < BVH_STACK_SIZE) stack[top++] = right;
            ref = left;
        } else if (tl != CS_INF) {
            ref = left;
        } else if (tr != CS_INF) {
            ref = right;
        } else {
            if (top == 0) break;
            ref = stack[--top];
        }
    }
    return 0;
}

#endif
