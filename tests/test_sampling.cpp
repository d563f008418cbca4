// Chi-square tests of the sampling routines against their pdfs, run on the device (PoCL): the
// cosine hemisphere, area-light sampling (light chosen by power, points uniform by area), and
// the path tracer's BSDF lobe choice (Fresnel-weighted for dielectrics, albedo-weighted for the
// mixture material).
#include <catch2/catch.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include "render/device_scene.h"
#include "scene/gpu_scene.h"
#include "test_support.h"

using namespace caustic;

namespace {

double chi2(const std::vector<double>& observed, const std::vector<double>& expected) {
    double c = 0;
    for (size_t i = 0; i < observed.size(); ++i) c += (observed[i] - expected[i]) * (observed[i] - expected[i]) / expected[i];
    return c;
}

Scene light_scene() {
    Scene s = test_scene(8, 8, {0, 0, 3}, {0, 0, 0}, 40);
    int m = add_diffuse(s, glm::vec3(0.5f));
    // two rectangle lights of different size and radiance: chosen by power, uniform by area
    add_rectangle(s, glm::translate(glm::dmat4(1.0), glm::dvec3(-0.5, 0.0, 1.0)) * glm::rotate(glm::dmat4(1.0), M_PI, glm::dvec3(1, 0, 0)) *
                         glm::scale(glm::dmat4(1.0), glm::dvec3(0.4, 0.3, 1.0)), m);
    last_shape(s).emitter = true;
    last_shape(s).radiance = glm::vec3(2.0f);
    add_rectangle(s, glm::translate(glm::dmat4(1.0), glm::dvec3(0.6, 0.2, 0.8)) * glm::rotate(glm::dmat4(1.0), M_PI, glm::dvec3(1, 0, 0)) *
                         glm::scale(glm::dmat4(1.0), glm::dvec3(0.2, 0.2, 1.0)), m);
    last_shape(s).emitter = true;
    last_shape(s).radiance = glm::vec3(5.0f);
    return s;
}

}  // namespace

TEST_CASE("device cosine-hemisphere sampling matches cos(theta)/pi", "[unit]") {
    Scene s = light_scene();
    GpuScene g = build_gpu_scene(s, 8, 8, 8, glm::dvec3(0.0));
    const uint32_t n = 200000;
    auto r = sampling_probe(g, 0, n, {0, 0, 0}, 0);
    const int nt = 10, np = 12;
    std::vector<double> obs(nt * np, 0), exp(nt * np, (double)n / (nt * np));
    for (const auto& v : r) {
        REQUIRE(v.w == Approx(v.z / M_PI).epsilon(1e-5));
        int a = std::min(nt - 1, (int)(v.z * v.z * nt));
        int b = std::min(np - 1, (int)((std::atan2(v.y, v.x) + M_PI) / (2 * M_PI) * np));
        obs[a * np + b]++;
    }
    CHECK(chi2_p_value(chi2(obs, exp), nt * np - 1) > 1e-3);
}

