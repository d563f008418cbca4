// Mesh files. PLY: the same mesh in ASCII and in binary of both byte orders reads the same;
// polygons are fanned; the shipped bunny written as PLY loads as its OBJ does; truncated files and
// lying headers are refused with the file and the place (header line, data line or byte).
// Mitsuba's serialized format: the shipped bunny.serialized (scripts/make-assets.py) holds the
// OBJ's mesh twice, float32 with normals and uvs, float64 without; version 3 files; errors.
// A mesh without normals is smoothed as Mitsuba smooths it.
#include <catch2/catch.hpp>
#include <zlib.h>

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
    MeshFile a = read_ply(quad_ply("ascii", "q-ascii.ply"));
    MeshFile le = read_ply(quad_ply("binary_little_endian", "q-le.ply"));
    MeshFile be = read_ply(quad_ply("binary_big_endian", "q-be.ply"));
    for (const MeshFile* m : {&a, &le, &be}) {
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
    MeshFile ply = read_ply(ply_path);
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

TEST_CASE("a mesh file without normals is smoothed as Mitsuba smooths it: angle-weighted, unless face_normals", "[scene]") {
    // a cube of 12 triangles: at a corner, each of the three faces adds its normal with the
    // weight pi/2 (one triangle's right angle, or two triangles' 45 degrees), so every corner's
    // normal is the diagonal (+-1, +-1, +-1)/sqrt(3) however the faces are split
    std::string cube =
        "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
        "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 4 8 7 3\nf 1 5 8 4\nf 2 3 7 6\n";
    write_temp_file("smooth-cube.obj", cube);
    auto scene_with = [&](const std::string& extra) {
        return write_temp_file("smooth-cube" + std::to_string(extra.size()) + ".xml",
                               "<scene version=\"3.0.0\">\n"
                               "  <sensor type=\"perspective\"><transform name=\"to_world\"><lookat origin=\"0,0,9\" target=\"0,0,0\" up=\"0,1,0\"/></transform></sensor>\n"
                               "  <shape type=\"obj\"><string name=\"filename\" value=\"smooth-cube.obj\"/>" + extra +
                               "\n    <transform name=\"to_world\"><translate x=\"3\"/></transform></shape>\n"
                               "  <emitter type=\"constant\"/>\n</scene>\n");
    };
    Scene smooth = load_scene(scene_with(""));
    REQUIRE(smooth.shapes.size() == 1);
    const SceneShape& s = smooth.shapes[0];
    REQUIRE(s.normals.size() == 8);
    for (size_t i = 0; i < 8; ++i) {
        glm::dvec3 diagonal = glm::normalize(s.positions[i] - glm::dvec3(3, 0, 0));  // the world-space cube
        INFO("vertex " << i);
        CHECK(glm::length(glm::dvec3(s.normals[i]) - diagonal) < 1e-6);
    }
    CHECK(load_scene(scene_with("<boolean name=\"face_normals\" value=\"true\"/>")).shapes[0].normals.empty());

    // unequal corner angles: a vertex shared by a thin and a wide triangle in two planes leans to
    // the plane that has more angle there, by the angles' ratio
    std::vector<glm::dvec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0.2, 1}};
    // triangle 0 in z = 0 (normal +z, angle 90 degrees at vertex 0); triangle 1 in x = 0 (normal
    // +x, angle atan(0.2) at vertex 0)
    std::vector<glm::uvec3> t = {{0, 1, 2}, {0, 3, 4}};
    size_t zero = 0;
    std::vector<glm::vec3> n = angle_weighted_normals(p, t, &zero);
    double a0 = M_PI / 2, a1 = std::atan(0.2);
    glm::dvec3 want = glm::normalize(glm::dvec3(0, 0, 1) * a0 + glm::dvec3(glm::normalize(glm::cross(p[3] - p[0], p[4] - p[0]))) * a1);
    CHECK(glm::length(glm::dvec3(n[0]) - want) < 1e-6);
    CHECK(zero == 0);
    // a vertex only on a degenerate triangle gets (1, 0, 0), as in Mitsuba, and is counted
    p.push_back({5, 5, 5});
    t.push_back({5, 5, 1});
    n = angle_weighted_normals(p, t, &zero);
    CHECK(n[5] == glm::vec3(1, 0, 0));
    CHECK(zero == 1);
}

