/* ray.h - rays, and robust spawning of secondary rays without a global epsilon.
   A hit point comes with a conservative bound on its floating-point error (pbrt-v3/v4, section
   "Managing rounding error"); a new ray starts just outside that error box, on the side it
   leaves to, so it can neither re-hit its own surface nor tunnel through a neighbour. */
#ifndef CS_RAY_H
#define CS_RAY_H

typedef struct {
    float3 o, d;
    float tmin, tmax;
} Ray;

CS_INLINE Ray make_ray(float3 o, float3 d, float tmin, float tmax) {
    Ray r;
    r.o = o; r.d = d; r.tmin = tmin; r.tmax = tmax;
    return r;
}

CS_INLINE float next_float_away(float x, float dir) {
    if (dir > 0.0f) return cs_nextafter(x, CS_INF);
    if (dir < 0.0f) return cs_nextafter(x, -CS_INF);
    return x;
}

/* p: hit point, err: its absolute error bound per axis, ng: geometric normal (unit), w: the
   direction the new ray leaves in. */
CS_INLINE float3 offset_ray_origin(float3 p, float3 err, float3 ng, float3 w) {
    float d = dot(fabs(ng), err);
    float3 off = ng * d;
    if (dot(w, ng) < 0.0f) off = -off;
    float3 po = p + off;
    po.x = next_float_away(po.x, off.x);
    po.y = next_float_away(po.y, off.y);
    po.z = next_float_away(po.z, off.z);
    return po;
}

/* Shadow rays stop just short of the target, which was offset off its own surface too. */
#define SHADOW_EPSILON 1e-4f

#endif