TEST_CASE("device area-light sampling: lights by power, points uniform by area, pdf as stated", "[unit]") {
    Scene s = light_scene();
    GpuScene g = build_gpu_scene(s, 8, 8, 8, glm::dvec3(0.0));
    const uint32_t n = 200000;
    glm::dvec3 p(0.1, -0.2, 0.0);
    auto r = sampling_probe(g, 1, n, glm::vec3(p), 0);
    // light powers: 0.8 x 0.6 x 2 and 0.4 x 0.4 x 5
    const double a0 = 0.48, a1 = 0.16, w0 = a0 * 2.0, w1 = a1 * 5.0;
    const int bins = 6;
    std::vector<double> obs(2 * bins * bins, 0), exp(2 * bins * bins);
    for (int l = 0; l < 2; ++l)
        for (int i = 0; i < bins * bins; ++i) exp[l * bins * bins + i] = n * (l == 0 ? w0 : w1) / (w0 + w1) / (bins * bins);
    int pdf_mismatch = 0;
    for (const auto& v : r) {
        REQUIRE(v.w > 0.0f);
        glm::dvec3 d(v.x, v.y, v.z);
        // which light: intersect with each light plane (z = 1 and z = 0.8) and see which rectangle holds it
        for (int l = 0; l < 2; ++l) {
            double z = l == 0 ? 1.0 : 0.8, cx = l == 0 ? -0.5 : 0.6, cy = l == 0 ? 0.0 : 0.2, hx = l == 0 ? 0.4 : 0.2, hy = l == 0 ? 0.3 : 0.2;
            double t = (z - p.z) / d.z;
            glm::dvec3 q = p + d * t;
            double u = (q.x - cx) / hx, w = (q.y - cy) / hy;
            if (std::fabs(u) > 1.0 + 1e-4 || std::fabs(w) > 1.0 + 1e-4) continue;
            int bu = std::min(bins - 1, std::max(0, (int)((u + 1) * 0.5 * bins))), bw = std::min(bins - 1, std::max(0, (int)((w + 1) * 0.5 * bins)));
            obs[l * bins * bins + bu * bins + bw]++;
            double pdf = (l == 0 ? w0 : w1) / (w0 + w1) * t * t / (std::fabs(d.z) * (l == 0 ? a0 : a1));
            pdf_mismatch += std::fabs(v.w / pdf - 1.0) > 1e-3;
            break;
        }
    }
    double total = 0;
    for (double o : obs) total += o;
    CHECK(total == n);
    CHECK(pdf_mismatch == 0);
    CHECK(chi2_p_value(chi2(obs, exp), 2 * bins * bins - 1) > 1e-3);
}

TEST_CASE("device BSDF lobe choice: Fresnel for glass, albedo for the mixture", "[unit]") {
    Scene s = light_scene();
    SceneMaterial glass;
    glass.type = SceneMaterial::Dielectric;
    glass.int_ior = 1.5f;
    glass.ext_ior = 1.0f;
    int gi = add_material(s, glass);
    SceneMaterial mix;
    mix.type = SceneMaterial::Mixture;
    mix.diffuse = glm::vec3(0.2f, 0.3f, 0.1f);
    mix.specular = glm::vec3(0.3f);
    mix.transmit = glm::vec3(0.1f, 0.2f, 0.5f);
    int mi = add_material(s, mix);
    GpuScene g = build_gpu_scene(s, 8, 8, 8, glm::dvec3(0.0));
    const uint32_t n = 100000;
    auto lum = [](glm::vec3 c) { return 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z; };
    for (double theta : {0.0, 0.8, 1.4}) {
        glm::vec3 wo((float)std::sin(theta), 0.0f, (float)std::cos(theta));
        auto r = sampling_probe(g, 2, n, wo, (uint32_t)gi);
        // Fresnel at this angle, and the radiance scaling of the refracted lobe
        double ci = std::cos(theta), eta = 1.5, st2 = (1 - ci * ci) / (eta * eta), ct = std::sqrt(1 - st2);
        double rs = (ci - eta * ct) / (ci + eta * ct), rp = (eta * ci - ct) / (eta * ci + ct), F = 0.5 * (rs * rs + rp * rp);
        double p0 = F / (F + (1 - F) / (eta * eta));
        std::vector<double> obs(2, 0), exp = {n * p0, n * (1 - p0)};
        for (const auto& v : r) obs[(int)v.x]++;
        INFO("theta " << theta);
        CHECK(chi2_p_value(chi2(obs, exp), 1) > 1e-3);
        CHECK(r[0].y == Approx(r[0].x == 0 ? p0 : 1 - p0).epsilon(1e-3));
    }
    glm::vec3 wo(0.3f, 0.0f, 0.954f);
    auto r = sampling_probe(g, 2, n, glm::normalize(wo), (uint32_t)mi);
    // mixture: diffuse, reflect, transmit in proportion to their luminance (transmission at
    // this angle refracts: weight rho_t / eta^2 in radiance mode)
    double ld = lum(mix.diffuse), ls = lum(mix.specular), lt = lum(mix.transmit) / (1.5 * 1.5), tot = ld + ls + lt;
    std::vector<double> obs(3, 0), exp = {n * ld / tot, n * ls / tot, n * lt / tot};
    for (const auto& v : r) obs[(int)v.x + 1]++;
    CHECK(chi2_p_value(chi2(obs, exp), 2) > 1e-3);
}
