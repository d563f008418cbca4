// The rough materials (cl/microfacet.h, cl/materials.h: GGX and Beckmann, isotropic and
// anisotropic), as plain C++ through host/common/prelude_cpp.h: chi-square tests of the
// visible-normal sampling against its density, and of the sampled lobes (what the path tracer,
// sppm and the light tracer follow) against the BSDF's evaluation (what the light tracer connects
// with), in radiance and importance modes; the evaluation against Mitsuba 3's.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "common/prelude_cpp.h"
#include "cl/features.h"
#include "cl/math.h"
#include "cl/types.h"
#include "cl/rng.h"
#include "cl/sampling.h"
#include "cl/ray.h"
#include "cl/intersect.h"
#include "cl/surface.h"
#include "cl/microfacet.h"
#include "cl/materials.h"
#include "render/session.h"
#include "render/surface_pick.h"
#include "scene/gpu_scene.h"
#include "scene/scene.h"
#include "test_support.h"

namespace {

float3 from_angles(double theta, double phi) {
    return MAKE_FLOAT3((float)(std::sin(theta) * std::cos(phi)), (float)(std::sin(theta) * std::sin(phi)), (float)std::cos(theta));
}

Material rough(int type, float alpha, float alpha_v = -1.0f, int distribution = MICROFACET_GGX) {
    Material m{};
    m.type = type;
    m.int_ior = 1.5f;
    m.ext_ior = 1.0f;
    m.diffuse = MAKE_FLOAT4(0, 0, 0, alpha);
    m.alpha_v = alpha_v > 0.0f ? alpha_v : alpha;
    m.distribution = distribution;
    m.specular = MAKE_FLOAT4(1, 1, 1, 0);
    m.transmit = MAKE_FLOAT4(1, 1, 1, 0);
    return m;
}

}  // namespace

TEST_CASE("GGX and Beckmann: visible normals are drawn with the density G1 max(0, v.m) D / v.z (chi-square)", "[unit]") {
    // bins in t = tan^2 / (alpha^2 + tan^2), the CDF of GGX's D cos over theta (near-uniform bins at
    // every roughness; alpha the geometric mean of alpha_u and alpha_v), and in phi; each bin's
    // expectation by the midpoint rule on 64 x 8 points in theta and phi
    const int nt = 16, np = 16, sub_t = 64, sub_p = 8, n = 400000;
    struct Case { int type; float ax, ay; };
    for (Case c : {Case{MICROFACET_GGX, 0.05f, 0.05f}, Case{MICROFACET_GGX, 0.3f, 0.3f}, Case{MICROFACET_GGX, 0.8f, 0.8f},
                   Case{MICROFACET_BECKMANN, 0.05f, 0.05f}, Case{MICROFACET_BECKMANN, 0.3f, 0.3f}, Case{MICROFACET_BECKMANN, 0.8f, 0.8f},
                   Case{MICROFACET_GGX, 0.1f, 0.5f}, Case{MICROFACET_BECKMANN, 0.6f, 0.08f}})
        for (double view : {0.0, 40.0, 80.0}) {
            Microfacet mf = make_microfacet(c.type, c.ax, c.ay);
            float alpha = std::sqrt(c.ax * c.ay);
            float3 v = from_angles(view * M_PI / 180.0, 0.3);
            std::vector<double> observed(nt * np, 0.0), expected(nt * np, 0.0);
            for (int i = 0; i < n; ++i) {
                RngStream s = rng_stream(7, (uint32_t)i, 0);
                float3 m = microfacet_sample_visible(v, mf, rng_uniform(s, 0), rng_uniform(s, 1));
                REQUIRE(std::fabs(length(m) - 1.0f) < 1e-4f);
                double tan2 = (1.0 - (double)m.z * m.z) / std::max((double)m.z * m.z, 1e-30);
                double t = tan2 / ((double)alpha * alpha + tan2);
                double phi = std::atan2((double)m.y, (double)m.x) + M_PI;
                int a = std::min(nt - 1, (int)(t * nt)), b = std::min(np - 1, (int)(phi / (2 * M_PI) * np));
                observed[a * np + b] += 1;
            }
            double total = 0;
            for (int a = 0; a < nt; ++a)
                for (int b = 0; b < np; ++b) {
                    // the bin's theta range (t = 1 is theta = 90 degrees), integrated in theta
                    auto theta_of = [&](double t) { return t >= 1 ? M_PI / 2 : std::atan(alpha * std::sqrt(t / (1 - t))); };
                    double th0 = theta_of((double)a / nt), th1 = theta_of((double)(a + 1) / nt);
                    double e = 0;
                    for (int i = 0; i < sub_t; ++i)
                        for (int j = 0; j < sub_p; ++j) {
                            double theta = th0 + (th1 - th0) * (i + 0.5) / sub_t, phi = (b + (j + 0.5) / sub_p) / np * 2 * M_PI - M_PI;
                            e += microfacet_visible_pdf(v, from_angles(theta, phi), mf) * std::sin(theta);
                        }
                    e *= (th1 - th0) / sub_t * (2 * M_PI / (np * sub_p));
                    expected[a * np + b] = e * n;
                    total += e;
                }
            INFO((c.type == MICROFACET_GGX ? "GGX" : "Beckmann") << " alpha " << c.ax << " x " << c.ay << ", view " << view
                                                                << " deg: the density integrates to " << total);
            CHECK(total == Approx(1.0).epsilon(2e-3));
            double chi2 = 0, pooled_o = 0, pooled_e = 0;
            int dof = 0;
            for (int k = 0; k < nt * np; ++k) {
                if (expected[k] < 20) { pooled_o += observed[k]; pooled_e += expected[k]; continue; }
                chi2 += (observed[k] - expected[k]) * (observed[k] - expected[k]) / expected[k];
                ++dof;
            }
            if (pooled_e >= 20) { chi2 += (pooled_o - pooled_e) * (pooled_o - pooled_e) / pooled_e; ++dof; }
            INFO("chi2 " << chi2 << " over " << dof << " bins");
            CHECK(chi2_p_value(chi2, dof - 1) > 1e-4);
        }
}

