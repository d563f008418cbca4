/* irradiance.h - precomputed irradiance (Christensen 1999, "Faster photon map global
   illumination"): the radiance estimate of the global map is computed once per frame at every
   stride-th stored photon (1 in stride, chosen by a hash of the position), for a white Lambertian
   surface there, and kept with the surface's
   normal in a map of its own. A final-gather ray then reads the nearest such point on its side
   of the surface (the normal filter, the stored normal standing in for the photon's direction)
   instead of running a k-nearest search of its own: one k = 50 search per stride photons
   instead of one per gather ray. The nearest point's value is constant over its Voronoi cell, a
   blur that the gather's many rays average away. The map's radius is twice the global map's
   k-photon radius at the scene's mean density, with grid cells of half that: a lookup searches
   at most a few rings of cells. */
#ifndef CS_IRRADIANCE_H
#define CS_IRRADIANCE_H

#include "estimate.h"
#include "knn.h"
#include "photon_types.h"
#include "../rng.h"
#include "../stage.h"

/* Whether the photon at p is one of the 1-in-stride whose irradiance is precomputed: chosen by a
   hash of its position, not by its slot, which the trace's atomics make differ from run to run
   (the same seed must give the same image). */
CS_INLINE int irradiance_chosen(float3 p, uint32_t stride) {
    uint32_t h = rng_hash(cs_as_uint(p.x) ^ rng_hash(cs_as_uint(p.y) ^ rng_hash(cs_as_uint(p.z))));
    return stride <= 1u || h % stride == 0u;
}

/* The precomputed points are made in two stages with the same parameters, once each a frame.
   photon_irradiance_pick (items: the global map's stored photons; g_points its unsorted points,
   w the packed normal, trace.h) gives each chosen photon a slot of the irradiance map, its index
   in payload[slot].x, their count in counters[0]. photon_irradiance (items: the irradiance map's
   slots) then runs a k-nearest estimate for each, so that a warp searches for chosen photons
   only (over every photon, all but about one thread in irradiance_stride of a warp waited while
   the others searched). It writes each slot's position to points and replaces its payload with
   x: the radiance / the irradiance map's flux_scale in rgb9e5, y: the packed normal; so it runs
   once after each pick (it checks the index it reads, never trusts it). */
CS_KERNEL photon_irradiance_pick(PHOTON_MAP_PARAMS(g), CS_GLOBAL const float4 *g_points, CS_GLOBAL float4 *points,
                                 CS_GLOBAL uint2 *payload, CS_GLOBAL uint32_t *counters, uint32_t stride, uint32_t capacity,
                                 float inv_scale, STAGE_RANGE) {
    STAGE_ITEM(i);
    if (i >= point_count(g_counters, g_info->capacity)) return;
    if (!irradiance_chosen(f3(g_points[i]), stride)) return;
    uint32_t slot = atomic_inc_u32(counters);
    if (slot >= capacity) {
        atomic_inc_u32(counters + 1);
        return;
    }
    uint2 pick;
    pick.x = i;
    pick.y = 0u;
    payload[slot] = pick;
}

CS_KERNEL photon_irradiance(PHOTON_MAP_PARAMS(g), CS_GLOBAL const float4 *g_points, CS_GLOBAL float4 *points, CS_GLOBAL uint2 *payload,
                            CS_GLOBAL uint32_t *counters, uint32_t stride, uint32_t capacity, float inv_scale, STAGE_RANGE) {
    STAGE_ITEM(slot);
    PhotonMapRefs gm = PHOTON_MAP_REFS(g);
    KNN_HEAP_STORAGE(gm)
    if (slot >= point_count(counters, capacity)) return;
    uint32_t i = payload[slot].x;
    if (i >= point_count(g_counters, g_info->capacity)) return;
    float4 p = g_points[i];
    uint32_t nbits = cs_as_uint(p.w) & 0xffffu;
    float3 n = unpack_direction(nbits);
    uint32_t found;
    /* for albedo 1; with MAP_FLUX_OUTGOING the stored flux has the albedo in it already */
    float3 L = photon_radiance(gm, f3(p), n, f3s(1.0f), &found) * inv_scale;
    points[slot] = MAKE_FLOAT4(p.x, p.y, p.z, 0.0f);
    uint2 pl;
    pl.x = pack_rgb9e5(L);
    pl.y = nbits;
    payload[slot] = pl;
}

