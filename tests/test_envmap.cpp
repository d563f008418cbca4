// The environment map (Mitsuba 3's envmap): its lookup follows Mitsuba's conventions (u, v, the
// half-texel offset, the periodic column, the rotation); its sampler's stated density is the one
// envmap_pdf gives and integrates to one, and radiance over density estimates the map's integral;
// an envmap of one colour renders as the constant emitter under every algorithm; under a map with
// a sun, the path tracer agrees with itself with and without sampling the map, and every other
// algorithm agrees with it (the photons carry the map's power); bad maps are refused.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "common/prelude_cpp.h"
#include "cl/envmap.h"
#include "common/input_error.h"
#include "render/algorithms.h"
#include "render/image_io.h"
#include "render/session.h"
#include "scene/envmap_tables.h"
#include "scene/gpu_scene.h"
#include "test_support.h"

using namespace caustic;

namespace {

// A W x H float EXR of `sky` everywhere but the texels `bright` gives (x, y, value).
struct Texel { int x, y; float value; };
std::string write_map(const std::string& name, int w, int h, float sky, const std::vector<Texel>& bright = {}) {
    Image img{w, h, std::vector<float>((size_t)w * h * 3, sky)};
    for (const Texel& t : bright)
        for (int c = 0; c < 3; ++c) img.rgb[((size_t)t.y * w + t.x) * 3 + c] = t.value;
    std::string path = test_temp_dir() + "/" + name;
    write_image(path, img, {}, 0.0);
    return path;
}

std::string envmap_xml(const std::string& file, const std::string& transform = "", const std::string& extra = "") {
    return "<emitter type=\"envmap\"><string name=\"filename\" value=\"" + file + "\"/>" + extra +
           (transform.empty() ? "" : "<transform name=\"to_world\">" + transform + "</transform>") + "</emitter>\n";
}

// The kernels' view of a flattened scene, for calling cl/envmap.h on the host.
SceneRefs refs_of(const GpuScene& g) {
    SceneRefs sr;
    sr.info = &g.info;
#define CS_TEST_ARRAY_(T, name) sr.name = g.name.data();
    CS_SCENE_ARRAYS(CS_TEST_ARRAY_)
#undef CS_TEST_ARRAY_
    return sr;
}

// The direction of map coordinates (u, v) in the map's frame (Mitsuba's uv_to_direction).
float3 map_direction(double u, double v) {
    double phi = 2.0 * M_PI * u, theta = M_PI * v;
    return MAKE_FLOAT3((float)(std::sin(phi) * std::sin(theta)), (float)std::cos(theta), (float)(-std::cos(phi) * std::sin(theta)));
}

// A scene of nothing but a far-away speck and the map (a scene needs a shape).
GpuScene map_scene(const std::string& name, const std::string& env) {
    Scene s = load_scene(write_temp_file(name, "<scene version=\"3.0.0\"><sensor type=\"perspective\"/>"
                                               "<shape type=\"sphere\"><point name=\"center\" x=\"0\" y=\"0\" z=\"-100\"/><float name=\"radius\" value=\"0.01\"/></shape>" +
                                                   env + "</scene>"));
    return build_gpu_scene(s, 8, 8, 8, glm::dvec3(0.0));
}

}  // namespace