TEST_CASE("rough conductor and dielectric: the sampled lobes carry what the BSDF evaluates to (chi-square)", "[unit]") {
    // Per bin of directions over the sphere (cos theta x phi), the mean of (lobe weight / its
    // choice probability) x [direction in the bin] against the integral of f |cos| over the bin,
    // with the sample variance: sum of z^2 is chi-square. From outside and from inside the glass,
    // in radiance mode (the path tracer, sppm's eye) and importance mode (photons, the light tracer).
    const int nc = 24, np = 24, sub = 12, n = 300000;
    // complex: a conductor with eta + i k (1.2 + 1.5 i in the channel tested, whose Fresnel
    // reflectance varies strongly with the facet's angle), else the mirror's F = 1
    // beckmann: that distribution (else GGX); alpha_v: anisotropic (else alpha along both tangents)
    struct Case { int type; float alpha; double view; int inside; int radiance; int complex = 0; int beckmann = 0; float alpha_v = -1.0f; };
    for (Case c : {Case{MAT_ROUGHCONDUCTOR, 0.3f, 30, 0, 1}, Case{MAT_ROUGHCONDUCTOR, 0.7f, 70, 0, 1},
                   Case{MAT_ROUGHCONDUCTOR, 0.3f, 40, 0, 1, 1}, Case{MAT_ROUGHCONDUCTOR, 0.6f, 75, 0, 0, 1},
                   Case{MAT_ROUGHDIELECTRIC, 0.3f, 30, 0, 1}, Case{MAT_ROUGHDIELECTRIC, 0.5f, 60, 0, 0},
                   Case{MAT_ROUGHDIELECTRIC, 0.4f, 20, 1, 1}, Case{MAT_ROUGHDIELECTRIC, 0.6f, 50, 1, 0},
                   Case{MAT_ROUGHCONDUCTOR, 0.3f, 30, 0, 1, 0, 1}, Case{MAT_ROUGHCONDUCTOR, 0.1f, 60, 0, 1, 1, 1, 0.5f},
                   Case{MAT_ROUGHCONDUCTOR, 0.5f, 45, 0, 0, 0, 0, 0.12f}, Case{MAT_ROUGHDIELECTRIC, 0.4f, 40, 0, 0, 0, 1},
                   Case{MAT_ROUGHDIELECTRIC, 0.5f, 50, 1, 1, 0, 0, 0.15f}, Case{MAT_ROUGHDIELECTRIC, 0.15f, 30, 0, 1, 0, 1, 0.45f}}) {
        Material m = rough(c.type, c.alpha, c.alpha_v, c.beckmann ? MICROFACET_BECKMANN : MICROFACET_GGX);
        if (c.complex) {
            m.eta = MAKE_FLOAT4(1.2f, 0.4f, 1.4f, 1.0f);
            m.k = MAKE_FLOAT4(1.5f, 2.4f, 1.6f, 0.0f);
        }
        Surface s{};
        s.ng = s.ns = MAKE_FLOAT3(0, 0, c.inside ? -1.0f : 1.0f);  // inside: the outward normal points away
        s.dpdu = MAKE_FLOAT3(0.8f, 0.6f, 0.3f);  // an anisotropic roughness's first tangent: (0.8, 0.6, 0) across n
        float3 wo = from_angles(c.view * M_PI / 180.0, 1.1);
        std::vector<double> sum(nc * np, 0.0), sum2(nc * np, 0.0), integral(nc * np, 0.0), hits(nc * np, 0.0);
        for (int i = 0; i < n; ++i) {
            RngStream r = rng_stream(11, (uint32_t)i, 0);
            Scattering sc = material_scatter_sampled(m, s, wo, c.radiance, rng_uniform(r, 0), rng_uniform(r, 1));
            float prob;
            int lobe = choose_lobe(sc, rng_uniform(r, 2), &prob);
            if (lobe < 0) continue;  // nothing left (the facet's reflection below the surface)
            float3 d = sc.lobe[lobe].dir;
            double w = sc.lobe[lobe].weight.x / prob;
            int a = std::min(nc - 1, (int)((d.z + 1.0) * 0.5 * nc));
            int b = std::min(np - 1, (int)((std::atan2((double)d.y, (double)d.x) + M_PI) / (2 * M_PI) * np));
            sum[a * np + b] += w;
            sum2[a * np + b] += w * w;
            hits[a * np + b] += 1;
        }
        float3 n_wo = c.inside ? MAKE_FLOAT3(0, 0, 1) : MAKE_FLOAT3(0, 0, 1);  // wo is above z = 0 either way
        double expected_total = 0, sampled_total = 0;
        for (int a = 0; a < nc; ++a)
            for (int b = 0; b < np; ++b) {
                double e = 0;
                for (int i = 0; i < sub; ++i)
                    for (int j = 0; j < sub; ++j) {
                        double z = -1.0 + 2.0 * (a + (i + 0.5) / sub) / nc, phi = (b + (j + 0.5) / sub) / np * 2 * M_PI - M_PI;
                        double rxy = std::sqrt(std::max(0.0, 1 - z * z));
                        float3 wi = MAKE_FLOAT3((float)(rxy * std::cos(phi)), (float)(rxy * std::sin(phi)), (float)z);
                        e += material_eval_rough(m, s, n_wo, !c.inside, wo, wi, c.radiance).x;
                    }
                integral[a * np + b] = e * (2.0 / (nc * sub)) * (2 * M_PI / (np * sub));
                expected_total += integral[a * np + b];
                sampled_total += sum[a * np + b] / n;
            }
        // bins of fewer than 64 samples have no trustworthy sample variance: they are pooled
        double chi2 = 0, pool_sum = 0, pool_sum2 = 0, pool_int = 0;
        int dof = 0;
        auto z2 = [&](double s1, double s2, double integ) {
            double mean = s1 / n, var = (s2 / n - mean * mean) / n;
            return (mean - integ) * (mean - integ) / (std::max(var, 1e-12) + 1e-4 * integ * integ);  // 1%: the quadrature
        };
        for (int k = 0; k < nc * np; ++k) {
            if (hits[k] < 64) { pool_sum += sum[k]; pool_sum2 += sum2[k]; pool_int += integral[k]; continue; }
            double z = z2(sum[k], sum2[k], integral[k]);
            if (getenv("CHI2_DEBUG") && z > 9) printf("bin c%d p%d: %g hits, mean %g integral %g z2 %g\n", k / np, k % np, hits[k], sum[k] / n, integral[k], z);
            chi2 += z;
            ++dof;
        }
        chi2 += z2(pool_sum, pool_sum2, pool_int);
        ++dof;
        INFO((c.type == MAT_ROUGHCONDUCTOR ? (c.complex ? "roughconductor (eta + i k)" : "roughconductor") : "roughdielectric")
             << (c.beckmann ? " beckmann" : " ggx") << " alpha " << c.alpha << " x " << m.alpha_v << " view " << c.view
             << (c.inside ? " inside" : " outside") << (c.radiance ? " radiance" : " importance") << ": albedo sampled "
             << sampled_total << ", integrated " << expected_total << "; chi2 " << chi2 << " over " << dof << " bins");
        CHECK(sampled_total == Approx(expected_total).epsilon(0.01));
        if (!(c.inside && c.radiance)) CHECK(sampled_total <= 1.0 + 1e-3);  // radiance leaving glass gains eta^2
        CHECK(chi2_p_value(chi2, dof) > 1e-4);
    }
}

