// Mitsuba 3's principled BSDF (cl/principled.h): its evaluation against Mitsuba 3.9.1's own with
// every parameter away from its default, front and back side, radiance and importance; a
// chi-square test over the sphere of what the path tracer samples (the diffuse part by a cosine,
// the rest's mixture) against the evaluation, and of the rest's density against the pdf multiple
// importance sampling weighs it by; bad input; the algorithms on a principled plane in a
// uniform environment against the BSDF's own integral; and the light tracer against the path
// tracer through a spec_trans slab (the adjoint form).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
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
#include "common/input_error.h"
#include "render/algorithms.h"
#include "render/session.h"
#include "render/surface_pick.h"
#include "scene/gpu_scene.h"
#include "scene/scene.h"
#include "bsdf_sample.h"
#include "test_support.h"

using namespace caustic;

namespace {

Material principled(const std::string& name, const std::string& params) {
    Scene s = load_scene(write_temp_file(name, "<scene version=\"3.0.0\"><sensor type=\"perspective\"/><shape type=\"sphere\">"
                                               "<bsdf type=\"principled\">" + params + "</bsdf></shape></scene>"));
    GpuScene g = build_gpu_scene(s, 8, 8, 8, glm::dvec3(0.0));
    REQUIRE(g.materials.size() == 1);
    return g.materials[0];
}

Surface plane() {
    Surface s{};
    s.ng = s.ns = MAKE_FLOAT3(0.0f, 0.0f, 1.0f);
    s.dpdu = MAKE_FLOAT3(1.0f, 0.0f, 0.0f);
    return s;
}

float3 unit(double x, double y, double z) {
    double l = std::sqrt(x * x + y * y + z * z);
    return MAKE_FLOAT3((float)(x / l), (float)(y / l), (float)(z / l));
}

// f |cos| towards d seen from the viewer v, as the integrators add it up: the Scattering's
// diffuse part (through its Schlick factor towards d) and the rest.
float3 full_eval(const Material& m, float3 v, float3 d, int radiance_mode) {
    Surface s = plane();
    SceneRefs sr{};
    Scattering sc = material_scatter_sampled(m, s, v, radiance_mode, 0.5f, 0.5f);
    float3 diffuse = sc.diffuse * (coat_transmittance(sr, sc.coat, sc.n, d) * f_max(dot(sc.n, d), 0.0f) * CS_INV_PI);
    return diffuse + material_eval_rough(m, s, sc.n, dot(v, s.ng) > 0.0f, v, d, radiance_mode);
}

// every parameter away from its default (as the Mitsuba values below were made)
const char* kEvery = "<rgb name=\"base_color\" value=\"0.8, 0.3, 0.2\"/><float name=\"roughness\" value=\"0.4\"/>"
                     "<float name=\"metallic\" value=\"0.3\"/><float name=\"spec_tint\" value=\"0.4\"/>"
                     "<float name=\"anisotropic\" value=\"0.5\"/><float name=\"sheen\" value=\"0.7\"/>"
                     "<float name=\"sheen_tint\" value=\"0.3\"/><float name=\"clearcoat\" value=\"0.6\"/>"
                     "<float name=\"clearcoat_gloss\" value=\"0.7\"/><float name=\"spec_trans\" value=\"0.4\"/>";

}  // namespace

