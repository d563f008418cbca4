/* photon.h - the stored photon, 20 bytes: position (12), RGB flux in a shared exponent (4),
   incoming direction octahedrally packed into 16 bits and 16 bits of flags (4).
   Flux is stored relative to the map's flux_scale (the flux of an emitted photon), so values sit
   near 1, well inside rgb9e5's range (2^-24 .. 65408). Packing error, per channel: at most
   max(max(r, g, b) / 512, 2^-25) for the flux (half a step of 9-bit mantissas under the shared
   exponent; below 2^-15 the exponent bottoms out), and
   under 1.3 degrees for the direction (8 bits per octahedral axis); tests/test_photon.cpp checks
   both bounds. The normal filter only needs the direction's side of a surface.
   On the device a map keeps the record in two arrays: a uint4 of the position's bits and
   dir_flags, which the kNN search reads for every candidate in one aligned 16-byte load, and the
   flux, read only for the photons the estimate sums. */
#ifndef CS_PHOTON_H
#define CS_PHOTON_H

#include "../math.h"

typedef struct {
    float x, y, z;
    uint32_t flux;       /* rgb9e5 of flux / flux_scale */
    uint32_t dir_flags;  /* bits 0-15: octahedral incoming direction; 16-31: PHOTON_* flags */
} Photon;

#define PHOTON_CAUSTIC (1u << 16)  /* path L S+ D: only specular bounces before this hit */
#define PHOTON_BOUNCED (1u << 17)  /* the photon bounced at least once (not direct light) */

#define RGB9E5_BIAS 15
#define RGB9E5_MANTISSA 9
#define RGB9E5_MAX 65408.0f /* (511/512) * 2^16 */

/* 2^e for the small exponents used here (normal floats only) */
CS_INLINE float pow2i(int e) { return cs_as_float((uint32_t)(e + 127) << 23); }

CS_INLINE uint32_t pack_rgb9e5(float3 c) {
    float r = f_clamp(c.x, 0.0f, RGB9E5_MAX), g = f_clamp(c.y, 0.0f, RGB9E5_MAX), b = f_clamp(c.z, 0.0f, RGB9E5_MAX);
    if (!(r == r)) r = 0.0f;
    if (!(g == g)) g = 0.0f;
    if (!(b == b)) b = 0.0f;
    float m = f_max(r, f_max(g, b));
    if (m < pow2i(-RGB9E5_BIAS - RGB9E5_MANTISSA)) return 0u;
    /* floor(log2(m)) from the float's exponent bits: exact */
    int fl = (int)((cs_as_uint(m) >> 23) & 0xffu) - 127;
    int e = i_max(-RGB9E5_BIAS - 1, fl) + 1 + RGB9E5_BIAS;
    float inv_q = pow2i(RGB9E5_BIAS + RGB9E5_MANTISSA - e);
    uint32_t mm = (uint32_t)(m * inv_q + 0.5f);
    if (mm == 512u) { e += 1; inv_q *= 0.5f; }
    uint32_t rm = (uint32_t)(r * inv_q + 0.5f), gm = (uint32_t)(g * inv_q + 0.5f), bm = (uint32_t)(b * inv_q + 0.5f);
    if (rm > 511u) rm = 511u;
    if (gm > 511u) gm = 511u;
    if (bm > 511u) bm = 511u;
    return rm | (gm << 9) | (bm << 18) | ((uint32_t)e << 27);
}
CS_INLINE float3 unpack_rgb9e5(uint32_t v) {
    int e = (int)(v >> 27);
    float q = pow2i(e - RGB9E5_BIAS - RGB9E5_MANTISSA);
    return MAKE_FLOAT3((float)(v & 511u) * q, (float)((v >> 9) & 511u) * q, (float)((v >> 18) & 511u) * q);
}

/* Octahedral map of a unit vector to 8+8 bits (Cigolle et al. 2014). */
CS_INLINE uint32_t pack_direction(float3 d) {
    float s = fabs(d.x) + fabs(d.y) + fabs(d.z);
    float u = d.x / s, v = d.y / s;
    if (d.z < 0.0f) {
        float ou = (1.0f - fabs(v)) * (u >= 0.0f ? 1.0f : -1.0f);
        float ov = (1.0f - fabs(u)) * (v >= 0.0f ? 1.0f : -1.0f);
        u = ou; v = ov;
    }
    uint32_t qu = (uint32_t)f_clamp((u * 0.5f + 0.5f) * 255.0f + 0.5f, 0.0f, 255.0f);
    uint32_t qv = (uint32_t)f_clamp((v * 0.5f + 0.5f) * 255.0f + 0.5f, 0.0f, 255.0f);
    return qu | (qv << 8);
}
/* The direction before normalisation: enough for the sign of a dot product (the normal filter,
   once per candidate photon, skips the square root). */
CS_INLINE float3 unpack_direction_unnormalised(uint32_t bits) {
    float u = (float)(bits & 255u) * (2.0f / 255.0f) - 1.0f;
    float v = (float)((bits >> 8) & 255u) * (2.0f / 255.0f) - 1.0f;
    float z = 1.0f - fabs(u) - fabs(v);
    if (z < 0.0f) {
        float ou = (1.0f - fabs(v)) * (u >= 0.0f ? 1.0f : -1.0f);
        float ov = (1.0f - fabs(u)) * (v >= 0.0f ? 1.0f : -1.0f);
        u = ou; v = ov;
    }
    return MAKE_FLOAT3(u, v, z);
}
CS_INLINE float3 unpack_direction(uint32_t bits) { return normalize(unpack_direction_unnormalised(bits)); }

CS_INLINE float3 photon_position(Photon p) { return MAKE_FLOAT3(p.x, p.y, p.z); }

/* The search's half of a stored photon: position bits and dir_flags. */
CS_INLINE uint4 photon_search_record(Photon p) {
    uint4 r;
    r.x = cs_as_uint(p.x); r.y = cs_as_uint(p.y); r.z = cs_as_uint(p.z); r.w = p.dir_flags;
    return r;
}
CS_INLINE float3 photon_record_position(uint4 r) { return MAKE_FLOAT3(cs_as_float(r.x), cs_as_float(r.y), cs_as_float(r.z)); }
CS_INLINE Photon photon_from_parts(uint4 r, uint32_t flux) {
    Photon p;
    p.x = cs_as_float(r.x); p.y = cs_as_float(r.y); p.z = cs_as_float(r.z);
    p.flux = flux;
    p.dir_flags = r.w;
    return p;
}

#endif
