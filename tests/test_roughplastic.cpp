// Mitsuba 3's roughplastic: a diffuse base under a rough dielectric coat (cl/materials.h, the coat's
// tables host/scene/rough_coat_tables.cpp). Its evaluation against Mitsuba 3.9.1's own; the coat's
// table against a brute-force integral; a chi-square test of what the path tracer samples (the
// coat's glossy lobe and the base) against the evaluation, and of the glossy lobe's density
// against the pdf multiple importance sampling weighs it by; the algorithms on a roughplastic
// plane in a uniform environment against the BSDF's own integral.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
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
#include "cl/photon/hit_point.h"
#include "render/algorithms.h"
#include "render/session.h"
#include "scene/gpu_scene.h"
#include "scene/rough_coat_tables.h"
#include "scene/scene.h"
#include "bsdf_sample.h"
#include "test_support.h"

using namespace caustic;

namespace {

// A roughplastic as gpu_scene makes it from a file's <bsdf>, with the arrays its coat reads.
struct Coated {
    GpuScene g;
    Material m;
    SceneRefs sr() const {
        SceneRefs r{};
        r.info = &g.info;
        r.light_cdf = g.light_cdf.data();
        return r;
    }
};

Coated coated(const std::string& name, const std::string& bsdf) {
    Scene s = load_scene(write_temp_file(name, "<scene version=\"3.0.0\"><sensor type=\"perspective\"/><shape type=\"sphere\">" + bsdf +
                                                   "</shape></scene>"));
    Coated c{build_gpu_scene(s, 8, 8, 8, glm::dvec3(0.0)), Material{}};
    REQUIRE(c.g.materials.size() == 1);
    c.m = c.g.materials[0];
    return c;
}

Surface plane() {
    Surface s{};
    s.ng = s.ns = MAKE_FLOAT3(0.0f, 0.0f, 1.0f);
    s.dpdu = MAKE_FLOAT3(1.0f, 0.0f, 0.0f);
    return s;
}

// f cos towards wi seen from wo: the base (the Scattering's diffuse part through the coat both
// ways) and the coat's glossy reflection.
float3 full_eval(const Coated& c, float3 wo, float3 wi) {
    Surface s = plane();
    Material m = material_for_view(c.sr(), c.m, s, wo);
    Scattering sc = material_scatter_sampled(m, s, wo, 1, 0.5f, 0.5f);
    float3 diffuse = sc.diffuse * (coat_transmittance(c.sr(), sc.coat, sc.n, wi) * f_max(wi.z, 0.0f) * CS_INV_PI);
    return diffuse + material_eval_rough(m, s, sc.n, 1, wo, wi, 1);
}

float3 from_angles(double theta, double phi) {
    return MAKE_FLOAT3((float)(std::sin(theta) * std::cos(phi)), (float)(std::sin(theta) * std::sin(phi)), (float)std::cos(theta));
}

const char* kBase = "<rgb name=\"diffuse_reflectance\" value=\"0.2, 0.5, 0.8\"/>";

}  // namespace

