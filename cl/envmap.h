/* envmap.h - the environment: Mitsuba 3's constant emitter, or its envmap (a latitude-longitude
   image of the radiance arriving from each direction at infinity).

   The map's conventions are Mitsuba's: in the map's own frame (its to_world a rotation) +Y is up,
   a direction d has u = atan2(d.x, -d.z) / 2pi and v = acos(d.y) / pi; the radiance is the
   bilinear interpolation of texels whose centres lie at u = (i + 1/2) / W (periodic in u) and
   v = j / (H - 1) (the first and last rows on the poles, clamped), times scale.

   Sampling (host/scene/envmap_tables.cpp builds the tables): the sphere is cut into W x (H - 1)
   cells between texel centres, cell (i, j) spanning phi over [i + 1/2, i + 3/2] 2pi / W and
   theta over [j, j + 1] pi / (H - 1). Over a cell the radiance is bilinear in its four corner
   texels, so the cell's mean luminance is positive wherever the radiance is anywhere in it; each
   cell is chosen with probability (mean of its corners' luminance) x (its solid angle), and a
   direction is uniform in solid angle inside it (phi and cos theta uniform). The density is then
   constant over a cell, no pole singularity: prob / solid angle. */
#ifndef CS_ENVMAP_H
#define CS_ENVMAP_H

#include "features.h"
#include "math.h"
#include "lights.h"
#include "sampling.h"
#include "scene_refs.h"
#include "textures.h"
#include "types.h"

#if CS_FEATURE_ENVMAP
/* The map's frame: info.env_frame[k] is row k of the world-to-map rotation (its transpose takes
   map directions to the world). */
CS_INLINE float3 envmap_to_local(SceneInfo info, float3 d) {
    return MAKE_FLOAT3(dot(f3(info.env_frame[0]), d), dot(f3(info.env_frame[1]), d), dot(f3(info.env_frame[2]), d));
}
CS_INLINE float3 envmap_to_world(SceneInfo info, float3 l) {
    return f3(info.env_frame[0]) * l.x + f3(info.env_frame[1]) * l.y + f3(info.env_frame[2]) * l.z;
}

CS_INLINE float3 envmap_texel(SceneRefs sr, Texture t, int x, int y) {
    uint32_t i = (uint32_t)t.offset + ((uint32_t)y * (uint32_t)t.width + (uint32_t)x) * (t.rgba8 ? 1u : 4u);
    return t.rgba8 ? texel_rgba8(sr.texels, sr.texels[i], t.srgb) : texel_rgb32f(sr.texels, i);
}

/* The cell a map-frame direction falls in (its column i, row j) and the weights of the bilinear
   lookup within it. */
CS_INLINE void envmap_cell(Texture t, float3 l, int *i, int *j, float *wx, float *wy) {
    float u = atan2(l.x, -l.z) * (0.5f * CS_INV_PI);
    u -= floor(u);
    float v = acos(f_min(f_max(l.y, -1.0f), 1.0f)) * CS_INV_PI;
    float x = u * (float)t.width - 0.5f, y = v * (float)(t.height - 1);
    float fx = floor(x), fy = f_min(floor(y), (float)(t.height - 2));
    *wx = x - fx;
    *wy = f_min(f_max(y - fy, 0.0f), 1.0f);
    /* clamped: a direction of NaNs must not read past the texels */
    int c = (int)f_min(f_max(fx, -1.0f), (float)t.width);
    c = c < 0 ? c + t.width : (c >= t.width ? c - t.width : c);
    *i = c < 0 ? 0 : (c >= t.width ? t.width - 1 : c);
    *j = (int)f_min(f_max(fy, 0.0f), (float)(t.height - 2));
}

/* The radiance at weights (wx, wy) inside cell (i, j): its four corner texels, bilinearly. */
CS_INLINE float3 envmap_bilinear(SceneRefs sr, SceneInfo info, Texture t, int i, int j, float wx, float wy) {
    int i1 = i + 1 == t.width ? 0 : i + 1;
    float3 top = envmap_texel(sr, t, i, j) * (1.0f - wx) + envmap_texel(sr, t, i1, j) * wx;
    float3 bottom = envmap_texel(sr, t, i, j + 1) * (1.0f - wx) + envmap_texel(sr, t, i1, j + 1) * wx;
    return (top * (1.0f - wy) + bottom * wy) * info.env_scale;
}

/* The map's radiance from world direction d (towards the environment). */
CS_INLINE float3 envmap_eval(SceneRefs sr, SceneInfo info, float3 d) {
    Texture t = sr.textures[info.env_texture];
    int i, j;
    float wx, wy;
    envmap_cell(t, envmap_to_local(info, d), &i, &j, &wx, &wy);
    return envmap_bilinear(sr, info, t, i, j, wx, wy);
}

/* The solid angle of the cells of row j: 2pi / W (cos theta_j - cos theta_j+1), written as
   2 sin(mid) sin(step / 2), which keeps its precision at the poles (where the difference of
   cosines cancels to a few ulps in a tall map). */
