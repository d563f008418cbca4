// Textures: a textured plane (and a sphere) under a uniform sky renders as its texture, each lookup as Mitsuba 3
// defines it (a reference written here from the definitions: sRGB decoded per texel, texel
// centres at (i + 1/2) / size, repeat / mirror / clamp, nearest, to_uv, the checkerboard); every
// algorithm reads the same textured reflectance; bad textures are refused with file and line.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <vector>

#include <zlib.h>

#include "common/input_error.h"
#include "render/algorithms.h"
#include "render/session.h"
#include "scene/scene.h"
#include "test_support.h"

using namespace caustic;

namespace {

// The texture's reference value at (u, v): Mitsuba's definitions, written out independently of
// cl/textures.h.
struct RefTexture {
    const SceneTexture& t;
    static double decode(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }
    glm::dvec3 texel(int x, int y) const {
        auto wrap = [&](int i, int n) {
            if (t.wrap == SceneTexture::Clamp) return std::min(std::max(i, 0), n - 1);
            if (t.wrap == SceneTexture::Repeat) return ((i % n) + n) % n;
            int r = ((i % (2 * n)) + 2 * n) % (2 * n);
            return r < n ? r : 2 * n - 1 - r;
        };
        x = wrap(x, t.width);
        y = wrap(y, t.height);
        size_t i = ((size_t)y * t.width + x) * 4;
        if (!t.rgba8.empty()) {
            glm::dvec3 c(t.rgba8[i] / 255.0, t.rgba8[i + 1] / 255.0, t.rgba8[i + 2] / 255.0);
            return t.srgb ? glm::dvec3(decode(c.x), decode(c.y), decode(c.z)) : c;
        }
        return glm::dvec3(t.rgba32f[i], t.rgba32f[i + 1], t.rgba32f[i + 2]);
    }
    glm::dvec3 operator()(double u0, double v0) const {
        glm::dvec3 uv = t.to_uv * glm::dvec3(u0, v0, 1.0);
        double u = uv.x, v = uv.y;
        if (t.type == SceneTexture::Checkerboard)
            return (u - std::floor(u) > 0.5) == (v - std::floor(v) > 0.5) ? glm::dvec3(t.color0) : glm::dvec3(t.color1);
        if (!t.bilinear) return texel((int)std::floor(u * t.width), (int)std::floor(v * t.height));
        double px = u * t.width - 0.5, py = v * t.height - 0.5, fx = std::floor(px), fy = std::floor(py);
        double wx = px - fx, wy = py - fy;
        int x = (int)fx, y = (int)fy;
        return (texel(x, y) * (1 - wx) + texel(x + 1, y) * wx) * (1 - wy) + (texel(x, y + 1) * (1 - wx) + texel(x + 1, y + 1) * wx) * wy;
    }
};

// A 2 x 2 rectangle at z = 0 filling a W x W film from (0, 0, 3) under a constant sky of 1: a
// pixel's value is its texture's mean over the pixel (rectangle uv = ((x + 1) / 2, (y + 1) / 2),
// the image's top row at v = 1).
std::string plane_scene_with(const std::string& name, const std::string& bsdf, int size);
std::string plane_scene(const std::string& name, const std::string& texture, int size) {
    return plane_scene_with(name, "<bsdf type=\"diffuse\">" + texture + "</bsdf>", size);
}

// The same plane with a bsdf of its own (texture paths "$T/" as above).
std::string plane_scene_with(const std::string& name, const std::string& bsdf, int size) {
    std::string assets = test_source_dir() + "/scenes/textures/";
    std::string tex = bsdf;
    for (size_t p; (p = tex.find("$T/")) != std::string::npos;) tex.replace(p, 3, assets);
    return write_top_down_scene(name, "  <shape type=\"rectangle\">" + tex + "</shape>\n"
                                      "  <emitter type=\"constant\"><rgb name=\"radiance\" value=\"1\"/></emitter>", size);
}

// Each b x b block's mean of the image, and of the reference over the block's uv square
// (16 x 16 points a pixel).
void compare_blocks(const Image& img, const RefTexture& ref, int b, double tolerance) {
    int n = img.width;
    double worst = 0;
    for (int by = 0; by < n; by += b)
        for (int bx = 0; bx < n; bx += b) {
            glm::dvec3 got(0), want(0);
            for (int y = by; y < by + b; ++y)
                for (int x = bx; x < bx + b; ++x) {
                    const float* px = &img.rgb[((size_t)y * n + x) * 3];
                    got += glm::dvec3(px[0], px[1], px[2]);
                    for (int sy = 0; sy < 16; ++sy)
                        for (int sx = 0; sx < 16; ++sx)
                            want += ref((x + (sx + 0.5) / 16) / n, 1.0 - (y + (sy + 0.5) / 16) / n) / 256.0;
                }
            for (int c = 0; c < 3; ++c) {
                double d = std::fabs(got[c] - want[c]) / (b * b);
                worst = std::max(worst, d);
                INFO("block (" << bx << ", " << by << ") channel " << c << ": " << got[c] / (b * b) << " against " << want[c] / (b * b));
                CHECK(d <= tolerance);
            }
        }
    INFO("worst block difference " << worst);
    CHECK(worst <= tolerance);
}

}  // namespace