TEST_CASE("the envmap's lookup is Mitsuba's: u = atan2(x, -z) / 2 pi, v = acos(y) / pi, texel centres at (i + 1/2) / W and j / (H - 1)", "[unit]") {
    // 8 x 4 texels of 0.1; texel (2, 1) 10; row 1's last and first texels 4 and 2 (the seam)
    std::string file = write_map("conventions.exr", 8, 4, 0.1f, {{2, 1, 10.0f}, {7, 1, 4.0f}, {0, 1, 2.0f}});
    for (double turn : {0.0, 90.0}) {
        INFO("to_world turned " << turn << " degrees about +Y");
        GpuScene g = map_scene("conventions.xml", envmap_xml(file, "<rotate y=\"1\" angle=\"" + std::to_string(turn) + "\"/>"));
        REQUIRE(g.info.env_texture >= 0);
        SceneRefs sr = refs_of(g);
        double c = std::cos(turn * M_PI / 180.0), s = std::sin(turn * M_PI / 180.0);
        // map frame to world: the rotation about +Y (x' = c x + s z, z' = -s x + c z)
        auto world = [&](double u, double v) {
            float3 l = map_direction(u, v);
            return MAKE_FLOAT3((float)(c * l.x + s * l.z), l.y, (float)(-s * l.x + c * l.z));
        };
        auto at = [&](double u, double v) { return (double)envmap_eval(sr, g.info, world(u, v)).x; };
        CHECK(at(2.5 / 8, 1.0 / 3) == Approx(10.0).epsilon(1e-4));           // the texel's centre
        CHECK(at(3.0 / 8, 1.0 / 3) == Approx((10.0 + 0.1) / 2).epsilon(1e-4));  // halfway to the next column
        CHECK(at(2.5 / 8, 1.0 / 6) == Approx((10.0 + 0.1) / 2).epsilon(1e-4));  // halfway to the row above
        CHECK(at(0.0, 1.0 / 3) == Approx(3.0).epsilon(1e-4));                 // the seam: the last and the first column
        CHECK(at(0.999, 1.0 / 3) == Approx(4.0 + (2.0 - 4.0) * 0.492).epsilon(1e-3));
        CHECK(at(0.3, 0.0) == Approx(0.1).epsilon(1e-4));                     // the pole: row 0
        CHECK(at(0.3, 1.0) == Approx(0.1).epsilon(1e-4));
    }
    // scale multiplies
    GpuScene g = map_scene("scaled.xml", envmap_xml(file, "", "<float name=\"scale\" value=\"3\"/>"));
    CHECK(envmap_eval(refs_of(g), g.info, map_direction(2.5 / 8, 1.0 / 3)).x == Approx(30.0).epsilon(1e-4));
}

TEST_CASE("envmap sampling: the density it states is envmap_pdf's and integrates to one; radiance / density estimates the map's integral", "[unit]") {
    // a sun in the northern half and a bright patch in the southern (whose rows are drawn from
    // the south pole: both halves' weights are checked)
    const std::string sun = write_map("sun.exr", 32, 16, 0.2f, {{10, 4, 40.0f}, {11, 4, 40.0f}, {10, 5, 40.0f}, {11, 5, 40.0f},
                                                                 {22, 11, 15.0f}, {23, 11, 15.0f}, {22, 12, 15.0f}});
    for (const std::string& file : {sun, test_source_dir() + "/scenes/textures/sky.exr"}) {
        INFO(file);
        GpuScene g = map_scene("sampling.xml", envmap_xml(file, "<rotate x=\"1\" y=\"1\" angle=\"30\"/>"));
        SceneRefs sr = refs_of(g);
        Scene scene = load_scene(write_temp_file("sampling-tables.xml", "<scene version=\"3.0.0\"><sensor type=\"perspective\"/><shape type=\"sphere\"/>" +
                                                                            envmap_xml(file) + "</scene>"));
        glm::dvec3 integral = build_envmap_tables(scene.textures[scene.envmap.texture], 1.0).integral;
        // the integrals by quadrature over the sphere (a fine grid in phi and cos theta)
        const int nq = 1024;
        double pdf_sum = 0.0, radiance_sum = 0.0;
        for (int j = 0; j < nq; ++j)
            for (int i = 0; i < 2 * nq; ++i) {
                double z = 1.0 - 2.0 * (j + 0.5) / nq, r = std::sqrt(1.0 - z * z), phi = M_PI * (i + 0.5) / nq;
                float3 d = MAKE_FLOAT3((float)(r * std::cos(phi)), (float)z, (float)(r * std::sin(phi)));
                double dw = 4.0 * M_PI / (2.0 * nq * nq);
                pdf_sum += envmap_pdf(sr, g.info, d) * dw;
                radiance_sum += envmap_eval(sr, g.info, d).y * dw;
            }
        CHECK(pdf_sum == Approx(1.0).epsilon(0.005));
        CHECK(radiance_sum == Approx(integral.y).epsilon(0.005));
        std::mt19937 rng(7);
        std::uniform_real_distribution<float> uni(0.0f, 1.0f);
        const int n = 200000;
        int failed = 0, pdf_mismatch = 0, radiance_mismatch = 0;
        double estimate = 0.0;
        for (int k = 0; k < n; ++k) {
            float3 wi, radiance;
            float pdf;
            if (!envmap_sample(sr, g.info, uni(rng), uni(rng), &wi, &pdf, &radiance)) { ++failed; continue; }
            float stated = envmap_pdf(sr, g.info, wi);
            pdf_mismatch += std::fabs(stated / pdf - 1.0f) > 1e-3f;
            radiance_mismatch += std::fabs(radiance.y - envmap_eval(sr, g.info, wi).y) > 1e-3f * radiance.y;
            estimate += radiance.y / pdf / n;
        }
        INFO(failed << " failed draws, " << pdf_mismatch << " with another density, " << radiance_mismatch << " another radiance; estimate "
                    << estimate << " against " << integral.y);
        CHECK(failed == 0);
        // a draw on a cell's edge may be given to its neighbour by rounding
        CHECK(pdf_mismatch <= n / 10000);
        // the draw's radiance comes from its own cell weights, a ray's lookup through atan2 and
        // acos of the direction: their rounding at the sun's edge (1200 beside 0.5 within a
        // texel of the shipped sky) moves the bilinear value by more than 1e-3 in 0.11% of draws
        CHECK(radiance_mismatch <= n / 500);
        // radiance / pdf varies by the bilinear radiance within a cell: within 1% at 200,000 draws
        CHECK(estimate == Approx(integral.y).epsilon(0.01));
    }
}

