// Normal and bump maps (Mitsuba 3.9.1's normalmap and bumpmap bsdfs): a normal- or bump-mapped
// plane under a directional light renders as the formula written here from Mitsuba's definitions
// (the texel's 2 c - 1 in the frame of dp/du and the normal, the displaced surface's normal from
// the heights' gradient, the flip of normals the viewer sees from behind, the shadowing term);
// the light tracer and every photon algorithm see what the path tracer sees; bad ones are
// refused with file and line.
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

const double kAlbedo = 0.8, kIrradiance = 3.0;
const glm::dvec3 kToLight = glm::normalize(glm::dvec3(2.0, 0.0, 1.0));

// A 2 x 2 rectangle at z = 0 filling a size x size film from (0, 0, 3) (its u along +x, so dp/du
// is +x, and dp/dv +y, each of length 2), of the bsdf `bsdf`, lit by a directional light from
// kToLight; nothing else.
std::string lit_plane(const std::string& name, const std::string& bsdf, int size) {
    glm::dvec3 d = -kToLight;
    return write_top_down_scene(name, "  <shape type=\"rectangle\">" + bsdf + "</shape>\n"
                                      "  <emitter type=\"directional\"><vector name=\"direction\" value=\"" + std::to_string(d.x) + "," +
                                      std::to_string(d.y) + "," + std::to_string(d.z) + "\"/><rgb name=\"irradiance\" value=\"" +
                                      std::to_string(kIrradiance) + "\"/></emitter>", size);
}

std::string diffuse_bsdf() { return "<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"" + std::to_string(kAlbedo) + "\"/></bsdf>"; }

// The plane normal-mapped by a constant texel `texel` (a checkerboard of one colour; of two with
// texel1) over a diffuse bsdf.
std::string normal_mapped_plane(const std::string& name, const std::string& texel, const std::string& options, int size,
                                const std::string& texel1 = "") {
    return lit_plane(name, "<bsdf type=\"normalmap\">" + options + "<texture type=\"checkerboard\" name=\"normalmap\"><rgb name=\"color0\" value=\"" +
                               texel + "\"/><rgb name=\"color1\" value=\"" + (texel1.empty() ? texel : texel1) + "\"/></texture>" +
                               diffuse_bsdf() + "</bsdf>", size);
}

// The mean of channel 1 over a block of pixels.
double block_mean(const Image& img, int x0, int y0, int w, int h) {
    double sum = 0;
    for (int y = y0; y < y0 + h; ++y)
        for (int x = x0; x < x0 + w; ++x) sum += img.rgb[((size_t)y * img.width + x) * 3 + 1];
    return sum / (w * h);
}

// The radiance towards the camera from plane point (x, y) whose normal map gives nl (in the
// frame (+x, +y, +z): dp/du is +x here), from Mitsuba's definitions.
double reference_radiance_of(glm::dvec3 nl, bool flip, bool shadowing, double x, double y) {
    glm::dvec3 wo = glm::normalize(glm::dvec3(0, 0, 3) - glm::dvec3(x, y, 0));
    if (flip && wo.z * glm::dot(wo, nl) <= 0) nl = glm::dvec3(-nl.x, -nl.y, nl.z);
    nl = glm::normalize(nl);
    if (glm::dot(wo, nl) * wo.z <= 0) return 0.0;  // the viewer behind the new normal
    double c = glm::dot(kToLight, nl);
    if (c <= 0 || kToLight.z <= 0) return 0.0;
    double g = 1.0;
    if (shadowing) {
        double tan2_n = (1 - nl.z * nl.z) / (nl.z * nl.z), tan2_l = (1 - kToLight.z * kToLight.z) / (kToLight.z * kToLight.z);
        double a2 = std::min(0.125 * tan2_n, 1.0);
        g = 2.0 / (1.0 + std::sqrt(1.0 + a2 * tan2_l));
    }
    return kAlbedo / M_PI * kIrradiance * c * g;
}
double reference_radiance(glm::dvec3 texel, bool flip, bool shadowing, double x, double y) {
    return reference_radiance_of(texel * 2.0 - 1.0, flip, shadowing, x, y);
}