TEST_CASE("roughplastic evaluates as Mitsuba 3.9.1's: Beckmann and GGX, linear and nonlinear", "[unit]") {
    // Mitsuba 3.9.1 (scalar_rgb): roughplastic's eval for si.wi = (0.3, 0, 0.953939), towards wo1
    // = (-0.5, 0.2, sqrt(0.71)) (mostly the base) and wo2 = (-0.32, 0.04, ...) (near the mirror
    // direction: mostly the coat), diffuse_reflectance (0.2, 0.5, 0.8)
    const float3 wi = MAKE_FLOAT3(0.3f, 0.0f, 0.953939201f);
    const float3 wo1 = MAKE_FLOAT3(-0.5f, 0.2f, std::sqrt(0.71f)), wo2 = MAKE_FLOAT3(-0.32f, 0.04f, std::sqrt(1.0f - 0.32f * 0.32f - 0.04f * 0.04f));
    struct Case { const char* bsdf; double v1[3], v2[3]; double tolerance; };
    // (measured: within 2e-5 of Mitsuba's; Beckmann's Smith G1 in Mitsuba is a rational fit within
    // 0.35% of the exact one used here, which the coat's glossy part barely feels)
    for (const Case& k : {Case{"<bsdf type=\"roughplastic\">%s</bsdf>", {0.08125329, 0.159823, 0.2383928}, {0.3659094, 0.4543743, 0.5428393}, 5e-4},
                          Case{"<bsdf type=\"roughplastic\"><string name=\"distribution\" value=\"ggx\"/><float name=\"alpha\" value=\"0.3\"/>"
                               "<float name=\"int_ior\" value=\"1.7\"/><boolean name=\"nonlinear\" value=\"true\"/>%s</bsdf>",
                               {0.05768202, 0.09297959, 0.1466954}, {0.08125973, 0.1212299, 0.1820566}, 5e-4},
                          Case{"<bsdf type=\"roughplastic\"><float name=\"alpha\" value=\"0.05\"/>%s"
                               "<rgb name=\"specular_reflectance\" value=\"0.5\"/></bsdf>",
                               {0.05305265, 0.1325805, 0.2121084}, {0.5795981, 0.6691263, 0.7586545}, 5e-4}}) {
        char bsdf[512];
        std::snprintf(bsdf, sizeof bsdf, k.bsdf, kBase);
        Coated c = coated("roughplastic.xml", bsdf);
        float3 a = full_eval(c, wi, wo1), b = full_eval(c, wi, wo2);
        const float av[3] = {a.x, a.y, a.z}, bv[3] = {b.x, b.y, b.z};
        for (int ch = 0; ch < 3; ++ch) {
            INFO(bsdf << " channel " << ch << ": " << av[ch] << " and " << bv[ch] << " against " << k.v1[ch] << " and " << k.v2[ch]);
            CHECK(av[ch] == Approx(k.v1[ch]).epsilon(k.tolerance));
            CHECK(bv[ch] == Approx(k.v2[ch]).epsilon(k.tolerance));
        }
    }
    // seen from behind (one-sided, as in Mitsuba): nothing
    Coated c = coated("roughplastic-back.xml", std::string("<bsdf type=\"roughplastic\">") + kBase + "</bsdf>");
    Surface s = plane();
    const float3 back = MAKE_FLOAT3(0.0f, 0.0f, -1.0f);
    Scattering sc = material_scatter_sampled(material_for_view(c.sr(), c.m, s, back), s, back, 1, 0.3f, 0.6f);
    CHECK(f3_is_black(sc.diffuse));
    CHECK(sc.count == 0);
}

TEST_CASE("roughplastic's coat table and inner reflectance against brute force", "[unit]") {
    // the coat's transmittance from a direction is 1 - its reflectance there (energy lost to the
    // microfacets' shadowing aside): the reflectance integrated by a 2D midpoint rule over the
    // hemisphere of f_coat cos, f_coat the coat's glossy BSDF (D F G / (4 cos_i cos_o)); the
    // Gauss-Legendre table must agree with that (it differs only by the multiple scattering that
    // single-scattering microfacets leave out: the same in both)
    for (int dist : {MICROFACET_GGX, MICROFACET_BECKMANN}) {
        for (float alpha : {0.05f, 0.3f}) {
            const float eta = 1.49f;
            RoughCoat coat = build_rough_coat(dist, alpha, eta);
            REQUIRE(coat.transmittance.size() == (size_t)COAT_TABLE_SIZE);
            Microfacet mf = make_microfacet(dist, alpha, alpha);
            for (int i : {8, 32, 63}) {
                float mu = (float)i / (COAT_TABLE_SIZE - 1);
                float3 wi = MAKE_FLOAT3(std::sqrt(1.0f - mu * mu), 0.0f, mu);
                // the refracted share: G1 (1 - F) over the visible normals, by a fine midpoint rule
                const int n = 400;
                double t = 0.0;
                for (int a = 0; a < n; ++a)
                    for (int b = 0; b < n; ++b) {
                        float3 m = microfacet_sample_visible(wi, mf, (a + 0.5f) / n, (b + 0.5f) / n);
                        float cos_t, F = fresnel_dielectric(f_min(f_max(dot(wi, m), 0.0f), 1.0f), eta, &cos_t);
                        if (!(F < 1.0f)) continue;
                        float3 wo = refract_dir(wi, m, eta, cos_t);
                        if (wo.z < 0.0f) t += microfacet_g1(wo, m, mf) * (1.0 - F);
                    }
                t /= (double)n * n;
                INFO((dist == MICROFACET_GGX ? "ggx" : "beckmann") << " alpha " << alpha << " mu " << mu);
                CHECK(coat.transmittance[i] == Approx(t).epsilon(2e-3));
            }
            // the inner reflectance lies between the smooth interface's and 1
            INFO("inner reflectance " << coat.internal_reflectance << " against the smooth coat's " << fresnel_diffuse_reflectance(1.0 / eta));
            CHECK(coat.internal_reflectance > 0.3f);
            CHECK(coat.internal_reflectance < 0.75f);
        }
    }
    // the smoother the coat, the nearer its inner reflectance to the smooth interface's
    RoughCoat smooth = build_rough_coat(MICROFACET_GGX, 0.01f, 1.49f);
    CHECK(smooth.internal_reflectance == Approx(fresnel_diffuse_reflectance(1.0 / 1.49)).epsilon(0.02));
    // Mitsuba 3.9.1's internal reflectance, read back from its eval (the ratio of its nonlinear
    // and linear bases, (1 - inner) / (1 - rho inner) at rho 0.5): the defaults (Beckmann, alpha
    // 0.1, 1.49 / 1.000277), GGX of 0.3 at 1.7 / 1.000277, GGX of 0.05 at the default index
    struct Inner { int dist; float alpha, eta; double mitsuba; };
    for (const Inner& k : {Inner{MICROFACET_BECKMANN, 0.1f, 1.49f / 1.000277f, 0.574662}, Inner{MICROFACET_GGX, 0.3f, 1.7f / 1.000277f, 0.512856},
                           Inner{MICROFACET_GGX, 0.05f, 1.49f / 1.000277f, 0.569790}}) {
        RoughCoat coat = build_rough_coat(k.dist, k.alpha, k.eta);
        INFO("alpha " << k.alpha << " eta " << k.eta << ": " << coat.internal_reflectance << " against Mitsuba's " << k.mitsuba);
        CHECK(coat.internal_reflectance == Approx(k.mitsuba).epsilon(5e-4));  // measured: 1.3e-4 at most
    }
}

