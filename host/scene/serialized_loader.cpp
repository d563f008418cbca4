// serialized_loader.cpp - Mitsuba's `serialized` mesh files, as Mitsuba 3's `serialized` shape
// reads them. A file is one or more meshes, each a little-endian header (uint16 0x041C, uint16
// version 3 or 4) followed by a zlib stream of: uint32 flags; the mesh's name, NUL-terminated
// (version 4); uint64 vertex and triangle counts; positions, then normals (flag 0x0001), texture
// coordinates (0x0002) and colours (0x0008, read past), as float32 or float64 (0x2000); uint32
// triangle indices. A file of several meshes ends with a dictionary: each mesh's byte offset
// (uint64 in version 4, uint32 in 3), then the uint32 count. Mitsuba 3 ignores the file's
// face-normals flag (0x0010): only the shape's face_normals counts, so here too. Every error
// names the file, the mesh and the byte (of the file, or of the mesh's decompressed data).
#include <zlib.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>

#include "common/input_error.h"
#include "scene_files.h"
#include "scene.h"

namespace caustic {
namespace {

constexpr uint16_t kFormatId = 0x041C;
constexpr uint32_t kHasNormals = 0x0001, kHasTexcoords = 0x0002, kHasTangents = 0x0004, kHasColors = 0x0008,
                   kDoublePrecision = 0x2000;
// zlib's largest compression ratio (deflate's maximum, about 1032:1): a count that would need
// more decompressed bytes than that is a lie, refused before anything is allocated
constexpr uint64_t kMaxInflateRatio = 1100;

class MeshStream {
public:
    MeshStream(const std::string& path, int mesh, const std::string& file, size_t start)
        : path_(path), mesh_(mesh), file_(file) {
        std::memset(&z_, 0, sizeof z_);
        if (inflateInit(&z_) != Z_OK) fail_file(start, "zlib cannot start");
        next_ = start;
        refill();
        compressed_ = file_.size() - start;
    }
    ~MeshStream() { inflateEnd(&z_); }
    [[noreturn]] void fail(const std::string& what) const {
        throw InputError(path_, 0, "mesh " + std::to_string(mesh_) + ", decompressed byte " + std::to_string(pos_) + ": " + what);
    }
    [[noreturn]] void fail_file(size_t at, const std::string& what) const {
        throw InputError(path_, 0, "mesh " + std::to_string(mesh_) + ", byte " + std::to_string(at) + ": " + what);
    }
    void read(void* out, size_t n) {
        z_.next_out = (Bytef*)out;
        z_.avail_out = (uInt)n;
        while (z_.avail_out > 0) {
            if (ended_) fail("the mesh's data ends here, " + std::to_string(z_.avail_out) + " bytes short");
            int r = inflate(&z_, Z_NO_FLUSH);
            if (r == Z_STREAM_END) ended_ = true;
            else if (r != Z_OK) fail(std::string("the compressed data is corrupt (zlib: ") + (z_.msg ? z_.msg : "error") + ")");
            else if (z_.avail_in == 0 && z_.avail_out > 0 && !refill()) fail("the file ends inside the mesh's compressed data");
        }
        pos_ += n;
    }
    template <class T> T get() {
        T v;
        read(&v, sizeof v);  // little-endian, as this machine (x86-64, aarch64)
        return v;
    }
    // the decompressed bytes the rest of the stream can hold at most
    uint64_t capacity() const { return compressed_ * kMaxInflateRatio; }
    uint64_t position() const { return pos_; }
private:
    // hands zlib the next part of the file (zlib counts its input in 32 bits); false at the end
    bool refill() {
        size_t n = std::min<size_t>(file_.size() - next_, 1u << 30);
        if (n == 0) return false;
        z_.next_in = (Bytef*)file_.data() + next_;
        z_.avail_in = (uInt)n;
        next_ += n;
        return true;
    }
    std::string path_;
    int mesh_;
    size_t next_ = 0;
    const std::string& file_;
    z_stream z_;
    uint64_t pos_ = 0, compressed_ = 0;
    bool ended_ = false;
};

template <class T> T le_at(const std::string& file, size_t at) {
    T v;
    std::memcpy(&v, file.data() + at, sizeof v);
    return v;
}

}  // namespace

MeshFile read_serialized(const std::string& path, int shape_index) {
    std::string file;
    if (!read_scene_file(path, file)) throw InputError(path, 0, "cannot open the serialized mesh file");
    auto fail = [&](const std::string& what) -> void { throw InputError(path, 0, what); };
    if (file.size() < 4 || le_at<uint16_t>(file, 0) != kFormatId)
        fail("not a Mitsuba serialized mesh (its first two bytes must be 0x041C, little-endian)");
    uint16_t version = le_at<uint16_t>(file, 2);
    if (version != 3 && version != 4)
        fail("byte 2: serialized format version " + std::to_string(version) + " (Mitsuba 3 reads versions 3 and 4)");
    if (shape_index < 0) fail("shape_index " + std::to_string(shape_index) + " is negative");

    // where the mesh starts: the first right after the header; another from the dictionary
    size_t start = 4;
    if (shape_index > 0) {
        if (file.size() < 8) fail("the file is too short for a dictionary of meshes, so it holds one mesh (shape_index 0)");
        uint32_t count = le_at<uint32_t>(file, file.size() - 4);
        size_t entry = version == 4 ? 8 : 4;
        if ((uint64_t)count * entry + 4 > file.size())
            fail("byte " + std::to_string(file.size() - 4) + ": the dictionary claims " + std::to_string(count) +
                 " meshes, more than the file holds");
        if ((uint32_t)shape_index >= count)
            fail("shape_index " + std::to_string(shape_index) + ", but the file holds " + std::to_string(count) +
                 " meshes (0 to " + std::to_string(count - 1) + ")");
        size_t at = file.size() - 4 - (size_t)(count - shape_index) * entry;
        uint64_t offset = version == 4 ? le_at<uint64_t>(file, at) : le_at<uint32_t>(file, at);
        if (offset > file.size() - 4)  // (not offset + 4: it may wrap)
            fail("byte " + std::to_string(at) + ": mesh " + std::to_string(shape_index) + "'s offset " + std::to_string(offset) +
                 " lies past the file's end");
        if (le_at<uint16_t>(file, offset) != kFormatId || le_at<uint16_t>(file, offset + 2) != version)
            fail("byte " + std::to_string(offset) + ": mesh " + std::to_string(shape_index) +
                 " does not start with the header of the file's first mesh");
        start = offset + 4;
    }
    MeshStream z(path, shape_index, file, start);
    uint32_t flags = z.get<uint32_t>();
    if (flags & kHasTangents) z.fail("the mesh stores tangents (flag 0x0004), which Mitsuba 3 misreads (it does not skip them)");
    std::string name;
    if (version == 4)
        for (char c; (c = z.get<char>()) != 0;) {
            name += c;
            if (name.size() > 4096) z.fail("the mesh's name runs past 4096 bytes without its ending NUL");
        }
    uint64_t nv = z.get<uint64_t>(), nt = z.get<uint64_t>();
    bool dbl = (flags & kDoublePrecision) != 0;
    uint64_t real = dbl ? 8 : 4;
    uint64_t per_vertex = 3 + ((flags & kHasNormals) ? 3 : 0) + ((flags & kHasTexcoords) ? 2 : 0) + ((flags & kHasColors) ? 3 : 0);
    if (nv > (1ull << 32) || nt > (1ull << 32) || nv * per_vertex * real + nt * 12 > z.capacity())
        z.fail("the mesh claims " + std::to_string(nv) + " vertices and " + std::to_string(nt) +
               " triangles, more than its compressed data can hold");
    MeshFile m;
    // n reals of one vertex (float32 or float64 in the file), finite unless skipped
    auto reals = [&](size_t n, double* out, const char* what) {
        if (dbl) {
            z.read(out, n * 8);
        } else {
            float f[3];
            z.read(f, n * 4);
            for (size_t i = 0; i < n; ++i) out[i] = f[i];
        }
        for (size_t i = 0; what && i < n; ++i)
            if (!std::isfinite(out[i])) z.fail(std::string("a ") + what + " is not finite");
    };
    double v[3];
    m.positions.resize(nv);
    for (auto& p : m.positions) {
        reals(3, v, "position");
        p = glm::dvec3(v[0], v[1], v[2]);
    }
    if (flags & kHasNormals) {
        m.normals.resize(nv);
        for (auto& n : m.normals) {
            reals(3, v, "normal");
            n = glm::vec3(v[0], v[1], v[2]);
        }
    }
    if (flags & kHasTexcoords) {
        m.uvs.resize(nv);
        for (auto& uv : m.uvs) {
            reals(2, v, "texture coordinate");
            uv = glm::vec2(v[0], v[1]);
        }
    }
    if (flags & kHasColors) {
        for (uint64_t i = 0; i < nv; ++i) reals(3, v, nullptr);  // read past
        m.notes.push_back("vertex colours ignored (as Mitsuba's shapes ignore them)");
    }
    m.triangles.resize(nt);
    for (auto& t : m.triangles) {
        uint32_t idx[3];
        uint64_t at = z.position();
        z.read(idx, sizeof idx);
        for (uint32_t i : idx)
            if (i >= nv)
                throw InputError(path, 0, "mesh " + std::to_string(shape_index) + ", decompressed byte " + std::to_string(at) +
                                              ": vertex index " + std::to_string(i) + " out of range (" + std::to_string(nv) +
                                              " vertices)");
        t = glm::uvec3(idx[0], idx[1], idx[2]);
    }
    return m;
}

}  // namespace caustic
