/* bvh.h - stack-based BVH traversal: closest hit and any hit (shadow rays).
   The BVH is built on the host (host/scene/bvh_build.cpp); a node holds both children's boxes,
   leaves are tested as soon as they are met, and the nearer interior child is visited first. */
#ifndef CS_BVH_H
#define CS_BVH_H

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

/* Closest hit along r (within r.tmin, r.tmax). Returns 1 on a hit. steps, if not null, counts
   node visits (for the BVH heat map). */
CS_INLINE int bvh_closest_hit(CS_GLOBAL const BvhNode *nodes, CS_GLOBAL const Prim *prims, Ray r,
                              Hit *hit, int *steps) {
    RayPre pre = ray_precompute(r);
    int stack[BVH_STACK_SIZE];
    int top = 0;
    int node = 0;
    int found = 0;
    int visits = 0;
    for (;;) {
        BvhNode n = nodes[node];
        ++visits;
        int lcount = cs_as_int(n.lmax.w), rcount = cs_as_int(n.rmax.w);
        float tl = lcount >= 0 ? intersect_box(r.o, pre.inv_d, f3(n.lmin), f3(n.lmax), r.tmin, r.tmax) : CS_INF;
        float tr = rcount >= 0 ? intersect_box(r.o, pre.inv_d, f3(n.rmin), f3(n.rmax), r.tmin, r.tmax) : CS_INF;
        int left = cs_as_int(n.lmin.w), right = cs_as_int(n.rmin.w);
        if (tl != CS_INF && lcount > 0) {
            for (int i = 0; i < lcount; ++i) found |= intersect_prim(prims, left + i, &r, &pre, hit);
            tl = CS_INF;
        }
        if (tr != CS_INF && rcount > 0) {
            for (int i = 0; i < rcount; ++i) found |= intersect_prim(prims, right + i, &r, &pre, hit);
            tr = CS_INF;
        }
        /* the boxes were tested before the leaves shrank tmax: re-check against the new tmax */
        if (tl > r.tmax) tl = CS_INF;
        if (tr > r.tmax) tr = CS_INF;
        if (tl != CS_INF && tr != CS_INF) {
            int near_child = tl <= tr ? left : right;
            int far_child = tl <= tr ? right : left;
            if (top < BVH_STACK_SIZE) stack[top++] = far_child;
            node = near_child;
        } else if (tl != CS_INF) {
            node = left;
        } else if (tr != CS_INF) {
            node = right;
        } else {
            if (top == 0) break;
            node = stack[--top];
        }
    }
    if (steps) *steps = visits;
    return found;
}

/* Any hit within (r.tmin, r.tmax): the visibility query of shadow rays. */
CS_INLINE int bvh_any_hit(CS_GLOBAL const BvhNode *nodes, CS_GLOBAL const Prim *prims, Ray r) {
    RayPre pre = ray_precompute(r);
    int stack[BVH_STACK_SIZE];
    int top = 0;
    int node = 0;
    Hit hit;
    for (;;) {
        BvhNode n = nodes[node];
        int lcount = cs_as_int(n.lmax.w), rcount = cs_as_int(n.rmax.w);
        float tl = lcount >= 0 ? intersect_box(r.o, pre.inv_d, f3(n.lmin), f3(n.lmax), r.tmin, r.tmax) : CS_INF;
        float tr = rcount >= 0 ? intersect_box(r.o, pre.inv_d, f3(n.rmin), f3(n.rmax), r.tmin, r.tmax) : CS_INF;
        int left = cs_as_int(n.lmin.w), right = cs_as_int(n.rmin.w);
        if (tl != CS_INF && lcount > 0) {
            for (int i = 0; i < lcount; ++i)
                if (intersect_prim(prims, left + i, &r, &pre, &hit)) return 1;
            tl = CS_INF;
        }
        if (tr != CS_INF && rcount > 0) {
            for (int i = 0; i < rcount; ++i)
                if (intersect_prim(prims, right + i, &r, &pre, &hit)) return 1;
            tr = CS_INF;
        }
        if (tl != CS_INF && tr != CS_INF) {
            if (top < BVH_STACK_SIZE) stack[top++] = right;
            node = left;
        } else if (tl != CS_INF) {
            node = left;
        } else if (tr != CS_INF) {
            node = right;
        } else {
            if (top == 0) break;
            node = stack[--top];
        }
    }
    return 0;
}

#endif
