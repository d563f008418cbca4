/* textures.h - Mitsuba 3's bitmap and checkerboard textures, and the material a surface point
   sees: its material with the textured parameters looked up at the point's uv, and its shading
   normal replaced by a normal or bump map. Every integrator fetches materials through
   surface_shade, so the path tracer, the light tracer, the photon tracer (albedo, Russian
   roulette) and the hit points of the photon mappers (the estimate's f_r) read the same values. */
#ifndef CS_TEXTURES_H
#define CS_TEXTURES_H

#include "instances.h"
#include "math.h"
#include "scene_refs.h"
#include "surface.h"

#if CS_FEATURE_TEXTURES
/* A texel index wrapped into [0, n) as Mitsuba wraps each axis */
CS_INLINE int texel_wrap(int i, int n, int mode) {
    if (mode == TEX_WRAP_CLAMP) return i < 0 ? 0 : (i >= n ? n - 1 : i);
    if (mode == TEX_WRAP_REPEAT) {
        int r = i % n;
        return r < 0 ? r + n : r;
    }
    /* mirror: period 2n, the edge texel repeated (-1 -> 0, n -> n - 1) */
    int r = i % (2 * n);
    if (r < 0) r += 2 * n;
    return r < n ? r : 2 * n - 1 - r;
}

CS_INLINE float3 texel_fetch(CS_GLOBAL const Texture *t, CS_GLOBAL const uint32_t *texels, int x, int y) {
    /* 32-bit unsigned: the host keeps every texture's words below 2^31 */
    uint32_t i = (uint32_t)y * (uint32_t)t->width + (uint32_t)x;
    if (t->rgba8) {
        uint32_t w = texels[(uint32_t)t->offset + i];
        uint32_t r = w & 255u, g = (w >> 8) & 255u, b = (w >> 16) & 255u;
        if (t->srgb) /* the decode table at the start of texels (cl/types.h) */
            return MAKE_FLOAT3(cs_as_float(texels[r]), cs_as_float(texels[g]), cs_as_float(texels[b]));
        return MAKE_FLOAT3((float)r, (float)g, (float)b) * (1.0f / 255.0f);
    }
    CS_GLOBAL const uint32_t *p = texels + (uint32_t)t->offset + 4u * i;
    return MAKE_FLOAT3(cs_as_float(p[0]), cs_as_float(p[1]), cs_as_float(p[2]));
}

/* Mitsuba's luminance of a linear RGB colour (its one-channel view of a texture) */
CS_INLINE float texture_luminance(float3 c) { return 0.212671f * c.x + 0.715160f * c.y + 0.072169f * c.z; }

/* (u, v) through the texture's to_uv, kept where a texel index is an int (far outside [0, 1] a
   float has no fraction left anyway) */
CS_INLINE void texture_uv(CS_GLOBAL const Texture *t, float u0, float v0, float *u, float *v) {
    *u = fmin(fmax(t->to_u.x * u0 + t->to_u.y * v0 + t->to_u.z, -1.0e4f), 1.0e4f);
    *v = fmin(fmax(t->to_v.x * u0 + t->to_v.y * v0 + t->to_v.z, -1.0e4f), 1.0e4f);
}

/* The four texels a bilinear lookup at (u, v) (after to_uv) reads, wrapped, and the weights of
   the second column and row: texel centres sit at (i + 1/2) / size. */
typedef struct {
    int xa, xb, ya, yb;
    float wx, wy;
} TexelFootprint;
CS_INLINE TexelFootprint texel_footprint(CS_GLOBAL const Texture *t, float u, float v) {
    TexelFootprint f;
    float px = u * (float)t->width - 0.5f, py = v * (float)t->height - 0.5f;
    float fx = floor(px), fy = floor(py);
    f.wx = px - fx;
    f.wy = py - fy;
    int x0 = (int)fx, y0 = (int)fy;
    f.xa = texel_wrap(x0, t->width, t->wrap);
    f.xb = texel_wrap(x0 + 1, t->width, t->wrap);
    f.ya = texel_wrap(y0, t->height, t->wrap);
    f.yb = texel_wrap(y0 + 1, t->height, t->wrap);
    return f;
}

/* Whether a checkerboard shows color0 at (u, v) (after to_uv): where the fractional parts of u and
   v lie on the same side of 1/2. */
CS_INLINE int checker_first(float u, float v) { return (u - floor(u) > 0.5f) == (v - floor(v) > 0.5f); }

/* The texture's value at (u, v): uv (0, 0) is a bitmap's top-left corner; bilinear filtering
   interpolates decoded (linear) values. Out of line on CUDA (its prelude): a material's four
   textured parameters, each integrator's surfaces and the lights call it. */
