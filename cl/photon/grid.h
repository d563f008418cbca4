/* grid.h - the uniform grid over a point set (photons, or ppm's hit points): cubic cells, built
   on the device by a counting sort. Stages, in order:
     grid_count       cell of every point, points per cell (atomic counts)
     (prefix sum)     cell_start = exclusive scan of the counts (cl/util/scan.h), and a copy
                      of it: the cells' fill counters
     grid_scatter     every point's record into its cell's range
   The number of points is read on the device (counters[0], clipped to the capacity), so the
   build needs no read-back. */
#ifndef CS_GRID_H
#define CS_GRID_H

#include "photon_types.h"
#include "../math.h"
#include "../stage.h"
#include "../util/atomics.h"

CS_INLINE uint32_t point_count(CS_GLOBAL const uint32_t *counters, uint32_t capacity) {
    uint32_t n = counters[0];
    return n < capacity ? n : capacity;
}

#include "grid_cells.h"

CS_KERNEL grid_count(CS_GLOBAL const PhotonMapInfo *info, CS_GLOBAL const float4 *points, CS_GLOBAL const uint32_t *counters,
                     CS_GLOBAL uint32_t *cell_of, CS_GLOBAL uint32_t *cell_counts, STAGE_RANGE) {
    STAGE_ITEM(i);
    PhotonMapInfo g = *info;
    if (i >= point_count(counters, g.capacity)) return;
    uint32_t c = grid_cell_of(g, f3(points[i]));
    cell_of[i] = c;
    atomic_inc_u32(cell_counts + c);
}

/* Each point's record in its cell's range (the cells' fill counters start at cell_start: the
   scan's copy), in whatever order the atomics run: lookups must not depend on the order within a
   cell (see estimate.h). A record is the point's 20 bytes in the two arrays of photon.h. */
CS_KERNEL grid_scatter(CS_GLOBAL const PhotonMapInfo *info, CS_GLOBAL const uint32_t *counters, CS_GLOBAL const uint32_t *cell_of,
                       CS_GLOBAL uint32_t *cell_fill, CS_GLOBAL const float4 *points, CS_GLOBAL const uint2 *payload,
                       CS_GLOBAL uint4 *sorted_pos, CS_GLOBAL uint32_t *sorted_flux, STAGE_RANGE) {
    STAGE_ITEM(i);
    if (i >= point_count(counters, info->capacity)) return;
    uint32_t j = atomic_inc_u32(cell_fill + cell_of[i]);
    float4 p = points[i];
    uint2 pl = payload[i];
    uint4 r;
    r.x = cs_as_uint(p.x); r.y = cs_as_uint(p.y); r.z = cs_as_uint(p.z); r.w = pl.y;
    sorted_pos[j] = r;
    sorted_flux[j] = pl.x;
}

#endif