// The mean of the reference over each b x b block of an n x n film (8 x 8 points a pixel) against
// the image's channel 1: every block within 1% (of 0.2 at least) plus 2e-3. Returns the brightest.
template <class Ref>
double compare_to_reference(const Image& img, int n, int b, Ref ref) {
    double brightest = 0, worst = 0;
    for (int by = 0; by < n; by += b)
        for (int bx = 0; bx < n; bx += b) {
            double want = 0;
            for (int y = by; y < by + b; ++y)
                for (int x = bx; x < bx + b; ++x)
                    for (int sy = 0; sy < 8; ++sy)
                        for (int sx = 0; sx < 8; ++sx) want += ref((x + (sx + 0.5) / 8) / n * 2 - 1, 1 - (y + (sy + 0.5) / 8) / n * 2);
            want /= b * b * 64;
            double got = block_mean(img, bx, by, b, b);
            brightest = std::max(brightest, want);
            worst = std::max(worst, std::fabs(got - want));
            INFO("block (" << bx << ", " << by << "): " << got << " against " << want);
            CHECK(std::fabs(got - want) <= 0.01 * std::max(want, 0.2) + 2e-3);
        }
    INFO("worst block difference " << worst);
    CHECK(worst < 1.0);
    return brightest;
}

}  // namespace

TEST_CASE("a normal-mapped plane under a directional light: Mitsuba's frame, flip and shadowing term", "[render]") {
    struct Case { const char* name; const char* texel; bool flip, shadowing; };
    const Case cases[] = {
        {"tilted towards the light, shadowing on", "0.8, 0.5, 0.7", true, true},
        {"tilted towards the light, shadowing off", "0.8, 0.5, 0.7", true, false},
        {"tilted about y as well", "0.75, 0.2, 0.85", true, true},
        {"facing away from part of the film: flipped there", "0.05, 0.5, 0.55", true, true},
        {"facing away, no flip: the viewer behind it sees nothing", "0.05, 0.5, 0.55", false, true},
    };
    const int n = 32, b = 8;
    int index = 0;
    for (const Case& c : cases) {
        INFO(c.name);
        std::string options = std::string("<boolean name=\"flip_invalid_normals\" value=\"") + (c.flip ? "true" : "false") +
                              "\"/><boolean name=\"use_shadowing_function\" value=\"" + (c.shadowing ? "true" : "false") + "\"/>";
        Scene scene = load_scene(normal_mapped_plane("nm-" + std::to_string(index++) + ".xml", c.texel, options, n));
        Image img = render_image(test_device(), scene, render_settings(reference_algorithm().name).size(n).spp(16).max_depth(2));
        glm::dvec3 texel;
        REQUIRE(std::sscanf(c.texel, "%lf, %lf, %lf", &texel.x, &texel.y, &texel.z) == 3);
        double brightest = compare_to_reference(img, n, b, [&](double x, double y) {
            return reference_radiance(texel, c.flip, c.shadowing, x, y);
        });
        if (c.flip) CHECK(brightest > 0.3);  // lit somewhere: the test sees the light
    }
}

