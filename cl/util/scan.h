/* scan.h - a device prefix sum (exclusive) over uint32, in the portable dialect: no local
   memory, no barriers, no warp intrinsics, so PoCL, NVIDIA OpenCL and CUDA run the same code.
   Reduce-then-scan by chunks: each thread sums one chunk of SCAN_CHUNK values (scan_chunk_sums),
   the chunk sums are scanned recursively by the host's driver (host/render/prefix_sum.cpp), and
   each thread rescans its chunk from its offset (scan_chunk_apply). Deterministic: integer sums
   in a fixed order. */
#ifndef CS_SCAN_H
#define CS_SCAN_H

#include "scan_chunk.h"

/* sums[c] = data[c*CHUNK] + ... + data[c*CHUNK + CHUNK-1] (clipped at n) */
CS_KERNEL scan_chunk_sums(CS_GLOBAL const uint32_t *data, CS_GLOBAL uint32_t *sums, uint32_t n) {
    uint32_t c = cs_global_id();
    uint32_t begin = c * SCAN_CHUNK;
    if (begin >= n) return;
    uint32_t end = begin + SCAN_CHUNK < n ? begin + SCAN_CHUNK : n;
    uint32_t s = 0u;
    for (uint32_t i = begin; i < end; ++i) s += data[i];
    sums[c] = s;
}

/* out[i] = offsets[chunk of i] + data[chunk start] + ... + data[i - 1]; out may be data.
   With n <= SCAN_CHUNK and offsets = 0 this is the whole scan in one thread. total (when given,
   one element) gets the grand total from the last chunk's thread. */
CS_KERNEL scan_chunk_apply(CS_GLOBAL uint32_t *data, CS_GLOBAL const uint32_t *offsets, CS_GLOBAL uint32_t *out,
                           uint32_t n, uint32_t has_offsets, CS_GLOBAL uint32_t *total) {
    uint32_t c = cs_global_id();
    uint32_t begin = c * SCAN_CHUNK;
    if (begin >= n) return;
    uint32_t end = begin + SCAN_CHUNK < n ? begin + SCAN_CHUNK : n;
    uint32_t s = has_offsets ? offsets[c] : 0u;
    for (uint32_t i = begin; i < end; ++i) {
        uint32_t v = data[i];
        out[i] = s;
        s += v;
    }
    if (end == n) total[0] = s;
}

/* A single thread's exclusive scan of a short array (the top of the recursion). */
CS_KERNEL scan_serial(CS_GLOBAL uint32_t *data, uint32_t n, CS_GLOBAL uint32_t *total) {
    if (cs_global_id() != 0u) return;
    uint32_t s = 0u;
    for (uint32_t i = 0; i < n; ++i) {
        uint32_t v = data[i];
        data[i] = s;
        s += v;
    }
    total[0] = s;
}

#endif
