// Masks (Mitsuba 3.9.1's mask bsdf): a surface there with probability opacity. A shadow ray
// through a masked plane carries 1 - opacity of the light (exactly: volpath's transmittance,
// no noise), through a masked sphere (1 - opacity)^2; a camera ray meets the plane with
// probability opacity; an opacity of 1 is the wrapped bsdf and of 0 nothing at all, bit for bit;
// every algorithm sees what the path tracer sees; bad masks are refused with file and line.
#include <catch2/catch.hpp>

#include <cmath>

#include "common/input_error.h"
#include "render/algorithms.h"
#include "render/image_io.h"
#include "render/session.h"
#include "scene/scene.h"
#include "test_support.h"

using namespace caustic;

namespace {

const char* kFloor = "  <shape type=\"rectangle\"><bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0.8\"/></bsdf></shape>\n";
// the light arrives along (-2, 0, -1): from a floor point (x, y, 0) a shadow ray reaches z = 1 at
// (x + 2, y), so a plane at z = 1 over x in [1, 4] shadows the whole floor from outside the
// camera's view (which spans |x| < 2/3 there)
const char* kLight = "  <emitter type=\"directional\"><vector name=\"direction\" value=\"-2, 0, -1\"/><rgb name=\"irradiance\" value=\"3\"/></emitter>\n";

std::string black() { return "<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0\"/></bsdf>"; }

// A mask of opacity `opacity` (the inside of <bsdf type="mask">) around a black bsdf.
std::string mask(const std::string& opacity) { return "<bsdf type=\"mask\">" + opacity + black() + "</bsdf>"; }
std::string float_opacity(double a) { return "<float name=\"opacity\" value=\"" + std::to_string(a) + "\"/>"; }
// A checkerboard opacity of colours c0 and c1, its period `repeats` times over the shape's uvs
// (2 x repeats cells a side).
std::string checker_opacity(double c0, double c1, int repeats) {
    return "<texture type=\"checkerboard\" name=\"opacity\"><rgb name=\"color0\" value=\"" + std::to_string(c0) +
           "\"/><rgb name=\"color1\" value=\"" + std::to_string(c1) + "\"/><transform name=\"to_uv\"><scale value=\"" +
           std::to_string(repeats) + "\"/></transform></texture>";
}

// The floor lit past a plane of bsdf `bsdf` at z = 1 over x in [1, 4] (out of view).
std::string shadowed_floor(const std::string& name, const std::string& bsdf, int size) {
    std::string plane = bsdf.empty() ? "" : "  <shape type=\"rectangle\"><transform name=\"to_world\"><scale x=\"1.5\" y=\"2\"/>"
                                            "<translate x=\"2.5\" y=\"0\" z=\"1\"/></transform>" + bsdf + "</shape>\n";
    return write_top_down_scene(name, std::string(kFloor) + kLight + plane, size);
}

Image render(const std::string& path, const std::string& algo, int n, uint32_t spp = 4) {
    return render_image(test_device(), load_scene(path), render_settings(algo).size(n).spp(spp).passes(spp).photons(40000).max_depth(2));
}

double ratio_of_means(const Image& a, const Image& b) { return mean_value(a) / mean_value(b); }

double max_difference(const Image& a, const Image& b) {
    double worst = 0;
    for (size_t i = 0; i < a.rgb.size(); ++i) worst = std::max(worst, (double)std::fabs(a.rgb[i] - b.rgb[i]));
    return worst;
}

}  // namespace

