/* gather_sampling.h - the final gather's directions, as points of [0,1)^2 that the cosine map
   turns into directions: random; stratified (the cell centres of a near-square grid of n cells,
   moved by one random toroidal shift per gather, so each gather covers every cell once); linear
   (the same cell centres every time: the source's fixed pattern, biased, for comparison only). */
#ifndef CS_GATHER_SAMPLING_H
#define CS_GATHER_SAMPLING_H

#define GATHER_RANDOM 0u
#define GATHER_STRATIFIED 1u
#define GATHER_LINEAR 2u

/* Sample j of n of one gather, in [0,1)^2. */
CS_INLINE void gather_sample(uint32_t j, uint32_t n, uint32_t sampling, RngStream rs, float *u1, float *u2) {
    if (sampling == GATHER_RANDOM) {
        RngStream b = rng_branch(rs, j + 1u);
        *u1 = rng_uniform(b, 0u);
        *u2 = rng_uniform(b, 1u);
        return;
    }
    uint32_t cols = (uint32_t)ceil(sqrt((float)n));
    uint32_t rows = (n + cols - 1u) / cols;
    float x = ((float)(j % cols) + 0.5f) / (float)cols, y = ((float)(j / cols) + 0.5f) / (float)rows;
    if (sampling == GATHER_STRATIFIED) {
        x += rng_uniform(rs, 0u);
        y += rng_uniform(rs, 1u);
        x -= floor(x);
        y -= floor(y);
    }
    *u1 = f_min(x, 0.99999994f);
    *u2 = f_min(y, 0.99999994f);
}

#endif
