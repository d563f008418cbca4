// ply_loader.cpp - PLY meshes (the Stanford polygon format) as Mitsuba 3's `ply` shape reads
// them: ASCII or binary of either byte order; a vertex element with x y z, optionally nx ny nz
// and texture coordinates (u v, s t, texture_u texture_v or texture_s texture_t); a face element
// with a list of vertex indices (vertex_indices or vertex_index), polygons of more than three
// vertices fanned into triangles. Other elements and properties (colours, say) are skipped, with
// a note. Every error names the file and the header line or the byte (binary) or line (ASCII)
// of the data where it was found; a header that promises more than the file holds is refused
// before anything is allocated.
#include <algorithm>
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

enum class Format { Ascii, BinaryLittle, BinaryBig };

// A scalar type of the format and its size in bytes.
struct ScalarType {
    enum Kind { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 } kind;
    int bytes;
};

bool scalar_type(const std::string& name, ScalarType* t) {
    static const std::pair<const char*, ScalarType> names[] = {
        {"char", {ScalarType::Int8, 1}},     {"int8", {ScalarType::Int8, 1}},      {"uchar", {ScalarType::UInt8, 1}},
        {"uint8", {ScalarType::UInt8, 1}},   {"short", {ScalarType::Int16, 2}},    {"int16", {ScalarType::Int16, 2}},
        {"ushort", {ScalarType::UInt16, 2}}, {"uint16", {ScalarType::UInt16, 2}},  {"int", {ScalarType::Int32, 4}},
        {"int32", {ScalarType::Int32, 4}},   {"uint", {ScalarType::UInt32, 4}},    {"uint32", {ScalarType::UInt32, 4}},
        {"float", {ScalarType::Float32, 4}}, {"float32", {ScalarType::Float32, 4}}, {"double", {ScalarType::Float64, 8}},
        {"float64", {ScalarType::Float64, 8}}};
    for (const auto& n : names)
        if (name == n.first) {
            *t = n.second;
            return true;
        }
    return false;
}

struct Property {
    std::string name;
    bool list = false;
    ScalarType count{}, value{};  // count: the list's length type
};

struct Element {
    std::string name;
    uint64_t count = 0;
    std::vector<Property> properties;
    int header_line = 0;
    // the fewest bytes one item can take in binary (a list at least its count)
    uint64_t min_bytes() const {
        uint64_t b = 0;
        for (const auto& p : properties) b += p.list ? p.count.bytes : p.value.bytes;
        return b;
    }
};

// Reads the data after the header, item by item, in either encoding.
class DataReader {
public:
    DataReader(const std::string& path, const std::string& data, size_t pos, Format format, int line)
        : path_(path), data_(data), pos_(pos), format_(format), line_(line) {}

