// Conductors with a complex index of refraction (Mitsuba 3's conductor and roughconductor with
// eta and k, or a named material): the Fresnel reflectance against complex arithmetic, the named
// table against Mitsuba's own values, and every algorithm's image of a gold plane in a uniform
// environment against the reflectance at the viewing angle.
#include <catch2/catch.hpp>

#include <cmath>
#include <complex>

#include "common/prelude_cpp.h"
#include "cl/features.h"
#include "cl/math.h"
#include "cl/types.h"
#include "cl/ray.h"
#include "cl/intersect.h"
#include "cl/surface.h"
#include "cl/microfacet.h"
#include "cl/materials.h"
#include "render/algorithms.h"
#include "render/image_io.h"
#include "render/session.h"
#include "scene/conductor_iors.h"
#include "scene/scene.h"
#include "test_support.h"

using namespace caustic;

namespace {

// The unpolarised reflectance of the interface from vacuum into eta + i k at cos_i, from the
// amplitude ratios in complex arithmetic (double)
double fresnel_reference(double cos_i, double eta, double k) {
    std::complex<double> n(eta, k), n2 = n * n;
    std::complex<double> t = std::sqrt(n2 - (1.0 - cos_i * cos_i));
    std::complex<double> rs = (cos_i - t) / (cos_i + t), rp = (n2 * cos_i - t) / (n2 * cos_i + t);
    return 0.5 * (std::norm(rs) + std::norm(rp));
}


const char* kGold = "<bsdf type=\"conductor\"><string name=\"material\" value=\"Au\"/></bsdf>";

}  // namespace

TEST_CASE("conductor Fresnel: the closed form equals complex arithmetic; the mirror reflects everything", "[unit]") {
    double worst = 0;
    for (double eta : {0.05, 0.2, 0.6, 1.0, 1.5, 3.0})
        for (double k : {0.0, 0.3, 1.0, 2.5, 4.0, 9.0})
            for (int i = 0; i <= 40; ++i) {
                // no conductor: no interface, or a dielectric seen from its denser side, whose reflectance turns
                // to total at the critical angle (the closed form's square root is ill-conditioned there)
                if (k == 0.0 && eta <= 1.0) continue;
                double c = i / 40.0;
                double f = fresnel_conductor_1((float)c, (float)eta, (float)k), ref = fresnel_reference(c, eta, k);
                worst = std::max(worst, std::fabs(f - ref));
                INFO("eta " << eta << " k " << k << " cos " << c << ": " << f << " against " << ref);
                REQUIRE(std::fabs(f - ref) < 2e-5);
            }
    INFO("largest difference " << worst);
    // at normal incidence ((eta - 1)^2 + k^2) / ((eta + 1)^2 + k^2); at grazing incidence 1
    CHECK(fresnel_conductor_1(1.0f, 0.2f, 3.0f) == Approx((0.64 + 9.0) / (1.44 + 9.0)).epsilon(1e-5));
    CHECK(fresnel_conductor_1(0.0f, 0.2f, 3.0f) == Approx(1.0).epsilon(1e-6));
    // k = 0 is a dielectric seen from outside
    float cos_t;
    CHECK(fresnel_conductor_1(0.6f, 1.5f, 0.0f) == Approx(fresnel_dielectric(0.6f, 1.5f, &cos_t)).epsilon(1e-5));
    // Mitsuba's defaults eta 0, k 1 reflect everything at every angle; eta = k = 0 stays finite
    for (float c : {0.0f, 0.3f, 1.0f}) {
        CHECK(fresnel_conductor_1(c, 0.0f, 1.0f) == Approx(1.0).epsilon(1e-6));
        float f = fresnel_conductor_1(c, 0.0f, 0.0f);
        CHECK((std::isfinite(f) && f >= 0.0f && f <= 1.0f));
    }
    // the perfect mirror (no complex index) is its specular_reflectance exactly
    Material m{};
    m.type = MAT_CONDUCTOR;
    m.specular = MAKE_FLOAT4(0.3f, 0.6f, 0.9f, 0.0f);
    float3 r = conductor_reflectance(m, 0.2f);
    CHECK((r.x == 0.3f && r.y == 0.6f && r.z == 0.9f));
}