CS_INLINE float envmap_cell_solid_angle(Texture t, int j) {
    float step = CS_PI / (float)(t.height - 1);
    return (2.0f * CS_PI / (float)t.width) * 2.0f * sin(((float)j + 0.5f) * step) * sin(0.5f * step);
}

/* The solid-angle density of a direction in cell (i, j): the cell's probability over its solid angle. */
CS_INLINE float envmap_cell_pdf(SceneRefs sr, SceneInfo info, Texture t, int i, int j) {
    CS_GLOBAL const float *rows = sr.light_cdf + info.env_table;
    CS_GLOBAL const float *row = rows + (t.height - 1) + j * t.width;
    float omega = envmap_cell_solid_angle(t, j);
    return omega > 0.0f ? cdf_step(rows, j) * cdf_step(row, i) / omega : 0.0f;
}

/* The solid-angle density with which envmap_sample draws world direction d. */
CS_INLINE float envmap_pdf(SceneRefs sr, SceneInfo info, float3 d) {
    Texture t = sr.textures[info.env_texture];
    int i, j;
    float wx, wy;
    envmap_cell(t, envmap_to_local(info, d), &i, &j, &wx, &wy);
    return envmap_cell_pdf(sr, info, t, i, j);
}

/* A direction towards the map drawn from (u1, u2) by the tables, its density and the radiance
   from it. Returns 0 when the draw lands nowhere (a cell of no weight: never with the host's
   tables, which give such cells probability 0). */
CS_INLINE int envmap_sample(SceneRefs sr, SceneInfo info, float u1, float u2, float3 *wi, float *pdf, float3 *radiance) {
    Texture t = sr.textures[info.env_texture];
    int rows_n = t.height - 1;
    CS_GLOBAL const float *rows = sr.light_cdf + info.env_table;
    int j = sample_cdf(rows, rows_n, u2);
    CS_GLOBAL const float *row = rows + rows_n + j * t.width;
    int i = sample_cdf(row, t.width, u1);
    float p = cdf_step(rows, j) * cdf_step(row, i);
    float omega = envmap_cell_solid_angle(t, j);
    if (!(p > 0.0f) || !(omega > 0.0f)) return 0;
    float ru = f_min(f_max(grid_remap(row, i, u1), 0.0f), 1.0f), rv = f_min(f_max(grid_remap(rows, j, u2), 0.0f), 1.0f);
    /* cos theta uniform over the row, by its distance from the nearer pole (1 - cos = 2 sin^2 of
       the half angle, exact near it), so that the rows by the poles keep their precision */
    float step = CS_PI / (float)rows_n;
    int north = 2 * j < rows_n;
    float h0 = north ? (float)j * step : CS_PI - (float)(j + 1) * step, h1 = h0 + step;
    float s0 = sin(0.5f * h0), s1 = sin(0.5f * h1);
    float a = 2.0f * (s0 * s0 + (s1 * s1 - s0 * s0) * (north ? rv : 1.0f - rv));  /* 1 -+ cos theta */
    float sin_theta = safe_sqrt(a * (2.0f - a)), cos_theta = north ? 1.0f - a : a - 1.0f;
    float phi = (2.0f * CS_PI / (float)t.width) * ((float)i + 0.5f + ru);
    float3 l = MAKE_FLOAT3(sin(phi) * sin_theta, cos_theta, -cos(phi) * sin_theta);
    *wi = normalize(envmap_to_world(info, l));
    *pdf = p / omega;
    /* the radiance from the cell and the weights the draw gave (no inverse map to the cell) */
    float half_angle = asin(f_min(safe_sqrt(0.5f * a), 1.0f));  /* theta / 2 from the nearer pole: well conditioned */
    float theta = north ? 2.0f * half_angle : CS_PI - 2.0f * half_angle;
    float wy = f_min(f_max(theta / step - (float)j, 0.0f), 1.0f);
    *radiance = envmap_bilinear(sr, info, t, i, j, ru, wy);
    return 1;
}

/* The map's radiance from world direction d and, in *pdf, the density envmap_sample draws d
   with: one inverse map for both (a path's BSDF sample that leaves the scene needs the two). */
CS_INLINE float3 envmap_eval_pdf(SceneRefs sr, SceneInfo info, float3 d, float *pdf) {
    Texture t = sr.textures[info.env_texture];
    int i, j;
    float wx, wy;
    envmap_cell(t, envmap_to_local(info, d), &i, &j, &wx, &wy);
    *pdf = envmap_cell_pdf(sr, info, t, i, j);
    return envmap_bilinear(sr, info, t, i, j, wx, wy);
}
#endif

/* The radiance the environment sends along -d (d: a ray's direction into it). */
CS_INLINE float3 environment_radiance(SceneRefs sr, SceneInfo info, float3 d) {
#if CS_FEATURE_ENVMAP
    if (info.env_texture >= 0) return envmap_eval(sr, info, d);
#else
    (void)sr; (void)d;
#endif
    return f3(info.env_radiance);
}

#endif
