/* rng.h - the counter-based random numbers shared by every backend.
   A number is a pure function of (seed, pixel or photon index, sample or pass, path key,
   dimension), so the same seed gives the same image on any device, and a build with fewer
   features compiled in draws exactly the same numbers: each use has a fixed dimension id. */
#ifndef CS_RNG_H
#define CS_RNG_H

/* PCG-RXS-M-XS 32-bit hash (Jarzynski & Olano, "Hash Functions for GPU Rendering", 2020). */
CS_INLINE uint32_t rng_hash(uint32_t v) {
    uint32_t state = v * 747796405u + 2891336453u;
    uint32_t word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

typedef struct { uint32_t key; } RngStream;

CS_INLINE RngStream rng_stream(uint32_t seed, uint32_t index, uint32_t sample) {
    RngStream s;
    s.key = rng_hash(seed + rng_hash(index + rng_hash(sample)));
    return s;
}
/* A child stream, e.g. for one branch of a specular split: independent of its parent. */
CS_INLINE RngStream rng_branch(RngStream s, uint32_t branch) {
    RngStream c;
    c.key = rng_hash(s.key ^ rng_hash(branch + 0x632be5abu));
    return c;
}
/* 32 random bits of dimension dim: a key from which further numbers are hashed (a ray's draws at
   the masked surfaces it meets, masks.h) */
CS_INLINE uint32_t rng_key(RngStream s, uint32_t dim) { return rng_hash(s.key + rng_hash(dim ^ 0x9e3779b9u)); }
/* A uniform float in [0, 1): 24 of those bits. */
CS_INLINE float rng_uniform(RngStream s, uint32_t dim) { return (float)(rng_key(s, dim) >> 8) * (1.0f / 16777216.0f); }

/* Fixed dimension ids. Camera dimensions first, then a block per bounce. */
#define DIM_PIXEL_X 0u
#define DIM_PIXEL_Y 1u
#define DIM_LENS_U 2u
#define DIM_LENS_V 3u
#define DIM_BOUNCE_BASE 8u
#define DIMS_PER_BOUNCE 16u
#define DIM_LIGHT_SELECT 0u
#define DIM_LIGHT_U 1u
#define DIM_LIGHT_V 2u
#define DIM_BSDF_LOBE 3u
#define DIM_BSDF_U 4u
#define DIM_BSDF_V 5u
#define DIM_RR 6u
#define DIM_ENV_U 7u
#define DIM_ENV_V 8u
#define DIM_MICROFACET_U 9u /* a rough material's visible normal */
#define DIM_MICROFACET_V 10u
#define DIM_MASK 11u /* the key of a ray's draws at masked surfaces (masks.h) */
#define DIM_DEBUG 15u

CS_INLINE float rng_bounce(RngStream s, int bounce, uint32_t which) {
    return rng_uniform(s, DIM_BOUNCE_BASE + (uint32_t)bounce * DIMS_PER_BOUNCE + which);
}
CS_INLINE uint32_t rng_bounce_key(RngStream s, int bounce, uint32_t which) {
    return rng_key(s, DIM_BOUNCE_BASE + (uint32_t)bounce * DIMS_PER_BOUNCE + which);
}

#endif