TEST_CASE("named conductors carry Mitsuba 3.9.1's eta and k; eta and k as given; the mirror without", "[scene]") {
    auto material = [](const std::string& name, const std::string& bsdf) {
        Scene s = load_scene(write_temp_file(name, "<scene version=\"3.0.0\"><sensor type=\"perspective\"/><shape type=\"sphere\">" + bsdf +
                                                       "</shape></scene>"));
        REQUIRE(s.materials.size() == 1);
        return s.materials[0];
    };
    // the values Mitsuba 3.9.1 (scalar_rgb) reports for a conductor of material Au
    SceneMaterial au = material("au.xml", kGold);
    CHECK(au.complex_ior);
    const double eta[3] = {0.143036, 0.375307, 1.44205}, k[3] = {3.983, 2.38556, 1.60336};
    for (int c = 0; c < 3; ++c) {
        CHECK(au.eta[c] == Approx(eta[c]).epsilon(1e-5));
        CHECK(au.k[c] == Approx(k[c]).epsilon(1e-5));
    }
    SceneMaterial cu = material("cu.xml", "<bsdf type=\"roughconductor\"><string name=\"distribution\" value=\"ggx\"/><string name=\"material\" value=\"Cu\"/></bsdf>");
    CHECK(cu.type == SceneMaterial::RoughConductor);
    CHECK(cu.eta == find_conductor_ior("Cu")->eta);
    SceneMaterial given = material("eta.xml", "<bsdf type=\"conductor\"><rgb name=\"eta\" value=\"0.2, 0.9, 1.1\"/><float name=\"k\" value=\"3\"/></bsdf>");
    CHECK((given.complex_ior && given.eta == glm::vec3(0.2f, 0.9f, 1.1f) && given.k == glm::vec3(3.0f)));
    SceneMaterial k_only = material("k.xml", "<bsdf type=\"conductor\"><float name=\"k\" value=\"2\"/></bsdf>");
    CHECK((k_only.complex_ior && k_only.eta == glm::vec3(0.0f) && k_only.k == glm::vec3(2.0f)));
    SceneMaterial mirror = material("mirror.xml", "<bsdf type=\"conductor\"/>");
    CHECK(!mirror.complex_ior);
    // every name of the table loads, with finite, non-negative values
    std::string names = conductor_ior_names();
    int count = 0;
    for (size_t b = 0; b < names.size(); ++count) {
        size_t e = names.find(", ", b);
        std::string n = names.substr(b, e == std::string::npos ? std::string::npos : e - b);
        const ConductorIor* c = find_conductor_ior(n);
        INFO(n);
        REQUIRE(c);
        for (int i = 0; i < 3; ++i) CHECK((std::isfinite(c->eta[i]) && c->eta[i] >= 0 && std::isfinite(c->k[i]) && c->k[i] >= 0));
        b = e == std::string::npos ? names.size() : e + 2;
    }
    CHECK(count == 71);  // every pair of spectra in Mitsuba 3.9.1's data/ior
    CHECK(find_conductor_ior("au") == nullptr);  // names are case-sensitive, as in Mitsuba
}

TEST_CASE("every algorithm sees a gold plane in a uniform environment as its Fresnel reflectance", "[render]") {
    const ConductorIor* au = find_conductor_ior("Au");
    REQUIRE(au);
    for (const AlgorithmInfo& alg : algorithms()) {
        // a light tracer never reaches a pinhole camera through a mirror
        if (alg.light_paths_to_camera) continue;
        for (double degrees : {20.0, 75.0}) {
            Scene s = load_scene(uniform_sky_plane_scene("gold.xml", kGold, degrees));
            RenderSettings rs = render_settings(alg.name).size(16).passes(2).photons(1000);
            Image img = render_image(test_device(), s, rs);
            glm::dvec3 mean = image_mean(img);
            for (int c = 0; c < 3; ++c) {
                double expected = fresnel_reference(std::cos(degrees * M_PI / 180.0), au->eta[c], au->k[c]);
                INFO(alg.name << " at " << degrees << " degrees, channel " << c << ": " << mean[c] << " against " << expected);
                // a 1-degree field of view: the angle varies by half a degree across the image
                CHECK(mean[c] == Approx(expected).epsilon(0.003));
            }
        }
    }
}