TEST_CASE("a bump-mapped plane: a ramp of heights tilts the normal as Mitsuba's bumpmap does", "[render]") {
    // heights 0, 1/7, ..., 1 in 8 texels along u (a float EXR, clamped): between the first and
    // last texel centres (|x| < 7/8 on the plane) the bilinear heights rise by 8/7 per unit of u,
    // so scale -1.75 gives dh/du = -2 and, with dp/du = (2, 0, 0) and dp/dv = (0, 2, 0), the
    // displaced surface's normal (1, 0, 1) / sqrt 2; beyond, the clamped ends are flat
    Image ramp;
    ramp.width = 8;
    ramp.height = 1;
    for (int i = 0; i < 8; ++i)
        for (int c = 0; c < 3; ++c) ramp.rgb.push_back(i / 7.0f);
    std::string exr = test_temp_dir() + "/ramp.exr";
    write_image(exr, ramp, {}, 0.0);
    const int n = 32;
    for (bool shadowing : {true, false}) {
        INFO("shadowing " << shadowing);
        std::string bsdf = std::string("<bsdf type=\"bumpmap\"><float name=\"scale\" value=\"-1.75\"/><boolean name=\"use_shadowing_function\" value=\"") +
                           (shadowing ? "true" : "false") + "\"/><texture type=\"bitmap\" name=\"heights\"><string name=\"filename\" value=\"" + exr +
                           "\"/><string name=\"wrap_mode\" value=\"clamp\"/></texture>" + diffuse_bsdf() + "</bsdf>";
        Scene scene = load_scene(lit_plane(std::string("bump-") + (shadowing ? "s" : "n") + ".xml", bsdf, n));
        Image img = render_image(test_device(), scene, render_settings(reference_algorithm().name).size(n).spp(16).max_depth(2));
        double brightest = compare_to_reference(img, n, 8, [&](double x, double) {
            glm::dvec3 nl = std::fabs(x) < 0.875 ? glm::dvec3(1, 0, 1) : glm::dvec3(0, 0, 1);
            return reference_radiance_of(nl, true, shadowing, x, 0.0);
        });
        CHECK(brightest > 0.5);
    }
}

TEST_CASE("the light tracer and every photon algorithm see the normal map the path tracer sees", "[render]") {
    // Two planes' worth of normals: (a) without the flip, a checkerboard of a normal tilted towards
    // the light and one tilted away (dark), so the quadrants differ; (b) with the flip, the normal
    // that faces away from part of the film, the left half lit through its mirrored normal. A
    // shading normal read wrongly, or a light path's flux not corrected for it, moves them apart.
    // In (b) the light tracer is left out: the flip is decided by the direction the BSDF is seen
    // from, the camera's for camera paths and the light's for light paths (as in Mitsuba, whose
    // light tracer also flips by its incoming direction), so the two differ where the flip does.
    const int n = 16;
    const char* no_flip = "<boolean name=\"flip_invalid_normals\" value=\"false\"/>";
    struct Plane { const char* name; std::string xml; bool with_light_paths; };
    std::string a = normal_mapped_plane("nm-all-a.xml", "0.8, 0.5, 0.7", no_flip, n, "0.25, 0.5, 0.8");
    const Plane planes[] = {{"no flip, two normals", a, true},
                            {"flipped where the viewer is behind", normal_mapped_plane("nm-all-b.xml", "0.05, 0.5, 0.55", "", n), false}};
    for (const Plane& plane : planes) {
        INFO(plane.name);
        Scene scene = load_scene(plane.xml);
        Image ref = render_image(test_device(), scene, render_settings(reference_algorithm().name).size(n).spp(64).max_depth(2));
        // a quarter of each quadrant by the film's left or right edge: away from the edges where
        // the normals change (the middle, and the flip's edge at x = -1/3 in (b)), which the
        // photon methods' radius blurs at these photon counts
        auto quadrant = [&](const Image& img, int q) { return block_mean(img, q % 2 * 3 * n / 4, q / 2 * n / 2 + n / 8, n / 4, n / 4); };
        double ref_q[4], brightest = 0;
        for (int q = 0; q < 4; ++q) brightest = std::max(brightest, ref_q[q] = quadrant(ref, q));
        REQUIRE(brightest > 0.2);
        for (const AlgorithmInfo& alg : algorithms()) {
            const std::string algo = alg.name;
            if (alg.light_paths_to_camera && !plane.with_light_paths) continue;
            INFO(algo);
            Image img = render_image(test_device(), scene, render_settings(algo).size(n).spp(16).passes(16).photons(40000).max_depth(2));
            for (int q = 0; q < 4; ++q) {
                double got = quadrant(img, q);
                INFO("quadrant " << q << ": " << got << " against " << ref_q[q]);
                CHECK(std::fabs(got - ref_q[q]) <= 0.1 * std::max(ref_q[q], 0.1 * brightest));
            }
        }
    }
}