TEST_CASE("a textured plane under a uniform sky renders as its texture: bitmaps, filters, wraps, to_uv, checkerboard", "[render]") {
    struct Case { const char* name; std::string texture; };
    const Case cases[] = {
        {"png, bilinear, repeat, 3 x 2 periods", "<texture type=\"bitmap\" name=\"reflectance\"><string name=\"filename\" value=\"$T/letter-f.png\"/>"
                                                "<transform name=\"to_uv\"><scale x=\"3\" y=\"2\"/></transform></texture>"},
        {"png, nearest, mirror", "<texture type=\"bitmap\" name=\"reflectance\"><string name=\"filename\" value=\"$T/letter-f.png\"/>"
                                 "<string name=\"filter_type\" value=\"nearest\"/><string name=\"wrap_mode\" value=\"mirror\"/>"
                                 "<transform name=\"to_uv\"><scale x=\"2.5\" y=\"-1.5\"/></transform></texture>"},
        {"png raw, clamp, shifted", "<texture type=\"bitmap\" name=\"reflectance\"><string name=\"filename\" value=\"$T/letter-f.png\"/>"
                                    "<boolean name=\"raw\" value=\"true\"/><string name=\"wrap_mode\" value=\"clamp\"/>"
                                    "<transform name=\"to_uv\"><scale value=\"1.6\"/><translate x=\"-0.3\" y=\"-0.2\"/></transform></texture>"},
        {"exr (float, linear)", "<texture type=\"bitmap\" name=\"reflectance\"><string name=\"filename\" value=\"$T/letter-f.exr\"/></texture>"},
        {"checkerboard, turned", "<texture type=\"checkerboard\" name=\"reflectance\"><rgb name=\"color0\" value=\"0.9, 0.5, 0.1\"/>"
                                 "<rgb name=\"color1\" value=\"0.05, 0.2, 0.6\"/><transform name=\"to_uv\"><rotate z=\"1\" angle=\"30\"/>"
                                 "<scale value=\"3\"/></transform></texture>"},
    };
    int i = 0;
    for (const Case& c : cases) {
        INFO(c.name);
        Scene scene = load_scene(plane_scene("plane-" + std::to_string(i++) + ".xml", c.texture, 32));
        REQUIRE(scene.textures.size() == 1);
        Image img = render_image(test_device(), scene, render_settings(reference_algorithm().name).size(32).spp(64).max_depth(2));
        // 8 x 8 blocks of 64 spp: the sky's estimate is exact but for the jitter inside pixels
        compare_blocks(img, RefTexture{scene.textures[0]}, 8, 0.01);
    }
}

