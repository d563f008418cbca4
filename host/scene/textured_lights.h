// textured_lights.h - an area light whose radiance is a texture: its mean radiance (its power,
// for choosing lights and sharing out photons) and the grid its points are sampled by, both
// integrated over the texture as the primitive shows it (cl/lights.h reads the grid).
#pragma once
#include <vector>

#include "gpu_scene.h"

namespace caustic {

// The grid's side for light `light_index` of g: for each texel the primitive covers
// (a checkerboard counts 8 x 8 texels per unit of uv) four cells a side, from 1 (no grid) to 256:
// a cell that straddles an edge of the texture spreads its samples over both sides, so cells
// smaller than the texels keep the draws close to the radiance (tests/test_textured_lights.cpp).
int textured_light_grid_side(const GpuScene& g, int light_index);

struct TexturedLightTables {
    glm::dvec3 mean_radiance{0.0};  // over the primitive's area
    int side = 1;                   // the grid's side n
    std::vector<float> tables;      // the grid's (cl/lights.h), empty for a side of 1 or a black light
};

// Integrates light `light_index`'s radiance over its primitive on a grid of side n: every cell
// by k x k points (k = max(2, ceil(8 / n)): 64 points at least a primitive), each cell's weight
// its mean luminance, floored at 1% of the light's mean so that no cell the texture lights is
// left out by the quadrature. Reads g alone: lights may be integrated side by side.
TexturedLightTables integrate_textured_light(const GpuScene& g, int light_index, int n);

}  // namespace caustic
