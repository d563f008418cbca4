/* masks.h - Mitsuba 3's mask bsdf, decided while a ray traverses the BVH (FEATURE_MASKS).
   A masked surface is there with probability alpha, its opacity (a value, or a texture's
   luminance at the hit clipped to [0, 1]), and otherwise not at all. A ray that looks for its
   closest hit meets a masked candidate unless its draw for that primitive is alpha or more, so a
   camera, photon or gather ray meets the wrapped material with probability alpha and what lies
   behind it otherwise: in expectation Mitsuba's null lobe, with no bounce spent on the crossing
   (as in its volpath, which its docs recommend for masks). A shadow ray instead carries the
   product of (1 - alpha) over the masked surfaces it crosses (volpath's transmittance), which has
   no noise of its own. Crossing costs no new ray and no offset: the traversal goes on past the
   candidate, so nothing behind it is missed and nothing in front is hit twice. */
#ifndef CS_MASKS_H
#define CS_MASKS_H

#include "features.h"
#include "instances.h"
#include "intersect.h"
#include "math.h"
#include "ray.h"
#include "rng.h"
#include "scene_refs.h"
#include "surface.h"
#include "textures.h"
#include "types.h"

#if !CS_FEATURE_MASKS
typedef struct { int on; } MaskPass; /* a scene without masks: none to pass (bvh.h's traversals take one) */
#else

/* What a traversal passes masked surfaces with: the scene to look their opacity up in and the
   ray's key, from which it draws one number a primitive. on = 0: no masks (a geometric query,
   such as the ray benchmark's). */
typedef struct {
    SceneRefs sr;
    uint32_t key;
    int on;
} MaskPass;

CS_INLINE MaskPass mask_pass(SceneRefs sr, uint32_t key) {
    MaskPass mp;
    mp.sr = sr;
    mp.key = key;
    mp.on = 1;
    return mp;
}

/* The opacity of primitive `index` (leaf order) where r, in the primitive's own space (an
   instance's group's for its primitives), meets it at (t, u, v): 1 unless its material is masked. */
CS_INLINE float mask_opacity(SceneRefs sr, int index, Ray r, float t, float u, float v) {
    Shape sh = sr.shapes[cs_as_int(sr.prims[index].a.w)];
    if (!(sh.flags & SHAPE_MASKED)) return 1.0f; /* the common case: one load */
    int material = sh.material;
    int texture = sr.materials[material].opacity_texture;
#if CS_FEATURE_TEXTURES
    if (texture >= 0) {
        float tu, tv;
        hit_uv(sr.prims, sr.shapes, sr.uvs, index, r.o + r.d * t, u, v, &tu, &tv);
        return f_min(f_max(texture_eval_1(sr.textures + texture, sr.texels, tu, tv), 0.0f), 1.0f);
    }
#else
    (void)texture; (void)r; (void)t; (void)u; (void)v;
#endif
    return sr.materials[material].opacity;
}

/* The opacity where the world ray r has hit h. */
CS_INLINE float mask_opacity_at_hit(SceneRefs sr, Ray r, Hit h) {
#if CS_FEATURE_INSTANCES
    r = hit_ray_in_own_space(sr.instances, r, &h);
#endif
    return mask_opacity(sr, h.prim, r, h.t, h.u, h.v);
}

/* Whether the ray meets primitive `index` at (t, u, v); crossing: 0 for a primitive's first
   crossing, 1 for a sphere's far side (its own draw). */
CS_INLINE int mask_meets(MaskPass mp, int index, uint32_t crossing, Ray r, float t, float u, float v) {
    float alpha = mask_opacity(mp.sr, index, r, t, u, v);
    if (alpha >= 1.0f) return 1;
    uint32_t h = rng_hash(mp.key ^ rng_hash((uint32_t)index * 2u + crossing));
    return (float)(h >> 8) * (1.0f / 16777216.0f) < alpha;
}

/* What passes primitive `index`, which r (in its space) crosses at hit: 1 - alpha, times 1 - alpha of a
   sphere's far side where that is inside r too. 0 for an opaque primitive. */
CS_INLINE float mask_transmission(MaskPass mp, int index, Ray r, Hit hit) {
    float pass = 1.0f, t = hit.t, u = hit.u, v = hit.v;
    Prim pr = mp.sr.prims[index];
    Ray far = r;
    for (int crossing = 0;; ++crossing) {
        pass *= 1.0f - mask_opacity(mp.sr, index, r, t, u, v);
        if (!(pass > 0.0f) || crossing == 1 || !(CS_FEATURE_ANALYTIC && cs_as_int(pr.b.w) == PRIM_SPHERE)) return pass;
        far.tmin = t; /* the same ray: the near root is exactly t again, and refused */
        if (!intersect_sphere(far, f3(pr.a), pr.b.x, &t)) return pass;
        u = v = 0.0f;
    }
}

#endif /* CS_FEATURE_MASKS */

#endif