namespace {

// The top-down floor (reflectance 0.8, [-1, 1]^2 at z = 0) under `env`, with a diffuse ball
// above it when `ball`; the map's +Y turned to the floor's normal +Z.
std::string floor_scene(const std::string& name, const std::string& env, bool ball, int n) {
    std::string body = "<shape type=\"rectangle\"><bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0.8\"/></bsdf></shape>\n" + env;
    if (ball)
        body += "<shape type=\"sphere\"><point name=\"center\" x=\"0\" y=\"0\" z=\"0.6\"/><float name=\"radius\" value=\"0.3\"/>"
                "<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0.5\"/></bsdf></shape>\n";
    return write_top_down_scene(name, body, n);
}
const char* kUp = "<rotate x=\"1\" angle=\"90\"/>";

// The mean of the green channel over the film's central half (the photon estimates darken the
// floor's edges).
double centre_mean(const Image& img) {
    double sum = 0.0;
    int count = 0;
    for (int y = img.height / 4; y < img.height * 3 / 4; ++y)
        for (int x = img.width / 4; x < img.width * 3 / 4; ++x, ++count) sum += img.rgb[((size_t)y * img.width + x) * 3 + 1];
    return sum / count;
}

// The mean over each of 4 x 4 cells of the central half.
std::vector<double> cells(const Image& img) {
    std::vector<double> c(16, 0.0);
    int q = img.width / 8;
    for (int y = img.height / 4; y < img.height * 3 / 4; ++y)
        for (int x = img.width / 4; x < img.width * 3 / 4; ++x)
            c[((y - img.height / 4) / q) * 4 + (x - img.width / 4) / q] += img.rgb[((size_t)y * img.width + x) * 3 + 1] / (q * q);
    return c;
}

Image render(const std::string& path, const std::string& algo, int n, uint32_t spp, uint64_t photons, const Params& params = {}) {
    return render_image(test_device(), load_scene(path), render_settings(algo).size(n).passes(spp).photons(photons).params(params));
}

}  // namespace

TEST_CASE("an envmap of one colour renders as the constant emitter, under every algorithm", "[render]") {
    const int n = 32;
    std::string uniform = floor_scene("env-uniform.xml", envmap_xml(write_map("half.exr", 8, 4, 0.5f), kUp), false, n);
    std::string constant = floor_scene("env-constant.xml", "<emitter type=\"constant\"><rgb name=\"radiance\" value=\"0.5\"/></emitter>", false, n);
    for (const AlgorithmInfo& alg : algorithms()) {
        INFO(alg.name);
        // pm's one map: 3.1% low at 200,000 photons (its noise over the centre), 400,000 here;
        // the progressive ones 1.6 million in all
        uint64_t photons = photons_per_pass(alg.name) ? 100000 : 400000;
        double a = centre_mean(render(uniform, alg.name, n, 16, photons)), k = centre_mean(render(constant, alg.name, n, 16, photons));
        INFO("envmap " << a << ", constant " << k << ", exact 0.4");
        // the floor under a uniform sky of 0.5: 0.8 x 0.5
        CHECK(a == Approx(0.4).epsilon(0.03));
        CHECK(k == Approx(0.4).epsilon(0.03));
    }
}