TEST_CASE("a shadow through a mask carries 1 - opacity of the light: a plane, a texture, a sphere's two sides", "[render]") {
    const int n = 16;
    Image open = render(shadowed_floor("mask-open.xml", "", n), "path", n);
    REQUIRE(mean_value(open) > 0.3);
    struct Case { const char* name; std::string bsdf; double pass; };
    const Case cases[] = {
        {"opacity 0.3, a value", mask(float_opacity(0.3)), 0.7},
        {"opacity 0.3, a texture of one colour", mask(checker_opacity(0.3, 0.3, 4)), 0.7},
        {"opacity 1: the black bsdf itself", mask(float_opacity(1.0)), 0.0},
        {"opacity 0: nothing", mask(float_opacity(0.0)), 1.0},
    };
    int index = 0;
    for (const Case& c : cases) {
        INFO(c.name);
        Image img = render(shadowed_floor("mask-" + std::to_string(index++) + ".xml", c.bsdf, n), "path", n);
        // the same camera samples, the light scaled: pixel for pixel
        for (size_t i = 0; i < img.rgb.size(); ++i) REQUIRE(img.rgb[i] == Approx(c.pass * open.rgb[i]).margin(1e-6));
    }
    // the plane as an instance of a shapegroup: the shadow ray crosses it in the group's space
    for (const std::string& opacity : {float_opacity(0.3), checker_opacity(0.3, 0.3, 4)}) {
        std::string grouped = "  <shape type=\"shapegroup\" id=\"plane\"><shape type=\"rectangle\">" + mask(opacity) + "</shape></shape>\n"
                              "  <shape type=\"instance\"><ref id=\"plane\"/><transform name=\"to_world\"><scale x=\"1.5\" y=\"2\"/>"
                              "<translate x=\"2.5\" y=\"0\" z=\"1\"/></transform></shape>\n";
        Image img = render(write_top_down_scene("mask-instance-" + std::to_string(index++) + ".xml", std::string(kFloor) + kLight + grouped, n),
                           "path", n);
        INFO("in an instance: " << opacity);
        for (size_t i = 0; i < img.rgb.size(); ++i) REQUIRE(img.rgb[i] == Approx(0.7 * open.rgb[i]).margin(1e-6));
    }
    // a masked sphere of opacity 0.4 over the floor, the light straight down: under it the light
    // crosses the sphere twice, 0.6^2 passing; beside it all
    std::string sphere = "  <shape type=\"sphere\"><point name=\"center\" value=\"0, 0, 1.2\"/><float name=\"radius\" value=\"0.5\"/>" +
                         mask(float_opacity(0.4)) + "</shape>\n";
    const char* above = "  <emitter type=\"directional\"><vector name=\"direction\" value=\"0, 0, -1\"/><rgb name=\"irradiance\" value=\"3\"/></emitter>\n";
    Image cage = render(write_top_down_scene("mask-sphere.xml", std::string(kFloor) + above + sphere, 32), "whitted", 32, 1);
    Image bare = render(write_top_down_scene("mask-bare.xml", std::string(kFloor) + above, 32), "whitted", 32, 1);
    // pixels whose floor point the camera sees past the sphere (its silhouette covers r < 0.87
    // on the floor) and outside its shadow (r < 0.5): lit as if it were not there
    int outside = 0;
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            double fx = (x + 0.5) / 16 - 1, fy = 1 - (y + 0.5) / 16, r = std::sqrt(fx * fx + fy * fy);
            size_t i = ((size_t)y * 32 + x) * 3 + 1;
            if (r > 0.9) { CHECK(cage.rgb[i] == Approx(bare.rgb[i]).margin(1e-6)); ++outside; }
        }
    CHECK(outside > 300);
    // the middle, where the camera looks through both sides of the sphere at the floor in its
    // shadow: it passes each with 0.6 and the light too
    double seen = 0, lit = 0;
    Image many = render(write_top_down_scene("mask-sphere.xml", std::string(kFloor) + above + sphere, 32), "path", 32, 64);
    for (int y = 12; y < 20; ++y)
        for (int x = 12; x < 20; ++x) {
            size_t i = ((size_t)y * 32 + x) * 3 + 1;
            seen += many.rgb[i];
            lit += bare.rgb[i];
        }
    INFO("through the sphere: " << seen / lit << " of the bare floor");
    CHECK(seen / lit == Approx(std::pow(0.6, 4)).epsilon(0.05));
}

TEST_CASE("a cut-out mask's shadow: a checkerboard of opacity 1 and 0 lets light through its open cells alone", "[render]") {
    const int n = 32;
    Image open = render(shadowed_floor("cut-open.xml", "", n), "path", n);
    Image cut = render(shadowed_floor("cut.xml", mask(checker_opacity(1.0, 0.0, 3)), n), "path", n);
    int lit = 0, dark = 0, other = 0;
    for (size_t i = 1; i < cut.rgb.size(); i += 3) {
        double f = cut.rgb[i] / open.rgb[i];
        (f > 0.99 ? lit : f < 0.01 ? dark : other)++;
    }
    INFO("lit " << lit << ", dark " << dark << ", between " << other);
    // the floor's shadow of 6 x 6 cells (each 0.5 x 2/3 on the plane, of which the floor shows
    // x in [1, 3]): pixels fully lit or fully dark but for those straddling a cell's edge
    CHECK(lit > 200);
    CHECK(dark > 200);
    CHECK(other < 0.2 * n * n);
}