TEST_CASE("every algorithm reads the textured reflectance: a checkerboard's squares under a uniform sky", "[render]") {
    // two squares across the plane (1 period), dark and bright: a flat grey would be 50% off
    Scene scene = load_scene(plane_scene("plane-all.xml", "<texture type=\"checkerboard\" name=\"reflectance\">"
                                                          "<rgb name=\"color0\" value=\"0.8\"/><rgb name=\"color1\" value=\"0.2\"/></texture>", 16));
    for (const AlgorithmInfo& a : algorithms()) {
        const std::string algo = a.name;
        INFO(algo);
        Image img = render_image(test_device(), scene, render_settings(algo).size(16).spp(16).passes(16).photons(40000).max_depth(2));
        // the four 8 x 8 quadrants: color0 where u and v are on the same side of 1/2 (top-left
        // u < 1/2, v > 1/2: color1)
        for (int q = 0; q < 4; ++q) {
            int qx = q % 2, qy = q / 2;
            double sum = 0;
            for (int y = qy * 8; y < qy * 8 + 8; ++y)
                for (int x = qx * 8; x < qx * 8 + 8; ++x) sum += img.rgb[((size_t)y * 16 + x) * 3 + 1];
            double want = (qx == 1) != (qy == 0) ? 0.2 : 0.8;
            INFO("quadrant " << q << ": " << sum / 64 << " against " << want);
            CHECK(sum / 64 == Approx(want).epsilon(0.1));
        }
    }
}

TEST_CASE("textured specular reflectance, transmittance and roughness: each square as the constant it holds", "[render]") {
    // A checkerboard of two values over the plane (one period: four 16 x 16 quadrants of a 32 x 32
    // film) against the same plane with each value as a constant, same seed: every quadrant of the
    // textured image equals that quadrant of the constant one it holds. The response need not be
    // linear (a roughness is not), and the same seed makes the comparison nearly noise-free.
    struct Case { const char* name; std::string bsdf; const char* a; const char* b; };
    const Case cases[] = {
        {"conductor specular_reflectance", "<bsdf type=\"conductor\">$P</bsdf>", "specular_reflectance|0.9, 0.5, 0.1", "specular_reflectance|0.05, 0.2, 0.6"},
        {"roughconductor alpha", "<bsdf type=\"roughconductor\"><string name=\"distribution\" value=\"ggx\"/>$P</bsdf>", "alpha|0.05", "alpha|0.8"},
        {"roughdielectric specular_transmittance", "<bsdf type=\"roughdielectric\"><string name=\"distribution\" value=\"ggx\"/>"
                                                     "<float name=\"alpha\" value=\"0.3\"/>$P</bsdf>",
         "specular_transmittance|0.9, 0.8, 0.2", "specular_transmittance|0.1, 0.3, 0.7"},
        {"thindielectric specular_reflectance", "<bsdf type=\"thindielectric\">$P</bsdf>", "specular_reflectance|1, 0.6, 0.2", "specular_reflectance|0.1, 0.2, 0.9"},
    };
    const int n = 32;
    int index = 0;
    for (const Case& c : cases) {
        INFO(c.name);
        auto split = [](const std::string& s) { size_t bar = s.find('|'); return std::make_pair(s.substr(0, bar), s.substr(bar + 1)); };
        auto [param, a] = split(c.a);
        std::string b = split(c.b).second;
        auto with = [&](const std::string& props) { std::string x = c.bsdf; x.replace(x.find("$P"), 2, props); return x; };
        auto rgb = [](const std::string& v) { return "<rgb value=\"" + v + "\"/>"; };
        // a checkerboard of colours c0 and c1; one of one colour stands for the constant (it
        // compiles the same program as the textured plane, once; Mitsuba gives the two the same
        // image)
        auto checkerboard = [&](const std::string& c0, const std::string& c1) {
            return "<texture type=\"checkerboard\" name=\"" + param + "\">" + rgb(c0).insert(5, "name=\"color0\" ") +
                   rgb(c1).insert(5, "name=\"color1\" ") + "</texture>";
        };
        std::string checker = checkerboard(a, b);
        std::string tag = std::to_string(index++);
        Scene textured = load_scene(plane_scene_with("spec-t" + tag + ".xml", with(checker), n));
        REQUIRE(textured.textures.size() == 1);
        RenderSettings rs = render_settings(reference_algorithm().name).size(n).spp(64).max_depth(4);
        Image img = render_image(test_device(), textured, rs);
        Image img_a = render_image(test_device(), load_scene(plane_scene_with("spec-a" + tag + ".xml", with(checkerboard(a, a)), n)), rs);
        Image img_b = render_image(test_device(), load_scene(plane_scene_with("spec-b" + tag + ".xml", with(checkerboard(b, b)), n)), rs);
        // quadrants: color0 where u and v are on the same side of 1/2 (image top = v 1)
        double spread = 0;
        for (int q = 0; q < 4; ++q) {
            int qx = q % 2, qy = q / 2;
            // a one-channel parameter (alpha) reads a checkerboard's colours swapped, as Mitsuba
            // 3.9.1's eval_1 does
            bool color0 = ((qx == 1) == (qy == 0)) != (param == "alpha");
            const Image& want = color0 ? img_a : img_b;
            const Image& other = color0 ? img_b : img_a;
            for (int ch = 0; ch < 3; ++ch) {
                double got = 0, expect = 0, off = 0;
                for (int y = qy * 16; y < qy * 16 + 16; ++y)
                    for (int x = qx * 16; x < qx * 16 + 16; ++x) {
                        size_t i = ((size_t)y * n + x) * 3 + ch;
                        got += img.rgb[i];
                        expect += want.rgb[i];
                        off += other.rgb[i];
                    }
                spread = std::max(spread, std::fabs(off - expect) / expect);
                INFO("quadrant " << q << " channel " << ch << ": " << got / 256 << " against " << expect / 256 << " (the other value gives "
                                 << off / 256 << ")");
                CHECK(got == Approx(expect).epsilon(0.01));
            }
        }
        CHECK(spread > 0.05);  // the two values differ visibly: a texture read as either one fails
    }
}