/* The nearest point to x on its side (stored normal . n > 0) among cells x0 .. x1 of grid row
   (y, z), h2 the row's squared distance in y and z: the row's cells that can hold a point nearer
   than *best lie next to each other, and so do their points, scanned as one range. */
CS_INLINE void irradiance_row(PhotonMapRefs im, float3 x, float3 n, int x0, int x1, int y, int z, float h2, float *best,
                              int *found) {
    PhotonMapInfo g = im.info;
    if (!grid_row_reach(g, x.x, *best - h2, &x0, &x1)) return;
    uint32_t row = grid_cell_index(g, 0, y, z);
    uint32_t end = im.cell_start[row + (uint32_t)x1 + 1u];
    for (uint32_t j = im.cell_start[row + (uint32_t)x0]; j < end; ++j) {
        uint4 ph = im.photon_pos[j];
        float3 dv = photon_record_position(ph) - x;
        float d2 = dot(dv, dv);
        if (d2 >= *best || dot(unpack_direction_unnormalised(ph.w & 0xffffu), n) <= 0.0f) continue;
        *best = d2;
        *found = (int)j;
    }
}

/* The nearest precomputed point to x on its side of the surface within the irradiance map's
   radius, on its uniform grid, ring by ring and row by row as knn_grid searches (rows skipped
   whole by their distance in y and z, a row's cells within reach scanned as one range of
   points); -1 when there is none. A search of its own, not knn.h's: one candidate needs no heap,
   and the gather kernel that runs it per ray stays small. It visits the points a cell-by-cell
   search would, in the same order, past cells that could hold no nearer point: the same point
   (up to rounding in the cells' distances at the bound). */
CS_INLINE int irradiance_nearest_by_rows(PhotonMapRefs im, float3 x, float3 n) {
    PhotonMapInfo g = im.info;
    GridRings gr = grid_rings(g, x);
    int cx = gr.cx, cy = gr.cy, cz = gr.cz;
    float c = g.lo.w, best = g.max_radius2;
    int found = -1;
    for (int r = 0; r <= gr.rmax; ++r) {
        int z0 = i_max(cz - r, 0), z1 = i_min(cz + r, (int)g.dim_z - 1);
        int y0 = i_max(cy - r, 0), y1 = i_min(cy + r, (int)g.dim_y - 1);
        for (int z = z0; z <= z1; ++z) {
            float hz = slab_distance(x.z, g.lo.z, c, z);
            if (hz * hz >= best) continue;
            for (int y = y0; y <= y1; ++y) {
                float hy = slab_distance(x.y, g.lo.y, c, y);
                float h2 = hy * hy + hz * hz;
                if (h2 >= best) continue;
                if (abs(z - cz) == r || abs(y - cy) == r) { /* on the ring's faces in y or z: the whole row */
                    irradiance_row(im, x, n, cx - r, cx + r, y, z, h2, &best, &found);
                } else { /* inside them: the row's two end cells */
                    irradiance_row(im, x, n, cx - r, cx - r, y, z, h2, &best, &found);
                    irradiance_row(im, x, n, cx + r, cx + r, y, z, h2, &best, &found);
                }
            }
        }
        float reach = (float)r * c + gr.inner;
        if (reach * reach >= best) break;
    }
    return found;
}

