/* textures.h - Mitsuba 3's bitmap and checkerboard textures, and the material a surface point
   sees: its material with the textured parameters looked up at the point's uv, and its shading
   normal replaced by a normal or bump map. Every integrator fetches materials through
   surface_shade, so the path tracer, the light tracer, the photon tracer (albedo, Russian
   roulette) and the hit points of the photon mappers (the estimate's f_r) read the same values. */
#ifndef CS_TEXTURES_H
#define CS_TEXTURES_H

#include "instances.h"
#include "materials.h"
#include "math.h"
#include "scene_refs.h"
#include "surface.h"

/* A texel's linear RGB (bitmap textures; the environment map, cl/envmap.h, with or without
   FEATURE_TEXTURES): an 8-bit word through the sRGB decode table at the start of texels
   (cl/types.h) or scaled, or three float words at texels[i]. */
CS_INLINE float3 texel_rgba8(CS_GLOBAL const uint32_t *texels, uint32_t w, int srgb) {
    uint32_t r = w & 255u, g = (w >> 8) & 255u, b = (w >> 16) & 255u;
    if (srgb) return MAKE_FLOAT3(cs_as_float(texels[r]), cs_as_float(texels[g]), cs_as_float(texels[b]));
    return MAKE_FLOAT3((float)r, (float)g, (float)b) * (1.0f / 255.0f);
}
CS_INLINE float3 texel_rgb32f(CS_GLOBAL const uint32_t *texels, uint32_t i) {
    return MAKE_FLOAT3(cs_as_float(texels[i]), cs_as_float(texels[i + 1u]), cs_as_float(texels[i + 2u]));
}

#if CS_FEATURE_TEXTURES
/* A coordinate (after to_uv) brought into its wrap mode's period, [0, 1] repeating and [0, 2]
   mirrored (the upper end only where a tiny negative coordinate rounds up to it), so that the
   texel indices it gives lie in [-1, n] and [-1, 2n] and wrap by comparisons, not by integer
   division. x - floor(x) is exact for x >= 0 (and below -1/2, or -1 mirrored); a small negative
   x rounds by half an ulp at most, to the period's end when tiny, which picks the same texels. So
   the texels are those of Mitsuba's integer wrapping of x * size, up to rounding at a texel's
   edge, and beyond |x| size ~ 2^15 more precise. Clamped coordinates are kept (their indices are
   clamped). The lookup is written as selects, not branches, throughout: the kernels
   inline it at every material and light, and its length is what the GPU's instruction caches
   pay for (docs/benchmarks.md, "What textures cost"). */
CS_INLINE float texel_period(float x, int mode) {
    float period = mode == TEX_WRAP_MIRROR ? 2.0f : 1.0f;
    float wrapped = x - period * floor(x * (1.0f / period));
    return mode == TEX_WRAP_CLAMP ? x : wrapped;
}

/* A texel index from a coordinate in its period (texel_period) wrapped into [0, n) as Mitsuba
   wraps each axis: repeat takes i in [-1, n], mirror i in [-1, 2n] (period 2n, the edge texel
   repeated: -1 -> 0, n -> n - 1) */
CS_INLINE int texel_wrap(int i, int n, int mode) {
    int repeated = i < 0 ? i + n : (i >= n ? i - n : i);
    int j = i < 0 ? -1 - i : (i >= 2 * n ? i - 2 * n : i);
    int mirrored = j < n ? j : 2 * n - 1 - j;
    int clamped = i < 0 ? 0 : (i >= n ? n - 1 : i);
    return mode == TEX_WRAP_REPEAT ? repeated : (mode == TEX_WRAP_MIRROR ? mirrored : clamped);
}

/* The four texels a lookup at (u, v) (after to_uv) reads, wrapped, and the weights of the second
   column and row. Bilinear: texel centres sit at (i + 1/2) / size. Nearest: the texel under
   (u, v), four times, weights 0 (one code path for both). */