namespace {

// One mesh of a serialized file: the 4-byte header, then the zlib stream of its data.
std::string serialized_mesh(uint16_t version, uint32_t flags, const std::vector<glm::vec3>& p,
                            const std::vector<glm::uvec3>& t, uint64_t claimed_vertices = 0) {
    std::string data;
    auto put = [&](const void* v, size_t n) { data.append((const char*)v, n); };
    put(&flags, 4);
    if (version == 4) data += std::string("mesh") + '\0';
    uint64_t nv = claimed_vertices ? claimed_vertices : p.size(), nt = t.size();
    put(&nv, 8);
    put(&nt, 8);
    for (auto& v : p) put(&v, 12);
    for (auto& tri : t) put(&tri, 12);
    uLongf size = compressBound(data.size());
    std::string z(size, '\0');
    compress((Bytef*)&z[0], &size, (const Bytef*)data.data(), data.size());
    z.resize(size);
    uint16_t head[2] = {0x041C, version};
    return std::string((const char*)head, 4) + z;
}

std::string serialized_error(const std::string& name, const std::string& bytes, int index) {
    std::string path = write_temp_file(name, bytes);
    try {
        read_serialized(path, index);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("serialized: the shipped bunny.serialized holds the OBJ's mesh, float32 with normals and uvs, float64 without", "[scene]") {
    ObjMesh obj = read_obj(test_source_dir() + "/scenes/meshes/bunny-closed.obj", false);
    std::string path = test_source_dir() + "/scenes/meshes/bunny.serialized";
    MeshFile single = read_serialized(path, 0), dbl = read_serialized(path, 1);
    REQUIRE(single.positions.size() == obj.positions.size());
    REQUIRE(dbl.positions.size() == obj.positions.size());
    // the same triangles corner by corner (read_obj numbers the vertices in its own order)
    REQUIRE(single.triangles.size() == obj.triangles.size());
    REQUIRE(dbl.triangles == single.triangles);
    bool same = true;
    for (size_t k = 0; k < obj.triangles.size(); ++k)
        for (int c = 0; c < 3; ++c) {
            glm::dvec3 o = obj.positions[obj.triangles[k][c]];
            // the OBJ reader parses float32 (tinyobjloader), the script float64
            same = same && glm::vec3(dbl.positions[dbl.triangles[k][c]]) == glm::vec3(o) &&
                   single.positions[single.triangles[k][c]] == glm::dvec3(glm::vec3(o));
        }
    CHECK(same);
    CHECK(single.normals.size() == obj.positions.size());
    CHECK(single.uvs.size() == obj.positions.size());
    CHECK(dbl.normals.empty());
    CHECK(dbl.uvs.empty());
    // the normals it stores are the ones caustic computes for a mesh without any
    std::vector<glm::vec3> smooth = angle_weighted_normals(dbl.positions, dbl.triangles, nullptr);
    float worst = 0;
    for (size_t i = 0; i < smooth.size(); ++i) worst = std::max(worst, glm::length(smooth[i] - single.normals[i]));
    CHECK(worst < 1e-5f);
}

TEST_CASE("serialized: version 3 files, several meshes, and what is refused", "[scene][badinput]") {
    std::vector<glm::vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    std::vector<glm::uvec3> t = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    std::string a = serialized_mesh(3, 0x1000, p, t), b = serialized_mesh(3, 0x1000, p, {t[0]});
    uint32_t dict[3] = {0, (uint32_t)a.size(), 2};
    std::string v3 = a + b + std::string((const char*)dict, sizeof dict);
    std::string path = write_temp_file("two-v3.serialized", v3);
    CHECK(read_serialized(path, 0).triangles.size() == 4);
    CHECK(read_serialized(path, 1).triangles.size() == 1);
    CHECK_THAT(serialized_error("two-v3b.serialized", v3, 2), Catch::Contains("shape_index 2, but the file holds 2 meshes"));
    CHECK_THAT(serialized_error("v5.serialized", std::string("\x1c\x04\x05\x00", 4) + a.substr(4), 0),
               Catch::Contains("version 5"));
    CHECK_THAT(serialized_error("not.serialized", "ply\n", 0), Catch::Contains("not a Mitsuba serialized mesh"));
    // cut inside the compressed stream
    CHECK_THAT(serialized_error("cut.serialized", a.substr(0, a.size() / 2), 0), Catch::Contains("file ends inside the mesh"));
    // a corrupt stream
    std::string corrupt = a;
    for (size_t i = 8; i < corrupt.size(); i += 3) corrupt[i] = (char)(corrupt[i] ^ 0x5a);
    CHECK_THAT(serialized_error("corrupt.serialized", corrupt, 0), Catch::Contains("mesh 0"));
    // counts that the compressed data cannot hold are refused before allocating
    std::string lying = serialized_mesh(4, 0x1000, p, t, 1ull << 31);
    CHECK_THAT(serialized_error("lying.serialized", lying, 0), Catch::Contains("more than its compressed data can hold"));
    // a triangle that names a vertex past the end
    std::string bad_index = serialized_mesh(4, 0x1000, p, {glm::uvec3(0, 1, 9)});
    CHECK_THAT(serialized_error("index.serialized", bad_index, 0), Catch::Contains("vertex index 9 out of range (4 vertices)"));
    // tangents: Mitsuba 3 misreads them, caustic refuses
    CHECK_THAT(serialized_error("tangents.serialized", serialized_mesh(4, 0x1004, p, t), 0), Catch::Contains("tangents"));
}

TEST_CASE("OBJ texture coordinates: a vertex per distinct (v, vt, vn) as Mitsuba makes them, and flip_tex_coords", "[scene]") {
    // two triangles sharing the edge 1-3, whose vertex 3 has two texture coordinates (a seam)
    write_temp_file("seam.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.5\n"
                                "f 1/1 2/2 3/3\nf 1/1 3/5 4/4\n");
    auto scene_with = [&](const std::string& extra, const std::string& name) {
        return write_temp_file(name, "<scene version=\"3.0.0\">\n"
                                     "  <sensor type=\"perspective\"><transform name=\"to_world\"><lookat origin=\"0.5,0.5,3\" target=\"0.5,0.5,0\" up=\"0,1,0\"/></transform></sensor>\n"
                                     "  <shape type=\"obj\"><string name=\"filename\" value=\"seam.obj\"/>" + extra + "</shape>\n"
                                     "  <emitter type=\"constant\"/>\n</scene>\n");
    };
    Scene flipped = load_scene(scene_with("", "seam-a.xml"));
    const SceneShape& s = flipped.shapes[0];
    REQUIRE(s.positions.size() == 5);  // vertex 3 twice, once per texture coordinate
    REQUIRE(s.uvs.size() == 5);
    CHECK(s.uvs[1] == glm::vec2(1, 1));          // vt 1 0, v flipped (Mitsuba's obj default)
    CHECK(s.uvs[3] == glm::vec2(0.5f, 0.5f));
    Scene kept = load_scene(scene_with("<boolean name=\"flip_tex_coords\" value=\"false\"/>", "seam-b.xml"));
    CHECK(kept.shapes[0].uvs[1] == glm::vec2(1, 0));
    // without texture coordinates the vertices stay shared
    write_temp_file("plain.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n");
    std::string plain = write_temp_file("seam-c.xml", "<scene version=\"3.0.0\">\n"
                                        "  <sensor type=\"perspective\"><transform name=\"to_world\"><lookat origin=\"0.5,0.5,3\" target=\"0.5,0.5,0\" up=\"0,1,0\"/></transform></sensor>\n"
                                        "  <shape type=\"obj\"><string name=\"filename\" value=\"plain.obj\"/></shape>\n"
                                        "  <emitter type=\"constant\"/>\n</scene>\n");
    Scene shared = load_scene(plain);
    CHECK(shared.shapes[0].positions.size() == 4);
    CHECK(shared.shapes[0].uvs.empty());
}
