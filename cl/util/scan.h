/* scan.h - a device prefix sum (exclusive) over uint32, portable to PoCL, NVIDIA's OpenCL and
   CUDA alike: only the work-group's shared memory and barrier, no warp intrinsics.
   Reduce-then-scan by tiles of SCAN_TILE values, one work-group a tile:
     scan_tile_sums    each tile's total
     (the host's driver scans the tiles' totals: host/render/prefix_sum.cpp)
     scan_tile_apply   the tile into shared memory; each thread scans a run of consecutive values,
                       the threads' sums are scanned (Hillis and Steele), and the tile goes back
                       from the tile's offset
   Global memory is read and written in coalesced order; a length of one tile takes
   scan_tile_apply alone. So the photon map's ten million cells take three launches: few matter,
   as at most two launches are in flight (host/device/launch_window.h) and these are short.
   Deterministic: integer sums. Every thread of a group reaches every barrier, or a whole group
   past the end returns before the first. */
#ifndef CS_SCAN_H
#define CS_SCAN_H

#include "scan_chunk.h"

CS_INLINE uint32_t scan_min_u32(uint32_t a, uint32_t b) { return a < b ? a : b; }
/* a tile position's place in shared memory: a word of padding every 32, so the threads that each
   walk 32 consecutive values hit 32 different banks */
CS_INLINE uint32_t scan_padded(uint32_t k) { return k + (k >> 5); }

/* sums[t] = the total of tile t's values */
CS_KERNEL scan_tile_sums(CS_GLOBAL const uint32_t *data, CS_GLOBAL uint32_t *sums, uint32_t n) {
    CS_SHARED uint32_t tile_total[1];
    uint32_t lid = cs_local_id(), size = cs_local_size(), tile = cs_global_id() / size;
    uint32_t base = tile * SCAN_TILE, end = scan_min_u32(base + SCAN_TILE, n);
    if (base >= n) return;  /* the whole group past the end (a warm-up's launch over nothing) */
    if (lid == 0u) tile_total[0] = 0u;
    cs_barrier();
    uint32_t s = 0u;
    for (uint32_t i = base + lid; i < end; i += size) s += data[i];
    if (s) cs_local_add_u32(tile_total, s);
    cs_barrier();
    if (lid == 0u) sums[tile] = tile_total[0];
}

/* data[i] = offsets[tile of i] (0 without offsets) + the values before i in its tile; copy gets
   the same values (copy may be data); total (one element) the grand total. */
CS_KERNEL scan_tile_apply(CS_GLOBAL uint32_t *data, CS_GLOBAL const uint32_t *offsets, uint32_t n, uint32_t has_offsets,
                          CS_GLOBAL uint32_t *total, CS_GLOBAL uint32_t *copy) {
    CS_SHARED uint32_t values[SCAN_TILE + SCAN_TILE / 32u];
    CS_SHARED uint32_t part[SCAN_GROUP_MAX];
    uint32_t lid = cs_local_id(), size = cs_local_size(), tile = cs_global_id() / size;
    uint32_t base = tile * SCAN_TILE;
    if (base >= n) return;  /* the whole group past the end: it takes no barrier, as none of it does */
    for (uint32_t k = lid; k < SCAN_TILE; k += size) values[scan_padded(k)] = base + k < n ? data[base + k] : 0u;
    cs_barrier();
    uint32_t per = (SCAN_TILE + size - 1u) / size;
    uint32_t begin = scan_min_u32(lid * per, SCAN_TILE), end = scan_min_u32(begin + per, SCAN_TILE);
    uint32_t s = 0u;
    for (uint32_t k = begin; k < end; ++k) s += values[scan_padded(k)];
    part[lid] = s;
    cs_barrier();
    for (uint32_t d = 1u; d < size; d <<= 1) {  /* inclusive scan of the threads' sums */
        uint32_t v = part[lid] + (lid >= d ? part[lid - d] : 0u);
        cs_barrier();
        part[lid] = v;
        cs_barrier();
    }
    uint32_t offset = has_offsets ? offsets[tile] : 0u;
    uint32_t run = offset + part[lid] - s;
    for (uint32_t k = begin; k < end; ++k) {
        uint32_t v = values[scan_padded(k)];
        values[scan_padded(k)] = run;
        run += v;
    }
    cs_barrier();
    for (uint32_t k = lid; k < SCAN_TILE && base + k < n; k += size) {
        uint32_t v = values[scan_padded(k)];
        data[base + k] = v;
        copy[base + k] = v;
    }
    if (lid == 0u && n - base <= SCAN_TILE) total[0] = offset + part[size - 1u];
}

#endif
