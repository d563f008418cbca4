/* textures.h - Mitsuba 3's bitmap and checkerboard textures, and the material a surface point
   sees: its material with the textured parameters looked up at the point's uv. Every
   integrator fetches materials through surface_material, so the path tracer, the light tracer,
   the photon tracer (albedo, Russian roulette) and the hit points of the photon mappers (the
   estimate's f_r) read the same textured values. */
#ifndef CS_TEXTURES_H
#define CS_TEXTURES_H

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

CS_INLINE float3 texel_fetch(Texture t, CS_GLOBAL const uint32_t *texels, int x, int y) {
    /* 32-bit unsigned: the host keeps every texture's words below 2^31 */
    uint32_t i = (uint32_t)y * (uint32_t)t.width + (uint32_t)x;
    if (t.rgba8) {
        uint32_t w = texels[(uint32_t)t.offset + i];
        uint32_t r = w & 255u, g = (w >> 8) & 255u, b = (w >> 16) & 255u;
        if (t.srgb) /* the decode table at the start of texels (cl/types.h) */
            return MAKE_FLOAT3(cs_as_float(texels[r]), cs_as_float(texels[g]), cs_as_float(texels[b]));
        return MAKE_FLOAT3((float)r, (float)g, (float)b) * (1.0f / 255.0f);
    }
    CS_GLOBAL const uint32_t *p = texels + (uint32_t)t.offset + 4u * i;
    return MAKE_FLOAT3(cs_as_float(p[0]), cs_as_float(p[1]), cs_as_float(p[2]));
}

/* The texture's value at (u, v): uv (0, 0) is a bitmap's top-left corner; bilinear filtering
   puts texel centres at (i + 1/2) / size, interpolating decoded (linear) values. */
CS_INLINE float3 texture_eval(Texture t, CS_GLOBAL const uint32_t *texels, float u0, float v0) {
    float u = t.to_u.x * u0 + t.to_u.y * v0 + t.to_u.z;
    float v = t.to_v.x * u0 + t.to_v.y * v0 + t.to_v.z;
    /* far outside [0, 1] a float has no fraction left: keep the texel index an int */
    u = fmin(fmax(u, -1.0e4f), 1.0e4f);
    v = fmin(fmax(v, -1.0e4f), 1.0e4f);
    if (t.type == TEX_CHECKERBOARD) {
        int mu = u - floor(u) > 0.5f, mv = v - floor(v) > 0.5f;
        return mu == mv ? f3(t.color0) : f3(t.color1);
    }
    if (!t.bilinear) {
        int x = texel_wrap((int)floor(u * (float)t.width), t.width, t.wrap);
        int y = texel_wrap((int)floor(v * (float)t.height), t.height, t.wrap);
        return texel_fetch(t, texels, x, y);
    }
    float px = u * (float)t.width - 0.5f, py = v * (float)t.height - 0.5f;
    float fx = floor(px), fy = floor(py);
    float wx = px - fx, wy = py - fy;
    int x0 = (int)fx, y0 = (int)fy;
    int xa = texel_wrap(x0, t.width, t.wrap), xb = texel_wrap(x0 + 1, t.width, t.wrap);
    int ya = texel_wrap(y0, t.height, t.wrap), yb = texel_wrap(y0 + 1, t.height, t.wrap);
    float3 c00 = texel_fetch(t, texels, xa, ya), c10 = texel_fetch(t, texels, xb, ya);
    float3 c01 = texel_fetch(t, texels, xa, yb), c11 = texel_fetch(t, texels, xb, yb);
    return (c00 * (1.0f - wx) + c10 * wx) * (1.0f - wy) + (c01 * (1.0f - wx) + c11 * wx) * wy;
}
#endif

/* The material at a surface point, its textured parameters looked up there. */
CS_INLINE Material surface_material(SceneRefs sr, Surface s) {
    Material m = sr.materials[sr.shapes[s.shape].material];
#if CS_FEATURE_TEXTURES
    if (m.reflectance_texture >= 0) {
        float3 c = texture_eval(sr.textures[m.reflectance_texture], sr.texels, s.u, s.v);
        m.diffuse = MAKE_FLOAT4(c.x, c.y, c.z, m.diffuse.w);
    }
#endif
    return m;
}

/* What a ray hit, texture coordinates included. */
CS_INLINE Surface scene_hit_surface(SceneRefs sr, Ray r, Hit h) {
    return scene_surface(sr.prims, sr.shapes, sr.normals, sr.uvs, r, h);
}

#endif