TEST_CASE("rough conductor: anisotropic Beckmann and GGX evaluate as in Mitsuba 3", "[unit]") {
    // Mitsuba 3.9.1 (scalar_rgb): roughconductor, material none, alpha_u 0.1 along the shading
    // frame's s = (1, 0, 0), alpha_v 0.4; bsdf.eval (f cos of wo) and bsdf.pdf for si.wi = wi.
    // Beckmann's G1 here is Smith's exact one, Mitsuba's a rational fit within 0.35%: the Beckmann
    // values agree to that (the last row, grazing along the rougher axis, is where they differ most).
    struct Row { float wi[3], wo[3]; double beckmann_f, beckmann_pdf, ggx_f, ggx_pdf; };
    const Row rows[] = {
        {{0, 0, 1}, {0, 0, 1}, 1.989437, 1.989437, 1.989437, 1.989437},
        {{0.1961161f, 0, 0.9805807f}, {0, 0, 1}, 0.7760718, 0.7760718, 0.5273933, 0.5273933},
        {{0, 0.1961161f, 0.9805807f}, {0, 0, 1}, 1.945844, 1.945844, 1.833869, 1.833869},
        {{0.4472136f, 0, 0.8944272f}, {-0.2873479f, 0, 0.9578263f}, 1.071807, 1.071807, 0.7408179, 0.7409846},
        {{0, 0.4472136f, 0.8944272f}, {0, -0.2873479f, 0.9578263f}, 2.154824, 2.154824, 2.033626, 2.040920},
        {{0.3179994f, -0.4239992f, 0.8479983f}, {-0.1078328f, 0.6469966f, 0.7548294f}, 0.4002112, 0.4002112, 0.3006831, 0.3092885},
        {{0.9805807f, 0, 0.1961161f}, {-0.9578263f, 0, 0.2873479f}, 8.164618, 8.164618, 6.278386, 6.448192},
        {{0, 0.9805807f, 0.1961161f}, {0, -0.9578263f, 0.2873479f}, 7.793617, 8.353309, 4.594830, 6.126439},
    };
    Surface s{};
    s.ng = s.ns = MAKE_FLOAT3(0, 0, 1);
    s.dpdu = MAKE_FLOAT3(2, 0, 0.5f);  // its part across n is s
    for (int beckmann = 0; beckmann < 2; ++beckmann) {
        Material m = rough(MAT_ROUGHCONDUCTOR, 0.1f, 0.4f, beckmann ? MICROFACET_BECKMANN : MICROFACET_GGX);
        int index = 0;
        for (const Row& r : rows) {
            float pdf;
            float3 wi = MAKE_FLOAT3(r.wi[0], r.wi[1], r.wi[2]), wo = MAKE_FLOAT3(r.wo[0], r.wo[1], r.wo[2]);
            float3 f = material_eval_pdf_rough(m, s, s.ns, 1, wi, wo, 1, &pdf);
            double want_f = beckmann ? r.beckmann_f : r.ggx_f, want_pdf = beckmann ? r.beckmann_pdf : r.ggx_pdf;
            // Mitsuba's Beckmann G1 is 1 from a = 1.6 on (Smith's exact one 0.9997 there); in the
            // last row both G1s are below that, each off by up to 0.35%
            double tol = beckmann ? (index == 7 ? 7e-3 : 1e-3) : 2e-5;
            INFO((beckmann ? "Beckmann" : "GGX") << " row " << index << ": f " << f.x << " (Mitsuba " << want_f << "), pdf " << pdf
                                                 << " (Mitsuba " << want_pdf << ")");
            CHECK(f.x == Approx(want_f).epsilon(tol));
            CHECK(f.y == f.x);
            CHECK(pdf == Approx(want_pdf).epsilon(tol));
            ++index;
        }
    }
}

