// The path tracer (the unbiased reference): white furnaces at every scale and far from the
// origin, agreement with the analytic answers the Whitted tests use, and NaN injection.
#include <catch2/catch.hpp>

#include <glm/gtc/matrix_transform.hpp>
#include <map>

#include "common/prelude_cpp.h"
#include "cl/rng.h"
#include "render/image_io.h"
#include "render/session.h"
#include "test_support.h"

using namespace caustic;

namespace {

RenderSettings path_settings(int w, int h, uint32_t spp, uint32_t seed = 0) {
    return render_settings("path").size(w, h).spp(spp).seed(seed).max_depth(-1);
}

// A closed sphere, diffuse albedo 0.8, emitting 0.2 inwards: every path sees L = 0.2 / (1 - 0.8) = 1.
Scene furnace(double radius, glm::dvec3 centre) {
    Scene s = test_scene(16, 16, centre, centre + glm::dvec3(0, 0, -1), 70);
    int m = add_diffuse(s, glm::vec3(0.8f));
    add_sphere(s, centre, radius, m);
    SceneShape& sh = last_shape(s);
    sh.flip_normals = true;
    sh.emitter = true;
    sh.radiance = glm::vec3(0.2f);
    return s;
}

struct FurnaceResult { double mean = 0, max_abs_z = 0; };

// 32 independent batches of 4 samples give each pixel its own sample mean and variance (with
// fewer, the t distribution's tails would put some of the 768 values beyond |z| = 5 by chance).
FurnaceResult run_furnace(const Scene& s) {
    const int batches = 32;
    std::vector<Image> imgs;
    for (int b = 0; b < batches; ++b) imgs.push_back(render_image(test_device(), s, path_settings(16, 16, 4, 100 + b)));
    FurnaceResult r;
    size_t n = imgs[0].rgb.size();
    double total = 0;
    for (size_t i = 0; i < n; ++i) {
        double m = 0, m2 = 0;
        for (auto& im : imgs) { m += im.rgb[i]; m2 += (double)im.rgb[i] * im.rgb[i]; }
        m /= batches;
        double var = (m2 / batches - m * m) * batches / (batches - 1);
        double se = std::sqrt(std::max(var, 1e-12) / batches);
        r.max_abs_z = std::max(r.max_abs_z, std::fabs(m - 1.0) / se);
        total += m;
    }
    r.mean = total / n;
    return r;
}

}  // namespace

TEST_CASE("white furnace: every pixel converges to L = 1", "[render]") {
    FurnaceResult r = run_furnace(furnace(1.0, {0, 0, 0}));
    CHECK(r.mean == Approx(1.0).epsilon(0.005));
    CHECK(r.max_abs_z < 5.0);
}

TEST_CASE("white furnace at radii 1e-4 to 1e4 and 1e5 from the origin", "[stress]") {
    for (double radius : {1e-4, 1e-2, 1e2, 1e4}) {
        FurnaceResult r = run_furnace(furnace(radius, {0, 0, 0}));
        INFO("radius " << radius << ": mean " << r.mean << ", max |z| " << r.max_abs_z);
        CHECK(r.mean == Approx(1.0).epsilon(0.005));
        CHECK(r.max_abs_z < 5.0);
    }
    // Far from the origin, with the camera inside: the kernels see the scene relative to the camera
    // (build_gpu_scene), so the sphere is as precise as at the origin. In world space a float step
    // there is 1/128 of the radius and the estimate came out 2.5% low at 1e5, 0.4% at 1e4.
    for (double d : {1e4, 1e5}) {
        FurnaceResult r = run_furnace(furnace(1.0, {d, -d, d}));
        INFO("unit sphere at " << d << ": mean " << r.mean << ", max |z| " << r.max_abs_z);
        CHECK(r.mean == Approx(1.0).epsilon(0.005));
        CHECK(r.max_abs_z < 5.0);
    }
}

