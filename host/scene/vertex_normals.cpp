// vertex_normals.cpp - smooth normals for a mesh file that has none, as Mitsuba 3 computes them
// (a shape's face_normals=false): each triangle's unit normal added to its three vertices,
// weighted by the triangle's angle at that vertex (Thürmer and Wüthrich's weighting, so a vertex's
// normal does not depend on how the surface around it is split into triangles), over the
// world-space positions. Degenerate triangles add nothing; a vertex whose sum is zero gets
// (1, 0, 0), as in Mitsuba.
#include <cmath>

#include "scene.h"

namespace caustic {
namespace {

// The angle between unit vectors a and b, accurate near 0 and pi (where acos of the dot is not).
double unit_angle(const glm::dvec3& a, const glm::dvec3& b) {
    return glm::dot(a, b) >= 0 ? 2.0 * std::asin(std::min(1.0, glm::length(b - a) * 0.5))
                               : M_PI - 2.0 * std::asin(std::min(1.0, glm::length(a + b) * 0.5));
}

}  // namespace

std::vector<glm::vec3> angle_weighted_normals(const std::vector<glm::dvec3>& positions,
                                              const std::vector<glm::uvec3>& triangles, size_t* zero_normals) {
    std::vector<glm::dvec3> sum(positions.size(), glm::dvec3(0.0));
    for (const glm::uvec3& t : triangles) {
        const glm::dvec3 p[3] = {positions[t.x], positions[t.y], positions[t.z]};
        glm::dvec3 n = glm::cross(p[1] - p[0], p[2] - p[0]);
        double len = glm::length(n);
        if (!(len > 0)) continue;
        n /= len;
        const unsigned idx[3] = {t.x, t.y, t.z};
        for (int j = 0; j < 3; ++j) {
            glm::dvec3 e1 = p[(j + 1) % 3] - p[j], e2 = p[(j + 2) % 3] - p[j];
            double l1 = glm::length(e1), l2 = glm::length(e2);
            if (!(l1 > 0) || !(l2 > 0)) continue;
            sum[idx[j]] += n * unit_angle(e1 / l1, e2 / l2);
        }
    }
    std::vector<glm::vec3> out(positions.size());
    size_t zero = 0;
    for (size_t i = 0; i < sum.size(); ++i) {
        double len = glm::length(sum[i]);
        if (len > 0) {
            out[i] = glm::vec3(sum[i] / len);
        } else {
            out[i] = glm::vec3(1.0f, 0.0f, 0.0f);
            ++zero;
        }
    }
    if (zero_normals) *zero_normals = zero;
    return out;
}

}  // namespace caustic
