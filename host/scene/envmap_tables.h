// envmap_tables.h - the environment map's sampling tables (cl/envmap.h draws directions by
// them): a cell between every four neighbouring texel centres, as likely as its mean luminance
// times its solid angle; and the radiance integrated over the sphere, for the photon emitters.
#pragma once
#include <vector>

#include <glm/glm.hpp>

#include "scene.h"

namespace caustic {

struct EnvmapTables {
    std::vector<float> tables;      // the inclusive cdf over the H - 1 rows, then each row's over its W cells
    glm::dvec3 integral{0.0};       // the integral of the radiance over the sphere (W/m^2 per unit area across)
    glm::dvec3 mean_radiance{0.0};  // integral / 4 pi
};

// The map's texels (linear RGB, times scale): the texel at column x, row y.
glm::dvec3 envmap_texel(const SceneTexture& t, int x, int y, double scale);

// The tables for texture t scaled by scale. Throws InputError (the envmap's origin) when no cell
// has any weight.
EnvmapTables build_envmap_tables(const SceneTexture& t, double scale);

}  // namespace caustic