TEST_CASE("a hit point carries a rough coat's table index in its normal's length", "[unit]") {
    // three coats: each hit point's coat must find its own table back (coat_transmittance
    // rounds the index the normal's length carries)
    Scene s = load_scene(write_temp_file("roughplastic-three.xml", std::string("<scene version=\"3.0.0\"><sensor type=\"perspective\"/>") +
        "<shape type=\"sphere\"><bsdf type=\"roughplastic\"><float name=\"alpha\" value=\"0.05\"/></bsdf></shape>"
        "<shape type=\"sphere\"><bsdf type=\"roughplastic\"><float name=\"alpha\" value=\"0.4\"/></bsdf></shape>"
        "<shape type=\"sphere\"><bsdf type=\"roughplastic\"><float name=\"alpha\" value=\"0.05\"/>"
        "<float name=\"int_ior\" value=\"2.2\"/></bsdf></shape></scene>"));
    Coated c{build_gpu_scene(s, 8, 8, 8, glm::dvec3(0.0)), Material{}};
    REQUIRE(c.g.materials.size() == 3);
    REQUIRE(c.g.info.coat_tables >= 0);
    HitPoint storage;
    HitPointSink sink{&storage, 1u, 0u, 1u, 0u, 0u};
    Surface surf = plane();
    const float3 n = normalize(MAKE_FLOAT3(0.3f, -0.2f, 0.9f)), d = normalize(MAKE_FLOAT3(-0.4f, 0.1f, 0.5f));
    for (int i = 0; i < 3; ++i) {
        int table = cs_as_int(c.g.materials[i].transmit.w);
        CHECK(table == i);  // three coats, three tables
        sink.n = 0u;
        hit_point_store(&sink, surf, n, f3s(1.0f), f3s(0.5f), 0, COAT_ROUGH + (float)table);
        float coat = hit_point_coat(storage);
        CHECK(std::fabs(dot(hit_point_normal(storage), n) - 1.0f) < 1e-6f);
        CHECK(coat_transmittance(c.sr(), coat, hit_point_normal(storage), d) == rough_coat_lookup(c.sr(), table, dot(n, d)));
    }
    // the first table's code (COAT_ROUGH itself) comes back a few ulps either side of it: never
    // read as a smooth coat's eta, whatever the normal
    std::mt19937 rng(7);
    std::normal_distribution<float> gauss(0.0f, 1.0f);
    int misread = 0;
    for (int i = 0; i < 100000; ++i) {
        float3 ni = normalize(MAKE_FLOAT3(gauss(rng), gauss(rng), gauss(rng)));
        sink.n = 0u;
        hit_point_store(&sink, surf, ni, f3s(1.0f), f3s(0.5f), 0, COAT_ROUGH);
        float coat = hit_point_coat(storage);
        misread += !(coat_is_rough(coat) && coat_table(coat) == 0);
    }
    CHECK(misread == 0);
    // the tables differ: a rougher coat lets more through at grazing angles, a denser one less
    CHECK(rough_coat_lookup(c.sr(), 1, 0.1f) != rough_coat_lookup(c.sr(), 0, 0.1f));
    CHECK(rough_coat_lookup(c.sr(), 2, 0.9f) < rough_coat_lookup(c.sr(), 0, 0.9f));
}

