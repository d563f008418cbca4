/* ray.h - rays, and robust spawning of secondary rays without a global epsilon.
   A hit point comes with a conservative bound on its floating-point error (pbrt-v3/v4, section
   "Managing rounding error"); a new ray starts just outside that error box along the normal, on
   the side it leaves to, so it can neither re-hit its own surface nor tunnel through it. */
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

/* p: hit point, err: its absolute error bound per axis, ng: geometric normal (unit), w: the
   direction the new ray leaves in. The offset along ng covers the error box plus one float step
   of p per axis, so rounding p + offset cannot bring the origin back into the box. (pbrt instead
   steps every component to the next float: far from the origin that moves the point sideways by
   a whole float step, which near an edge can put it outside the neighbouring face.) */
CS_INLINE float3 offset_ray_origin(float3 p, float3 err, float3 ng, float3 w) {
    float d = dot(fabs(ng), err + fabs(p) * 1.1920929e-7f);
    float3 off = ng * d;
    if (dot(w, ng) < 0.0f) off = -off;
    return p + off;
}

/* Shadow rays stop just short of the target, which was offset off its own surface too. */
#define SHADOW_EPSILON 1e-4f

#endif