typedef struct {
    int xa, xb, ya, yb;
    float wx, wy;
} TexelFootprint;
CS_INLINE TexelFootprint texel_footprint(CS_GLOBAL const Texture *t, float u, float v) {
    TexelFootprint f;
    int bilinear = t->bilinear, w = t->width, h = t->height, wrap = t->wrap;
    float centre = bilinear ? 0.5f : 0.0f;
    float px = texel_period(u, wrap) * (float)w - centre, py = texel_period(v, wrap) * (float)h - centre;
    float fx = floor(px), fy = floor(py);
    f.wx = bilinear ? px - fx : 0.0f;
    f.wy = bilinear ? py - fy : 0.0f;
    int x0 = (int)fx, y0 = (int)fy, step = bilinear ? 1 : 0;
    f.xa = texel_wrap(x0, w, wrap);
    f.xb = texel_wrap(x0 + step, w, wrap);
    f.ya = texel_wrap(y0, h, wrap);
    f.yb = texel_wrap(y0 + step, h, wrap);
    return f;
}

/* The footprint's four texels: c[0] (xa, ya), c[1] (xb, ya), c[2] (xa, yb), c[3] (xb, yb). */
CS_INLINE void texel_quad(CS_GLOBAL const Texture *t, CS_GLOBAL const uint32_t *texels, TexelFootprint f, float3 *c) {
    /* 32-bit unsigned: the host keeps every texture's words below 2^31 */
    uint32_t w = (uint32_t)t->width, o = (uint32_t)t->offset;
    uint32_t ra = (uint32_t)f.ya * w, rb = (uint32_t)f.yb * w;
    uint32_t i0 = ra + (uint32_t)f.xa, i1 = ra + (uint32_t)f.xb, i2 = rb + (uint32_t)f.xa, i3 = rb + (uint32_t)f.xb;
    if (t->rgba8) {
        int srgb = t->srgb;
        c[0] = texel_rgba8(texels, texels[o + i0], srgb);
        c[1] = texel_rgba8(texels, texels[o + i1], srgb);
        c[2] = texel_rgba8(texels, texels[o + i2], srgb);
        c[3] = texel_rgba8(texels, texels[o + i3], srgb);
    } else {
        c[0] = texel_rgb32f(texels, o + 4u * i0);
        c[1] = texel_rgb32f(texels, o + 4u * i1);
        c[2] = texel_rgb32f(texels, o + 4u * i2);
        c[3] = texel_rgb32f(texels, o + 4u * i3);
    }
}

/* Mitsuba's luminance of a linear RGB colour (its one-channel view of a texture) */
CS_INLINE float texture_luminance(float3 c) { return 0.212671f * c.x + 0.715160f * c.y + 0.072169f * c.z; }

/* (u, v) through the texture's to_uv, kept where a texel index is an int (far outside [0, 1] a
   float has no fraction left anyway) */
CS_INLINE void texture_uv(CS_GLOBAL const Texture *t, float u0, float v0, float *u, float *v) {
    *u = fmin(fmax(t->to_u.x * u0 + t->to_u.y * v0 + t->to_u.z, -1.0e4f), 1.0e4f);
    *v = fmin(fmax(t->to_v.x * u0 + t->to_v.y * v0 + t->to_v.z, -1.0e4f), 1.0e4f);
}

/* Whether a checkerboard shows color0 at (u, v) (after to_uv): where the fractional parts of u and
   v lie on the same side of 1/2. */
CS_INLINE int checker_first(float u, float v) { return (u - floor(u) > 0.5f) == (v - floor(v) > 0.5f); }

/* The texture's value at (u, v): uv (0, 0) is a bitmap's top-left corner; bilinear filtering
   interpolates decoded (linear) values. */