TEST_CASE("roughplastic: what the path tracer samples carries what the BSDF evaluates to, and the coat's lobe its pdf (chi-square)", "[unit]") {
    // Per bin of directions over the hemisphere, the mean sampled weight (the base through the
    // coat by a cosine sample, the coat's lobe about a visible normal, chosen as choose_lobe
    // chooses) against the integral of f cos over the bin; and the coat lobe's samples counted
    // against the integral of material_pdf_rough (which includes the lobe's choice).
    const int nc = 16, np = 24, sub = 10, n = 300000;
    struct Case { const char* bsdf; double view; };
    for (const Case& k : {Case{"<bsdf type=\"roughplastic\"><float name=\"alpha\" value=\"0.2\"/>%s</bsdf>", 30},
                          Case{"<bsdf type=\"roughplastic\"><string name=\"distribution\" value=\"ggx\"/><float name=\"alpha\" value=\"0.5\"/>%s</bsdf>", 65},
                          Case{"<bsdf type=\"roughplastic\"><string name=\"distribution\" value=\"ggx\"/><float name=\"alpha\" value=\"0.1\"/>"
                               "<boolean name=\"nonlinear\" value=\"true\"/><float name=\"int_ior\" value=\"1.9\"/>%s</bsdf>", 10}}) {
        char bsdf[512];
        std::snprintf(bsdf, sizeof bsdf, k.bsdf, kBase);
        Coated c = coated("roughplastic-chi2.xml", bsdf);
        Surface s = plane();
        float3 wo = from_angles(k.view * M_PI / 180.0, 0.7);
        Material m = material_for_view(c.sr(), c.m, s, wo);
        auto sample = [&](int i) { return path_bsdf_sample(m, s, wo, c.sr(), 5, i); };
        BinnedSampler t = binned_sampler_test(nc, np, sub, n, false, sample, [&](float3 d) { return (double)full_eval(c, wo, d).x; },
                                              [&](float3 d) { return (double)material_pdf_rough(m, s, MAKE_FLOAT3(0, 0, 1), 1, wo, d, 1); });
        double sampled_total = t.sampled_total, expected_total = t.expected_total, chi2 = t.weights.chi2, chi2_pdf = t.counts.chi2;
        int dof = t.weights.dof, dof_pdf = t.counts.dof;
        INFO(bsdf << " view " << k.view << ": albedo sampled " << sampled_total << ", integrated " << expected_total << "; chi2 " << chi2
                  << " over " << dof << " bins; the lobe's density: chi2 " << chi2_pdf << " over " << dof_pdf << " bins");
        CHECK(sampled_total == Approx(expected_total).epsilon(0.01));
        CHECK(chi2_p_value(chi2, dof) > 1e-4);
        CHECK(dof_pdf > 20);
        CHECK(chi2_p_value(chi2_pdf, dof_pdf) > 1e-4);
    }
}


