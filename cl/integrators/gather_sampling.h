/* gather_sampling.h - the final gather's directions, as points of [0,1)^2 that the cosine map
   turns into directions: random; stratified (the cell centres of a near-square grid of n cells,
   moved by one random toroidal shift per gather, so each gather covers every cell once); linear
   (the same cell centres every time: the thesis's fixed pattern, biased, for comparison only). */
#ifndef CS_GATHER_SAMPLING_H
#define CS_GATHER_SAMPLING_H

#include "../math.h"
#include "../rng.h"

#define GATHER_RANDOM 0u
#define GATHER_STRATIFIED 1u
#define GATHER_LINEAR 2u
#define GATHER_IMPORTANCE 3u          /* from the nearest photons' incoming directions, by flux */
#define GATHER_IMPORTANCE_WEIGHTED 4u /* the same, each photon's flux times 1 - d / r */

/* Importance sampling works on the cosine-weighted hemisphere's unit square (a, b): a = sin^2
   theta, b = phi / 2 pi, where the cosine pdf is uniform. The square is cut into GI_A x GI_B
   cells of equal cosine measure; a cell's share is GATHER_MIX uniform (so no direction has zero
   probability) and 1 - GATHER_MIX in proportion to the photons arriving through it. */
#define GI_A 4
#define GI_B 8
#define GI_CELLS (GI_A * GI_B)
#define GATHER_MIX 0.5f

/* (a, b) to the local direction (z along the normal) and back */
CS_INLINE float3 gather_square_to_local(float a, float b) {
    float r = sqrt(a), phi = 2.0f * CS_PI * b;
    return MAKE_FLOAT3(r * cos(phi), r * sin(phi), sqrt(f_max(0.0f, 1.0f - a)));
}
CS_INLINE int gather_cell_of_local(float3 l) {
    float a = f_min(f_max(l.x * l.x + l.y * l.y, 0.0f), 0.99999994f);
    float b = atan2(l.y, l.x) * (0.5f * CS_INV_PI);
    if (b < 0.0f) b += 1.0f;
    int ia = i_min((int)(a * (float)GI_A), GI_A - 1), ib = i_min((int)(b * (float)GI_B), GI_B - 1);
    return ia * GI_B + ib;
}

/* Samples a direction's (a, b) from the mixture; *ratio gets pdf / cosine pdf of that cell. */
CS_INLINE void gather_importance_sample(const float *cell_w, float total, float u0, float u1, float u2, float u3,
                                        float *a, float *b, float *ratio) {
    int cell;
    if (!(total > 0.0f) || u0 < GATHER_MIX) {
        cell = i_min((int)(u1 * (float)GI_CELLS), GI_CELLS - 1);
    } else {
        float t = u1 * total, acc = 0.0f;
        cell = GI_CELLS - 1;
        for (int c = 0; c < GI_CELLS; ++c) {
            acc += cell_w[c];
            if (t < acc) { cell = c; break; }
        }
    }
    *a = ((float)(cell / GI_B) + u2) / (float)GI_A;
    *b = ((float)(cell % GI_B) + u3) / (float)GI_B;
    *a = f_min(*a, 0.99999994f);
    float share = total > 0.0f ? cell_w[cell] / total : 0.0f;
    *ratio = GATHER_MIX + (1.0f - GATHER_MIX) * (float)GI_CELLS * share;
}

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
