// Bad input: every hostile file gives an InputError naming the file, the line where there is
// one, and the problem - never a crash or a hang. The CLI's exit code 2 is checked in test_cli.
#include <catch2/catch.hpp>

#include <chrono>
#include <filesystem>

#include "scene/scene.h"
#include "test_support.h"

using namespace caustic;

namespace {

const char* kHead = R"(<scene version="3.0.0">
<sensor type="perspective"><transform name="to_world"><lookat origin="0,0,5" target="0,0,0"/></transform></sensor>
)";

// Loads text as a scene; returns the error message ("" when it loaded).
std::string load_error(const std::string& name, const std::string& text) {
    std::string p = write_temp_file("bad/" + name, text);
    try {
        load_scene(p);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

void expect_error(const std::string& name, const std::string& text, const std::string& needle, int line) {
    std::string e = load_error(name, text);
    INFO(name << ": " << e);
    REQUIRE(!e.empty());
    CHECK(e.find(needle) != std::string::npos);
    if (line > 0) CHECK(e.find(name + ":" + std::to_string(line) + ":") != std::string::npos);
}

}  // namespace

TEST_CASE("malformed XML names the file and line", "[badinput]") {
    expect_error("unterminated.xml", std::string(kHead) + "<shape type=\"sphere\">\n<float name=\"radius\" value=\"1\"/>\n", "malformed XML", 0);
    expect_error("garbage.xml", "<scene version=\"3.0.0\">\n<shape type=\"sphere\"\n</scene>\n", "malformed XML", 0);
    expect_error("notxml.xml", "hello\n", "malformed XML", 0);
    expect_error("root.xml", "<world/>\n", "expected <scene>", 1);
    expect_error("empty.xml", "", "malformed XML", 0);
}

TEST_CASE("unknown elements, types and parameters", "[badinput]") {
    expect_error("elem.xml", std::string(kHead) + "<teapot/>\n</scene>\n", "unknown element <teapot>", 3);
    expect_error("shape.xml", std::string(kHead) + "<shape type=\"torus\"/>\n</scene>\n", "unknown shape type 'torus'", 3);
    expect_error("param.xml", std::string(kHead) + "<shape type=\"sphere\">\n<float name=\"radius\" value=\"1\"/>\n<float name=\"wobble\" value=\"1\"/>\n</shape>\n</scene>\n",
                 "no parameter 'wobble'", 5);
    expect_error("bsdf.xml", std::string(kHead) + "<shape type=\"sphere\"><bsdf type=\"velvet\"/></shape>\n</scene>\n", "unknown bsdf type 'velvet'", 3);
    // roughplastic's coat is isotropic in Mitsuba 3 (it refuses alpha_u != alpha_v), its alpha a float
    expect_error("roughplastic.xml", std::string(kHead) + "<shape type=\"sphere\"><bsdf type=\"roughplastic\">\n<float name=\"alpha_u\" value=\"0.1\"/>"
                 "<float name=\"alpha_v\" value=\"0.3\"/></bsdf></shape>\n</scene>\n", "roughplastic's coat must be isotropic", 4);
    expect_error("roughplastic-tex.xml", std::string(kHead) + "<shape type=\"sphere\"><bsdf type=\"roughplastic\">\n<texture type=\"checkerboard\" name=\"alpha\"/>"
                 "</bsdf></shape>\n</scene>\n", "'alpha' cannot be a texture", 4);
    expect_error("roughplastic-alpha.xml", std::string(kHead) + "<shape type=\"sphere\"><bsdf type=\"roughplastic\">\n<float name=\"alpha\" value=\"0\"/>"
                 "</bsdf></shape>\n</scene>\n", "alpha must lie in (0, 1]", 4);
    expect_error("ref.xml", std::string(kHead) + "<shape type=\"sphere\"><ref id=\"nope\"/></shape>\n</scene>\n", "names no bsdf", 3);
    expect_error("dollar.xml", std::string(kHead) + "<shape type=\"sphere\"><float name=\"radius\" value=\"$r\"/></shape>\n</scene>\n", "$r", 3);
}

TEST_CASE("bad numbers: NaN, Inf, garbage, huge, negative radius, reflectance above 1", "[badinput]") {
    auto sphere = [](const std::string& radius) {
        return std::string(kHead) + "<shape type=\"sphere\">\n<float name=\"radius\" value=\"" + radius + "\"/>\n</shape>\n</scene>\n";
    };
    expect_error("nan.xml", sphere("nan"), "not finite", 4);
    expect_error("inf.xml", sphere("inf"), "not finite", 4);
    expect_error("garbage-number.xml", sphere("1.0abc"), "not a number", 4);
    expect_error("huge.xml", sphere("1e300"), "too large", 4);
    expect_error("negative.xml", sphere("-1"), "negative radius", 3);
    expect_error("albedo.xml", std::string(kHead) + "<shape type=\"sphere\"><bsdf type=\"diffuse\">\n<rgb name=\"reflectance\" value=\"0.5, 1.5, 0.5\"/>\n</bsdf></shape>\n</scene>\n",
                 "must lie in [0, 1]", 4);
    expect_error("point-nan.xml", std::string(kHead) + "<emitter type=\"point\">\n<point name=\"position\" x=\"nan\" y=\"0\" z=\"0\"/>\n</emitter>\n</scene>\n",
                 "not finite", 4);
}

TEST_CASE("films too large are refused while parsing", "[badinput]") {
    auto t0 = std::chrono::steady_clock::now();
    expect_error("film.xml", std::string("<scene version=\"3.0.0\">\n<sensor type=\"perspective\">\n<film type=\"hdrfilm\">\n"
                                         "<integer name=\"width\" value=\"2147483647\"/>\n<integer name=\"height\" value=\"1\"/>\n</film>\n</sensor>\n</scene>\n"),
                 "too large", 3);
    expect_error("film-overflow.xml", std::string("<scene version=\"3.0.0\">\n<sensor type=\"perspective\">\n<film type=\"hdrfilm\">\n"
                                                  "<integer name=\"width\" value=\"99999999999\"/>\n</film>\n</sensor>\n</scene>\n"),
                 "does not fit", 4);
    CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 10.0);
}

