// textured_lights.cpp - a textured area light's mean radiance and sampling grid, from the same
// texture lookups and surface maps the kernels use (cl/lights.h, cl/textures.h, on the host).
#include "textured_lights.h"

#include <algorithm>
#include <cmath>

#include "cl/lights.h"

namespace caustic {
namespace {

const Shape& light_shape(const GpuScene& g, const Light& l) { return g.shapes[cs_as_int(g.prims[l.prim].a.w)]; }

// The radiance at sample-space point (u1, u2) of the light's primitive.
glm::dvec3 radiance_at(const GpuScene& g, const Light& l, double u1, double u2) {
    const Prim& pr = g.prims[l.prim];
    const Shape& sh = light_shape(g, l);
    float3 p, err, n;
    float area, hu, hv, u, v;
    sample_prim_area(pr, sh.flags, (float)u1, (float)u2, &p, &err, &n, &area, &hu, &hv);
    hit_uv(g.prims.data(), g.shapes.data(), g.uvs.data(), l.prim, p, hu, hv, &u, &v);
    float3 c = texture_eval(&g.textures[sh.radiance_texture], g.texels.data(), u, v);
    return glm::dvec3(std::max(c.x, 0.0f), std::max(c.y, 0.0f), std::max(c.z, 0.0f));
}

double luminance(glm::dvec3 c) { return 0.212671 * c.x + 0.715160 * c.y + 0.072169 * c.z; }

}  // namespace

int textured_light_grid_side(const GpuScene& g, int light_index) {
    const Light& l = g.lights[light_index];
    const Prim& pr = g.prims[l.prim];
    const Shape& sh = light_shape(g, l);
    const Texture& t = g.textures[sh.radiance_texture];
    // the primitive's area in the texture's uv: a sphere and a disk cover the unit square, a
    // triangle its own uv triangle (its barycentrics without stored coordinates)
    double uv_area = 1.0;
    if (cs_as_int(pr.b.w) == PRIM_TRIANGLE) {
        uv_area = 0.5;
        if (sh.flags & SHAPE_UVS) {
            const PrimUVs& q = g.uvs[cs_as_int(pr.c.w)];
            double du0 = q.uv01.z - q.uv01.x, dv0 = q.uv01.w - q.uv01.y, du1 = q.uv2.x - q.uv01.x, dv1 = q.uv2.y - q.uv01.y;
            uv_area = 0.5 * std::fabs(du0 * dv1 - dv0 * du1);
        }
    }
    uv_area *= std::fabs((double)t.to_u.x * t.to_v.y - (double)t.to_u.y * t.to_v.x);
    // a checkerboard's 2 x 2 squares a unit of uv counted as 8 x 8 texels: its edges then fall
    // in cells an eighth of a square wide (four cells a texel side, below)
    double texels = uv_area * (t.type == TEX_CHECKERBOARD ? 64.0 : (double)t.width * t.height);
    return (int)std::clamp(std::ceil(4.0 * std::sqrt(std::max(texels, 0.0))), 1.0, 256.0);
}

TexturedLightTables integrate_textured_light(const GpuScene& g, int light_index, int n) {
    const Light& l = g.lights[light_index];
    TexturedLightTables out;
    out.side = n;
    const int k = std::max(2, (8 + n - 1) / n);  // quadrature points per cell and axis
    std::vector<double> weight((size_t)n * n);
    glm::dvec3 sum(0.0);
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            glm::dvec3 cell(0.0);
            for (int j = 0; j < k; ++j)
                for (int i = 0; i < k; ++i)
                    cell += radiance_at(g, l, (x + (i + 0.5) / k) / n, (y + (j + 0.5) / k) / n);
            sum += cell;
            weight[(size_t)y * n + x] = luminance(cell);
        }
    out.mean_radiance = sum / ((double)n * n * k * k);
    double mean_weight = luminance(sum) / ((double)n * n);
    if (n == 1 || !(mean_weight > 0)) return out;
    // the tables: rows' inclusive cdf, then each row's (cl/lights.h)
    for (double& w : weight) w += 0.01 * mean_weight;
    std::vector<double> row_sum(n, 0.0);
    double total = 0;
    for (int y = 0; y < n; ++y) {
        for (int x = 0; x < n; ++x) row_sum[y] += weight[(size_t)y * n + x];
        total += row_sum[y];
    }
    out.tables.resize((size_t)n + (size_t)n * n);
    double acc = 0;
    for (int y = 0; y < n; ++y) {
        acc += row_sum[y];
        out.tables[y] = (float)(acc / total);
        double racc = 0;
        for (int x = 0; x < n; ++x) {
            racc += weight[(size_t)y * n + x];
            out.tables[n + (size_t)y * n + x] = (float)(racc / row_sum[y]);
        }
        out.tables[n + (size_t)y * n + n - 1] = 1.0f;
    }
    out.tables[n - 1] = 1.0f;
    return out;
}

}  // namespace caustic