TEST_CASE("a roughplastic plane in a uniform environment: every algorithm sees the BSDF's integral, whitted its smooth counterpart", "[render]") {
    // the radiance towards the viewer is the BSDF's albedo there: its evaluation integrated over
    // the hemisphere (a fine midpoint rule). The light tracer sees the coat's glossy reflection
    // through its connections, the photon mappers' eye samples it; whitted follows the coat as a
    // smooth one (by design)
    const std::string bsdf = std::string("<bsdf type=\"roughplastic\"><string name=\"distribution\" value=\"ggx\"/>"
                                         "<float name=\"alpha\" value=\"0.3\"/>") + kBase + "</bsdf>";
    Coated c = coated("roughplastic-plane-bsdf.xml", bsdf);
    const double eta = c.m.int_ior / c.m.ext_ior;
    for (double degrees : {20.0, 70.0}) {
        float3 wo = from_angles(degrees * M_PI / 180.0, 0.0);
        const int n = 400;
        glm::dvec3 albedo(0.0);
        for (int a = 0; a < n; ++a)
            for (int b = 0; b < n; ++b) {
                double z = (a + 0.5) / n, phi = (b + 0.5) / n * 2 * M_PI, r = std::sqrt(1 - z * z);
                float3 f = full_eval(c, wo, MAKE_FLOAT3((float)(r * std::cos(phi)), (float)(r * std::sin(phi)), (float)z));
                albedo += glm::dvec3(f.x, f.y, f.z) * (2 * M_PI / ((double)n * n));
            }
        // the smooth counterpart: the coat's mirror reflection, the base through 1 - F both ways
        double Fo = fresnel_reflectance(std::cos(degrees * M_PI / 180.0), eta), through = 0.0;
        for (int i = 0; i < 20000; ++i) through += (1.0 - fresnel_reflectance(std::sqrt((i + 0.5) / 20000), eta)) / 20000;
        const double base[3] = {0.2, 0.5, 0.8};
        Scene s = load_scene(uniform_sky_plane_scene("roughplastic-plane.xml", bsdf, degrees, 1.0, 0.1));
        for (const AlgorithmInfo& alg : algorithms()) {
            const char* algo = alg.name.c_str();
            RenderSettings rs = render_settings(algo).size(16).passes(16).photons(photons_per_pass(algo) ? 250000 : 1000000);
            glm::dvec3 mean = image_mean(render_image(test_device(), s, rs));
            for (int ch = 0; ch < 3; ++ch) {
                double expected = albedo[ch];
                if (std::string(algo) == "whitted")
                    expected = Fo + base[ch] / (1.0 - c.m.coat_fdr_int) * (1.0 - Fo) / (eta * eta) * through;
                INFO(algo << " at " << degrees << " degrees, channel " << ch << ": " << mean[ch] << " against " << expected);
                // measured: within 0.7% (path, sppm, whitted, pm_direct, pm_accurate, fg1), 1%
                // (ptracer, pm), 1.1% (pppm), 1.9% (ppm, whose 256 pixels keep one glossy sample
                // each whatever the photons: 3% for it)
                CHECK(mean[ch] == Approx(expected).epsilon(alg.name == "ppm" ? 0.03 : 0.02));
            }
        }
    }
}

TEST_CASE("a roughplastic floor under a spot light: the highlight as the path tracer sees it under pm, sppm and the light tracer", "[render]") {
    // the floor (GGX, alpha 0.2, a dark base) at z = 0, the spot 2 up and 1 to the side aimed at
    // the origin, the camera at its mirror image: the glossy highlight fills the film's centre
    // (five times the base's light there), which no photon lights as a diffuse part and no lobe
    // can hit (the eye samples the spot there). Measured: pm +0.14%, sppm +0.02%, ptracer -0.18%
    std::string file = write_temp_file("roughplastic-spot.xml", std::string("<scene version=\"3.0.0\">\n") +
        "<sensor type=\"perspective\"><float name=\"fov\" value=\"30\"/><transform name=\"to_world\"><lookat origin=\"1, 0, 2\" target=\"0, 0, 0\" up=\"0, 0, 1\"/></transform>"
        "<film type=\"hdrfilm\"><integer name=\"width\" value=\"32\"/><integer name=\"height\" value=\"32\"/></film></sensor>\n"
        "<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"3\"/></transform><bsdf type=\"roughplastic\">"
        "<string name=\"distribution\" value=\"ggx\"/><float name=\"alpha\" value=\"0.2\"/>"
        "<rgb name=\"diffuse_reflectance\" value=\"0.05\"/></bsdf></shape>\n"
        "<emitter type=\"spot\"><transform name=\"to_world\"><lookat origin=\"-1, 0, 2\" target=\"0, 0, 0\" up=\"0, 0, 1\"/></transform>"
        "<rgb name=\"intensity\" value=\"10\"/><float name=\"cutoff_angle\" value=\"40\"/></emitter>\n</scene>\n");
    Scene scene = load_scene(file);
    const int n = 32;
    auto crop = [&](const Image& img) {  // the central 12 x 12 pixels
        glm::dvec3 sum(0.0);
        for (int y = 10; y < 22; ++y)
            for (int x = 10; x < 22; ++x)
                for (int c = 0; c < 3; ++c) sum[c] += img.rgb[((size_t)y * n + x) * 3 + c];
        return sum / 144.0;
    };
    glm::dvec3 ref = crop(render_image(test_device(), scene, render_settings(reference_algorithm().name).size(n).spp(1024).seed(1)));
    struct Case { const char* algo; uint32_t passes; uint64_t photons; };
    for (const Case& c : {Case{"pm", 64, 200000}, Case{"sppm", 64, 50000}, Case{"ptracer", 1, 2000000}}) {
        glm::dvec3 m = crop(render_image(test_device(), scene, render_settings(c.algo).size(n).passes(c.passes).photons(c.photons).seed(2)));
        for (int ch = 0; ch < 3; ++ch) {
            INFO(c.algo << " channel " << ch << ": " << m[ch] << " against path's " << ref[ch]);
            CHECK(m[ch] == Approx(ref[ch]).epsilon(0.02));
        }
    }
}
