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

/* n consecutive slots of a global counter for each thread of a work-group, through one global
   atomic for the whole group: where every thread appends to one array, a global atomic per thread
   makes them queue on one word (on PoCL's two cores, a quarter of an sppm pass). Every thread of
   the group must call it (it meets barriers); scratch: two words of the group's shared memory. The
   slots' order within the group is not fixed: only for arrays whose order nothing depends on. */
CS_INLINE uint32_t wg_reserve_u32(CS_GLOBAL uint32_t *counter, uint32_t n, CS_LOCAL uint32_t *scratch) {
    uint32_t lid = cs_local_id();
    if (lid == 0u) scratch[0] = 0u;
    cs_barrier();
    uint32_t mine = cs_local_add_u32(scratch, n);
    cs_barrier();
    if (lid == 0u) scratch[1] = scratch[0] > 0u ? cs_atomic_add_u32(counter, scratch[0]) : 0u;
    cs_barrier();
    return scratch[1] + mine;
}

/* Fixed-point encoding of a non-negative float sum: FIXED_SCALE steps per unit. 2^32 keeps
   2.3e-10 resolution and room for 4.3e9 units in a signed-free 64-bit word. */
#define FIXED_SCALE 4294967296.0f
CS_INLINE uint64_t to_fixed(float v, float scale) {
    float x = v * scale;
    return x > 0.0f ? (uint64_t)(x + 0.5f) : (uint64_t)0;
}

#endif
