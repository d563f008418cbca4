/* bvh.h - stack-based BVH traversal: closest hit and transmittance (shadow rays).
   The BVH is built on the host (host/scene/bvh_build.cpp); a node holds both children's boxes and
   a reference to each child that is either another node or a leaf's primitive range (cl/types.h),
   so a leaf costs no fetch of its own. One loop, one copy of each test: a step either tests the
   two boxes of a node (going on with the nearer child hit, pushing the other) or the primitives
   of a leaf; keeping the loop body small keeps registers low and warps converged. With
   instances (FEATURE_INSTANCES) the same loop walks two levels: an instance primitive in a leaf
   pushes an entry that, popped, moves the ray into the instance's group space and goes on at the
   group's root, above a marker that brings it back to the world. */
#ifndef CS_BVH_H
#define CS_BVH_H

#include "features.h"
#include "instances.h"
#include "intersect.h"
#include "math.h"
#include "ray.h"
#include "scene_refs.h"
#include "types.h"
#include "masks.h"

/* the builder caps a BVH's depth at 60 (host/scene/bvh_build.cpp), so a traversal's pending
   entries stay below 64; with instances both levels' do, plus a leaf's deferred instances (at
   most 8) and the marker between them */
#if CS_FEATURE_INSTANCES
#define BVH_STACK_SIZE 136
#else
#define BVH_STACK_SIZE 64
#endif
/* stack entries above the node references (fewer than 2^30 nodes): enter the instance primitive
   prims[ref - BVH_REF_INSTANCE]; leave the group for the world */
#define BVH_REF_INSTANCE 0x40000000
#define BVH_REF_EXIT 0x7fffffff
#define BVH_LOOP_END (-1 - BVH_REF_EXIT) /* below every leaf reference: the traversal is over */

CS_INLINE MaskPass mask_pass_none(void) {
    MaskPass mp;
    mp.on = 0;
#if CS_FEATURE_MASKS
    mp.key = 0u; /* hashed per instance all the same (bvh_instance_space); its scene is never read */
#endif
    return mp;
}

/* The geometric test of one primitive against r: 1 with its distance and parameters. */
CS_ALWAYS_INLINE int prim_test(Prim pr, Ray r, RayPre pre, float *t, float *u, float *v) {
#if CS_FEATURE_ANALYTIC
    int kind = cs_as_int(pr.b.w);
    if (kind == PRIM_SPHERE) {
        *u = 0.0f;
        *v = 0.0f;
        return intersect_sphere(r, f3(pr.a), pr.b.x, t);
    }
    if (kind == PRIM_DISK) return intersect_disk(r, f3(pr.a), f3(pr.b), f3(pr.c), t, u, v);
#endif
    return intersect_triangle(r, pre, f3(pr.a), f3(pr.b), f3(pr.c), t, u, v);
}

/* Tests one primitive; on a hit closer than r->tmax that the masks let the ray meet (mp), shrinks
   r->tmax and fills hit. A sphere let through on its near side is tested again on its far side
   (the same ray with tmin at the near root finds exactly the far one), with a draw of its own. */
CS_ALWAYS_INLINE int intersect_prim(CS_GLOBAL const Prim *prims, int index, Ray *r, RayPre *pre, Hit *hit, MaskPass mp) {
    Prim pr = prims[index];
    float t, u, v;
    Ray probe = *r;
    for (uint32_t crossing = 0u;; ++crossing) {
        if (!prim_test(pr, probe, *pre, &t, &u, &v)) return 0;
#if CS_FEATURE_MASKS
        if (!mp.on || mask_meets(mp, index, crossing, *r, t, u, v)) break;
        if (crossing == 1u || !(CS_FEATURE_ANALYTIC && cs_as_int(pr.b.w) == PRIM_SPHERE)) return 0;
        probe.tmin = t;
#else
        (void)mp; (void)crossing;
        break;
#endif
    }
    r->tmax = t;
    hit->t = t; hit->u = u; hit->v = v; hit->prim = index;
    return 1;
}

/* Decodes a leaf reference (< 0) into its first primitive and count. */
CS_ALWAYS_INLINE int bvh_leaf_first(int ref) { return (~ref) >> BVH_LEAF_COUNT_BITS; }
CS_ALWAYS_INLINE int bvh_leaf_count(int ref) { return ((~ref) & ((1 << BVH_LEAF_COUNT_BITS) - 1)) + 1; }