// A 16-bit RGB PNG of w x h texels, row by row (written here: stb writes only 8-bit PNGs).
static void write_png16(const std::string& path, int w, int h, const std::vector<uint16_t>& rgb) {
    auto be32 = [](std::string& out, uint32_t v) { for (int s = 24; s >= 0; s -= 8) out += (char)(v >> s); };
    auto chunk = [&](std::string& out, const char* type, const std::string& data) {
        be32(out, (uint32_t)data.size());
        std::string body = std::string(type, 4) + data;
        out += body;
        be32(out, (uint32_t)crc32(0, (const Bytef*)body.data(), (uInt)body.size()));
    };
    std::string ihdr;
    be32(ihdr, (uint32_t)w);
    be32(ihdr, (uint32_t)h);
    ihdr += std::string("\x10\x02\x00\x00\x00", 5);  // 16 bits, RGB, deflate, no filter, no interlace
    std::string raw;
    for (int y = 0; y < h; ++y) {
        raw += '\0';
        for (int i = 0; i < w * 3; ++i) { raw += (char)(rgb[(size_t)y * w * 3 + i] >> 8); raw += (char)(rgb[(size_t)y * w * 3 + i] & 255); }
    }
    std::vector<Bytef> z(compressBound((uLong)raw.size()));
    uLongf zn = (uLongf)z.size();
    REQUIRE(compress(z.data(), &zn, (const Bytef*)raw.data(), (uLong)raw.size()) == Z_OK);
    std::string png = "\x89PNG\r\n\x1a\n";
    chunk(png, "IHDR", ihdr);
    chunk(png, "IDAT", std::string((const char*)z.data(), zn));
    chunk(png, "IEND", "");
    std::ofstream(path, std::ios::binary) << png;
}