TEST_CASE("a camera ray meets a mask with probability opacity; opacity 1 and 0 are exact", "[render]") {
    const int n = 32;
    // the plane over the whole view at z = 1, lit from straight above through itself
    auto covered = [&](const std::string& name, const std::string& bsdf) {
        std::string plane = bsdf.empty() ? "" : "  <shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"3\"/>"
                                                "<translate x=\"0\" y=\"0\" z=\"1\"/></transform>" + bsdf + "</shape>\n";
        return write_top_down_scene(name, std::string(kFloor) +
                                              "  <emitter type=\"directional\"><vector name=\"direction\" value=\"0, 0, -1\"/>"
                                              "<rgb name=\"irradiance\" value=\"3\"/></emitter>\n" + plane, n);
    };
    Image bare = render(covered("cover-none.xml", ""), "path", n, 16);
    Image quarter = render(covered("cover-quarter.xml", mask(float_opacity(0.25))), "path", n, 16);
    // light and camera each pass with 0.75; the black bsdf met adds nothing
    INFO("ratio " << ratio_of_means(quarter, bare));
    CHECK(ratio_of_means(quarter, bare) == Approx(0.75 * 0.75).epsilon(0.02));
    // a texture of opacity 1 everywhere is the wrapped bsdf and of 0 nothing: the same images bit
    // for bit as the plane without a mask and no plane (the draws are hashes, not taken from the
    // camera's stream)
    std::string white = "<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0.5\"/></bsdf>";
    Image plain = render(covered("cover-plain.xml", white), "path", n, 4);
    Image one = render(covered("cover-one.xml", "<bsdf type=\"mask\">" + checker_opacity(1, 1, 2) + white + "</bsdf>"), "path", n, 4);
    Image zero = render(covered("cover-zero.xml", "<bsdf type=\"mask\">" + checker_opacity(0, 0, 2) + white + "</bsdf>"), "path", n, 4);
    Image none = render(covered("cover-none4.xml", ""), "path", n, 4);
    CHECK(max_difference(one, plain) == 0.0);
    CHECK(max_difference(zero, none) < 1e-6);
}

TEST_CASE("the light tracer and every photon algorithm see a mask as the path tracer does", "[render]") {
    // the floor behind a screen that the camera looks through (opacity 0.5 in the left half, in
    // the right cut-out cells of 1 and 0, one a quadrant), lit through it from straight above (so
    // that the floor's shadows have the quadrants' edges): a mask read
    // wrongly by the photons (which must stand for all that arrive, met or not), the gather rays
    // or the light paths' camera connections moves a quadrant
    const int n = 32; /* ppm and sppm start at two pixels' widths: 1/8 of a quadrant */
    std::string screen =
        "  <shape type=\"rectangle\"><transform name=\"to_world\"><scale x=\"0.75\" y=\"1.5\"/><translate x=\"-0.75\" y=\"0\" z=\"1\"/></transform>" +
        std::string("<bsdf type=\"mask\">") + float_opacity(0.5) + "<bsdf type=\"twosided\"><bsdf type=\"diffuse\"/></bsdf></bsdf></shape>\n"
        "  <shape type=\"rectangle\"><transform name=\"to_world\"><scale x=\"1.5\" y=\"1.5\"/><translate x=\"1.5\" y=\"0\" z=\"1\"/></transform>" +
        "<bsdf type=\"mask\">" + checker_opacity(1, 0, 1) + "<bsdf type=\"twosided\"><bsdf type=\"diffuse\"/></bsdf></bsdf></shape>\n";
    std::string path = write_top_down_scene("mask-all.xml", std::string(kFloor) + screen +
                                                                "  <emitter type=\"directional\"><vector name=\"direction\" value=\"0, 0, -1\"/>"
                                                                "<rgb name=\"irradiance\" value=\"3\"/></emitter>\n", n);
    Scene scene = load_scene(path);
    Image ref = render_image(test_device(), scene, render_settings(reference_algorithm().name).size(n).spp(128).max_depth(3));
    // the middle of each quadrant, away from the edges where the opacity changes (the screens'
    // and the cells'): there a density estimate's radius finds photons on one side alone, which
    // darkens it as at any edge of a surface
    auto quadrant = [&](const Image& img, int q) {
        double sum = 0;
        for (int y = q / 2 * n / 2 + n / 8; y < q / 2 * n / 2 + 3 * n / 8; ++y)
            for (int x = q % 2 * n / 2 + n / 8; x < q % 2 * n / 2 + 3 * n / 8; ++x) sum += img.rgb[((size_t)y * n + x) * 3 + 1];
        return sum / (n * n / 16);
    };
    double ref_q[4], brightest = 0;
    for (int q = 0; q < 4; ++q) brightest = std::max(brightest, ref_q[q] = quadrant(ref, q));
    REQUIRE(brightest > 0.1);
    for (const AlgorithmInfo& alg : algorithms()) {
        const std::string algo = alg.name;
        INFO(algo);
        Image img = render_image(test_device(), scene, render_settings(algo).size(n).spp(16).passes(16).photons(alg.light_paths_to_camera ? 500000 : 60000).max_depth(3));
        for (int q = 0; q < 4; ++q) {
            double got = quadrant(img, q);
            INFO("quadrant " << q << ": " << got << " against " << ref_q[q]);
            CHECK(std::fabs(got - ref_q[q]) <= 0.08 * std::max(ref_q[q], 0.1 * brightest));
        }
    }
}