TEST_CASE("principled evaluates as Mitsuba 3.9.1's: every parameter, both sides, radiance and importance", "[unit]") {
    // Mitsuba 3.9.1 (scalar_rgb): eval (cosine included) for si.wi = v in the shading frame
    const float3 v = unit(0.3, 0.2, 0.93);
    const float3 d1 = unit(-0.4, 0.1, 0.91), d2 = unit(0.5, -0.6, 0.62), d3 = unit(0.2, 0.1, -0.97);
    struct Pair { float3 view, dir; int radiance; double value[3]; };
    struct Case { std::string params; std::vector<Pair> pairs; };
    const std::string every = kEvery;
    for (const Case& k : {
             Case{every + "<float name=\"eta\" value=\"1.45\"/>",
                  {Pair{v, d1, 1, {0.2162133, 0.0899300, 0.0646734}}, Pair{v, d2, 1, {0.0794323, 0.0306067, 0.0208416}},
                   Pair{v, d3, 1, {0.0011492, 0.0007037, 0.0005746}}, Pair{v, d3, 0, {0.0024162, 0.0014796, 0.0012081}},
                   // the back side: out through the surface, and reflected inside
                   Pair{d3, v, 1, {0.0023119, 0.0014157, 0.0011559}}, Pair{d3, unit(-0.1, 0.3, -0.9), 1, {0.0017335, 0.0017335, 0.0017335}}}},
             Case{every + "<float name=\"specular\" value=\"0.6\"/>",
                  {Pair{v, d1, 1, {0.2218777, 0.0935726, 0.0679116}}, Pair{v, d2, 1, {0.0800589, 0.0310103, 0.0212005}},
                   Pair{v, d3, 1, {0.0018559, 0.0011365, 0.0009279}}, Pair{v, d3, 0, {0.0045229, 0.0027697, 0.0022614}}}},
             Case{every + "<float name=\"eta\" value=\"1.45\"/><float name=\"flatness\" value=\"0.5\"/>",
                  {Pair{v, d1, 1, {0.2005361, 0.0840511, 0.0607541}}, Pair{v, d2, 1, {0.0728576, 0.0281412, 0.0191979}}}}}) {
        Material m = principled("principled.xml", k.params);
        for (const Pair& p : k.pairs) {
            float3 f = full_eval(m, p.view, p.dir, p.radiance);
            const float fv[3] = {f.x, f.y, f.z};
            for (int c = 0; c < 3; ++c) {
                INFO(k.params << "\nview (" << p.view.x << ", " << p.view.y << ", " << p.view.z << "), direction (" << p.dir.x << ", "
                              << p.dir.y << ", " << p.dir.z << ")" << (p.radiance ? "" : ", importance") << ", channel " << c << ": "
                              << fv[c] << " against " << p.value[c]);
                CHECK(fv[c] == Approx(p.value[c]).epsilon(1e-4));  // measured: within 3.7e-5
            }
        }
    }
    // the defaults, and a metal: one-sided (nothing seen from behind without spec_trans)
    Material m = principled("principled-default.xml", "");
    Scattering sc = material_scatter_sampled(m, plane(), d3, 1, 0.3f, 0.6f);
    CHECK(f3_is_black(sc.diffuse));
    CHECK(f3_is_black(full_eval(m, d3, unit(0.1, 0.2, -0.9), 1)));
}

TEST_CASE("principled: what the path tracer samples carries what the BSDF evaluates to, and the rest its pdf (chi-square)", "[unit]") {
    // Per bin of directions over the sphere, the mean sampled weight (the diffuse part by a
    // cosine sample, the rest by its mixture, chosen as choose_lobe chooses) against the integral
    // of f |cos| over the bin; and the rest's samples counted against the integral of
    // material_pdf_rough (which includes the choice against the diffuse part).
    const int nc = 32, np = 24, sub = 12, n = 300000;
    struct Case { std::string params; double view; };
    const std::string every = kEvery;
    for (const Case& k : {Case{every + "<float name=\"eta\" value=\"1.45\"/><float name=\"flatness\" value=\"0.3\"/>", 35},
                          Case{every + "<float name=\"eta\" value=\"1.45\"/>", 150},  // from inside
                          Case{"<rgb name=\"base_color\" value=\"0.9, 0.6, 0.3\"/><float name=\"metallic\" value=\"1\"/>"
                               "<float name=\"roughness\" value=\"0.3\"/><float name=\"anisotropic\" value=\"0.8\"/>", 60},
                          Case{"<float name=\"spec_trans\" value=\"1\"/><float name=\"roughness\" value=\"0.35\"/>", 20},
                          Case{"<float name=\"spec_trans\" value=\"1\"/><float name=\"roughness\" value=\"0.35\"/>", 130}}) {
        Material m = principled("principled-chi2.xml", k.params);
        Surface s = plane();
        SceneRefs sr{};
        float3 view = MAKE_FLOAT3((float)std::sin(k.view * M_PI / 180.0) * 0.8f, (float)std::sin(k.view * M_PI / 180.0) * 0.6f,
                                  (float)std::cos(k.view * M_PI / 180.0));
        int front = view.z > 0.0f;
        auto sample = [&](int i) { return path_bsdf_sample(m, s, view, sr, 7, i); };
        BinnedSampler t = binned_sampler_test(nc, np, sub, n, true, sample, [&](float3 d) { return (double)full_eval(m, view, d, 1).x; },
                                              [&](float3 d) { return (double)material_pdf_rough(m, s, front ? s.ns : -s.ns, front, view, d, 1); });
        double sampled_total = t.sampled_total, expected_total = t.expected_total, chi2 = t.weights.chi2, chi2_pdf = t.counts.chi2;
        int dof = t.weights.dof, dof_pdf = t.counts.dof;
        INFO(k.params << " view " << k.view << ": albedo sampled " << sampled_total << ", integrated " << expected_total << "; chi2 " << chi2
                      << " over " << dof << " bins; the rest's density: chi2 " << chi2_pdf << " over " << dof_pdf << " bins");
        CHECK(sampled_total == Approx(expected_total).epsilon(0.01));
        CHECK(chi2_p_value(chi2, dof) > 1e-4);
        CHECK(dof_pdf > 20);
        CHECK(chi2_p_value(chi2_pdf, dof_pdf) > 1e-4);
    }
}