TEST_CASE("bad normalmaps and bumpmaps are refused with the file, the line and the problem", "[badinput]") {
    auto error_of = [](const std::string& name, const std::string& body) {
        std::string path = write_temp_file(name, "<scene version=\"3.0.0\">\n<shape type=\"sphere\">\n" + body +
                                                     "\n</shape>\n<emitter type=\"constant\"/>\n</scene>\n");
        try {
            load_scene(path);
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    const std::string tex = "<texture type=\"checkerboard\" name=\"normalmap\"/>";
    CHECK_THAT(error_of("nm1.xml", "<bsdf type=\"normalmap\">" + tex + "</bsdf>"), Catch::Contains("nm1.xml:3") && Catch::Contains("exactly one bsdf"));
    CHECK_THAT(error_of("nm2.xml", "<bsdf type=\"normalmap\"><bsdf type=\"diffuse\"/></bsdf>"),
               Catch::Contains("nm2.xml:3") && Catch::Contains("needs <texture name=\"normalmap\">"));
    CHECK_THAT(error_of("nm3.xml", "<bsdf type=\"normalmap\">" + tex + "<bsdf type=\"normalmap\">" + tex +
                                       "<bsdf type=\"diffuse\"/></bsdf></bsdf>"),
               Catch::Contains("has a normal or bump map already"));
    CHECK_THAT(error_of("nm4.xml", "<bsdf type=\"normalmap\"><texture type=\"checkerboard\" name=\"bumps\"/><bsdf type=\"diffuse\"/></bsdf>"),
               Catch::Contains("<texture name=\"bumps\"> is not allowed"));
    CHECK_THAT(error_of("nm5.xml", "<bsdf type=\"normalmap\">" + tex + "<bsdf type=\"diffuse\"/><float name=\"scale\" value=\"2\"/></bsdf>"),
               Catch::Contains("scale"));
    CHECK_THAT(error_of("nm6.xml", "<bsdf type=\"bumpmap\"><texture type=\"checkerboard\"/><bsdf type=\"diffuse\"/></bsdf>"),
               Catch::Contains("nm6.xml:3") && Catch::Contains("the heights must be a bitmap"));
    // a bumpmap's texture by a <ref id> of no name, its bsdf by another: both found
    std::string refs = write_temp_file("nm8.xml", "<scene version=\"3.0.0\">\n<texture type=\"bitmap\" id=\"h\"><string name=\"filename\" value=\"" +
                                                      test_source_dir() + "/scenes/textures/bump-heights.png\"/></texture>\n"
                                                      "<bsdf type=\"diffuse\" id=\"d\"/>\n<shape type=\"sphere\"><bsdf type=\"bumpmap\"><ref id=\"h\"/><ref id=\"d\"/></bsdf></shape>\n"
                                                      "<sensor type=\"perspective\"><transform name=\"to_world\"><lookat origin=\"0,0,5\" target=\"0,0,0\" up=\"0,1,0\"/></transform></sensor>\n"
                                                      "<emitter type=\"constant\"/>\n</scene>\n");
    Scene with_refs = load_scene(refs);
    REQUIRE(with_refs.materials.size() >= 2);
    CHECK(with_refs.materials[with_refs.shapes[0].material].normal_texture == 0);
    CHECK(with_refs.materials[with_refs.shapes[0].material].bump);
    CHECK_THAT(error_of("nm7.xml", "<bsdf type=\"bumpmap\"><bsdf type=\"diffuse\"/></bsdf>"), Catch::Contains("needs a <texture type=\"bitmap\"> of heights"));
}
