/* pixel_tiles.h - the pixel a per-pixel stage's item i works on, in tiles of 8 x 4 pixels (tiles in
   rows), so that a warp of 32 threads covers a compact patch of the image rather than a strip of
   one row. Neighbouring pixels see neighbouring surface points: the k-nearest searches of a warp
   then visit the same grid cells, with loops of alike length, and share the photons they load.
   A bijection on 0 .. width * height - 1 for any size: the pixels right of the last whole tile
   column and below the last whole tile row follow the tiles, row by row. */
#ifndef CS_PIXEL_TILES_H
#define CS_PIXEL_TILES_H

/* overridable for tuning runs; 1 x 1 is plain row order */
#ifndef PIXEL_TILE_W
#define PIXEL_TILE_W 8u
#endif
#ifndef PIXEL_TILE_H
#define PIXEL_TILE_H 4u
#endif

CS_INLINE uint32_t tiled_pixel(uint32_t i, uint32_t width, uint32_t height) {
    uint32_t tw = width / PIXEL_TILE_W * PIXEL_TILE_W, th = height / PIXEL_TILE_H * PIXEL_TILE_H;
    uint32_t tiled = tw * th;
    if (i < tiled) {
        const uint32_t per_tile = PIXEL_TILE_W * PIXEL_TILE_H;
        uint32_t t = i / per_tile, in = i % per_tile, tiles_x = tw / PIXEL_TILE_W;
        uint32_t x = (t % tiles_x) * PIXEL_TILE_W + in % PIXEL_TILE_W, y = (t / tiles_x) * PIXEL_TILE_H + in / PIXEL_TILE_W;
        return y * width + x;
    }
    uint32_t r = i - tiled, right = width - tw;
    if (r < th * right) return (r / right) * width + tw + r % right; /* the strip right of the tiles */
    r -= th * right;
    return (th + r / width) * width + r % width; /* the rows below them */
}

#endif