TEST_CASE("Mitsuba rules: sphere shear, point with both position and to_world, twosided dielectric, a conductor's eta, k and name", "[badinput]") {
    expect_error("shear.xml", std::string(kHead) + "<shape type=\"sphere\">\n<transform name=\"to_world\"><scale x=\"1\" y=\"2\" z=\"1\"/></transform>\n</shape>\n</scene>\n",
                 "non-uniformly", 3);
    expect_error("point.xml", std::string(kHead) + "<emitter type=\"point\">\n<point name=\"position\" value=\"0,0,0\"/>\n"
                                                   "<transform name=\"to_world\"><translate x=\"1\"/></transform>\n</emitter>\n</scene>\n",
                 "not both", 3);
    expect_error("twosided.xml", std::string(kHead) + "<bsdf type=\"twosided\" id=\"a\">\n<bsdf type=\"dielectric\"/>\n</bsdf>\n</scene>\n",
                 "transmissive", 3);
    expect_error("conductor.xml", std::string(kHead) + "<bsdf type=\"conductor\" id=\"a\">\n<string name=\"material\" value=\"Au\"/>\n<float name=\"eta\" value=\"1\"/>\n</bsdf>\n</scene>\n",
                 "not both", 5);
    // a named conductor Mitsuba does not know (the message lists the names), a negative or NaN
    // index of refraction
    expect_error("unknown-ior.xml", std::string(kHead) + "<bsdf type=\"conductor\" id=\"a\">\n<string name=\"material\" value=\"gold\"/>\n</bsdf>\n</scene>\n",
                 "unknown material 'gold' (none, a-C, Ag, Al,", 4);
    expect_error("negative-k.xml", std::string(kHead) + "<bsdf type=\"conductor\" id=\"a\">\n<rgb name=\"k\" value=\"1, -2, 3\"/>\n</bsdf>\n</scene>\n",
                 "'k' must not be negative", 4);
    expect_error("spectrum-file.xml", std::string(kHead) + "<bsdf type=\"conductor\" id=\"a\">\n<spectrum name=\"eta\" filename=\"Au.eta.spd\"/>\n</bsdf>\n</scene>\n",
                 "spectrum file not found", 4);
    expect_error("huge-k.xml", std::string(kHead) + "<bsdf type=\"conductor\" id=\"a\">\n<float name=\"k\" value=\"1e20\"/>\n</bsdf>\n</scene>\n",
                 "at most 10^4", 4);
    expect_error("nan-eta.xml", std::string(kHead) + "<bsdf type=\"roughconductor\" id=\"a\">\n<float name=\"eta\" value=\"nan\"/>\n</bsdf>\n</scene>\n",
                 "not finite", 4);
}

