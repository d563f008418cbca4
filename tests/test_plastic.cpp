// Mitsuba 3's plastic: a diffuse base under a smooth dielectric coat. Its evaluation against
// Mitsuba 3.9.1's own (linear and nonlinear); the coat's diffuse Fresnel reflectance against the
// integral; every algorithm's image of a plastic plane in a uniform environment against the
// closed form (the light tracer's: its diffuse part); the photon mappers against the path tracer
// in a plastic Cornell box; the final gather's coat on a floor lit only through it.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "common/prelude_cpp.h"
#include "cl/features.h"
#include "cl/math.h"
#include "cl/types.h"
#include "cl/ray.h"
#include "cl/intersect.h"
#include "cl/surface.h"
#include "cl/microfacet.h"
#include "cl/materials.h"
#include "cl/photon/hit_point.h"
#include "common/input_error.h"
#include "render/algorithms.h"
#include "render/session.h"
#include "scene/gpu_scene.h"
#include "scene/scene.h"
#include "test_support.h"

using namespace caustic;

namespace {

// The hemispherical (cosine-weighted) average of fresnel over incidence.
double fresnel_average(double eta) {
    const int n = 20000;
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
        double c = std::sqrt((i + 0.5) / n);  // cos theta of equal cosine-weighted measure
        sum += fresnel_reflectance(c, eta);
    }
    return sum / n;
}

// A plastic material as gpu_scene makes it from a file's <bsdf>.
Material plastic_material(const std::string& name, const std::string& bsdf) {
    Scene s = load_scene(write_temp_file(name, "<scene version=\"3.0.0\"><sensor type=\"perspective\"/><shape type=\"sphere\">" + bsdf +
                                                   "</shape></scene>"));
    GpuScene g = build_gpu_scene(s, 8, 8, 8, glm::dvec3(0.0));
    REQUIRE(g.materials.size() == 1);
    return g.materials[0];
}

// f cos towards wi of the diffuse part seen from wo, at a surface of normal +z.
float3 diffuse_eval(const Material& m, float3 wo, float3 wi) {
    Surface s{};
    s.ng = s.ns = MAKE_FLOAT3(0.0f, 0.0f, 1.0f);
    Scattering sc = material_scatter(m, s, wo, 1);
    return sc.diffuse * (coat_transmittance(SceneRefs{}, sc.coat, sc.n, wi) * wi.z * CS_INV_PI);
}

// The plane tests' square is 0.2 across, seen through a 1-degree view (all of it on the square):
// small, so that the photon estimates' radius is small against the view and their noise averages out.

const char* kPlastic = "<bsdf type=\"plastic\"><rgb name=\"diffuse_reflectance\" value=\"0.2, 0.5, 0.8\"/></bsdf>";

}  // namespace

TEST_CASE("plastic evaluates as Mitsuba 3.9.1's, linear and nonlinear; its inner diffuse reflectance is the integral's", "[unit]") {
    // Mitsuba 3.9.1 (scalar_rgb): plastic's eval for si.wi = (0.3, 0, 0.953939) and wo =
    // (-0.5, 0.2, sqrt(0.71)), diffuse_reflectance (0.2, 0.5, 0.8), its defaults otherwise
    const float3 wo = MAKE_FLOAT3(0.3f, 0.0f, 0.953939201f), wi = MAKE_FLOAT3(-0.5f, 0.2f, std::sqrt(0.71f));
    const double linear[3] = {0.0544244, 0.136061, 0.217697}, nonlinear[3] = {0.0252725, 0.0790621, 0.168971};
    float3 a = diffuse_eval(plastic_material("plastic.xml", kPlastic), wo, wi);
    float3 b = diffuse_eval(plastic_material("plastic-nl.xml", "<bsdf type=\"plastic\"><boolean name=\"nonlinear\" value=\"true\"/>"
                                                               "<rgb name=\"diffuse_reflectance\" value=\"0.2, 0.5, 0.8\"/></bsdf>"),
                            wo, wi);
    const float av[3] = {a.x, a.y, a.z}, bv[3] = {b.x, b.y, b.z};
    for (int c = 0; c < 3; ++c) {
        INFO("channel " << c);
        CHECK(av[c] == Approx(linear[c]).epsilon(2e-5));
        CHECK(bv[c] == Approx(nonlinear[c]).epsilon(2e-5));
    }
    // Mitsuba's fits of the diffuse Fresnel reflectance against the integral, from inside
    // (total internal reflection included) and outside the coat
    for (double eta : {1.33, 1.49, 1.7}) {
        INFO("eta " << eta);
        CHECK(fresnel_diffuse_reflectance(1.0 / eta) == Approx(fresnel_average(1.0 / eta)).epsilon(0.006));
        CHECK(fresnel_diffuse_reflectance(eta) == Approx(fresnel_average(eta)).epsilon(0.006));
    }
    CHECK(fresnel_diffuse_reflectance(1.0 / 1.49) == Approx(0.5907325).epsilon(1e-5));  // Mitsuba's own value
    // seen from behind (one-sided, as in Mitsuba): nothing
    Surface s{};
    s.ng = s.ns = MAKE_FLOAT3(0.0f, 0.0f, 1.0f);
    Scattering back = material_scatter(plastic_material("plastic-back.xml", kPlastic), s, MAKE_FLOAT3(0.0f, 0.0f, -1.0f), 1);
    CHECK(f3_is_black(back.diffuse));
    CHECK(back.count == 0);
}