// ---- rendering with them ---------------------------------------------------------------------

TEST_CASE("rough Cornell box: path, ptracer and sppm agree", "[render]") {
    using namespace caustic;
    Scene s = load_scene(test_source_dir() + "/scenes/cornell-rough.xml");
    // max_depth 24: the depth rules differ (sppm's eye and photon paths are cut apart), and the
    // glass box's long internal paths would tell them apart at 8
    auto settings = [](const char* algo, uint32_t spp, uint32_t seed) {
        RenderSettingsBuilder rs = render_settings(algo).size(32).passes(spp).seed(seed).max_depth(24);
        if (std::string(algo) == "sppm") rs.photons(20000);
        return (RenderSettings)rs;
    };
    Image path = render_image(test_device(), s, settings("path", 2048, 1)), path2 = render_image(test_device(), s, settings("path", 2048, 2));
    Image pt = render_image(test_device(), s, settings("ptracer", 2048, 3)), sppm = render_image(test_device(), s, settings("sppm", 512, 4));
    // 16 blocks of 8 x 8 pixels: each block's mean against the path tracer's, relative
    std::vector<double> ref = block_means(path, 8);
    auto worst = [&](const Image& img) { return worst_block_difference(img, ref); };
    double noise = worst(path2), w_pt = worst(pt), w_sppm = worst(sppm);
    INFO("largest block difference from path: path (seed 2) " << noise << ", ptracer " << w_pt << ", sppm " << w_sppm
                                                             << "; image means " << mean_value(path) << " / " << mean_value(pt) << " / "
                                                             << mean_value(sppm));
    CHECK(mean_value(pt) == Approx(mean_value(path)).epsilon(0.02));
    CHECK(mean_value(sppm) == Approx(mean_value(path)).epsilon(0.02));
    CHECK(w_pt < 0.06);
    CHECK(w_sppm < 0.06);
    // a point light instead of the lamp: only light sampling finds it at the rough surfaces (the
    // path tracer's rough_direct_light), the light tracer connects through the evaluation
    Scene spot = s;
    for (auto& sh : spot.shapes) sh.emitter = false;
    add_point_light(spot, {0.0, 0.8, 0.2}, glm::vec3(2.0f));
    Image pl_path = render_image(test_device(), spot, settings("path", 2048, 6)),
          pl_path2 = render_image(test_device(), spot, settings("path", 2048, 7)),
          pl_pt = render_image(test_device(), spot, settings("ptracer", 2048, 8));
    ref = block_means(pl_path, 8);
    double pl_noise = worst(pl_path2), pl_w = worst(pl_pt);
    INFO("point light: largest block difference from path: path (seed 7) " << pl_noise << ", ptracer " << pl_w << "; means "
                                                                            << mean_value(pl_path) << " / " << mean_value(pl_pt));
    CHECK(mean_value(pl_pt) == Approx(mean_value(pl_path)).epsilon(0.02));
    CHECK(pl_w < 0.06);
}

