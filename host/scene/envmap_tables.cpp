// envmap_tables.cpp - the environment map's sampling tables: cells of W x (H - 1) between the
// texel centres (cl/envmap.h has the layout and the conventions).
#include "envmap_tables.h"

#include <cmath>

#include "common/input_error.h"

namespace caustic {

glm::dvec3 envmap_texel(const SceneTexture& t, int x, int y, double scale) {
    size_t i = ((size_t)y * t.width + x) * 4;
    glm::dvec3 c;
    if (!t.rgba8.empty()) {
        for (int k = 0; k < 3; ++k) c[k] = t.srgb ? srgb_to_linear(t.rgba8[i + k] / 255.0) : t.rgba8[i + k] / 255.0;
    } else {
        for (int k = 0; k < 3; ++k) c[k] = t.rgba32f[i + k];
    }
    return c * scale;
}

EnvmapTables build_envmap_tables(const SceneTexture& t, double scale) {
    const int w = t.width, rows = t.height - 1;
    auto luminance = [](const glm::dvec3& c) { return 0.212671 * c.x + 0.715160 * c.y + 0.072169 * c.z; };
    std::vector<double> lum((size_t)w * t.height);
    std::vector<glm::dvec3> rgb((size_t)w * t.height);
    for (int y = 0; y < t.height; ++y)
        for (int x = 0; x < w; ++x) {
            rgb[(size_t)y * w + x] = envmap_texel(t, x, y, scale);
            lum[(size_t)y * w + x] = std::max(0.0, luminance(rgb[(size_t)y * w + x]));
        }
    EnvmapTables out;
    out.tables.resize((size_t)rows + (size_t)rows * w);
    std::vector<double> row_weight(rows, 0.0);
    const double step = M_PI / rows, dphi = 2.0 * M_PI / w;
    for (int j = 0; j < rows; ++j) {
        double omega = dphi * (std::cos(j * step) - std::cos((j + 1) * step));
        // the exact integral of the bilinear radiance over the cell in (phi, theta), weighted by
        // sin theta: the two rows' texels weighted by the integrals of (1 - s) and s times sin
        double t0 = j * step, a = 0, b = 0;
        // integral over [t0, t0 + step] of sin(theta) (1 - s) and sin(theta) s, s = (theta - t0) / step
        {
            double c0 = std::cos(t0), c1 = std::cos(t0 + step), s0 = std::sin(t0), s1 = std::sin(t0 + step);
            double total = c0 - c1;                                       // of sin theta
            double first = (-step * c1 + (s1 - s0)) / step;               // of sin theta x (theta - t0) / step
            b = first;
            a = total - first;
        }
        double sum = 0.0;
        float* cdf = out.tables.data() + rows + (size_t)j * w;
        for (int i = 0; i < w; ++i) {
            int i1 = i + 1 == w ? 0 : i + 1;
            size_t r0 = (size_t)j * w, r1 = (size_t)(j + 1) * w;
            // the cell's weight: the mean of its corners' luminance times its solid angle, positive
            // wherever its bilinear radiance is
            double weight = 0.25 * (lum[r0 + i] + lum[r0 + i1] + lum[r1 + i] + lum[r1 + i1]) * omega;
            sum += weight;
            cdf[i] = (float)sum;
            // the radiance's integral: each half-column in phi takes its two texels' mean
            out.integral += 0.5 * dphi * (a * (rgb[r0 + i] + rgb[r0 + i1]) + b * (rgb[r1 + i] + rgb[r1 + i1]));
        }
        for (int i = 0; i < w; ++i) cdf[i] = sum > 0 ? (float)(cdf[i] / sum) : (float)(i + 1) / w;
        cdf[w - 1] = 1.0f;
        row_weight[j] = sum;
    }
    double total = 0.0;
    for (int j = 0; j < rows; ++j) {
        total += row_weight[j];
        out.tables[j] = (float)total;
    }
    if (!(total > 0)) throw InputError(t.origin, 0, "the envmap emits nothing");
    for (int j = 0; j < rows; ++j) out.tables[j] = (float)(out.tables[j] / total);
    out.tables[rows - 1] = 1.0f;
    out.mean_radiance = out.integral / (4.0 * M_PI);
    return out;
}

}  // namespace caustic