CS_INLINE float3 texture_eval(CS_GLOBAL const Texture *t, CS_GLOBAL const uint32_t *texels, float u0, float v0) {
    float u, v;
    texture_uv(t, u0, v0, &u, &v);
    if (t->type == TEX_CHECKERBOARD) return checker_first(u, v) ? f3(t->color0) : f3(t->color1);
    float3 c[4];
    TexelFootprint f = texel_footprint(t, u, v);
    texel_quad(t, texels, f, c);
    return (c[0] * (1.0f - f.wx) + c[1] * f.wx) * (1.0f - f.wy) + (c[2] * (1.0f - f.wx) + c[3] * f.wx) * f.wy;
}
#endif

#if CS_FEATURE_TEXTURES
/* A one-channel parameter's value at (u, v), as Mitsuba 3.9.1's eval_1 gives it: a bitmap's
   luminance, and a checkerboard's colour with the two colours swapped (its eval_1 picks color1
   where its eval picks color0: measured on the PyPI build; matched, since the same file must give
   the same image). texture_eval_channels: the colour a parameter of that many channels (1 or 3)
   reads, a one-channel one taking its luminance. */
CS_INLINE float3 texture_eval_channels(CS_GLOBAL const Texture *t, CS_GLOBAL const uint32_t *texels, float u0, float v0, int channels) {
    if (channels == 1 && t->type == TEX_CHECKERBOARD) {
        float u, v;
        texture_uv(t, u0, v0, &u, &v);
        return checker_first(u, v) ? f3(t->color1) : f3(t->color0);
    }
    return texture_eval(t, texels, u0, v0);
}
CS_INLINE float texture_eval_1(CS_GLOBAL const Texture *t, CS_GLOBAL const uint32_t *texels, float u0, float v0) {
    return texture_luminance(texture_eval_channels(t, texels, u0, v0, 1));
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
    float3 c[4];
    texel_quad(t, texels, f, c);
    float f00 = texture_luminance(c[0]), f10 = texture_luminance(c[1]), f01 = texture_luminance(c[2]), f11 = texture_luminance(c[3]);
    float wx = f.wx, wy = f.wy;
    /* per texel, then per unit of the transformed uv, then of the surface's uv */
    float dx = ((1.0f - wy) * (f10 - f00) + wy * (f11 - f01)) * (float)t->width;
    float dy = ((1.0f - wx) * (f01 - f00) + wx * (f11 - f10)) * (float)t->height;
    *gu = dx * t->to_u.x + dy * t->to_v.x;
    *gv = dx * t->to_u.y + dy * t->to_v.y;
}
#endif
#endif

/* The material at a surface point, its textured parameters looked up there. One lookup in a
   loop over the seven parameters, not seven: every integrator inlines this, and the lookups inlined
   at every call site had doubled the path tracer's kernel (docs/benchmarks.md, "What textures
   cost"). */