TEST_CASE("rough Cornell box: every photon mapper approaches the path tracer on the rough objects; whitted sees the smooth counterparts", "[render]") {
    using namespace caustic;
    Scene s = load_scene(test_source_dir() + "/scenes/cornell-rough.xml");
    const int n = 32;
    // the pixels whose camera ray meets a rough object first (the glass box, the metal box)
    GpuScene g = build_gpu_scene(s, n, n, 8);
    std::vector<int> rough_pixels;
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            SurfacePick pick = pick_surface(g, x, y);
            if (pick.hit && s.materials[pick.material].rough()) rough_pixels.push_back(y * n + x);
        }
    REQUIRE(rough_pixels.size() > 100);
    auto rough_mean = [&](const Image& img) {
        double sum = 0;
        for (int p : rough_pixels)
            for (int c = 0; c < 3; ++c) sum += img.rgb[(size_t)p * 3 + c];
        return sum / (3.0 * rough_pixels.size());
    };
    // max_depth 24: deep enough that the depth rules (the path tracer's vertices; the eye's and
    // the photon's together) no longer tell the algorithms apart (path gains 0.01% to 48)
    const int depth = 24;
    double ref = rough_mean(render_image(test_device(), s, render_settings("path").size(n).spp(8192).seed(1).max_depth(depth)));
    // 10^6 photons each: in one map (pm, pm_direct, pm_accurate's global and caustic maps), or
    // 400 passes of 2,500 (the progressive ones); the eye samples the rough lobes anew each
    // sample, so its samples (not the photons) set the glossy noise: 256 of them, pm_accurate's
    // with 8 gather rays each, ppm's 64 (eye_samples: its one eye pass keeps them all; at one
    // the mean swings by 15% from seed to seed). Measured (seed 2): pm +0.10%, pm_direct -0.03%,
    // pm_accurate +0.03%, ppm -0.14%, sppm +0.02%, pppm -1.29% (its radius's blur;
    // docs/photon-mapping.md has 10^7). fg1 (one bounce of indirect light by definition) is left out
    // sppm with light_vertex=on: the emitters' light from the photons, the rough lobes' light
    // sampling then leaving the area lights alone (the two would count a highlight twice)
    struct Case { const char* algo; uint32_t passes; uint64_t photons; double tolerance; const char* light_vertex; };
    for (const Case& c : {Case{"pm", 256, 1000000, 0.02, ""}, Case{"pm_direct", 256, 1000000, 0.02, ""},
                          Case{"pm_accurate", 256, 1000000, 0.02, ""}, Case{"ppm", 400, 2500, 0.02, ""}, Case{"sppm", 400, 2500, 0.02, ""},
                          Case{"sppm", 400, 2500, 0.02, "on"}, Case{"pppm", 400, 2500, 0.02, ""}}) {
        RenderSettingsBuilder rs = render_settings(c.algo).size(n).passes(c.passes).photons(c.photons).seed(2).max_depth(depth);
        if (std::string(c.algo) == "pm_accurate") rs.param("final_gather_rays", "8");
        if (std::string(c.algo) == "ppm") rs.param("eye_samples", "64");
        if (*c.light_vertex) rs.param("light_vertex", c.light_vertex);
        double m = rough_mean(render_image(test_device(), s, rs));
        INFO(c.algo << (*c.light_vertex ? " (light_vertex=on)" : "") << ": the rough objects' mean " << m << " against path's " << ref << " ("
                    << (m / ref - 1) * 100 << "%)");
        CHECK(m == Approx(ref).epsilon(c.tolerance));
    }
    // whitted, a deterministic tracer, follows the smooth counterparts: the same scene with a
    // mirror and glass renders the same image
    Scene smooth = s;
    for (auto& m : smooth.materials) {
        if (m.type == SceneMaterial::RoughConductor) m.type = SceneMaterial::Conductor;
        if (m.type == SceneMaterial::RoughDielectric) m.type = SceneMaterial::Dielectric;
    }
    RenderSettings rs = render_settings("whitted").size(n).spp(4).seed(5);
    Image a = render_image(test_device(), s, rs), b = render_image(test_device(), smooth, rs);
    double diff = 0;
    for (size_t i = 0; i < a.rgb.size(); ++i) diff = std::max(diff, (double)std::fabs(a.rgb[i] - b.rgb[i]));
    INFO("whitted: largest pixel difference, rough against smooth " << diff);
    CHECK(diff < 1e-5);
}