TEST_CASE("a rough gold plane: path, ptracer and sppm see its Fresnel reflectance; the roughness darkens it", "[render]") {
    auto rough = [](const std::string& ior) {
        return "<bsdf type=\"roughconductor\"><string name=\"distribution\" value=\"ggx\"/><float name=\"alpha\" value=\"0.4\"/>" + ior + "</bsdf>";
    };
    // a large plane seen at 70 degrees from its normal through a 20-degree field of view (all of
    // the view on the plane: a light tracer does not see the environment itself), whose light
    // the light tracer's photons find often enough
    Scene gold = load_scene(uniform_sky_plane_scene("rough-gold.xml", rough("<string name=\"material\" value=\"Au\"/>"), 70.0, 20.0, 10.0));
    Scene mirror = load_scene(uniform_sky_plane_scene("rough-mirror.xml", rough(""), 70.0, 20.0, 10.0));
    Scene smooth = load_scene(uniform_sky_plane_scene("smooth-gold.xml", kGold, 70.0, 20.0, 10.0));
    auto render = [&](const Scene& s, const char* algo, uint32_t spp, uint32_t seed, uint64_t photons) {
        return render_image(test_device(), s, render_settings(algo).size(16).passes(spp).seed(seed).photons(photons));
    };
    glm::dvec3 path = image_mean(render(gold, "path", 256, 1, 0)), path_ratio = path / image_mean(render(mirror, "path", 256, 1, 0));
    glm::dvec3 sppm = image_mean(render(gold, "sppm", 64, 3, 20000)), smooth_path = image_mean(render(smooth, "path", 4, 1, 0));
    // the light tracer's image of this plane is noisy (its grazing side by 10% from seed to seed
    // at 1,024 passes), its gold against its mirror less so: the same photons, whose paths the
    // Fresnel factor does not move
    glm::dvec3 pt_ratio = image_mean(render(gold, "ptracer", 4096, 2, 0)) / image_mean(render(mirror, "ptracer", 4096, 2, 0));
    for (int c = 0; c < 3; ++c) {
        INFO("channel " << c << ": path " << path[c] << " (against its mirror " << path_ratio[c] << "), ptracer against its mirror "
                        << pt_ratio[c] << ", sppm " << sppm[c] << ", the smooth plane " << smooth_path[c]);
        CHECK(pt_ratio[c] == Approx(path_ratio[c]).epsilon(0.02));  // within 1.1% under seeds 2, 5, 9
        CHECK(sppm[c] == Approx(path[c]).epsilon(0.02));
        CHECK(path_ratio[c] < 1.0);
        CHECK(path[c] < smooth_path[c]);  // the shadowing, and each facet's own Fresnel
        CHECK(path[c] > 0.5 * smooth_path[c]);
    }
}

TEST_CASE("photons reflected by a gold mirror carry its Fresnel reflectance: a spot light's caustic, gold against the mirror", "[render]") {
    // a narrow spot light meets a conductor plane at 45 degrees; the reflected beam lights a
    // diffuse screen the spot itself does not reach, seen by the camera. Only light paths carry
    // this light (a camera path cannot reach a point light through a mirror): per algorithm that
    // sees it, the screen under gold against the screen under the perfect mirror, from the same
    // seed, is gold's reflectance at 45 degrees (the cone spans 35-55 degrees: F varies by 1%)
    auto scene = [](const std::string& name, const std::string& ior) {
        return load_scene(write_temp_file(name, std::string("<scene version=\"3.0.0\">\n") +
            "<sensor type=\"perspective\"><float name=\"fov\" value=\"30\"/>\n"
            "<transform name=\"to_world\"><lookat origin=\"0, 0, 1.5\" target=\"1.5, 0, 1.5\" up=\"0, 0, 1\"/></transform>\n"
            "<film type=\"hdrfilm\"><integer name=\"width\" value=\"16\"/><integer name=\"height\" value=\"16\"/></film></sensor>\n"
            "<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"3\"/></transform>"
            "<bsdf type=\"conductor\">" + ior + "</bsdf></shape>\n"
            "<shape type=\"rectangle\"><transform name=\"to_world\"><rotate y=\"1\" angle=\"-90\"/><translate x=\"1.5\" z=\"1.5\"/></transform>"
            "<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0.8\"/></bsdf></shape>\n"
            "<emitter type=\"spot\"><float name=\"cutoff_angle\" value=\"10\"/><float name=\"beam_width\" value=\"8\"/>"
            "<rgb name=\"intensity\" value=\"20\"/>"
            "<transform name=\"to_world\"><lookat origin=\"-1, 0, 1\" target=\"0, 0, 0\" up=\"0, 0, 1\"/></transform></emitter>\n</scene>\n"));
    };
    Scene gold = scene("caustic-gold.xml", "<string name=\"material\" value=\"Au\"/>"), mirror = scene("caustic-mirror.xml", "");
    const ConductorIor* au = find_conductor_ior("Au");
    int seen = 0;
    for (const AlgorithmInfo& alg : algorithms()) {
        RenderSettings rs = render_settings(alg.name).size(16).passes(8).photons(200000).seed(5);
        glm::dvec3 g = image_mean(render_image(test_device(), gold, rs)), m = image_mean(render_image(test_device(), mirror, rs));
        INFO(alg.name << ": gold " << g.x << ", " << g.y << ", " << g.z << "; the mirror " << m.x);
        if (!(m.x > 1e-3)) {
            CHECK(g.x < 1e-6);  // an algorithm that cannot see the caustic sees it under neither
            continue;
        }
        ++seen;
        for (int c = 0; c < 3; ++c) CHECK(g[c] / m[c] == Approx(fresnel_reference(std::sqrt(0.5), au->eta[c], au->k[c])).epsilon(0.03));
    }
    CHECK(seen >= 5);  // the photon maps and the light tracer
}