CS_NOINLINE float3 texture_eval(CS_GLOBAL const Texture *t, CS_GLOBAL const uint32_t *texels, float u0, float v0) {
    float u, v;
    texture_uv(t, u0, v0, &u, &v);
    if (t->type == TEX_CHECKERBOARD) return checker_first(u, v) ? f3(t->color0) : f3(t->color1);
    if (!t->bilinear) {
        int x = texel_wrap((int)floor(u * (float)t->width), t->width, t->wrap);
        int y = texel_wrap((int)floor(v * (float)t->height), t->height, t->wrap);
        return texel_fetch(t, texels, x, y);
    }
    TexelFootprint f = texel_footprint(t, u, v);
    float3 c00 = texel_fetch(t, texels, f.xa, f.ya), c10 = texel_fetch(t, texels, f.xb, f.ya);
    float3 c01 = texel_fetch(t, texels, f.xa, f.yb), c11 = texel_fetch(t, texels, f.xb, f.yb);
    return (c00 * (1.0f - f.wx) + c10 * f.wx) * (1.0f - f.wy) + (c01 * (1.0f - f.wx) + c11 * f.wx) * f.wy;
}
#endif

#if CS_FEATURE_TEXTURES
/* A one-channel parameter's value at (u, v), as Mitsuba 3.9.1's eval_1 gives it: a bitmap's
   luminance, and a checkerboard's colour with the two colours swapped (its eval_1 picks color1
   where its eval picks color0: measured on the PyPI build; matched, since the same file must give
   the same image). */
CS_INLINE float texture_eval_1(CS_GLOBAL const Texture *t, CS_GLOBAL const uint32_t *texels, float u0, float v0) {
    if (t->type == TEX_CHECKERBOARD) {
        float u, v;
        texture_uv(t, u0, v0, &u, &v);
        return texture_luminance(checker_first(u, v) ? f3(t->color1) : f3(t->color0));
    }
    return texture_luminance(texture_eval(t, texels, u0, v0));
}

#if CS_FEATURE_NORMAL_MAPS
/* The gradient (d/du, d/dv) of a bitmap's luminance at (u, v), as Mitsuba 3.9.1's eval_1_grad
   gives it: the derivative of the bilinear interpolation of the four texels around the point
   (zero for nearest filtering), through to_uv: *gu, *gv. A bump map's slope. */
CS_INLINE void texture_gradient(CS_GLOBAL const Texture *t, CS_GLOBAL const uint32_t *texels, float u0, float v0, float *gu, float *gv) {
    *gu = *gv = 0.0f;
    if (t->type != TEX_BITMAP || !t->bilinear) return;
    float u, v;
    texture_uv(t, u0, v0, &u, &v);
    TexelFootprint f = texel_footprint(t, u, v);
    float f00 = texture_luminance(texel_fetch(t, texels, f.xa, f.ya)), f10 = texture_luminance(texel_fetch(t, texels, f.xb, f.ya));
    float f01 = texture_luminance(texel_fetch(t, texels, f.xa, f.yb)), f11 = texture_luminance(texel_fetch(t, texels, f.xb, f.yb));
    float wx = f.wx, wy = f.wy;
    /* per texel, then per unit of the transformed uv, then of the surface's uv */
    float dx = ((1.0f - wy) * (f10 - f00) + wy * (f11 - f01)) * (float)t->width;
    float dy = ((1.0f - wx) * (f01 - f00) + wx * (f11 - f10)) * (float)t->height;
    *gu = dx * t->to_u.x + dy * t->to_v.x;
    *gv = dx * t->to_u.y + dy * t->to_v.y;
}
#endif
#endif

/* The material at a surface point, its textured parameters looked up there. */
CS_INLINE Material surface_material(SceneRefs sr, Surface s) {
    Material m = sr.materials[sr.shapes[s.shape].material];
#if CS_FEATURE_TEXTURES
    if (m.reflectance_texture >= 0) {
        float3 c = texture_eval(sr.textures + m.reflectance_texture, sr.texels, s.u, s.v);
        m.diffuse = MAKE_FLOAT4(c.x, c.y, c.z, m.diffuse.w);
    }
    if (m.specular_texture >= 0) {
        float3 c = texture_eval(sr.textures + m.specular_texture, sr.texels, s.u, s.v);
        m.specular = MAKE_FLOAT4(c.x, c.y, c.z, m.specular.w);
    }
    if (m.transmit_texture >= 0) {
        float3 c = texture_eval(sr.textures + m.transmit_texture, sr.texels, s.u, s.v);
        m.transmit = MAKE_FLOAT4(c.x, c.y, c.z, m.transmit.w);
    }
    if (m.alpha_texture >= 0) {
        /* clamped as Mitsuba clamps every microfacet alpha */
        m.diffuse.w = f_max(texture_eval_1(sr.textures + m.alpha_texture, sr.texels, s.u, s.v), 1e-4f);
    }
#endif
    return m;
}