TEST_CASE("anisotropic Beckmann and GGX in the rough Cornell box: path and ptracer agree", "[render]") {
    // the rough box's metal made Beckmann with alpha_u 0.05 and alpha_v 0.4 along its faces' dp/du
    // and dp/dv, its glass GGX with 0.4 and 0.1: the light tracer connects through the evaluation,
    // the path tracer samples the visible normals and weighs light samples by the evaluated pdf
    using namespace caustic;
    Scene s = load_scene(test_source_dir() + "/scenes/cornell-rough.xml");
    for (auto& m : s.materials) {
        if (m.type == SceneMaterial::RoughConductor) { m.distribution = SceneMaterial::Beckmann; m.alpha = 0.05f; m.alpha_v = 0.4f; }
        if (m.type == SceneMaterial::RoughDielectric) { m.distribution = SceneMaterial::GGX; m.alpha = 0.4f; m.alpha_v = 0.1f; }
    }
    uint32_t f = analyse_features(s);
    REQUIRE((f & FEATURE_BECKMANN));
    REQUIRE((f & FEATURE_ANISOTROPIC));
    auto settings = [](const char* algo, uint32_t spp, uint32_t seed) { return (RenderSettings)render_settings(algo).size(32).passes(spp).seed(seed); };
    Image path = render_image(test_device(), s, settings("path", 2048, 1)), path2 = render_image(test_device(), s, settings("path", 2048, 2));
    Image pt = render_image(test_device(), s, settings("ptracer", 2048, 3));
    std::vector<double> ref = block_means(path, 8);
    auto worst = [&](const Image& img) { return worst_block_difference(img, ref); };
    double noise = worst(path2), w_pt = worst(pt);
    INFO("largest block difference from path: path (seed 2) " << noise << ", ptracer " << w_pt << "; image means " << mean_value(path)
                                                             << " / " << mean_value(pt));
    CHECK(mean_value(pt) == Approx(mean_value(path)).epsilon(0.02));
    CHECK(w_pt < 0.06);
}