TEST_CASE("eta and k as textures: one texel of gold renders as gold; two texels, gold and copper, each half as its constant", "[render]") {
    const ConductorIor* au = find_conductor_ior("Au");
    const ConductorIor* cu = find_conductor_ior("Cu");
    REQUIRE((au && cu));
    // float EXRs of eta and of k: texel 0 gold, texel 1 (where there are two) copper
    auto texture = [&](const std::string& name, bool two, bool of_k) {
        Image img;
        img.width = two ? 2 : 1;
        img.height = 1;
        for (const ConductorIor* c : {au, cu}) {
            if (c == cu && !two) break;
            for (int i = 0; i < 3; ++i) img.rgb.push_back(of_k ? c->k[i] : c->eta[i]);
        }
        std::string path = test_temp_dir() + "/" + name;
        write_image(path, img, {}, 0.0);
        return "<texture type=\"bitmap\" name=\"" + std::string(of_k ? "k" : "eta") + "\"><string name=\"filename\" value=\"" + path +
               "\"/><string name=\"filter_type\" value=\"nearest\"/></texture>";
    };
    auto render = [&](const std::string& name, const std::string& ior) {
        // the plane at 60 degrees through a 2-degree field of view: the film's left half sees
        // u < 0.5 (texel 0), its right half u > 0.5
        Scene s = load_scene(uniform_sky_plane_scene(name, "<bsdf type=\"conductor\">" + ior + "</bsdf>", 60.0, 2.0));
        return render_image(test_device(), s, render_settings(reference_algorithm().name).size(16).spp(2));
    };
    auto named = [](const char* n) { return std::string("<string name=\"material\" value=\"") + n + "\"/>"; };
    Image gold = render("au-constant.xml", named("Au")), copper = render("cu-constant.xml", named("Cu"));
    Image one = render("au-texture.xml", texture("au-eta.exr", false, false) + texture("au-k.exr", false, true));
    Image two = render("au-cu-texture.xml", texture("au-cu-eta.exr", true, false) + texture("au-cu-k.exr", true, true));
    // eta textured and k constant: the k of the texture's gold
    Image mixed = render("au-mixed.xml", texture("au-eta2.exr", false, false) + "<rgb name=\"k\" value=\"" + std::to_string(au->k[0]) + ", " +
                                             std::to_string(au->k[1]) + ", " + std::to_string(au->k[2]) + "\"/>");
    REQUIRE(gold.rgb.size() == one.rgb.size());
    double worst_one = 0.0, worst_two = 0.0, worst_mixed = 0.0;
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
            if (x == 7 || x == 8) continue;  // the pixels the texel boundary may cross
            for (int c = 0; c < 3; ++c) {
                size_t i = (size_t(y) * 16 + x) * 3 + c;
                double against = (x < 8 ? gold : copper).rgb[i];
                // float texels, nearest: equal but for rounding
                worst_one = std::max(worst_one, std::fabs(double(one.rgb[i]) - gold.rgb[i]) / gold.rgb[i]);
                worst_two = std::max(worst_two, std::fabs(two.rgb[i] - against) / against);
                worst_mixed = std::max(worst_mixed, std::fabs(double(mixed.rgb[i]) - gold.rgb[i]) / gold.rgb[i]);
            }
        }
    INFO("worst relative difference: one texel " << worst_one << ", gold and copper " << worst_two << ", eta only " << worst_mixed);
    CHECK(worst_one < 2e-3);
    CHECK(worst_two < 2e-3);
    CHECK(worst_mixed < 2e-3);
    // copper is not gold: the test can tell them apart
    CHECK(std::fabs(gold.rgb[2] - copper.rgb[2]) > 0.05 * gold.rgb[2]);
    // a texture and a named material at once is refused
    std::string both = uniform_sky_plane_scene("au-both.xml", "<bsdf type=\"conductor\">" + named("Au") + texture("au-eta3.exr", false, false) + "</bsdf>", 60.0);
    CHECK_THROWS_WITH(load_scene(both), Catch::Contains("not both"));
}