    double scalar(const ScalarType& t, const char* what) {
        if (format_ == Format::Ascii) return ascii_number(t, what);
        if (pos_ + t.bytes > data_.size())
            fail("the file ends inside " + std::string(what) + " (byte " + std::to_string(pos_) + " of " +
                 std::to_string(data_.size()) + ")");
        unsigned char b[8];
        std::memcpy(b, data_.data() + pos_, t.bytes);
        if (swap()) std::reverse(b, b + t.bytes);
        pos_ += t.bytes;
        switch (t.kind) {
        case ScalarType::Int8: { int8_t v; std::memcpy(&v, b, 1); return v; }
        case ScalarType::UInt8: return b[0];
        case ScalarType::Int16: { int16_t v; std::memcpy(&v, b, 2); return v; }
        case ScalarType::UInt16: { uint16_t v; std::memcpy(&v, b, 2); return v; }
        case ScalarType::Int32: { int32_t v; std::memcpy(&v, b, 4); return v; }
        case ScalarType::UInt32: { uint32_t v; std::memcpy(&v, b, 4); return v; }
        case ScalarType::Float32: { float v; std::memcpy(&v, b, 4); return v; }
        case ScalarType::Float64: { double v; std::memcpy(&v, b, 8); return v; }
        }
        return 0;
    }
    // ASCII: an item is one line; binary items follow each other
    void end_item() {
        if (format_ != Format::Ascii) return;
        skip_blanks();
        if (pos_ < data_.size() && data_[pos_] != '\n' && data_[pos_] != '\r')
            fail("more values on the line than the header's properties");
        next_line();
    }
    [[noreturn]] void fail(const std::string& what) const {
        if (format_ == Format::Ascii) throw InputError(path_, line_, what);
        throw InputError(path_, 0, "byte " + std::to_string(pos_) + ": " + what);
    }
    size_t remaining() const { return data_.size() - pos_; }

private:
    bool swap() const {
        const uint16_t one = 1;
        bool little = *reinterpret_cast<const unsigned char*>(&one) == 1;
        return (format_ == Format::BinaryLittle) != little;
    }
    void skip_blanks() {
        while (pos_ < data_.size() && (data_[pos_] == ' ' || data_[pos_] == '\t')) ++pos_;
    }
    void next_line() {
        while (pos_ < data_.size() && data_[pos_] != '\n') ++pos_;
        if (pos_ < data_.size()) ++pos_;
        ++line_;
    }
    double ascii_number(const ScalarType& t, const char* what) {
        // blank lines between items carry nothing
        for (;;) {
            skip_blanks();
            if (pos_ < data_.size() && (data_[pos_] == '\n' || data_[pos_] == '\r') && at_item_start_) {
                next_line();
                continue;
            }
            break;
        }
        at_item_start_ = false;
        if (pos_ >= data_.size() || data_[pos_] == '\n' || data_[pos_] == '\r')
            fail(pos_ >= data_.size() ? "the file ends before " + std::string(what) : "the line ends before " + std::string(what));
        size_t end = pos_;
        while (end < data_.size() && !std::isspace((unsigned char)data_[end])) ++end;
        std::string token = data_.substr(pos_, end - pos_);
        char* e = nullptr;
        double v = std::strtod(token.c_str(), &e);
        if (token.empty() || *e != '\0') fail("'" + token + "' is not a number (" + std::string(what) + ")");
        if (t.kind != ScalarType::Float32 && t.kind != ScalarType::Float64 && v != std::floor(v))
            fail("'" + token + "' is not an integer (" + std::string(what) + ")");
        pos_ = end;
        return v;
    }
public:
    void begin_item() { at_item_start_ = true; }

private:
    const std::string& path_;
    const std::string& data_;
    size_t pos_;
    Format format_;
    int line_;
    bool at_item_start_ = true;
};

int find_property(const Element& e, std::initializer_list<const char*> names) {
    for (size_t i = 0; i < e.properties.size(); ++i)
        for (const char* n : names)
            if (e.properties[i].name == n && !e.properties[i].list) return (int)i;
    return -1;
}

}  // namespace