/* Fetches node ref and tests its two child boxes against r: the entry distances (CS_INF: missed)
   and the child references. */
CS_ALWAYS_INLINE void bvh_test_children(CS_GLOBAL const BvhNode *nodes, int ref, Ray r, RayPre pre,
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
CS_ALWAYS_INLINE int bvh_step(CS_GLOBAL const BvhNode *nodes, Ray r, RayPre pre, int *ref, int *stack, int *top) {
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

/* What a traversal is in: the world, or an instance's group space (masks.h draws anew there). */
typedef struct {
    Ray r;
    RayPre pre;
    float scale; /* the space's units per world unit along the ray */
    int inst;    /* the instance, or -1 */
    MaskPass mp;
} BvhSpace;

CS_INLINE BvhSpace bvh_world_space(Ray r, MaskPass mp) {
    BvhSpace sp;
    sp.r = r;
    sp.pre = ray_precompute(r);
    sp.scale = 1.0f;
    sp.inst = -1;
    sp.mp = mp;
    return sp;
}

#if CS_FEATURE_INSTANCES
/* The space of instance primitive p for the world ray `world`, its interval ending at tmax
   (world units); *root: where its group's BVH starts. */
CS_INLINE BvhSpace bvh_instance_space(CS_GLOBAL const Prim *prims, CS_GLOBAL const Instance *instances, int p, Ray world,
                                      float tmax, MaskPass mp, int *root) {
    BvhSpace sp;
    sp.inst = cs_as_int(prims[p].c.w);
    CS_GLOBAL const Instance *inst = instances + sp.inst;
    world.tmax = tmax;
    sp.r = instance_ray(inst, world, &sp.scale);
    sp.pre = ray_precompute(sp.r);
    sp.mp = mp;
#if CS_FEATURE_MASKS
    sp.mp.key = rng_hash(mp.key ^ rng_hash((uint32_t)sp.inst + 0x1b873593u)); /* each instance its own draws */
#endif
    *root = inst->root;
    return sp;
}
#endif

/* Moves *ref to the next entry of the stack: 0 when it is empty. */
CS_ALWAYS_INLINE int bvh_pop(int *ref, int *stack, int *top) {
    if (*top == 0) return 0;
    *ref = stack[--(*top)];
    return 1;
}

/* Handles a stack entry above the node references (instances): enters an instance (pushing the
   way back) or returns to the world. tmax: the closest hit so far, in world units. */
CS_INLINE void bvh_switch_space(CS_GLOBAL const Prim *prims, CS_GLOBAL const Instance *instances, Ray world, float tmax,
                                MaskPass world_mp, BvhSpace *sp, int *ref, int *stack, int *top) {
#if CS_FEATURE_INSTANCES
    if (*ref == BVH_REF_EXIT) {
        world.tmax = tmax;
        *sp = bvh_world_space(world, world_mp);
        if (!bvh_pop(ref, stack, top)) *ref = BVH_LOOP_END; /* nothing left */
        return;
    }
    *sp = bvh_instance_space(prims, instances, *ref - BVH_REF_INSTANCE, world, tmax, world_mp, ref);
    if (*top < BVH_STACK_SIZE) stack[(*top)++] = BVH_REF_EXIT;
#else
    (void)prims; (void)instances; (void)world; (void)tmax; (void)world_mp; (void)sp; (void)stack; (void)top;
    *ref = BVH_LOOP_END; /* no such entries without instances */
#endif
}

/* A leaf's instance primitive: its entry pushed (1), to be entered after the leaf. */
CS_ALWAYS_INLINE int bvh_defer_instance(CS_GLOBAL const Prim *prims, int p, int *stack, int *top) {
#if CS_FEATURE_INSTANCES
    if (cs_as_int(prims[p].b.w) != PRIM_INSTANCE) return 0;
    if (*top < BVH_STACK_SIZE) stack[(*top)++] = BVH_REF_INSTANCE + p;
    return 1;
#else
    (void)prims; (void)p; (void)stack; (void)top;
    return 0;
#endif
}

/* Closest hit along r (within r.tmin, r.tmax) that the masks let the ray meet (mp). Returns 1
   on a hit. steps, if not null, counts node visits (for the BVH heat map). */
CS_ALWAYS_INLINE int bvh_closest_hit_masked(CS_GLOBAL const BvhNode *nodes, CS_GLOBAL const Prim *prims,
                                     CS_GLOBAL const Instance *instances, Ray r, Hit *hit, int *steps, MaskPass mp) {
    BvhSpace sp = bvh_world_space(r, mp);
    int stack[BVH_STACK_SIZE];
    int top = 0;
    int ref = 0;
    int found = 0;
    int visits = 0;
    for (;;) {
        if (ref >= BVH_REF_INSTANCE) {
            bvh_switch_space(prims, instances, r, found ? hit->t : r.tmax, mp, &sp, &ref, stack, &top);
            if (ref == BVH_LOOP_END) break;
            continue;
        }
        if (ref >= 0) {
            ++visits;
            if (!bvh_step(nodes, sp.r, sp.pre, &ref, stack, &top)) break;
            continue;
        }
        int first = bvh_leaf_first(ref), count = bvh_leaf_count(ref);
        for (int i = 0; i < count; ++i) {
            if (bvh_defer_instance(prims, first + i, stack, &top)) continue;
            if (intersect_prim(prims, first + i, &sp.r, &sp.pre, hit, sp.mp)) {
                found = 1;
                hit->inst = sp.inst;
                if (sp.inst >= 0) hit->t = hit->t / sp.scale;
            }
        }
        if (!bvh_pop(&ref, stack, &top)) break;
    }
    if (steps) *steps = visits;
    return found;
}

/* Geometry alone: the ray benchmark's query. */
CS_INLINE int bvh_closest_hit(CS_GLOBAL const BvhNode *nodes, CS_GLOBAL const Prim *prims, CS_GLOBAL const Instance *instances,
                              Ray r, Hit *hit, int *steps) {
    return bvh_closest_hit_masked(nodes, prims, instances, r, hit, steps, mask_pass_none());
}

/* The fraction of light that passes along r within (r.tmin, r.tmax), the query of shadow rays: 0
   at the first opaque surface found, else the product of (1 - opacity) over the masked surfaces
   crossed (mp). A product does not care about order, so the traversal never shrinks r and visits
   every surface on the segment once; without masks it ends at the first hit. */
CS_ALWAYS_INLINE float bvh_transmittance(CS_GLOBAL const BvhNode *nodes, CS_GLOBAL const Prim *prims,
                                  CS_GLOBAL const Instance *instances, Ray r, MaskPass mp) {
    BvhSpace sp = bvh_world_space(r, mp);
    int stack[BVH_STACK_SIZE];
    int top = 0;
    int ref = 0;
    float pass = 1.0f;
    Hit hit;
    for (;;) {
        if (ref >= BVH_REF_INSTANCE) {
            bvh_switch_space(prims, instances, r, r.tmax, mp, &sp, &ref, stack, &top);
            if (ref == BVH_LOOP_END) break;
            continue;
        }
        if (ref >= 0) {
            if (!bvh_step(nodes, sp.r, sp.pre, &ref, stack, &top)) break;
            continue;
        }
        int first = bvh_leaf_first(ref), count = bvh_leaf_count(ref);
        for (int i = 0; i < count; ++i) {
            if (bvh_defer_instance(prims, first + i, stack, &top)) continue;
            Ray probe = sp.r;
            if (!intersect_prim(prims, first + i, &probe, &sp.pre, &hit, mask_pass_none())) continue;
#if CS_FEATURE_MASKS
            if (sp.mp.on) {
                pass *= mask_transmission(sp.mp, first + i, sp.r, hit);
                if (pass > 0.0f) continue;
            }
#endif
            return 0.0f;
        }
        if (!bvh_pop(&ref, stack, &top)) break;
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
CS_ALWAYS_INLINE int scene_closest_hit(SceneRefs sr, Ray r, Hit *hit, uint32_t key) {
    return bvh_closest_hit_masked(sr.nodes, sr.prims, sr.instances, r, hit, 0, scene_mask_pass(sr, key));
}
CS_ALWAYS_INLINE float scene_transmittance(SceneRefs sr, Ray r) {
    return bvh_transmittance(sr.nodes, sr.prims, sr.instances, r, scene_mask_pass(sr, 0u));
}

#endif