TEST_CASE("under a map with a sun, path agrees with and without sampling the map, and every algorithm agrees with path", "[render]") {
    const int n = 32;
    // a sky of 0.2 and a sun of 2 x 2 texels of 40 about 35 degrees from the zenith, casting the
    // ball's shadow onto the floor beside it
    std::string sun = write_map("sun-floor.exr", 32, 16, 0.2f, {{10, 3, 40.0f}, {11, 3, 40.0f}, {10, 4, 40.0f}, {11, 4, 40.0f}});
    std::string scene = floor_scene("env-sun.xml", envmap_xml(sun, kUp), true, n);
    const std::string ref_algo = reference_algorithm().name;
    std::vector<double> ref = cells(render(scene, ref_algo, n, 1024, 0));
    std::vector<double> off = cells(render(scene, ref_algo, n, 4096, 0, {{"envmap_sampling", "off"}}));
    double lo = 1e30, hi = 0.0;
    for (int i = 0; i < 16; ++i) {
        INFO("cell " << i << ": " << off[i] << " without sampling the map, " << ref[i] << " with");
        CHECK(off[i] == Approx(ref[i]).epsilon(0.05));
        lo = std::min(lo, ref[i]);
        hi = std::max(hi, ref[i]);
    }
    CHECK(lo < 0.6 * hi);  // the shadow is in the view
    for (const AlgorithmInfo& alg : algorithms()) {
        if (alg.name == ref_algo) continue;
        INFO(alg.name);
        uint64_t photons = photons_per_pass(alg.name) ? 50000 : alg.light_paths_to_camera ? 400000 : 300000;
        std::vector<double> c = cells(render(scene, alg.name, n, 32, photons));
        double sum = 0.0, ref_sum = 0.0;
        for (int i = 0; i < 16; ++i) sum += c[i], ref_sum += ref[i];
        // the photons carry the map's power: the floor's total within 5%
        INFO(sum << " against path's " << ref_sum);
        CHECK(sum == Approx(ref_sum).epsilon(0.05));
    }
}

TEST_CASE("envmaps: bad ones are refused with the file and the problem; odd ones warned of", "[badinput]") {
    auto load = [](const std::string& name, const std::string& env) {
        return load_scene(write_temp_file(name, "<scene version=\"3.0.0\"><sensor type=\"perspective\"/><shape type=\"sphere\"/>\n" + env + "</scene>"));
    };
    auto refused = [&](const std::string& name, const std::string& env, const std::string& problem) {
        INFO(name);
        try {
            load(name, env);
            FAIL("loaded");
        } catch (const InputError& e) {
            std::string what = e.what();
            INFO(what);
            CHECK(what.find(problem) != std::string::npos);
        }
    };
    refused("env-missing.xml", envmap_xml(test_temp_dir() + "/no-such-map.exr"), "not found");
    refused("env-small.xml", envmap_xml(write_map("tiny.exr", 2, 2, 1.0f)), "at least 2 x 3");
    refused("env-nofile.xml", "<emitter type=\"envmap\"/>", "filename");
    refused("env-scaled.xml", envmap_xml(write_map("ok.exr", 8, 4, 1.0f), "<scale value=\"2\"/>"), "rotation");
    refused("env-two.xml", envmap_xml(write_map("ok.exr", 8, 4, 1.0f)) + "<emitter type=\"constant\"/>", "one environment");
    refused("env-two-b.xml", "<emitter type=\"constant\"/>" + envmap_xml(write_map("ok.exr", 8, 4, 1.0f)), "one environment");
    refused("env-negative-scale.xml", envmap_xml(write_map("ok.exr", 8, 4, 1.0f), "", "<float name=\"scale\" value=\"-1\"/>"), "scale");
    // NaN texels: the EXR reader's check names the texel
    {
        std::string path = write_map("nan.exr", 8, 4, 1.0f, {{3, 2, std::nanf("")}});
        refused("env-nan.xml", envmap_xml(path), "finite");
    }
    // not twice as wide as high: read, with a warning; all black: dropped, with a warning
    Scene odd = load("env-odd.xml", envmap_xml(write_map("square.exr", 8, 8, 1.0f)));
    CHECK(odd.envmap.texture >= 0);
    bool warned = false;
    for (const std::string& w : odd.warnings) warned |= w.find("twice as wide") != std::string::npos;
    CHECK(warned);
    Scene black = load("env-black.xml", envmap_xml(write_map("black.exr", 8, 4, 0.0f)));
    CHECK(black.envmap.texture < 0);
    CHECK(!(analyse_features(black) & FEATURE_ENVMAP));
    warned = false;
    for (const std::string& w : black.warnings) warned |= w.find("emits nothing") != std::string::npos;
    CHECK(warned);
}
