/* grid_cells.h - which cell of the uniform grid or the hash grid a point falls in: the part of
   grid.h without kernels, which the host's debug views use too. */
#ifndef CS_GRID_CELLS_H
#define CS_GRID_CELLS_H

#include "photon_types.h"
#include "../math.h"

CS_INLINE int grid_axis_cell(float x, float lo, float inv_cell, uint32_t dim) {
    int c = (int)floor((x - lo) * inv_cell);
    return i_max(0, i_min(c, (int)dim - 1));
}

CS_INLINE uint32_t grid_cell_index(PhotonMapInfo g, int cx, int cy, int cz) {
    return ((uint32_t)cz * g.dim_y + (uint32_t)cy) * g.dim_x + (uint32_t)cx;
}

/* The hash grid: integer cell coordinates (unbounded) hashed into num_cells buckets
   (Teschner et al. 2003's primes). */
CS_INLINE int hash_axis_cell(float x, float lo, float inv_cell) { return (int)floor((x - lo) * inv_cell); }
CS_INLINE uint32_t hash_bucket(PhotonMapInfo g, int cx, int cy, int cz) {
    uint32_t h = ((uint32_t)cx * 73856093u) ^ ((uint32_t)cy * 19349663u) ^ ((uint32_t)cz * 83492791u);
    return h % g.num_cells;
}

/* The bucket a point sorts into: its grid cell, or its hash grid bucket. */
CS_INLINE uint32_t grid_cell_of(PhotonMapInfo g, float3 p) {
    if (g.flags & MAP_HASHGRID)
        return hash_bucket(g, hash_axis_cell(p.x, g.lo.x, g.inv_cell), hash_axis_cell(p.y, g.lo.y, g.inv_cell),
                           hash_axis_cell(p.z, g.lo.z, g.inv_cell));
    return grid_cell_index(g, grid_axis_cell(p.x, g.lo.x, g.inv_cell, g.dim_x), grid_axis_cell(p.y, g.lo.y, g.inv_cell, g.dim_y),
                           grid_axis_cell(p.z, g.lo.z, g.inv_cell, g.dim_z));
}

#endif