TEST_CASE("a principled plane in a uniform environment: every algorithm sees the BSDF's integral, whitted its smooth counterpart", "[render]") {
    // every parameter but spec_trans away from its default (an opaque plane: no light from below)
    const std::string params = std::string(kEvery).substr(0, std::string(kEvery).find("<float name=\"spec_trans\"")) +
                               "<float name=\"flatness\" value=\"0.3\"/>";
    Material m = principled("principled-plane-bsdf.xml", params);
    for (double degrees : {20.0, 70.0}) {
        float3 view = MAKE_FLOAT3((float)std::sin(degrees * M_PI / 180.0), 0.0f, (float)std::cos(degrees * M_PI / 180.0));
        // the albedo: f cos over the hemisphere by a midpoint rule in (cos theta, phi)
        const int n = 400;
        glm::dvec3 albedo(0.0);
        for (int a = 0; a < n; ++a)
            for (int b = 0; b < n; ++b) {
                double z = (a + 0.5) / n, phi = (b + 0.5) / n * 2 * M_PI, r = std::sqrt(1 - z * z);
                float3 f = full_eval(m, view, MAKE_FLOAT3((float)(r * std::cos(phi)), (float)(r * std::sin(phi)), (float)z), 1);
                albedo += glm::dvec3(f.x, f.y, f.z) * (2 * M_PI / ((double)n * n));
            }
        // the smooth counterpart: its diffuse part, and its mirror carrying the lobes' Fresnel
        Scattering smooth = material_scatter(m, plane(), view, 1);
        double through = 0.0;
        for (int i = 0; i < 20000; ++i) through += (1.0 - 0.5 * schlick_weight((float)std::sqrt((i + 0.5) / 20000))) / 20000;
        Scene s = load_scene(uniform_sky_plane_scene("principled-plane.xml", "<bsdf type=\"principled\">" + params + "</bsdf>", degrees, 1.0, 0.1));
        for (const AlgorithmInfo& alg : algorithms()) {
            // the light tracer's connections meet the clearcoat's narrow lobe (alpha 0.03) rarely:
            // its mean swung by 1.5% from seed to seed at 10^6 paths, 4 x 10^6 here
            uint64_t photons = photons_per_pass(alg.name) ? 250000 : alg.light_paths_to_camera ? 4000000 : 1000000;
            RenderSettings rs = render_settings(alg.name).size(16).passes(16).photons(photons);
            glm::dvec3 mean = image_mean(render_image(test_device(), s, rs));
            for (int ch = 0; ch < 3; ++ch) {
                double expected = albedo[ch];
                if (alg.name == "whitted")
                    expected = f3_get(smooth.diffuse, ch) * through + f3_get(smooth.lobe[0].weight, ch);
                INFO(alg.name << " at " << degrees << " degrees, channel " << ch << ": " << mean[ch] << " against " << expected);
                CHECK(mean[ch] == Approx(expected).epsilon(alg.name == "ppm" ? 0.03 : 0.02));
            }
        }
    }
}