/* The same search cell by cell: every cell of ring r in turn, skipped when its box is as far as
   the best point so far. Kept beside the rows to time the two against each other on a GPU
   (IRRADIANCE_BY_CELLS=1 through CAUSTIC_KERNEL_DEFINES): with one gather chunk a pixel the
   gather kernel with the rows was 13% slower on an H100 than 149f360's by cells, the rows or the
   chunks' bookkeeping (docs/benchmarks.md, "Final gathering"). */
CS_INLINE int irradiance_nearest_by_cells(PhotonMapRefs im, float3 x, float3 n) {
    PhotonMapInfo g = im.info;
    GridRings gr = grid_rings(g, x);
    int cx = gr.cx, cy = gr.cy, cz = gr.cz, rmax = gr.rmax;
    float inner = gr.inner;
    float best = g.max_radius2;
    int found = -1;
    for (int r = 0; r <= rmax; ++r) {
        for (int dz = -r; dz <= r; ++dz)
            for (int dy = -r; dy <= r; ++dy)
                for (int dx = -r; dx <= r; ++dx) {
                    if (i_max(abs(dx), i_max(abs(dy), abs(dz))) != r) continue;
                    int ax = cx + dx, ay = cy + dy, az = cz + dz;
                    if (ax < 0 || ay < 0 || az < 0 || ax >= (int)g.dim_x || ay >= (int)g.dim_y || az >= (int)g.dim_z) continue;
                    if (cell_distance2(g, x, ax, ay, az) >= best) continue;
                    uint32_t c = grid_cell_index(g, ax, ay, az);
                    uint32_t end = im.cell_start[c + 1u];
                    for (uint32_t j = im.cell_start[c]; j < end; ++j) {
                        uint4 ph = im.photon_pos[j];
                        float3 d = photon_record_position(ph) - x;
                        float d2 = dot(d, d);
                        if (d2 >= best || dot(unpack_direction_unnormalised(ph.w & 0xffffu), n) <= 0.0f) continue;
                        best = d2;
                        found = (int)j;
                    }
                }
        float reach = (float)r * g.lo.w + inner;
        if (reach * reach >= best) break;
    }
    return found;
}

#ifndef IRRADIANCE_BY_CELLS
#define IRRADIANCE_BY_CELLS 0
#endif
/* The nearest precomputed point to x on its side of the surface, -1 when there is none. */
CS_INLINE int irradiance_nearest(PhotonMapRefs im, float3 x, float3 n) {
#if IRRADIANCE_BY_CELLS
    return irradiance_nearest_by_cells(im, x, n);
#else
    return irradiance_nearest_by_rows(im, x, n);
#endif
}

/* Radiance of a Lambertian surface of albedo rho at x (normal n on the viewer's side): the
   nearest precomputed point's on that side; 0 where none lies within the map's radius (where
   the global map has so few photons that its own estimate would be near 0 too). */
CS_INLINE float3 precomputed_radiance(PhotonMapRefs im, float3 x, float3 n, float3 rho, int flux_outgoing) {
    int j = irradiance_nearest(im, x, n);
    if (j < 0) return f3s(0.0f);
    float3 L = unpack_rgb9e5(im.photon_flux[j]) * im.info.flux_scale;
    return flux_outgoing ? L : L * rho;
}

/* For the tests: the nearest point irradiance_nearest finds for each query (normal in
   normals[i]); out_d2[i] its squared distance, -1 where there is none. */
CS_KERNEL irradiance_nearest_probe(PHOTON_MAP_PARAMS(m), CS_GLOBAL const float4 *queries, CS_GLOBAL const float4 *normals,
                                   CS_GLOBAL float *out_d2, STAGE_RANGE) {
    STAGE_ITEM(i);
    PhotonMapRefs im = PHOTON_MAP_REFS(m);
    float3 x = f3(queries[i]);
    int j = irradiance_nearest(im, x, f3(normals[i]));
    float3 d = j < 0 ? f3s(0.0f) : photon_record_position(im.photon_pos[j]) - x;
    out_d2[i] = j < 0 ? -1.0f : dot(d, d);
}

#endif