TEST_CASE("a 16-bit PNG keeps its 16 bits, decoded from sRGB unless raw", "[scene]") {
    // two texels that one 8-bit value would merge: 0x8000 and 0x80ff
    std::string png = test_temp_dir() + "/deep.png";
    write_png16(png, 2, 1, {0x8000, 0x8000, 0x8000, 0x80ff, 0x1234, 0xffff});
    for (bool raw : {false, true}) {
        INFO("raw " << raw);
        Scene scene = load_scene(plane_scene(std::string("deep-") + (raw ? "r" : "s") + ".xml",
                                             "<texture type=\"bitmap\" name=\"reflectance\"><string name=\"filename\" value=\"" + png + "\"/>" +
                                                 "<boolean name=\"raw\" value=\"" + (raw ? "true" : "false") + "\"/></texture>", 8));
        REQUIRE(scene.textures.size() == 1);
        const SceneTexture& t = scene.textures[0];
        REQUIRE(t.rgba8.empty());
        REQUIRE(t.rgba32f.size() == 8);
        const uint16_t want[6] = {0x8000, 0x8000, 0x8000, 0x80ff, 0x1234, 0xffff};
        for (int i = 0; i < 6; ++i) {
            double c = want[i] / 65535.0;
            if (!raw) c = RefTexture::decode(c);
            CHECK(t.rgba32f[(i / 3) * 4 + i % 3] == Approx(c).epsilon(1e-6));
        }
        CHECK(t.rgba32f[0] != t.rgba32f[4]);  // the low byte is kept
    }
}