TEST_CASE("masks are read as Mitsuba reads them, and bad ones are refused with the file, the line and the problem", "[badinput]") {
    auto load = [](const std::string& name, const std::string& shape_body, const std::string& extra = "") {
        return write_temp_file(name, "<scene version=\"3.0.0\">\n" + extra + "<shape type=\"sphere\">\n" + shape_body +
                                         "\n</shape>\n<emitter type=\"constant\"/>\n<sensor type=\"perspective\"><transform name=\"to_world\">"
                                         "<lookat origin=\"0,0,5\" target=\"0,0,0\" up=\"0,1,0\"/></transform></sensor>\n</scene>\n");
    };
    auto error_of = [&](const std::string& name, const std::string& body) {
        try {
            load_scene(load(name, body));
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    auto material_of = [&](const std::string& name, const std::string& body) {
        Scene s = load_scene(load(name, body));
        return s.materials[s.shapes[0].material];
    };
    // Mitsuba's default opacity is 0.5; an <rgb> gives its luminance; a texture is kept as such
    CHECK(material_of("m-default.xml", "<bsdf type=\"mask\"><bsdf type=\"diffuse\"/></bsdf>").opacity == Approx(0.5));
    CHECK(material_of("m-rgb.xml", "<bsdf type=\"mask\"><rgb name=\"opacity\" value=\"1, 0, 0\"/><bsdf type=\"diffuse\"/></bsdf>").opacity ==
          Approx(0.212671));
    SceneMaterial textured = material_of("m-tex.xml", "<bsdf type=\"mask\">" + checker_opacity(1, 0, 2) + "<bsdf type=\"conductor\"/></bsdf>");
    CHECK(textured.opacity_texture == 0);
    CHECK(textured.type == SceneMaterial::Conductor);
    CHECK(material_of("m-2s.xml", "<bsdf type=\"twosided\"><bsdf type=\"mask\"><bsdf type=\"diffuse\"/></bsdf></bsdf>").twosided);
    CHECK(material_of("m-1.xml", "<bsdf type=\"mask\"><float name=\"opacity\" value=\"1\"/><bsdf type=\"diffuse\"/></bsdf>").masked() == false);
    // a <ref id> of a bsdf declared before, and of a texture named opacity
    Scene refs = load_scene(load("m-refs.xml", "<bsdf type=\"mask\"><ref id=\"d\"/><ref name=\"opacity\" id=\"t\"/></bsdf>",
                                 "<bsdf type=\"diffuse\" id=\"d\"/><texture type=\"checkerboard\" id=\"t\"/>\n"));
    CHECK(refs.materials[refs.shapes[0].material].opacity_texture == 0);

    CHECK_THAT(error_of("m1.xml", "<bsdf type=\"mask\"><float name=\"opacity\" value=\"0.3\"/></bsdf>"),
               Catch::Contains("m1.xml:3") && Catch::Contains("exactly one bsdf"));
    CHECK_THAT(error_of("m2.xml", "<bsdf type=\"mask\"><bsdf type=\"diffuse\"/><bsdf type=\"diffuse\"/></bsdf>"), Catch::Contains("exactly one bsdf"));
    CHECK_THAT(error_of("m3.xml", "<bsdf type=\"mask\"><float name=\"opacity\" value=\"1.5\"/><bsdf type=\"diffuse\"/></bsdf>"),
               Catch::Contains("m3.xml:3") && Catch::Contains("'opacity' must lie in [0, 1]"));
    CHECK_THAT(error_of("m4.xml", "<bsdf type=\"mask\"><float name=\"opacity\" value=\"0.5\"/>" + checker_opacity(1, 0, 2) +
                                      "<bsdf type=\"diffuse\"/></bsdf>"),
               Catch::Contains("'opacity' is given twice"));
    CHECK_THAT(error_of("m5.xml", "<bsdf type=\"mask\"><bsdf type=\"mask\"><bsdf type=\"diffuse\"/></bsdf></bsdf>"),
               Catch::Contains("has a mask already"));
    CHECK_THAT(error_of("m6.xml", "<bsdf type=\"mask\"><texture type=\"checkerboard\" name=\"alpha\"/><bsdf type=\"diffuse\"/></bsdf>"),
               Catch::Contains("<texture name=\"alpha\"> is not allowed"));
    CHECK_THAT(error_of("m7.xml", "<bsdf type=\"mask\"><bsdf type=\"diffuse\"/></bsdf><emitter type=\"area\"/>"),
               Catch::Contains("m7.xml:2") && Catch::Contains("mask"));
    CHECK_THAT(error_of("m8.xml", "<bsdf type=\"mask\"><string name=\"opacity\" value=\"x\"/><bsdf type=\"diffuse\"/></bsdf>"),
               Catch::Contains("m8.xml:3") && Catch::Contains("opacity"));
}
