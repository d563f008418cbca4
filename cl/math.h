/* math.h - constants and small scalar/vector helpers used by every kernel file. */
#ifndef CS_MATH_H
#define CS_MATH_H

#define CS_PI 3.14159265358979323846f
#define CS_INV_PI 0.31830988618379067154f
#define CS_INF (cs_as_float(0x7f800000u))
#define CS_FLOAT_MAX 3.402823466e+38f
/* half of float32's machine epsilon: the unit roundoff of pbrt's error analysis */
#define CS_UNIT_ROUNDOFF (5.96046448e-08f)

CS_INLINE float cs_gamma(int n) { return ((float)n * CS_UNIT_ROUNDOFF) / (1.0f - (float)n * CS_UNIT_ROUNDOFF); }
CS_INLINE float f_min(float a, float b) { return a < b ? a : b; }
CS_INLINE float f_max(float a, float b) { return a > b ? a : b; }
CS_INLINE float f_clamp(float x, float lo, float hi) { return x < lo ? lo : (x > hi ? hi : x); }
CS_INLINE int i_min(int a, int b) { return a < b ? a : b; }
CS_INLINE int i_max(int a, int b) { return a > b ? a : b; }
CS_INLINE float f_sqr(float x) { return x * x; }
CS_INLINE float safe_sqrt(float x) { return sqrt(f_max(x, 0.0f)); }

CS_INLINE float3 f3(float4 v) { return MAKE_FLOAT3(v.x, v.y, v.z); }
CS_INLINE float3 f3s(float s) { return MAKE_FLOAT3(s, s, s); }
CS_INLINE float4 f4(float3 v, float w) { return MAKE_FLOAT4(v.x, v.y, v.z, w); }
CS_INLINE float f3_max_component(float3 v) { return f_max(v.x, f_max(v.y, v.z)); }
CS_INLINE float f3_luminance(float3 v) { return 0.2126f * v.x + 0.7152f * v.y + 0.0722f * v.z; }
CS_INLINE int f3_is_finite(float3 v) {
    return v.x - v.x == 0.0f && v.y - v.y == 0.0f && v.z - v.z == 0.0f;
}
CS_INLINE int f3_is_black(float3 v) { return v.x == 0.0f && v.y == 0.0f && v.z == 0.0f; }
CS_INLINE float f3_get(float3 v, int axis) { return axis == 0 ? v.x : (axis == 1 ? v.y : v.z); }

/* An orthonormal basis around unit n (Duff et al. 2017, branchless). */
CS_INLINE void make_basis(float3 n, float3 *t, float3 *b) {
    float sign = n.z >= 0.0f ? 1.0f : -1.0f;
    float a = -1.0f / (sign + n.z);
    float c = n.x * n.y * a;
    *t = MAKE_FLOAT3(1.0f + sign * n.x * n.x * a, sign * c, -sign * n.x);
    *b = MAKE_FLOAT3(c, sign + n.y * n.y * a, -n.y);
}
CS_INLINE float3 to_world_frame(float3 lv, float3 n) {
    float3 t, b;
    make_basis(n, &t, &b);
    return t * lv.x + b * lv.y + n * lv.z;
}

#endif