TEST_CASE("bad textures are refused with the file, the line and the problem", "[badinput]") {
    auto error_of = [](const std::string& name, const std::string& texture) {
        try {
            load_scene(plane_scene(name, texture, 8));
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    CHECK_THAT(error_of("t1.xml", "<texture type=\"bitmap\" name=\"reflectance\"><string name=\"filename\" value=\"nowhere.png\"/></texture>"),
               Catch::Contains("t1.xml:5") && Catch::Contains("texture file not found"));
    std::string not_png = write_temp_file("not-an-image.png", "hello");
    CHECK_THAT(error_of("t2.xml", "<texture type=\"bitmap\" name=\"reflectance\"><string name=\"filename\" value=\"" + not_png + "\"/></texture>"),
               Catch::Contains("not-an-image.png") && Catch::Contains("cannot read the texture image"));
    CHECK_THAT(error_of("t3.xml", "<texture type=\"bitmap\" name=\"reflectance\"><string name=\"filename\" value=\"$T/letter-f.png\"/>"
                                  "<string name=\"wrap_mode\" value=\"spiral\"/></texture>"),
               Catch::Contains("wrap_mode 'spiral'"));
    CHECK_THAT(error_of("t4.xml", "<texture type=\"noise\" name=\"reflectance\"/>"), Catch::Contains("unknown texture type 'noise'"));
    CHECK_THAT(error_of("t5.xml", "<rgb name=\"reflectance\" value=\"0.5\"/><texture type=\"checkerboard\" name=\"reflectance\"/>"),
               Catch::Contains("given twice"));
    CHECK_THAT(error_of("t6.xml", "<ref name=\"reflectance\" id=\"nothing\"/>"), Catch::Contains("names no <texture>"));
    // a top-level texture that nothing names warns
    std::string unused = write_temp_file("t8.xml", "<scene version=\"3.0.0\">\n<texture type=\"checkerboard\" id=\"spare\"/>\n"
                                                   "<sensor type=\"perspective\"><transform name=\"to_world\"><lookat origin=\"0,0,5\" target=\"0,0,0\" up=\"0,1,0\"/></transform></sensor>\n"
                                                   "<shape type=\"sphere\"/>\n<emitter type=\"constant\"/>\n</scene>\n");
    Scene with_unused = load_scene(unused);
    bool warned = false;
    for (const auto& w : with_unused.warnings) warned |= w.find("t8.xml:2") != std::string::npos && w.find("never referenced") != std::string::npos;
    CHECK(warned);
    CHECK_THAT(error_of("t7.xml", "<texture type=\"checkerboard\" name=\"reflectance\"><rgb name=\"color0\" value=\"1.5\"/></texture>"),
               Catch::Contains("must lie in [0, 1]"));
    // 65,536 texels wide, and none at all
    std::string wide = test_temp_dir() + "/wide.png", empty = test_temp_dir() + "/empty.png";
    write_png16(wide, 65536, 1, std::vector<uint16_t>(65536 * 3, 0x4000));
    write_png16(empty, 0, 0, {});
    CHECK_THAT(error_of("t9.xml", "<texture type=\"bitmap\" name=\"reflectance\"><string name=\"filename\" value=\"" + wide + "\"/></texture>"),
               Catch::Contains("wide.png") && Catch::Contains("65536 x 1 texels (1 to 32768 a side)"));
    CHECK_THAT(error_of("t10.xml", "<texture type=\"bitmap\" name=\"reflectance\"><string name=\"filename\" value=\"" + empty + "\"/></texture>"),
               Catch::Contains("empty.png") && Catch::Contains("texture"));
}

TEST_CASE("to_uv acts on (u, v) by its 4x4's upper-left 2x2 and translation, in document order", "[scene]") {
    // scale, then translate (each tag multiplies from the left): (u, v) -> (3u + 0.5, 2v + 0.25);
    // a rotation about z turns uv; z parts are dropped
    Scene scene = load_scene(plane_scene("to-uv.xml", "<texture type=\"checkerboard\" name=\"reflectance\"><transform name=\"to_uv\">"
                                                      "<scale x=\"3\" y=\"2\" z=\"7\"/><translate x=\"0.5\" y=\"0.25\" z=\"9\"/>"
                                                      "</transform></texture>", 8));
    REQUIRE(scene.textures.size() == 1);
    glm::dvec3 uv = scene.textures[0].to_uv * glm::dvec3(1.0, 1.0, 1.0);
    CHECK(uv.x == Approx(3.5));
    CHECK(uv.y == Approx(2.25));
    CHECK(uv.z == Approx(1.0));
    Scene turned = load_scene(plane_scene("to-uv-r.xml", "<texture type=\"checkerboard\" name=\"reflectance\"><transform name=\"to_uv\">"
                                                         "<rotate z=\"1\" angle=\"90\"/></transform></texture>", 8));
    glm::dvec3 r = turned.textures[0].to_uv * glm::dvec3(1.0, 0.0, 1.0);
    CHECK(r.x == Approx(0.0).margin(1e-12));
    CHECK(r.y == Approx(1.0));
}

TEST_CASE("a disk's texture coordinates are Mitsuba's radius and angle over 2 pi", "[render]") {
    // a unit disk at z = 0 filling the film from (0, 0, 3), a checkerboard of 2 x 4 periods over
    // its (r, phi / 2 pi), under a sky of 1: a pixel shows the checker colour it holds, the sky
    // outside the disk
    const int n = 32;
    std::string path = write_top_down_scene("disk-uv.xml", "  <shape type=\"disk\"><bsdf type=\"diffuse\"><texture type=\"checkerboard\" name=\"reflectance\">"
        "<rgb name=\"color0\" value=\"0.8\"/><rgb name=\"color1\" value=\"0.1\"/>"
        "<transform name=\"to_uv\"><scale x=\"2\" y=\"4\"/></transform></texture></bsdf></shape>\n"
        "  <emitter type=\"constant\"><rgb name=\"radiance\" value=\"1\"/></emitter>", n);
    Scene scene = load_scene(path);
    Image img = render_image(test_device(), scene, render_settings(reference_algorithm().name).size(n).spp(64).max_depth(2));
    auto reference = [](double x, double y) {
        double r = std::sqrt(x * x + y * y);
        if (r > 1.0) return 1.0;  // the sky
        double phi = std::atan2(y, x);
        if (phi < 0) phi += 2.0 * M_PI;
        double u = 2.0 * r, v = 4.0 * phi / (2.0 * M_PI);
        return (u - std::floor(u) > 0.5) == (v - std::floor(v) > 0.5) ? 0.8 : 0.1;
    };
    double worst = 0;
    for (int by = 0; by < n; by += 8)
        for (int bx = 0; bx < n; bx += 8) {
            double got = 0, want = 0;
            for (int y = by; y < by + 8; ++y)
                for (int x = bx; x < bx + 8; ++x) {
                    got += img.rgb[((size_t)y * n + x) * 3 + 1];
                    for (int sy = 0; sy < 8; ++sy)
                        for (int sx = 0; sx < 8; ++sx)
                            want += reference((x + (sx + 0.5) / 8) / n * 2 - 1, 1 - (y + (sy + 0.5) / 8) / n * 2) / 64.0;
                }
            got /= 64;
            want /= 64;
            worst = std::max(worst, std::fabs(got - want));
            INFO("block (" << bx << ", " << by << "): " << got << " against " << want);
            CHECK(std::fabs(got - want) <= 0.02);
        }
    INFO("worst block " << worst);
    CHECK(worst <= 0.02);
}

TEST_CASE("a sphere's texture coordinates are Mitsuba's angles in its object frame, turned with its to_world", "[render]") {
    // A diffuse unit sphere under a uniform sky is its reflectance. A checkerboard of 2 x 1
    // periods (to_uv scale x 2): on the hemisphere facing +z (v = theta / pi < 1/2) color1 where
    // phi / 2 pi lies in (1/4, 1/2) or (3/4, 1): the quadrants x < 0 < y and y < 0 < x of the
    // object frame; a quarter turn about z swaps the quadrants.
    auto sphere_scene = [](const std::string& name, const std::string& turn) {
        return write_temp_file(name, "<scene version=\"3.0.0\">\n"
                                     "  <sensor type=\"perspective\"><float name=\"fov\" value=\"32\"/>\n"
                                     "    <transform name=\"to_world\"><lookat origin=\"0,0,4\" target=\"0,0,0\" up=\"0,1,0\"/></transform>\n"
                                     "    <film type=\"hdrfilm\"><integer name=\"width\" value=\"32\"/><integer name=\"height\" value=\"32\"/></film></sensor>\n"
                                     "  <shape type=\"sphere\"><transform name=\"to_world\">" + turn + "</transform>\n"
                                     "    <bsdf type=\"diffuse\"><texture type=\"checkerboard\" name=\"reflectance\">"
                                     "<rgb name=\"color0\" value=\"0.8\"/><rgb name=\"color1\" value=\"0.2\"/>"
                                     "<transform name=\"to_uv\"><scale x=\"2\"/></transform></texture></bsdf></shape>\n"
                                     "  <emitter type=\"constant\"><rgb name=\"radiance\" value=\"1\"/></emitter>\n</scene>\n");
    };
    for (int turned = 0; turned < 2; ++turned) {
        Scene scene = load_scene(sphere_scene("sphere-uv-" + std::to_string(turned) + ".xml",
                                              turned ? "<rotate z=\"1\" angle=\"90\"/>" : ""));
        Image img = render_image(test_device(), scene, render_settings(reference_algorithm().name).size(32).spp(32).max_depth(2));
        // the image's quadrants, away from the axes and the silhouette (image x grows with world x)
        double sum[2][2] = {{0, 0}, {0, 0}};
        int count[2][2] = {{0, 0}, {0, 0}};
        for (int y = 0; y < 32; ++y)
            for (int x = 0; x < 32; ++x) {
                double px = (x + 0.5) / 16 - 1, py = 1 - (y + 0.5) / 16, r = std::sqrt(px * px + py * py);
                if (r > 0.7 || std::fabs(px) < 0.15 || std::fabs(py) < 0.15) continue;
                sum[py > 0][px > 0] += img.rgb[((size_t)y * 32 + x) * 3];
                ++count[py > 0][px > 0];
            }
        for (int top = 0; top < 2; ++top)
            for (int right = 0; right < 2; ++right) {
                bool dark = (top != right) != (turned == 1);  // x < 0 < y or y < 0 < x: color1, unless turned
                double mean = sum[top][right] / count[top][right];
                INFO("turned " << turned << ", quadrant top " << top << " right " << right << ": " << mean);
                CHECK(mean == Approx(dark ? 0.2 : 0.8).epsilon(0.05));
            }
    }
}