TEST_CASE("every algorithm sees a plastic plane in a uniform environment as its closed form", "[render]") {
    const double eta = 1.49 / 1.000277, fdr_int = fresnel_diffuse_reflectance(1.0 / eta), through = 1.0 - fresnel_average(eta);
    const double base[3] = {0.2, 0.5, 0.8};
    for (const AlgorithmInfo& alg : algorithms()) {
        for (double degrees : {20.0, 70.0}) {
            Scene s = load_scene(uniform_sky_plane_scene("plastic-plane.xml", kPlastic, degrees, 1.0, 0.1));
            // pm (one map) spread by 2-3% from seed to seed at 200,000 photons; path by 2.5% at 8 spp.
            // The progressive ones: 4 million photons in all
            RenderSettings rs = render_settings(alg.name).size(16).passes(32).photons(photons_per_pass(alg.name) ? 125000 : 1000000);
            INFO(alg.name << " at " << degrees << " degrees");
            Image img = render_image(test_device(), s, rs);
            glm::dvec3 mean = image_mean(img);
            double Fo = fresnel_reflectance(std::cos(degrees * M_PI / 180.0), eta);
            for (int c = 0; c < 3; ++c) {
                // the coat's reflection of the environment (which a light tracer does not see)
                // and the base's light: in through the coat from every direction, out towards wo
                double diffuse = base[c] / (1.0 - fdr_int) * (1.0 - Fo) / (eta * eta) * through;
                double expected = (alg.light_paths_to_camera ? 0.0 : Fo) + diffuse;
                INFO("channel " << c << ": " << mean[c] << " against " << expected);
                CHECK(mean[c] == Approx(expected).epsilon(0.02));  // measured: within 0.9% (pm), 0.5% (path, ptracer)
            }
        }
    }
}

TEST_CASE("in a Cornell box of plastic, the photon mappers agree with the path tracer", "[render]") {
    // scenes/plastic.xml: a sphere, a textured nonlinear box and a half-reflecting box of
    // plastic. Each estimate weighs the coat at both ends: the photons' (their flux through the
    // coat) and the eye's (the hit point's albedo, and the final gather's rays each by the
    // coat towards them).
    Scene scene = load_scene(test_source_dir() + "/scenes/plastic.xml");
    const int n = 24;
    // the lower half of the film: the objects and the floor. The lamp's few pixels would
    // dominate the image's mean and their antialiasing its noise (2.5% at 16 spp of 24^2)
    auto render = [&](const std::string& algo, uint32_t passes, uint64_t photons) {
        return lower_half_mean(render_image(test_device(), scene, render_settings(algo).size(n).passes(passes).photons(photons)));
    };
    // path at 1024 spp read 0.3% above itself at 8192 (the coat's caustics: fireflies)
    glm::dvec3 ref = render(reference_algorithm().name, 4096, 0);
    struct Case { const char* algo; uint32_t passes; uint64_t photons; };
    // (the light tracer cannot see the coat's mirror reflection of the room: 2.5% darker here;
    // its diffuse part is the plane's test above)
    for (const Case& c : {Case{"pm", 16, 200000}, Case{"pm_accurate", 16, 200000}, Case{"sppm", 32, 100000}, Case{"pppm", 32, 100000}}) {
        glm::dvec3 m = render(c.algo, c.passes, c.photons);
        for (int ch = 0; ch < 3; ++ch) {
            INFO(c.algo << " channel " << ch << ": " << m[ch] << " against path's " << ref[ch]);
            // measured: pm 0.3%, pm_accurate 1.4%, pppm 1.3%, sppm 1.7% below path at 8192 spp
            CHECK(m[ch] == Approx(ref[ch]).epsilon(0.03));
        }
    }
}