MeshFile read_ply(const std::string& path) {
    std::string data;
    if (!read_scene_file(path, data)) throw InputError(path, 0, "cannot open the PLY file");

    // ---- the header: text lines up to end_header
    size_t pos = 0;
    int line = 0;
    auto header_line = [&](std::string* out) {
        if (pos >= data.size()) return false;
        size_t end = data.find('\n', pos);
        if (end == std::string::npos) end = data.size();
        *out = data.substr(pos, end - pos);
        if (!out->empty() && out->back() == '\r') out->pop_back();
        pos = end < data.size() ? end + 1 : end;
        ++line;
        return true;
    };
    std::string text;
    if (!header_line(&text) || text != "ply") throw InputError(path, 1, "not a PLY file (its first line must be 'ply')");
    Format format = Format::Ascii;
    bool have_format = false, ended = false;
    std::vector<Element> elements;
    while (header_line(&text)) {
        std::istringstream ss(text);
        std::string word;
        ss >> word;
        if (word.empty() || word == "comment" || word == "obj_info") continue;
        if (word == "end_header") {
            ended = true;
            break;
        }
        if (word == "format") {
            std::string f, version;
            ss >> f >> version;
            if (f == "ascii") format = Format::Ascii;
            else if (f == "binary_little_endian") format = Format::BinaryLittle;
            else if (f == "binary_big_endian") format = Format::BinaryBig;
            else throw InputError(path, line, "unknown PLY format '" + f + "' (ascii, binary_little_endian, binary_big_endian)");
            if (version != "1.0") throw InputError(path, line, "PLY version '" + version + "' (only 1.0 is defined)");
            have_format = true;
        } else if (word == "element") {
            Element e;
            std::string count;
            ss >> e.name >> count;
            char* end = nullptr;
            unsigned long long n = std::strtoull(count.c_str(), &end, 10);
            if (e.name.empty() || count.empty() || *end != '\0' || count[0] == '-')
                throw InputError(path, line, "element needs a name and a count: '" + text + "'");
            e.count = n;
            e.header_line = line;
            elements.push_back(e);
        } else if (word == "property") {
            if (elements.empty()) throw InputError(path, line, "property before any element");
            Property p;
            std::string t;
            ss >> t;
            if (t == "list") {
                std::string ct, vt;
                ss >> ct >> vt >> p.name;
                if (!scalar_type(ct, &p.count) || !scalar_type(vt, &p.value))
                    throw InputError(path, line, "unknown type in '" + text + "'");
                if (p.count.kind == ScalarType::Float32 || p.count.kind == ScalarType::Float64)
                    throw InputError(path, line, "a list's count must be an integer type: '" + text + "'");
                p.list = true;
            } else {
                if (!scalar_type(t, &p.value)) throw InputError(path, line, "unknown property type '" + t + "'");
                ss >> p.name;
            }
            if (p.name.empty()) throw InputError(path, line, "property without a name: '" + text + "'");
            elements.back().properties.push_back(p);
        } else {
            throw InputError(path, line, "unknown header line '" + text + "'");
        }
    }
    if (!ended) throw InputError(path, line, "the header has no end_header");
    // an item of no properties takes no bytes: its count would bound nothing (and loop as long)
    for (const auto& e : elements)
        if (e.properties.empty() && e.count > 0)
            throw InputError(path, e.header_line, "element " + e.name + " has " + std::to_string(e.count) + " items and no properties");
    if (!have_format) throw InputError(path, line, "the header has no format line");

    // a binary file must hold at least what the header promises (before anything is allocated)
    if (format != Format::Ascii) {
        uint64_t need = 0;
        for (const auto& e : elements) {
            uint64_t b = e.min_bytes();
            if (b && e.count > (UINT64_MAX - need) / b)
                throw InputError(path, e.header_line, "element " + e.name + ": a count of " + std::to_string(e.count) + " cannot fit any file");
            need += e.count * b;
        }
        if (need > data.size() - pos)
            throw InputError(path, 0, "the header promises at least " + std::to_string(need) + " bytes of data, the file has " +
                                          std::to_string(data.size() - pos) + " after its header (byte " + std::to_string(pos) + ")");
    } else {
        // an ASCII item is at least two characters a property ("0 "): a lying count fails here too
        uint64_t need = 0;
        for (const auto& e : elements) need += e.count * std::max<uint64_t>(1, e.properties.size());
        if (need > 2 * (uint64_t)(data.size() - pos) + 2)
            throw InputError(path, line, "the header promises more items than the file's " + std::to_string(data.size() - pos) +
                                             " bytes of data can hold");
    }

    MeshFile mesh;
    DataReader reader(path, data, pos, format, line + 1);
    const uint64_t kMaxVertices = 1ull << 31, kMaxFaces = 1ull << 31;
    bool have_vertices = false;
    for (const Element& e : elements) {
        if (e.name == "vertex") {
            if (e.count > kMaxVertices) throw InputError(path, e.header_line, "more than 2^31 vertices");
            int x = find_property(e, {"x"}), y = find_property(e, {"y"}), z = find_property(e, {"z"});
            if (x < 0 || y < 0 || z < 0) throw InputError(path, e.header_line, "the vertex element needs x, y and z");
            int nx = find_property(e, {"nx"}), ny = find_property(e, {"ny"}), nz = find_property(e, {"nz"});
            bool normals = nx >= 0 && ny >= 0 && nz >= 0;
            int u = find_property(e, {"u", "s", "texture_u", "texture_s"}), v = find_property(e, {"v", "t", "texture_v", "texture_t"});
            bool uvs = u >= 0 && v >= 0;
            for (const auto& p : e.properties) {
                static const char* known[] = {"x", "y", "z", "nx", "ny", "nz", "u", "v", "s", "t", "texture_u", "texture_v", "texture_s", "texture_t"};
                if (std::find_if(std::begin(known), std::end(known), [&](const char* k) { return p.name == k; }) == std::end(known)) {
                    mesh.notes.push_back("vertex property '" + p.name + "' ignored");
                }
            }
            mesh.positions.resize(e.count);
            if (normals) mesh.normals.resize(e.count);
            if (uvs) mesh.uvs.resize(e.count);
            std::vector<double> values(e.properties.size());
            for (uint64_t i = 0; i < e.count; ++i) {
                reader.begin_item();
                for (size_t k = 0; k < e.properties.size(); ++k) {
                    const Property& p = e.properties[k];
                    if (p.list) {
                        double n = reader.scalar(p.count, "a list's count");
                        if (n < 0) reader.fail("a negative list length");
                        for (double j = 0; j < n; ++j) reader.scalar(p.value, "a list's value");
                        continue;
                    }
                    values[k] = reader.scalar(p.value, "a vertex property");
                }
                if (uvs && (!std::isfinite((float)values[u]) || !std::isfinite((float)values[v])))
                    reader.fail("a texture coordinate is not finite (float32)");
                reader.end_item();
                mesh.positions[i] = glm::dvec3(values[x], values[y], values[z]);
                if (normals) mesh.normals[i] = glm::vec3((float)values[nx], (float)values[ny], (float)values[nz]);
                if (uvs) mesh.uvs[i] = glm::vec2((float)values[u], (float)values[v]);
            }
            have_vertices = true;
        } else if (e.name == "face") {
            if (e.count > kMaxFaces) throw InputError(path, e.header_line, "more than 2^31 faces");
            int list = -1;
            for (size_t k = 0; k < e.properties.size(); ++k)
                if (e.properties[k].list && (e.properties[k].name == "vertex_indices" || e.properties[k].name == "vertex_index")) list = (int)k;
            if (list < 0) throw InputError(path, e.header_line, "the face element needs a list vertex_indices (or vertex_index)");
            if (!have_vertices) throw InputError(path, e.header_line, "faces before the vertex element");
            const Property& lp = e.properties[list];
            if (lp.value.kind == ScalarType::Float32 || lp.value.kind == ScalarType::Float64)
                throw InputError(path, e.header_line, "vertex indices must be of an integer type");
            mesh.triangles.reserve(std::min<uint64_t>(e.count, 1u << 26));
            std::vector<uint32_t> polygon;
            bool fanned = false;
            for (uint64_t i = 0; i < e.count; ++i) {
                reader.begin_item();
                for (size_t k = 0; k < e.properties.size(); ++k) {
                    const Property& p = e.properties[k];
                    if (!p.list) {
                        reader.scalar(p.value, "a face property");
                        continue;
                    }
                    double n = reader.scalar(p.count, "a face's vertex count");
                    if (n < 0 || n > 1e6) reader.fail("a face of " + std::to_string((long long)n) + " vertices");
                    polygon.clear();
                    for (double j = 0; j < n; ++j) {
                        double idx = reader.scalar(p.value, "a vertex index");
                        if ((int)k == list) {
                            if (idx < 0 || idx >= (double)mesh.positions.size())
                                reader.fail("vertex index " + std::to_string((long long)idx) + " of face " + std::to_string(i) +
                                            " is outside 0 .. " + std::to_string((long long)mesh.positions.size() - 1));
                            polygon.push_back((uint32_t)idx);
                        }
                    }
                    if ((int)k != list) continue;
                    if (polygon.size() < 3) reader.fail("face " + std::to_string(i) + " has " + std::to_string(polygon.size()) + " vertices");
                    fanned |= polygon.size() > 3;
                    for (size_t j = 1; j + 1 < polygon.size(); ++j) mesh.triangles.push_back(glm::uvec3(polygon[0], polygon[j], polygon[j + 1]));
                }
                reader.end_item();
            }
            if (fanned) mesh.notes.push_back("faces of more than three vertices fanned into triangles");
        } else {
            // another element: read past it
            if (format != Format::Ascii || e.count > 0) mesh.notes.push_back("element '" + e.name + "' ignored");
            for (uint64_t i = 0; i < e.count; ++i) {
                reader.begin_item();
                for (const auto& p : e.properties) {
                    if (!p.list) {
                        reader.scalar(p.value, "a property");
                        continue;
                    }
                    double n = reader.scalar(p.count, "a list's count");
                    if (n < 0) reader.fail("a negative list length");
                    for (double j = 0; j < n; ++j) reader.scalar(p.value, "a list's value");
                }
                reader.end_item();
            }
        }
    }
    if (!have_vertices) throw InputError(path, 0, "no vertex element");
    for (const auto& p : mesh.positions)
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) throw InputError(path, 0, "a vertex position is not finite");
    return mesh;
}

}  // namespace caustic