TEST_CASE("principled's bad input: eta and specular both, values outside [0, 1], a base colour above 1, an unknown parameter", "[badinput]") {
    struct Case { const char* params; const char* message; };
    for (const Case& k : {Case{"<float name=\"eta\" value=\"1.5\"/><float name=\"specular\" value=\"0.3\"/>", "either 'eta' or 'specular'"},
                          Case{"<float name=\"roughness\" value=\"-0.1\"/>", "'roughness' must lie in [0, 1]"},
                          Case{"<float name=\"clearcoat_gloss\" value=\"2\"/>", "'clearcoat_gloss' must lie in [0, 1]"},
                          Case{"<rgb name=\"base_color\" value=\"1.2, 0.5, 0.5\"/>", "'base_color' must lie in [0, 1]"},
                          Case{"<float name=\"eta\" value=\"0\"/>", "'eta' must lie in (0, 10]"},
                          Case{"<float name=\"clearcoat_sampling_rate\" value=\"-1\"/>", "must not be negative"},
                          Case{"<float name=\"sample_visible\" value=\"1\"/>", "has no parameter 'sample_visible'"}}) {
        std::string file = write_temp_file("principled-bad.xml", std::string("<scene version=\"3.0.0\"><sensor type=\"perspective\"/>\n"
                                                                             "<shape type=\"sphere\"><bsdf type=\"principled\">") +
                                                                     k.params + "</bsdf></shape></scene>");
        INFO(k.params);
        try {
            load_scene(file);
            FAIL("loaded");
        } catch (const InputError& e) {
            std::string what = e.what();
            INFO(what);
            CHECK(what.find(k.message) != std::string::npos);
            CHECK(what.find("principled-bad.xml:2") != std::string::npos);
        }
    }
    // Mitsuba's rules where spec_trans is on: eta 1 becomes 1.001, specular 0 becomes 0.001
    CHECK(principled("p.xml", "<float name=\"spec_trans\" value=\"1\"/><float name=\"eta\" value=\"1\"/>").int_ior == Approx(1.001f));
    CHECK(principled("p.xml", "<float name=\"spec_trans\" value=\"1\"/><float name=\"specular\" value=\"0\"/>").int_ior > 1.0f);
    CHECK(principled("p.xml", "<float name=\"specular\" value=\"0.5\"/>").int_ior == Approx(1.5f).epsilon(1e-5));
}

TEST_CASE("in the principled Cornell box, the photon mappers and the light tracer agree with the path tracer", "[render]") {
    // scenes/principled.xml: a partly transmissive sphere with every parameter set, a brushed
    // metal box, a textured box under a clearcoat, a flat floor. The lower half of the film (the
    // objects and the floor; the lamp's few pixels would dominate the mean)
    Scene scene = load_scene(test_source_dir() + "/scenes/principled.xml");
    const int n = 24;
    auto render = [&](const std::string& algo, uint32_t passes, uint64_t photons) {
        return lower_half_mean(render_image(test_device(), scene, render_settings(algo).size(n).passes(passes).photons(photons).seed(3)));
    };
    glm::dvec3 ref = render(reference_algorithm().name, 4096, 0);
    // photons stored only where absorbed (flux / P(absorbed)) against stored at every hit, the
    // same seed: the rest's sampled weight can reach 1, where a roulette capped at 1 absorbs
    // nothing, and that lost 2.3% here before the cap moved below 1 (PHOTON_ABSORBED_MOST_SURVIVAL)
    {
        RenderSettingsBuilder rs = render_settings("sppm").size(n).passes(64).photons(50000).seed(3);
        glm::dvec3 every = lower_half_mean(render_image(test_device(), scene, rs));
        glm::dvec3 absorbed = lower_half_mean(render_image(test_device(), scene, rs.param("store", "absorbed")));
        for (int ch = 0; ch < 3; ++ch) {
            INFO("sppm store=absorbed, channel " << ch << ": " << absorbed[ch] << " against every_hit's " << every[ch]);
            CHECK(absorbed[ch] == Approx(every[ch]).epsilon(0.01));
        }
    }
    struct Case { const char* algo; uint32_t passes; uint64_t photons; };
    for (const Case& c : {Case{"pm", 16, 400000}, Case{"pm_accurate", 16, 400000}, Case{"sppm", 64, 50000}, Case{"pppm", 64, 50000},
                          Case{"ptracer", 1, 4000000}}) {
        glm::dvec3 m = render(c.algo, c.passes, c.photons);
        for (int ch = 0; ch < 3; ++ch) {
            INFO(c.algo << " channel " << ch << ": " << m[ch] << " against path's " << ref[ch]);
            CHECK(m[ch] == Approx(ref[ch]).epsilon(0.03));
        }
    }
}

