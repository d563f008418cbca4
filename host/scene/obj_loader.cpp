// obj_loader.cpp - OBJ meshes through tinyobjloader, after a validating pass of our own:
// tinyobjloader reads "nan" and garbage as 0 and only warns about bad face indices, so every
// v/vn/vt/f line is checked here first and a bad one is an error naming the file and line.
#include <tiny_obj_loader.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <unordered_map>

#include "scene.h"
#include "scene_files.h"

namespace caustic {
namespace {

namespace fs = std::filesystem;

bool parse_strict(const std::string& tok, double& v) {
    const char* b = tok.c_str();
    char* e = nullptr;
    v = std::strtod(b, &e);
    return e != b && *e == '\0';
}

void check_numbers(const std::string& path, int line, std::istringstream& ss, size_t min_count, size_t max_count,
                   const std::string& what) {
    std::string tok;
    size_t n = 0;
    while (ss >> tok) {
        double v;
        if (!parse_strict(tok, v)) throw InputError(path, line, what + ": '" + tok + "' is not a number");
        if (!std::isfinite(v)) throw InputError(path, line, what + ": " + tok + " is not finite");
        if (std::fabs(v) > 1e30) throw InputError(path, line, what + ": " + tok + " is too large (|x| > 1e30)");
        ++n;
    }
    if (n < min_count || n > max_count)
        throw InputError(path, line, what + " needs " + std::to_string(min_count) +
                                         (max_count != min_count ? " to " + std::to_string(max_count) : std::string()) +
                                         " numbers, found " + std::to_string(n));
}

// Checks every line; returns the counts of v/vn/vt.
// mtl_libs: the material libraries it names that exist, in order (with_materials: else none is looked for).
void validate_obj_text(const std::string& path, const std::string& text, bool with_materials, std::vector<std::string>& warnings,
                       std::vector<std::string>& mtl_libs) {
    std::istringstream in(text);
    {
        // a binary file (an image, a compiled program) given as .obj: say so, not "no vertices"
        char head[4096];
        in.read(head, sizeof head);
        std::streamsize n = in.gcount();
        int odd = 0;
        for (std::streamsize i = 0; i < n; ++i) {
            unsigned char c = (unsigned char)head[i];
            if (c == 0) throw InputError(path, 0, "not a text file (an OBJ mesh is text)");
            if (c < 9 || (c > 13 && c < 32)) ++odd;
        }
        if (n > 0 && odd * 10 > n) throw InputError(path, 0, "not a text file (an OBJ mesh is text)");
        in.clear();
        in.seekg(0);
    }
    std::string line;
    int lineno = 0;
    long long nv = 0, nvn = 0, nvt = 0, faces = 0;
    struct Pending { long long index; int line; char kind; };
    std::vector<Pending> forward;  // positive indices beyond the count so far: checked at the end
    while (std::getline(in, line)) {
        ++lineno;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        auto hash = line.find('#');
        if (hash != std::string::npos) line.resize(hash);
        size_t start = line.find_first_not_of(" \t");
        if (start == std::string::npos) continue;
        size_t end = line.find_first_of(" \t", start);
        std::string key = line.substr(start, end == std::string::npos ? std::string::npos : end - start);
        std::istringstream ss(end == std::string::npos ? std::string() : line.substr(end));
        if (key.empty() || key[0] == '\r' || key[0] == '\v' || key[0] == '\f') continue;
        if (key == "v") { check_numbers(path, lineno, ss, 3, 7, "vertex"); ++nv; }
        else if (key == "vn") { check_numbers(path, lineno, ss, 3, 3, "normal"); ++nvn; }
        else if (key == "vt") { check_numbers(path, lineno, ss, 1, 3, "texture coordinate"); ++nvt; }
        else if (key == "f") {
            std::string tok;
            int count = 0;
            while (ss >> tok) {
                ++count;
                long long idx[3] = {0, 0, 0};
                bool present[3] = {false, false, false};
                size_t start = 0;
                for (int k = 0; k < 3 && start <= tok.size(); ++k) {
                    size_t slash = tok.find('/', start);
                    std::string part = tok.substr(start, slash == std::string::npos ? std::string::npos : slash - start);
                    if (!part.empty()) {
                        char* e = nullptr;
                        long long v = std::strtoll(part.c_str(), &e, 10);
                        if (*e != '\0' || v == 0)
                            throw InputError(path, lineno, "face: '" + tok + "' is not a valid vertex reference");
                        idx[k] = v;
                        present[k] = true;
                    } else if (k == 0) {
                        throw InputError(path, lineno, "face: '" + tok + "' has no vertex index");
                    }
                    if (slash == std::string::npos) break;
                    start = slash + 1;
                }
                const long long counts[3] = {nv, nvt, nvn};
                const char kinds[3] = {'v', 't', 'n'};
                const char* names[3] = {"vertex", "texture coordinate", "normal"};
                for (int k = 0; k < 3; ++k) {
                    if (!present[k]) continue;
                    if (idx[k] < 0 && idx[k] + counts[k] < 0)
                        throw InputError(path, lineno, std::string("face: relative ") + names[k] + " index " +
                                                           std::to_string(idx[k]) + " points before the first " + names[k]);
                    if (idx[k] > counts[k]) forward.push_back({idx[k], lineno, kinds[k]});
                }
            }
            if (count < 3) throw InputError(path, lineno, "face with " + std::to_string(count) + " vertices (at least 3 needed)");
            ++faces;
        } else if (key == "mtllib") {
            if (!with_materials) continue;  // (a shape of an XML scene: its BSDF is the scene's)
            std::string lib;
            std::getline(ss >> std::ws, lib);
            while (!lib.empty() && (lib.back() == ' ' || lib.back() == '\t')) lib.pop_back();
            std::string lib_path = (fs::path(path).parent_path() / lib).lexically_normal().string();
            if (!lib.empty() && scene_file_exists(lib_path)) mtl_libs.push_back(lib_path);
            else if (!lib.empty())
                warnings.push_back(InputError::format(path, lineno, "warning: material library '" + lib +
                                                                         "' not found: its materials are grey diffuse"));
        } else if (key == "o" || key == "g" || key == "s" || key == "usemtl") {
            continue;
        } else if (key == "l" || key == "p") {
            warnings.push_back(InputError::format(path, lineno, "warning: line and point elements are ignored"));
        } else {
            warnings.push_back(InputError::format(path, lineno, "warning: unknown OBJ statement '" + key + "' ignored"));
        }
    }
    for (const auto& p : forward) {
        long long count = p.kind == 'v' ? nv : (p.kind == 't' ? nvt : nvn);
        if (p.index > count)
            throw InputError(path, p.line, std::string("face: ") + (p.kind == 'v' ? "vertex" : p.kind == 't' ? "texture coordinate" : "normal") +
                                               " index " + std::to_string(p.index) + " is out of range (the file has " +
                                               std::to_string(count) + ")");
    }
    if (nv == 0) throw InputError(path, 0, "the mesh has no vertices");
    if (faces == 0) throw InputError(path, 0, "the mesh has no faces");
}

}  // namespace

ObjMesh read_obj(const std::string& path, bool with_materials) {
    ObjMesh mesh;
    std::string text, mtl_text;
    if (!read_scene_file(path, text)) throw InputError(path, 0, "cannot open the mesh file");
    std::vector<std::string> mtl_libs;
    validate_obj_text(path, text, with_materials, mesh.warnings, mtl_libs);
    // the libraries' text read here (from disk, or the bytes an MPI render sent), one after the other
    for (const std::string& lib : mtl_libs) {
        std::string t;
        if (read_scene_file(lib, t)) mtl_text += t + "\n";
    }
    tinyobj::ObjReaderConfig config;
    config.triangulate = true;
    config.vertex_color = false;
    tinyobj::ObjReader reader;
    if (!reader.ParseFromString(text, mtl_text, config))
        throw InputError(path, 0, "cannot read the mesh: " + reader.Error());
    if (with_materials && !reader.Warning().empty()) {
        std::istringstream ws(reader.Warning());
        std::string w;
        while (std::getline(ws, w)) {
            // a missing .mtl is reported above, in our words and with its line
            if (w.empty() || w.find("Material file") != std::string::npos || w.find("Failed to load material") != std::string::npos)
                continue;
            mesh.warnings.push_back(path + ": warning: " + w);
        }
    }
    const auto& attrib = reader.GetAttrib();
    bool has_normals = !attrib.normals.empty();
    // tinyobjloader and the check above must agree on every index: a line they read differently
    // (e.g. "v" followed by a vertical tab) must not turn into an out-of-range access
    const long long nverts = (long long)attrib.vertices.size() / 3, nnormals = (long long)attrib.normals.size() / 3;
    const long long nuvs = (long long)attrib.texcoords.size() / 2;
    bool has_uvs = nuvs > 0;
    for (const auto& shape : reader.GetShapes())
        for (const auto& idx : shape.mesh.indices)
            if (idx.vertex_index < 0 || idx.vertex_index >= nverts || idx.normal_index >= nnormals || idx.normal_index < -1 ||
                idx.texcoord_index >= nuvs || idx.texcoord_index < -1)
                throw InputError(path, 0, "a face refers to a vertex, normal or texture coordinate that does not exist (lines "
                                          "tinyobjloader could not read as vertices?)");
    // a vertex for each distinct (position, texture coordinate, normal) of the faces, as Mitsuba's
    // obj shape makes them: a position on a seam of either becomes several vertices
    struct Key {
        int v, t, n;
        bool operator==(const Key& o) const { return v == o.v && t == o.t && n == o.n; }
    };
    struct KeyHash {
        size_t operator()(const Key& k) const {
            uint64_t h = (uint64_t)(uint32_t)k.v * 0x9E3779B97F4A7C15ull;
            h ^= ((uint64_t)(uint32_t)k.t + 0x632BE59BD9B4E019ull) * 0xC2B2AE3D27D4EB4Full;
            h ^= ((uint64_t)(uint32_t)k.n + 0x85EBCA77C2B2AE63ull) * 0x165667B19E3779F9ull;
            return (size_t)(h ^ (h >> 29));
        }
    };
    std::unordered_map<Key, uint32_t, KeyHash> remap;
    for (const auto& shape : reader.GetShapes()) {
        const auto& m = shape.mesh;
        size_t offset = 0;
        for (size_t face = 0; face < m.num_face_vertices.size(); ++face) {
            unsigned fv = m.num_face_vertices[face];
            if (fv != 3) { offset += fv; continue; }
            glm::uvec3 tri;
            bool use_normals = has_normals;
            for (unsigned k = 0; k < 3; ++k) if (m.indices[offset + k].normal_index < 0) use_normals = false;
            for (unsigned k = 0; k < 3; ++k) {
                const auto& idx = m.indices[offset + k];
                Key key{idx.vertex_index, has_uvs ? idx.texcoord_index : -1, use_normals ? idx.normal_index : -1};
                auto it = remap.find(key);
                if (it == remap.end()) {
                    uint32_t id = (uint32_t)mesh.positions.size();
                    const float* v = &attrib.vertices[3 * (size_t)idx.vertex_index];
                    mesh.positions.push_back(glm::dvec3(v[0], v[1], v[2]));
                    if (has_normals) {
                        glm::vec3 n(0.0f);
                        if (use_normals) {
                            const float* nn = &attrib.normals[3 * (size_t)idx.normal_index];
                            n = glm::vec3(nn[0], nn[1], nn[2]);
                        }
                        mesh.normals.push_back(n);
                    }
                    if (has_uvs) {
                        glm::vec2 uv(0.0f);  // a face corner without one (Mitsuba leaves it undefined)
                        if (idx.texcoord_index >= 0) {
                            const float* t = &attrib.texcoords[2 * (size_t)idx.texcoord_index];
                            uv = glm::vec2(t[0], t[1]);
                        }
                        mesh.uvs.push_back(uv);
                    }
                    it = remap.emplace(key, id).first;
                }
                tri[k] = it->second;
            }
            mesh.triangles.push_back(tri);
            mesh.material_ids.push_back(face < m.material_ids.size() ? m.material_ids[face] : -1);
            offset += fv;
        }
    }
    // a normal of zero length (missing on some faces) means: use face normals for the mesh
    for (const auto& n : mesh.normals)
        if (glm::length(n) == 0.0f) { mesh.normals.clear(); break; }
    if (with_materials) {
        for (const auto& m : reader.GetMaterials()) {
            ObjMesh::Material mm;
            mm.name = m.name;
            mm.kd = {m.diffuse[0], m.diffuse[1], m.diffuse[2]};
            mm.ks = {m.specular[0], m.specular[1], m.specular[2]};
            mm.ke = {m.emission[0], m.emission[1], m.emission[2]};
            mm.ni = m.ior;
            mm.d = m.dissolve;
            mm.illum = m.illum;
            mesh.materials.push_back(mm);
        }
    }
    return mesh;
}

Scene load_obj_scene(const std::string& path) {
    Scene scene;
    scene.path = path;
    SceneFileScope files;  // the mesh and its .mtl
    scene.name = fs::path(path).stem().string();
    scene.width = 768;
    scene.height = 576;
    scene.spp = 16;
    ObjMesh mesh = read_obj(path, true);
    scene.warnings = mesh.warnings;
    // one shape per material used
    std::map<int, int> shape_of;
    auto check01 = [&](const std::string& mat, const char* what, glm::vec3 v) {
        for (int i = 0; i < 3; ++i)
            if (!(v[i] >= 0.0f && v[i] <= 1.0f))
                throw InputError(path, 0, "material '" + mat + "': " + what + " must lie in [0, 1]");
    };
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
        int mid = mesh.material_ids[t];
        if (mid >= (int)mesh.materials.size()) mid = -1;
        auto it = shape_of.find(mid);
        if (it == shape_of.end()) {
            SceneShape s;
            s.type = "obj";
            s.origin = path;
            SceneMaterial m;
            if (mid < 0) {
                scene.warnings.push_back(path + ": warning: faces without a material get a grey diffuse default");
            } else {
                const auto& om = mesh.materials[mid];
                if (om.illum == 4 || om.illum == 6 || om.illum == 7 || om.d < 1.0f) {
                    m.type = SceneMaterial::Dielectric;
                    m.int_ior = om.ni > 1.0f ? om.ni : 1.5f;
                    m.ext_ior = 1.0f;
                } else if ((om.illum == 3 || om.illum == 5) && glm::length(om.ks) > 0.0f) {
                    check01(om.name, "Ks", om.ks);
                    m.type = SceneMaterial::Conductor;
                    m.specular = om.ks;
                } else {
                    check01(om.name, "Kd", om.kd);
                    m.diffuse = om.kd;
                }
                if (om.ke.x < 0 || om.ke.y < 0 || om.ke.z < 0)
                    throw InputError(path, 0, "material '" + om.name + "': Ke must not be negative");
                if (om.ke.x > 0 || om.ke.y > 0 || om.ke.z > 0) { s.emitter = true; s.radiance = om.ke; }
            }
            scene.materials.push_back(m);
            s.material = (int)scene.materials.size() - 1;
            scene.shapes.push_back(s);
            it = shape_of.emplace(mid, (int)scene.shapes.size() - 1).first;
        }
        SceneShape& s = scene.shapes[it->second];
        glm::uvec3 tri = mesh.triangles[t];
        glm::uvec3 local;
        for (int k = 0; k < 3; ++k) {
            local[k] = (uint32_t)s.positions.size();
            s.positions.push_back(mesh.positions[tri[k]]);
            if (!mesh.normals.empty()) s.normals.push_back(mesh.normals[tri[k]]);
        }
        s.triangles.push_back(local);
    }
    frame_camera(scene);
    bool lit = false;
    for (const auto& s : scene.shapes) lit |= s.emitter;
    if (!lit) {
        scene.warnings.push_back(path + ": warning: no emitting material (Ke): a point light is placed at the camera");
        glm::dvec3 lo, hi;
        scene.bounds(lo, hi);
        SceneLight l;
        l.type = SceneLight::Point;
        l.position = scene.camera.origin;
        double d = glm::length(scene.camera.origin - (lo + hi) * 0.5);
        l.intensity = glm::vec3((float)(d * d));  // irradiance about 1 at the model
        l.origin = path;
        scene.lights.push_back(l);
    }
    validate_scene(scene);
    scene.files = files.paths();
    return scene;
}

}  // namespace caustic