CS_INLINE Material surface_material(SceneRefs sr, Surface s) {
    Material m = sr.materials[sr.shapes[s.shape].material];
#if CS_FEATURE_TEXTURES
    CS_NO_UNROLL
    for (int k = 0; k < 7; ++k) {
        int index = k == 0 ? m.reflectance_texture : k == 1 ? m.specular_texture : k == 2 ? m.transmit_texture
                  : k == 3 ? m.alpha_texture : k == 4 ? m.alpha_v_texture : k == 5 ? m.eta_texture : m.k_texture;
        if (index < 0) continue;
        /* alpha_v from alpha_u's own texture (an isotropic alpha): no second lookup */
        if (k == 4 && index == m.alpha_texture) { m.alpha_v = m.diffuse.w; continue; }
        /* alpha_u and alpha_v are one-channel parameters (texture_eval_1), clamped as Mitsuba
           clamps every microfacet alpha */
        float3 c = texture_eval_channels(sr.textures + index, sr.texels, s.u, s.v, k == 3 || k == 4 ? 1 : 3);
        if (k == 0) m.diffuse = MAKE_FLOAT4(c.x, c.y, c.z, m.diffuse.w);
        else if (k == 1) m.specular = MAKE_FLOAT4(c.x, c.y, c.z, m.specular.w);
        else if (k == 2) m.transmit = MAKE_FLOAT4(c.x, c.y, c.z, m.transmit.w);
        else if (k == 3) m.diffuse.w = f_max(texture_luminance(c), 1e-4f);
        else if (k == 4) m.alpha_v = f_max(texture_luminance(c), 1e-4f);
        /* eta and k per channel, kept where the Fresnel formula holds (as the loader keeps constants) */
        else if (k == 5) m.eta = MAKE_FLOAT4(f_min(f_max(c.x, 0.0f), 1e4f), f_min(f_max(c.y, 0.0f), 1e4f), f_min(f_max(c.z, 0.0f), 1e4f), m.eta.w);
        else m.k = MAKE_FLOAT4(f_min(f_max(c.x, 0.0f), 1e4f), f_min(f_max(c.y, 0.0f), 1e4f), f_min(f_max(c.z, 0.0f), 1e4f), m.k.w);
    }
#if CS_FEATURE_PRINCIPLED
    if (m.type == MAT_PRINCIPLED && cs_as_int(m.eta.z) >= 0) {
        /* its textured scalars (principled.h's order), each a texture's luminance as Mitsuba's
           eval_1 reads it; then the microfacet roughness from roughness and anisotropic */
        CS_GLOBAL const int *entries = sr.material_textures + cs_as_int(m.eta.z);
        CS_NO_UNROLL
        for (int k = 0; k < PRINCIPLED_TEXTURE_COUNT; ++k) {
            int index = entries[k];
            if (index < 0) continue;
            /* within [0, 1], as the loader keeps the constants */
            float v = f_clamp(texture_luminance(texture_eval_channels(sr.textures + index, sr.texels, s.u, s.v, 1)), 0.0f, 1.0f);
            if (k == 0) m.eta.x = v;
            else if (k == 1) m.eta.y = v;
            else if (k == 2) m.specular.x = v;
            else if (k == 3) m.specular.y = v;
            else if (k == 4) m.specular.z = v;
            else if (k == 5) m.specular.w = v;
            else if (k == 6) m.transmit.x = v;
            else if (k == 7) m.transmit.y = v;
            else if (k == 8) m.transmit.z = v;
            else m.transmit.w = v;
        }
        float au, av;
        principled_alphas(m.eta.x, m.eta.y, &au, &av);
        m.diffuse.w = au;
        m.alpha_v = av;
    }
#endif
#endif
    return m;
}

/* The material at *s seen from direction wo (towards where the ray came from), with s's shading
   normal replaced by the material's normal or bump map where it has one (Mitsuba 3.9.1's
   normalmap: the texel's 2 c - 1 in the frame (t, b, ns), t the part of dp/du across ns;
   bumpmap: the normal of the surface displaced by the heights, in the same frame); with
   NORMAL_MAP_FLIP_INVALID a normal that wo sees from behind, relative to ns, is mirrored about ns
   (its x and y negated). ns_unmapped keeps the normal before, and shadow_a2 the shadowing term's
   alpha^2 (normal_map_light_term); and a roughplastic's coat towards wo (material_for_view).
   Every integrator fetches its materials through here. */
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
            /* an anisotropic roughness's first tangent: the frame's before, as Mitsuba's
               normalmap keeps it (microfacet_frame turns it across the new normal) */
            s->dpdu = t;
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
#endif
#if CS_FEATURE_PLASTIC
    m = material_for_view(sr, m, *s, wo);
#endif
    (void)wo;
    return m;
}

/* What a ray hit, texture coordinates included, in the world (an instance's hit carried there). */
CS_ALWAYS_INLINE Surface scene_hit_surface(SceneRefs sr, Ray r, Hit h) {
#if CS_FEATURE_INSTANCES
    if (h.inst >= 0) {
        Ray group_ray = hit_ray_in_own_space(sr.instances, r, &h);
        return surface_to_world(sr.instances + h.inst, scene_surface(sr.prims, sr.shapes, sr.normals, sr.uvs, group_ray, h));
    }
#endif
    return scene_surface(sr.prims, sr.shapes, sr.normals, sr.uvs, r, h);
}

#endif