TEST_CASE("path tracing agrees with whitted where whitted is exact", "[render]") {
    // direct light only (max_depth 2) from a point light and an area light on a plane: the two
    // estimators must agree (whitted samples the area light alone, path adds MIS with the BSDF)
    Scene s = test_scene(32, 32, {0.3, -0.4, 3.0}, {0.0, 0.0, 0.0}, 50);
    int m = add_diffuse(s, glm::vec3(0.6f));
    add_rectangle(s, glm::scale(glm::dmat4(1.0), glm::dvec3(20.0)), m);
    int lm = add_diffuse(s, glm::vec3(0.0f));
    add_rectangle(s, glm::translate(glm::dmat4(1.0), glm::dvec3(-0.8, 0.5, 1.2)) * glm::rotate(glm::dmat4(1.0), M_PI, glm::dvec3(1, 0, 0)) *
                         glm::scale(glm::dmat4(1.0), glm::dvec3(0.3)), lm);
    last_shape(s).emitter = true;
    last_shape(s).radiance = glm::vec3(4.0f);
    add_point_light(s, {0.5, 0.0, 1.0}, glm::vec3(1.0f));
    RenderSettings w = render_settings("whitted").size(32).spp(64).max_depth(2);
    RenderSettings p = render_settings("path").size(32).spp(64).max_depth(2);
    Image iw = render_image(test_device(), s, w), ip = render_image(test_device(), s, p);
    double sw = 0, sp = 0;
    for (size_t i = 0; i < iw.rgb.size(); ++i) { sw += iw.rgb[i]; sp += ip.rgb[i]; }
    CHECK(sp / sw == Approx(1.0).epsilon(0.01));
}

TEST_CASE("glass spheres in the furnace: refraction, TIR and mixture conserve energy", "[render]") {
    for (int type = 0; type < 3; ++type) {
        Scene s = test_scene(16, 16, {0.0, 0.0, 3.0}, {0.0, 0.0, 0.0}, 40);
        SceneMaterial glass;
        glass.type = type == 0 ? SceneMaterial::Dielectric : (type == 1 ? SceneMaterial::ThinDielectric : SceneMaterial::Mixture);
        glass.int_ior = 1.5f;
        glass.ext_ior = 1.0f;
        if (type == 2) { glass.diffuse = glm::vec3(0.3f); glass.specular = glm::vec3(0.3f); glass.transmit = glm::vec3(0.4f); }
        add_sphere(s, {0, 0, 0}, 0.8, add_material(s, glass));
        s.env_radiance = glm::vec3(1.0f);
        Image img = render_image(test_device(), s, path_settings(16, 16, 64));
        double m = 0;
        for (float v : img.rgb) m += v;
        m /= img.rgb.size();
        INFO("material " << type);
        CHECK(m == Approx(1.0).epsilon(0.01));
    }
}

TEST_CASE("NaN injected into the throughput: no NaN pixel, every injected sample counted", "[stress]") {
    Scene s = furnace(1.0, {0, 0, 0});
    RenderSettings rs = path_settings(16, 16, 8, 5);
    const uint32_t period = 7;
    rs.kernel_defines.push_back("CS_TEST_NAN_PERIOD=" + std::to_string(period));
    uint64_t discarded = 0;
    Image img = render_image(test_device(), s, rs, &discarded);
    uint64_t expected = 0;
    for (uint32_t px = 0; px < 16 * 16; ++px)
        for (uint32_t k = 0; k < 8; ++k) expected += rng_stream(5, px, k).key % period == 0;
    CHECK(expected > 100);
    CHECK(discarded == expected);
    int bad = 0;
    double mean = 0;
    for (float v : img.rgb) { bad += !std::isfinite(v); mean += v; }
    CHECK(bad == 0);
    CHECK(mean / img.rgb.size() == Approx(1.0).epsilon(0.05));  // the kept samples are unbiased
}

TEST_CASE("the path tracer converges to the committed references", "[render]") {
    // scenes/refs/*-64.exr: 4096-spp path-traced references (scripts/accuracy.sh, seed 12345)
    // relMSE at 64 spp as measured (noise, mostly: the glass sphere's caustic is found only by
    // BSDF sampling); three times that is each scene's bound
    const std::map<std::string, double> bound = {{"cornell-box", 0.015}, {"cornell-spheres", 0.25}, {"glass-bunny", 0.005}};
    for (const char* name : {"cornell-box", "cornell-spheres", "glass-bunny"}) {
        Scene s = load_scene(test_source_dir() + "/scenes/" + name + ".xml");
        Image ref = read_image(test_source_dir() + "/scenes/refs/" + name + "-64.exr");
        RenderSettings rs = path_settings(64, 64, 64, 1);
        rs.max_depth = std::atoi(s.integrator_params["max_depth"].c_str());
        Image img = render_image(test_device(), s, rs);
        RefError e = reference_error(img, ref);
        INFO(name << ": mean ratio " << e.mean_ratio << ", relMSE " << e.relmse);
        // 262,144 paths: the image mean is known to a few tenths of a percent
        CHECK(e.mean_ratio == Approx(1.0).epsilon(0.015));
        CHECK(e.relmse < bound.at(name));
    }
}