TEST_CASE("a plastic floor lit only from a ceiling: the final gather weighs its rays by the coat", "[render]") {
    // the floor (plastic, [-1, 1]^2 at z = 0) seen from 1.2 above through a 45-degree view; a
    // white ceiling at z = 1.5 lit by a lamp beside the view that faces it (the floor sees the
    // lamp's back, which emits nothing): all of the floor's light comes by the ceiling, through
    // the gather rays of pm_accurate and fg1, each weighed by the coat's transmittance towards
    // it (left out, the floor read 5.5% brighter under both)
    std::string file = write_temp_file("plastic-ceiling.xml", std::string("<scene version=\"3.0.0\">\n") +
        "<sensor type=\"perspective\"><float name=\"fov\" value=\"45\"/><transform name=\"to_world\"><lookat origin=\"0,0,1.2\" target=\"0,0,0\" up=\"0,1,0\"/></transform>"
        "<film type=\"hdrfilm\"><integer name=\"width\" value=\"16\"/><integer name=\"height\" value=\"16\"/></film></sensor>\n"
        "<shape type=\"rectangle\">" + kPlastic + "</shape>\n"
        "<shape type=\"rectangle\"><transform name=\"to_world\"><rotate x=\"1\" angle=\"180\"/><scale value=\"3\"/><translate z=\"1.5\"/></transform>"
        "<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0.8\"/></bsdf></shape>\n"
        "<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"0.3\"/><translate x=\"2.2\" z=\"0.3\"/></transform>"
        "<emitter type=\"area\"><rgb name=\"radiance\" value=\"40\"/></emitter></shape>\n</scene>\n");
    Scene scene = load_scene(file);
    auto render = [&](const std::string& algo, uint32_t spp, uint64_t photons, int depth) {
        return image_mean(render_image(test_device(), scene, render_settings(algo).size(16).spp(spp).photons(photons).max_depth(depth)));
    };
    // fg1 follows one bounce past the floor: the path tracer to the same depth (3 segments)
    struct Case { const char* algo; int depth; };
    for (const Case& k : {Case{"fg1", 3}, Case{"pm_accurate", 8}}) {
        const char* algo = k.algo;
        glm::dvec3 ref = render(reference_algorithm().name, 2048, 0, k.depth);
        glm::dvec3 m = render(algo, 4, 200000, k.depth);
        for (int c = 0; c < 3; ++c) {
            INFO(algo << " channel " << c << ": " << m[c] << " against path's " << ref[c]);
            CHECK(m[c] == Approx(ref[c]).epsilon(0.03));
        }
    }
}

TEST_CASE("a hit point carries a plastic's coat in its normal's length, and a bare surface's normal none", "[unit]") {
    std::mt19937 rng(3);
    std::normal_distribution<float> g(0.0f, 1.0f);
    HitPoint storage;
    HitPointSink sink{&storage, 1u, 0u, 1u, 0u, 0u};
    Surface s{};
    int bare_with_coat = 0;
    for (int i = 0; i < 100000; ++i) {
        float3 n = normalize(MAKE_FLOAT3(g(rng), g(rng), g(rng)));
        sink.n = 0u;
        hit_point_store(&sink, s, n, f3s(1.0f), f3s(0.5f), 0, 0.0f);
        bare_with_coat += hit_point_coat(storage) != 0.0f;
        float3 back = hit_point_normal(storage);
        CHECK(std::fabs(dot(back, n) - 1.0f) < 1e-6f);
        if (i % 1000 == 0) {
            sink.n = 0u;
            hit_point_store(&sink, s, n, f3s(1.0f), f3s(0.5f), 0, 1.49f);
            CHECK(hit_point_coat(storage) == Approx(1.49f).epsilon(1e-5));
            CHECK(std::fabs(dot(hit_point_normal(storage), n) - 1.0f) < 1e-6f);
        }
    }
    CHECK(bare_with_coat == 0);
}

TEST_CASE("plastic's bad input: an index ratio past the closed form's range; flux=outgoing; a switch as a <boolean>", "[badinput]") {
    auto scene = [](const std::string& name, const std::string& bsdf, const std::string& integrator = "") {
        return write_temp_file(name, "<scene version=\"3.0.0\">" + integrator +
                                         "<sensor type=\"perspective\"><transform name=\"to_world\"><lookat origin=\"0,0,5\" target=\"0,0,0\"/></transform>"
                                         "<film type=\"hdrfilm\"><integer name=\"width\" value=\"8\"/><integer name=\"height\" value=\"8\"/></film></sensor>"
                                         "<shape type=\"sphere\">" + bsdf + "</shape><emitter type=\"constant\"/></scene>");
    };
    for (const char* ior : {"4.0", "0.4"}) {
        INFO("int_ior " << ior);
        CHECK_THROWS_WITH(load_scene(scene("plastic-ior.xml", std::string("<bsdf type=\"plastic\"><float name=\"int_ior\" value=\"") + ior + "\"/></bsdf>")),
                          Catch::Contains("int_ior / ext_ior") && Catch::Contains("plastic-ior.xml:"));
    }
    // an outgoing flux leaves the query's albedo out: Lambertian only
    Scene s = load_scene(scene("plastic-outgoing.xml", kPlastic));
    CHECK_THROWS_WITH(render_image(test_device(), s, render_settings("pm").size(8).spp(1).photons(1000).param("flux", "outgoing")),
                      Catch::Contains("flux=outgoing"));
    // a switch written as a scene file's <boolean>
    std::string out;
    std::string file = scene("switch.xml", kPlastic, "<integrator type=\"path\"><boolean name=\"envmap_sampling\" value=\"false\"/></integrator>");
    CHECK(run_caustic("info " + file + " --algo path", &out) == 0);
    INFO(out);
}
