/* atomics.h - the integer atomics the stages need, spelled once over the preludes' primitives:
   a 32-bit increment (photon and cell counters) and a 64-bit add for fixed-point sums (the film of
   splatting integrators, per-pass flux). OpenCL 1.2 has no float atomics, so sums of radiance go
   through fixed point: value * scale rounded to a 64-bit integer, exact and order-independent, so
   the same seed gives the same image whatever order the threads run in. */
#ifndef CS_ATOMICS_H
#define CS_ATOMICS_H

CS_INLINE uint32_t atomic_inc_u32(CS_GLOBAL uint32_t *p) { return cs_atomic_inc_u32(p); }
CS_INLINE void atomic_add_u64(CS_GLOBAL uint64_t *p, uint64_t v) { cs_atomic_add_u64(p, v); }
/* The largest of many non-negative floats (their bits order as the values do): read first, so
   that most threads, which hold no new largest value, leave the word alone. */
CS_INLINE void atomic_max_positive_f32(CS_GLOBAL uint32_t *p, float v) {
    uint32_t b = cs_as_uint(v);
    if (v > 0.0f && b > *(CS_GLOBAL volatile uint32_t *)p) cs_atomic_max_u32(p, b);
}

/* Fixed-point encoding of a non-negative float sum: FIXED_SCALE steps per unit. 2^32 keeps
   2.3e-10 resolution and room for 4.3e9 units in a signed-free 64-bit word. */
#define FIXED_SCALE 4294967296.0f
CS_INLINE uint64_t to_fixed(float v, float scale) {
    float x = v * scale;
    return x > 0.0f ? (uint64_t)(x + 0.5f) : (uint64_t)0;
}

#endif