TEST_CASE("recursive include and missing files", "[badinput]") {
    write_temp_file("bad/loop-b.xml", "<scene version=\"3.0.0\">\n<include filename=\"loop-a.xml\"/>\n</scene>\n");
    expect_error("loop-a.xml", "<scene version=\"3.0.0\">\n<include filename=\"loop-b.xml\"/>\n</scene>\n", "recursive <include>", 0);
    expect_error("self.xml", "<scene version=\"3.0.0\">\n<include filename=\"self.xml\"/>\n</scene>\n", "recursive <include>", 2);
    expect_error("mesh.xml", std::string(kHead) + "<shape type=\"obj\">\n<string name=\"filename\" value=\"nowhere.obj\"/>\n</shape>\n</scene>\n",
                 "mesh file not found", 3);
    CHECK_THROWS_AS(load_scene(test_temp_dir() + "/does-not-exist.xml"), InputError);
}

TEST_CASE("empty scenes and scenes without a sensor", "[badinput]") {
    expect_error("noshape.xml", std::string(kHead) + "</scene>\n", "empty scene", 0);
    expect_error("nosensor.xml", "<scene version=\"3.0.0\">\n<shape type=\"sphere\"/>\n</scene>\n", "no <sensor>", 0);
}

TEST_CASE("bad OBJ files: NaN, garbage, out-of-range indices, degenerate faces", "[badinput]") {
    auto obj_scene = [](const std::string& objname) {
        return std::string(kHead) + "<shape type=\"obj\"><string name=\"filename\" value=\"" + objname + "\"/></shape>\n</scene>\n";
    };
    auto obj_error = [&](const std::string& objname, const std::string& obj, const std::string& needle, int line) {
        write_temp_file("bad/" + objname, obj);
        std::string e = load_error(objname + ".xml", obj_scene(objname));
        INFO(objname << ": " << e);
        REQUIRE(!e.empty());
        CHECK(e.find(needle) != std::string::npos);
        if (line > 0) CHECK(e.find(objname + ":" + std::to_string(line) + ":") != std::string::npos);
    };
    obj_error("nan.obj", "v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n", "not finite", 3);
    obj_error("garbage.obj", "v 0 0 0\nv 1 zero 0\nv 0 1 0\nf 1 2 3\n", "not a number", 2);
    obj_error("short.obj", "v 0 0\nf 1 1 1\n", "needs 3", 1);
    obj_error("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "out of range", 4);
    obj_error("negative.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n", "before the first", 4);
    obj_error("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "not a valid vertex reference", 4);
    obj_error("twovert.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n", "at least 3", 3);
    obj_error("degenerate.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\nf 1 1 2\n", "degenerate", 0);
    obj_error("noface.obj", "v 0 0 0\nv 1 0 0\n", "no faces", 0);
    // a mesh with some degenerate triangles loads, with a warning
    write_temp_file("bad/somedegenerate.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nf 1 2 3\nf 1 2 4\n");
    Scene s = load_scene(write_temp_file("bad/somedegenerate.xml", obj_scene("somedegenerate.obj")));
    CHECK(s.triangle_count() == 1);
    bool warned = false;
    for (auto& w : s.warnings) warned |= w.find("degenerate") != std::string::npos;
    CHECK(warned);
}

TEST_CASE("an OBJ of a million identical lines is handled quickly", "[badinput]") {
    std::string obj;
    obj.reserve(12 * 1000000);
    for (int i = 0; i < 1000000; ++i) obj += "v 1 2 3\n";
    write_temp_file("bad/million.obj", obj);
    auto t0 = std::chrono::steady_clock::now();
    std::string e = load_error("million.xml", std::string(kHead) + "<shape type=\"obj\"><string name=\"filename\" value=\"million.obj\"/></shape>\n</scene>\n");
    CHECK(e.find("no faces") != std::string::npos);
    CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 10.0);
}

TEST_CASE("shapes too small for float32 at their distance are refused", "[badinput]") {
    expect_error("far-tiny.xml", std::string(kHead) + "<shape type=\"sphere\">\n<point name=\"center\" x=\"1e5\" y=\"-1e5\" z=\"1e5\"/>\n"
                                                      "<float name=\"radius\" value=\"1e-4\"/>\n</shape>\n</scene>\n",
                 "cannot be represented in float32", 0);
    // a unit sphere that far away is fine
    CHECK(load_error("far-unit.xml", std::string(kHead) + "<shape type=\"sphere\"><point name=\"center\" x=\"1e5\" y=\"-1e5\" z=\"1e5\"/></shape>\n"
                                                          "<emitter type=\"constant\"/>\n</scene>\n") == "");
}

TEST_CASE("inputs the fuzzers found: no crash, a clear error or a scene", "[badinput]") {
    // tests/data/fuzz/: every file that once crashed a loader under scripts/fuzz.sh
    for (auto& e : std::filesystem::directory_iterator(test_source_dir() + "/tests/data/fuzz")) {
        std::string p = e.path().string();
        INFO(p);
        try {
            if (e.path().extension() == ".ply") read_ply(p);  // the mesh readers' own finds
            else if (e.path().extension() == ".serialized") for (int i : {0, 1}) read_serialized(p, i);
            else load_scene(p);
        } catch (const InputError& err) {
            CHECK(std::string(err.what()).find(e.path().filename().string()) != std::string::npos);
        }
    }
}

TEST_CASE("bad input says where and what: includes, mismatched tags, binary meshes, missing .mtl, unused defaults", "[badinput]") {
    // a missing <include>: the including file and line
    expect_error("inc.xml", std::string(kHead) + "<include filename=\"nothere.xml\"/>\n</scene>\n", "<include>: cannot open", 3);
    // a mismatched end tag: the line of the element it should have closed, too
    expect_error("mismatch.xml", std::string(kHead) + "<shape type=\"sphere\">\n<float name=\"radius\" value=\"1\"/>\n</bsdf>\n</scene>\n",
                 "opened at line 3", 5);
    // a binary file as .obj
    std::string bin(600, '\0');
    for (size_t i = 0; i < bin.size(); ++i) bin[i] = (char)(i * 37 % 256);
    std::string p = write_temp_file("bad/binary.obj", bin);
    try {
        load_scene(p);
        FAIL("a binary .obj loaded");
    } catch (const InputError& e) {
        CHECK(std::string(e.what()).find("not a text file") != std::string::npos);
    }
    // a missing .mtl: one warning in caustic's words, with the OBJ's line
    std::string obj = write_temp_file("bad/nomtl.obj", "# a triangle\nmtllib missing.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    Scene s = load_scene(obj);
    int mtl_warnings = 0;
    for (const auto& w : s.warnings) mtl_warnings += w.find("missing.mtl") != std::string::npos || w.find("aterial file") != std::string::npos;
    CHECK(mtl_warnings == 1);
    bool named = false;
    for (const auto& w : s.warnings) named = named || w.find("nomtl.obj:2: warning: material library 'missing.mtl' not found") != std::string::npos;
    CHECK(named);
    // a <default> nothing reads warns, naming its line
    std::string xml = write_temp_file("bad/unused-default.xml", std::string(kHead) + "<default name=\"spp_typo\" value=\"4\"/>\n"
                                                                 "<shape type=\"sphere\"/>\n</scene>\n");
    Scene u = load_scene(xml);
    bool warned = false;
    for (const auto& w : u.warnings) warned = warned || w.find("unused-default.xml:3: warning: <default name=\"spp_typo\"> is never referenced") != std::string::npos;
    CHECK(warned);
}

TEST_CASE("rough materials: a known distribution, alpha in (0, 1], alpha or both alpha_u and alpha_v", "[badinput]") {
    auto shape = [](const std::string& bsdf) {
        return std::string(kHead) + "<shape type=\"sphere\">\n" + bsdf + "\n</shape>\n</scene>\n";
    };
    expect_error("phong.xml", shape(R"(<bsdf type="roughconductor"><string name="distribution" value="phong"/></bsdf>)"),
                 "unknown distribution 'phong' (beckmann or ggx)", 4);
    expect_error("alpha0.xml", shape(R"(<bsdf type="roughdielectric"><string name="distribution" value="ggx"/>
<float name="alpha" value="0"/></bsdf>)"), "alpha must lie in (0, 1]", 5);
    expect_error("alpha-v-negative.xml", shape(R"(<bsdf type="roughconductor">
<float name="alpha_u" value="0.1"/><float name="alpha_v" value="-0.3"/></bsdf>)"), "alpha_v must lie in (0, 1]", 5);
    expect_error("alpha-u-alone.xml", shape(R"(<bsdf type="roughconductor">
<float name="alpha_u" value="0.1"/></bsdf>)"), "give both alpha_u and alpha_v, or alpha", 5);
    expect_error("alpha-and-alpha-u.xml", shape(R"(<bsdf type="roughconductor"><float name="alpha" value="0.2"/>
<float name="alpha_u" value="0.1"/><float name="alpha_v" value="0.3"/></bsdf>)"), "give alpha, or alpha_u and alpha_v, not both", 5);
    expect_error("twosided-rough-glass.xml", shape(R"(<bsdf type="twosided"><bsdf type="roughdielectric"><string name="distribution" value="ggx"/></bsdf></bsdf>)"),
                 "twosided may not wrap a transmissive bsdf", 4);
}