/* The material at *s seen from direction wo (towards where the ray came from), with s's shading
   normal replaced by the material's normal or bump map where it has one (Mitsuba 3.9.1's
   normalmap: the texel's 2 c - 1 in the frame (t, b, ns), t the part of dp/du across ns;
   bumpmap: the normal of the surface displaced by the heights, in the same frame); with
   NORMAL_MAP_FLIP_INVALID a normal that wo sees from behind, relative to ns, is mirrored about ns
   (its x and y negated). ns_unmapped keeps the normal before, and shadow_a2 the shadowing term's
   alpha^2 (normal_map_light_term). Every integrator fetches its materials through here. */
CS_INLINE Material surface_shade(SceneRefs sr, Surface *s, float3 wo) {
    Material m = surface_material(sr, *s);
#if CS_FEATURE_NORMAL_MAPS
    if (m.normal_texture >= 0) {
        CS_GLOBAL const Texture *tex = sr.textures + m.normal_texture;
        float3 n0 = s->ns, t, b;
        t = s->dpdu - n0 * dot(n0, s->dpdu);
        float lt = length(t);
        if (lt > 0.0f) {
            t = t * (1.0f / lt);
            b = cross(n0, t);
        } else {
            make_basis(n0, &t, &b);  /* no tangent (no uv area, a sphere's pole): any frame */
        }
        float3 nl;
        if (m.normal_flags & NORMAL_MAP_BUMP) {
            /* Mitsuba's bumpmap: the surface displaced along n0 by scale x height, its new
               derivatives dp/du + n0 (dh/du - n0.dp/du) and likewise in v, their cross product
               the normal, on the geometric normal's side; then in the frame above */
            float3 du = s->dpdu, dv = s->dpdv;
            if (!(dot(du, du) > 0.0f) || !(dot(dv, dv) > 0.0f)) { du = t; dv = b; }
            float gu, gv;
            texture_gradient(tex, sr.texels, s->u, s->v, &gu, &gv);
            float3 pu = du + n0 * (gu * m.bump_scale - dot(n0, du)), pv = dv + n0 * (gv * m.bump_scale - dot(n0, dv));
            float3 nw = cross(pu, pv);
            if (dot(nw, s->ng) < 0.0f) nw = -nw;
            nl = MAKE_FLOAT3(dot(nw, t), dot(nw, b), dot(nw, n0));
        } else {
            nl = texture_eval(tex, sr.texels, s->u, s->v) * 2.0f - f3s(1.0f);
        }
        if (m.normal_flags & NORMAL_MAP_FLIP_INVALID) {
            float wz = dot(wo, n0);
            if (wz * (dot(wo, t) * nl.x + dot(wo, b) * nl.y + wz * nl.z) <= 0.0f) {
                nl.x = -nl.x;
                nl.y = -nl.y;
            }
        }
        float ln = length(nl);
        if (ln > 0.0f) {
            nl = nl * (1.0f / ln);
            s->ns = normalize(t * nl.x + b * nl.y + n0 * nl.z);
            s->ns_unmapped = n0;
            if (m.normal_flags & NORMAL_MAP_SHADOWING) {
                float z2 = nl.z * nl.z;
                s->shadow_a2 = z2 > 0.0f ? f_min(0.125f * f_max(1.0f - z2, 0.0f) / z2, 1.0f) : 1.0f;
            }
            /* wo behind the new normal but not the old one: Mitsuba's reflecting BSDFs give
               nothing there (material_scatter would fall back to the geometric normal) */
            if (dot(wo, s->ns) * dot(wo, n0) <= 0.0f && m.type != MAT_DIELECTRIC && m.type != MAT_THINDIELECTRIC &&
                m.type != MAT_ROUGHDIELECTRIC) {
                m.type = MAT_DIFFUSE;
                m.diffuse = MAKE_FLOAT4(0.0f, 0.0f, 0.0f, 0.0f);
            }
        }
    }
#else
    (void)wo;
#endif
    return m;
}

/* What a ray hit, texture coordinates included, in the world (an instance's hit carried there). */
CS_INLINE Surface scene_hit_surface(SceneRefs sr, Ray r, Hit h) {
#if CS_FEATURE_INSTANCES
    if (h.inst >= 0) {
        Ray group_ray = hit_ray_in_own_space(sr.instances, r, &h);
        return surface_to_world(sr.instances + h.inst, scene_surface(sr.prims, sr.shapes, sr.normals, sr.uvs, group_ray, h));
    }
#endif
    return scene_surface(sr.prims, sr.shapes, sr.normals, sr.uvs, r, h);
}

#endif