TEST_CASE("a rough principled glass slab, lit from above and from a lamp inside it: the light tracer equals the path tracer", "[render]") {
    // a spec_trans slab (roughness 0.3, eta 1.5) over a diffuse floor, seen from above at an
    // angle: the floor lit through it, and the floor seen through it. The light tracer's photons
    // refract (its sampled weights) and connect to the camera through the slab's rough faces (its
    // evaluations) in the importance form, the path tracer carries radiance. With the lamp above,
    // every path crosses the glass in and out and the two forms' eta^2 factors cancel; with the
    // lamp inside the slab (facing the floor) a path crosses once, and using the radiance form for
    // the photons would put the light tracer off by eta^2 = 2.25.
    auto scene = [](const std::string& lamp) {
        return R"(<scene version="3.0.0">
<sensor type="perspective"><float name="fov" value="40"/>
  <transform name="to_world"><lookat origin="0, 2.2, 2.2" target="0, 0.2, 0" up="0, 1, 0"/></transform></sensor>
<shape type="rectangle"><transform name="to_world"><scale value="1.5"/><rotate x="1" angle="-90"/></transform>
  <bsdf type="diffuse"><rgb name="reflectance" value="0.8"/></bsdf></shape>
<shape type="cube"><transform name="to_world"><scale x="0.6" y="0.06" z="0.6"/><translate y="0.5"/></transform>
  <bsdf type="principled"><rgb name="base_color" value="0.9, 0.8, 0.7"/><float name="spec_trans" value="1"/>
    <float name="roughness" value="0.3"/><float name="eta" value="1.5"/></bsdf></shape>
<shape type="rectangle"><transform name="to_world"><scale value="0.3"/><rotate x="1" angle="90"/><translate y=")" + lamp + R"("/></transform>
  <emitter type="area"><rgb name="radiance" value="20"/></emitter></shape>
</scene>)";
    };
    const int n = 32;
    auto mean_over = [](const Image& img, const std::vector<int>& pixels) {
        double sum = 0;
        for (int p : pixels)
            for (int c = 0; c < 3; ++c) sum += img.rgb[(size_t)p * 3 + c];
        return sum / (3.0 * pixels.size());
    };
    auto settings = [&](const char* algo, uint32_t seed) { return (RenderSettings)render_settings(algo).size(n).spp(4096).seed(seed).max_depth(64); };
    // the lamp above the slab, and inside it. Measured over ptracer seeds 3, 4, 5: lamp above,
    // the slab's pixels +1.5%, -1.3%, -0.3%, the floor's -0.9%, -0.2%, -0.6%; lamp inside, the
    // slab's pixels -4.2%, -1.3%, +0.3% (light that leaves the glass only through its rough top
    // face, a few connections carrying much of it), the floor's -1.0%, -0.6%, -0.9%
    for (const char* lamp : {"1.6", "0.5"}) {
        Scene s = load_scene(write_temp_file(std::string("principled-slab-") + lamp + ".xml", scene(lamp)));
        // the pixels whose camera ray meets the slab first, and the others (the floor)
        GpuScene g = build_gpu_scene(s, n, n, 8);
        std::vector<int> slab, floor;
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                SurfacePick pick = pick_surface(g, x, y);
                if (pick.hit) (s.materials[pick.material].type == SceneMaterial::Principled ? slab : floor).push_back(y * n + x);
            }
        REQUIRE(slab.size() > 100);
        Image path = render_image(test_device(), s, settings("path", 1)), pt = render_image(test_device(), s, settings("ptracer", 3));
        INFO("lamp at y = " << lamp << ": the slab's pixels: ptracer " << mean_over(pt, slab) << ", path " << mean_over(path, slab)
                            << "; the floor's: ptracer " << mean_over(pt, floor) << ", path " << mean_over(path, floor));
        CHECK(mean_over(pt, slab) == Approx(mean_over(path, slab)).epsilon(std::string(lamp) == "0.5" ? 0.06 : 0.03));
        CHECK(mean_over(pt, floor) == Approx(mean_over(path, floor)).epsilon(0.02));
    }
}
