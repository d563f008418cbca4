// PLY meshes: the same mesh in ASCII and in binary of both byte orders reads the same; polygons
// are fanned; the shipped bunny written as PLY loads as its OBJ does; truncated files and lying
// headers are refused with the file and the place (header line, data line or byte).
#include <catch2/catch.hpp>

#include <cstring>
#include <fstream>

#include "common/input_error.h"
#include "scene/scene.h"
#include "test_support.h"

using namespace caustic;

namespace {

// A PLY file of a quad (one face of four vertices) and a triangle, with normals and uvs, in the
// given format ("ascii", "binary_little_endian", "binary_big_endian").
std::string quad_ply(const std::string& format, const std::string& name) {
    const float v[5][8] = {{0, 0, 0, 0, 0, 1, 0, 0}, {1, 0, 0, 0, 0, 1, 1, 0}, {1, 1, 0, 0, 0, 1, 1, 1},
                           {0, 1, 0, 0, 0, 1, 0, 1}, {0.5f, 0.5f, 1, 0, 1, 0, 0.5f, 0.5f}};
    std::string header = "ply\nformat " + format + " 1.0\ncomment a test mesh\nelement vertex 5\n"
                         "property float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\n"
                         "property float nz\nproperty float u\nproperty float v\nproperty uchar red\n"
                         "element face 2\nproperty list uchar int vertex_indices\nend_header\n";
    std::string body;
    if (format == "ascii") {
        for (const auto& r : v) {
            for (float x : r) body += std::to_string(x) + " ";
            body += "255\n";
        }
        body += "4 0 1 2 3\n3 0 4 1\n";
    } else {
        bool big = format == "binary_big_endian";
        auto put = [&](const void* p, size_t n) {
            std::string b((const char*)p, n);
            if (big) std::reverse(b.begin(), b.end());  // this machine is little-endian (x86-64)
            body += b;
        };
        for (const auto& r : v) {
            for (float x : r) put(&x, 4);
            unsigned char red = 255;
            put(&red, 1);
        }
        int32_t faces[2][5] = {{4, 0, 1, 2, 3}, {3, 0, 4, 1, 0}};
        for (int f = 0; f < 2; ++f) {
            unsigned char n = (unsigned char)faces[f][0];
            put(&n, 1);
            for (int j = 1; j <= n; ++j) put(&faces[f][j], 4);
        }
    }
    return write_temp_file(name, header + body);
}

std::string error_of(const std::string& path) {
    try {
        read_ply(path);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("PLY: ASCII and binary of both byte orders read the same mesh; polygons are fanned", "[scene]") {
    PlyMesh a = read_ply(quad_ply("ascii", "q-ascii.ply"));
    PlyMesh le = read_ply(quad_ply("binary_little_endian", "q-le.ply"));
    PlyMesh be = read_ply(quad_ply("binary_big_endian", "q-be.ply"));
    for (const PlyMesh* m : {&a, &le, &be}) {
        REQUIRE(m->positions.size() == 5);
        REQUIRE(m->normals.size() == 5);
        REQUIRE(m->uvs.size() == 5);
        REQUIRE(m->triangles.size() == 3);  // the quad as two triangles, then the triangle
        CHECK(m->triangles[0] == glm::uvec3(0, 1, 2));
        CHECK(m->triangles[1] == glm::uvec3(0, 2, 3));
        CHECK(m->triangles[2] == glm::uvec3(0, 4, 1));
        CHECK(m->positions[4] == glm::dvec3(0.5, 0.5, 1.0));
        CHECK(m->normals[4] == glm::vec3(0, 1, 0));
        CHECK(m->uvs[2] == glm::vec2(1, 1));
        bool colour_noted = false, fan_noted = false;
        for (const auto& n : m->notes) {
            colour_noted |= n.find("'red' ignored") != std::string::npos;
            fan_noted |= n.find("fanned") != std::string::npos;
        }
        CHECK(colour_noted);
        CHECK(fan_noted);
    }
}

TEST_CASE("PLY: the shipped bunny written as binary PLY loads as its OBJ does, in a scene too", "[scene]") {
    ObjMesh obj = read_obj(test_source_dir() + "/scenes/meshes/bunny-closed.obj", false);
    REQUIRE(!obj.triangles.empty());
    std::string header = "ply\nformat binary_big_endian 1.0\nelement vertex " + std::to_string(obj.positions.size()) +
                         "\nproperty double x\nproperty double y\nproperty double z\nelement face " +
                         std::to_string(obj.triangles.size()) + "\nproperty list uchar uint vertex_index\nend_header\n";
    std::string body;
    auto put = [&](const void* p, size_t n) {
        std::string b((const char*)p, n);
        std::reverse(b.begin(), b.end());
        body += b;
    };
    for (const auto& p : obj.positions) for (int k = 0; k < 3; ++k) put(&p[k], 8);
    for (const auto& t : obj.triangles) {
        unsigned char three = 3;
        put(&three, 1);
        for (int k = 0; k < 3; ++k) put(&t[k], 4);
    }
    std::string ply_path = write_temp_file("bunny.ply", header + body);
    PlyMesh ply = read_ply(ply_path);
    REQUIRE(ply.positions.size() == obj.positions.size());
    REQUIRE(ply.triangles.size() == obj.triangles.size());
    CHECK(ply.positions == obj.positions);
    CHECK(ply.triangles == obj.triangles);
    // as a scene element, with to_world, beside the same mesh as OBJ
    std::string obj_copy = write_temp_file("bunny-copy.obj", read_text(test_source_dir() + "/scenes/meshes/bunny-closed.obj"));
    auto scene_with = [&](const std::string& type, const std::string& file) {
        return write_temp_file("ply-scene-" + type + ".xml",
                               "<scene version=\"3.0.0\">\n"
                               "  <sensor type=\"perspective\"><transform name=\"to_world\"><lookat origin=\"0,0.1,0.5\" target=\"0,0.1,0\" up=\"0,1,0\"/></transform></sensor>\n"
                               "  <shape type=\"" + type + "\"><string name=\"filename\" value=\"" + file + "\"/>\n"
                               "    <transform name=\"to_world\"><scale value=\"2\"/></transform></shape>\n"
                               "  <emitter type=\"constant\"/>\n</scene>\n");
    };
    Scene from_ply = load_scene(scene_with("ply", "bunny.ply"));
    Scene from_obj = load_scene(scene_with("obj", "bunny-copy.obj"));
    REQUIRE(from_ply.shapes.size() == 1);
    REQUIRE(from_obj.shapes.size() == 1);
    CHECK(from_ply.shapes[0].positions == from_obj.shapes[0].positions);
    CHECK(from_ply.shapes[0].triangles == from_obj.shapes[0].triangles);
}

TEST_CASE("PLY: truncated files and lying headers are refused with the file and the place", "[scene][badinput]") {
    std::string good = read_text(quad_ply("binary_little_endian", "q-good.ply"));
    // cut inside the face data: the header promises more bytes than there are
    std::string cut = write_temp_file("q-cut.ply", good.substr(0, good.size() - 6));
    std::string e = error_of(cut);
    CHECK(e.find("q-cut.ply") != std::string::npos);
    CHECK((e.find("byte") != std::string::npos || e.find("bytes") != std::string::npos));
    // a header that claims 10^12 vertices: refused before anything is allocated
    std::string lying = good;
    lying.replace(lying.find("element vertex 5"), 16, "element vertex 1000000000000");
    e = error_of(write_temp_file("q-lying.ply", lying));
    CHECK(e.find("q-lying.ply") != std::string::npos);
    CHECK(e.find("promises") != std::string::npos);
    // an index outside the vertices, in ASCII: the data line is named
    std::string ascii = read_text(quad_ply("ascii", "q-a.ply"));
    ascii.replace(ascii.find("3 0 4 1"), 7, "3 0 9 1");
    e = error_of(write_temp_file("q-index.ply", ascii));
    CHECK(e.find("q-index.ply:23") != std::string::npos);
    CHECK(e.find("vertex index 9") != std::string::npos);
    // not a PLY, an unknown format, a face of two vertices, a missing end_header
    CHECK(error_of(write_temp_file("q-not.ply", "solid x\n")).find("not a PLY file") != std::string::npos);
    std::string unknown = good;
    unknown.replace(unknown.find("binary_little_endian"), 20, "binary_middle_endian");
    CHECK(error_of(write_temp_file("q-fmt.ply", unknown)).find("q-fmt.ply:2: unknown PLY format") != std::string::npos);
    std::string two = read_text(quad_ply("ascii", "q-b.ply"));
    two.replace(two.find("3 0 4 1"), 7, "2 0 4");
    CHECK(error_of(write_temp_file("q-two.ply", two)).find("has 2 vertices") != std::string::npos);
    CHECK(error_of(write_temp_file("q-end.ply", "ply\nformat ascii 1.0\nelement vertex 0\n")).find("no end_header") != std::string::npos);
    // through the CLI: exit 2, the file named
    std::string scene = write_temp_file("ply-bad-scene.xml",
                                        "<scene version=\"3.0.0\"><sensor type=\"perspective\"/>"
                                        "<shape type=\"ply\"><string name=\"filename\" value=\"q-cut.ply\"/></shape>"
                                        "<emitter type=\"constant\"/></scene>\n");
    std::string out;
    CHECK(run_caustic("info " + scene, &out) == 2);
    CHECK(out.find("q-cut.ply") != std::string::npos);
}
