// xml_loader.cpp - the Mitsuba 3 scene-XML subset of docs/scene-format.md (0.6 camelCase names
// accepted too). Every element and parameter is either understood, in the short list that warns
// and falls back, or an error naming the file, the line and the element.
#include <pugixml.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <glm/gtc/matrix_transform.hpp>
#include <set>
#include <sstream>

#include "conductor_iors.h"
#include "scene.h"
#include "scene_files.h"
#include "spectrum.h"

namespace caustic {
namespace {

namespace fs = std::filesystem;

// camelCase (Mitsuba 0.6) to snake_case (Mitsuba 3): toWorld -> to_world, intIOR -> int_ior
std::string canonical_name(const std::string& n) {
    static const std::map<std::string, std::string> special = {
        {"intIOR", "int_ior"}, {"extIOR", "ext_ior"}, {"toWorld", "to_world"}};
    auto it = special.find(n);
    if (it != special.end()) return it->second;
    std::string out;
    for (size_t i = 0; i < n.size(); ++i) {
        char c = n[i];
        if (c >= 'A' && c <= 'Z') {
            if (i > 0 && out.back() != '_') out += '_';
            out += (char)(c - 'A' + 'a');
        } else {
            out += c;
        }
    }
    return out;
}

struct SourceFile {
    std::string path;
    std::string text;
    std::vector<size_t> newlines;
    pugi::xml_document doc;
    int line_at(ptrdiff_t offset) const {
        if (offset < 0) return 0;
        return 1 + (int)(std::upper_bound(newlines.begin(), newlines.end(), (size_t)offset) - newlines.begin());
    }
};

struct Named {
    std::map<std::string, float> ior = {{"vacuum", 1.0f}, {"air", 1.000277f}, {"water", 1.3330f},
        {"bk7", 1.5046f}, {"fused quartz", 1.458f}, {"acrylic glass", 1.49f}, {"diamond", 2.419f},
        {"helium", 1.000036f}, {"hydrogen", 1.000132f}, {"ice", 1.31f}, {"polypropylene", 1.49f},
        {"pmma", 1.4905f}, {"sodium chloride", 1.544f}, {"amber", 1.55f}, {"pet", 1.5750f},
        {"carbon dioxide", 1.00045f}, {"water ice", 1.31f}, {"acetone", 1.36f}, {"ethanol", 1.361f},
        {"carbon tetrachloride", 1.461f}, {"glycerol", 1.4729f}, {"benzene", 1.501f},
        {"silicone oil", 1.52045f}, {"bromine", 1.661f}};
};

class XmlLoader {
public:
    XmlLoader(Scene& scene, const std::map<std::string, std::string>& overrides) : scene_(scene), overrides_(overrides) {
        defaults_ = overrides;
    }

    void load_root(const std::string& path) {
        SourceFile& f = open(path);
        pugi::xml_node root = f.doc.document_element();
        if (std::string(root.name()) != "scene")
            fail(f, root, "the root element is <" + std::string(root.name()) + ">, expected <scene>");
        std::string version = root.attribute("version").value();
        if (version.empty()) fail(f, root, "<scene> needs a version attribute (e.g. version=\"3.0.0\")");
        scene_children(f, root);
        // a <default> that nothing reads is most likely a typo in a $name or a -D
        for (const auto& d : default_nodes_)
            if (!used_defaults_.count(d.first)) warn(*d.second.first, d.second.second, "<default name=\"" + d.first + "\"> is never referenced");
        // a texture that no bsdf names was read and uploaded for nothing
        for (const auto& t : texture_nodes_)
            if (!used_textures_.count(t.first))
                warn(*t.second.first, t.second.second, "<texture id=\"" + t.first + "\"> is never referenced");
    }

private:
    Scene& scene_;
    std::map<std::string, std::string> overrides_, defaults_;
    std::map<std::string, int> bsdf_ids_;
    std::map<std::string, int> texture_ids_;
    std::map<std::string, int> group_ids_;  // shapegroup id -> Scene::groups index
    std::map<std::string, std::pair<const SourceFile*, pugi::xml_node>> texture_nodes_;  // top-level, by id
    std::set<std::string> used_textures_;
    std::vector<std::unique_ptr<SourceFile>> files_;
    std::vector<std::string> include_stack_;
    std::set<std::string> used_defaults_;
    std::map<std::string, std::pair<const SourceFile*, pugi::xml_node>> default_nodes_;
    std::set<std::string> warned_;
    bool sensor_seen_ = false, integrator_seen_ = false;

    [[noreturn]] void fail(const SourceFile& f, const pugi::xml_node& n, const std::string& what) {
        throw InputError(f.path, f.line_at(n.offset_debug()), what);
    }
    void warn(const SourceFile& f, const pugi::xml_node& n, const std::string& what) {
        std::string msg = InputError::format(f.path, f.line_at(n.offset_debug()), "warning: " + what);
        if (warned_.insert(what).second) scene_.warnings.push_back(msg);
    }

    // The line of the innermost element still open at offset end (a tag stack over the text; comments,
    // declarations and self-closing tags skipped), or 0.
    static int unclosed_element_line(const std::string& text, size_t end) {
        std::vector<size_t> stack;
        for (size_t i = 0; i < end && i < text.size(); ++i) {
            if (text[i] != '<') continue;
            if (text.compare(i, 4, "<!--") == 0) { size_t e = text.find("-->", i); if (e == std::string::npos) break; i = e; continue; }
            size_t close = text.find('>', i);
            if (close == std::string::npos || close >= end) break;
            if (text[i + 1] == '?' || text[i + 1] == '!') { i = close; continue; }
            if (text[i + 1] == '/') { if (!stack.empty()) stack.pop_back(); }
            else if (text[close - 1] != '/') stack.push_back(i);
            i = close;
        }
        if (stack.empty()) return 0;
        return 1 + (int)std::count(text.begin(), text.begin() + (long)stack.back(), '\n');
    }

    SourceFile& open(const std::string& path) {
        auto f = std::make_unique<SourceFile>();
        f->path = path;
        if (!read_scene_file(path, f->text)) throw InputError(path, 0, "cannot open the scene file");
        for (size_t i = 0; i < f->text.size(); ++i) if (f->text[i] == '\n') f->newlines.push_back(i);
        pugi::xml_parse_result r = f->doc.load_buffer(f->text.data(), f->text.size(), pugi::parse_default | pugi::parse_comments);
        if (!r) {
            std::string what = std::string("malformed XML: ") + r.description();
            // a mismatched end tag: say where the element it should close was opened
            if (r.status == pugi::status_end_element_mismatch) {
                int open_line = unclosed_element_line(f->text, (size_t)r.offset);
                if (open_line > 0) what += " (the element open here was opened at line " + std::to_string(open_line) + ")";
            }
            throw InputError(path, f->line_at(r.offset), what);
        }
        files_.push_back(std::move(f));
        return *files_.back();
    }

    // $name substitution from <default> and -D
    std::string attr(const SourceFile& f, const pugi::xml_node& n, const char* name) {
        std::string v = n.attribute(name).value();
        std::string out;
        for (size_t i = 0; i < v.size(); ++i) {
            if (v[i] != '$') { out += v[i]; continue; }
            size_t j = i + 1;
            while (j < v.size() && (std::isalnum((unsigned char)v[j]) || v[j] == '_')) ++j;
            std::string key = v.substr(i + 1, j - i - 1);
            auto it = defaults_.find(key);
            used_defaults_.insert(key);
            if (key.empty() || it == defaults_.end())
                fail(f, n, "$" + key + " in attribute '" + name + "' has no <default> and no -D " + key + "=...");
            out += it->second;
            i = j - 1;
        }
        return out;
    }

    // ---------------------------------------------------------------- values
    double parse_number(const SourceFile& f, const pugi::xml_node& n, const std::string& s, const std::string& what) {
        const char* b = s.c_str();
        while (*b == ' ' || *b == '\t') ++b;
        char* e = nullptr;
        double v = std::strtod(b, &e);
        while (e && (*e == ' ' || *e == '\t')) ++e;
        if (b == e || *b == '\0' || (e && *e != '\0')) fail(f, n, what + ": '" + s + "' is not a number");
        if (!std::isfinite(v)) fail(f, n, what + ": " + s + " is not finite");
        if (std::fabs(v) > 1e30) fail(f, n, what + ": " + s + " is too large (|x| > 1e30)");
        return v;
    }
    std::vector<double> parse_list(const SourceFile& f, const pugi::xml_node& n, const std::string& s, const std::string& what) {
        std::vector<double> out;
        std::string t = s;
        std::replace(t.begin(), t.end(), ',', ' ');
        std::istringstream ss(t);
        std::string tok;
        while (ss >> tok) out.push_back(parse_number(f, n, tok, what));
        return out;
    }

    struct Prop {
        std::string tag, name;
        pugi::xml_node node;
        bool used = false;
    };
    struct Props {
        std::vector<Prop> items;
        std::vector<pugi::xml_node> nested;  // bsdf, emitter, film, sampler, rfilter, ref
    };

    Props collect(const SourceFile& f, const pugi::xml_node& el) {
        static const std::set<std::string> value_tags = {"float", "integer", "boolean", "string", "point", "vector",
                                                         "rgb", "spectrum", "transform", "color"};
        static const std::set<std::string> nested_tags = {"bsdf", "emitter", "film", "sampler", "rfilter", "ref",
                                                          "shape", "sensor", "texture", "medium", "integrator"};
        Props p;
        for (pugi::xml_node c = el.first_child(); c; c = c.next_sibling()) {
            if (c.type() != pugi::node_element) {
                if (c.type() == pugi::node_pcdata && std::string(c.value()).find_first_not_of(" \t\r\n") != std::string::npos)
                    fail(f, c, "unexpected text inside <" + std::string(el.name()) + ">");
                continue;
            }
            std::string tag = c.name();
            if (value_tags.count(tag)) {
                std::string name = attr(f, c, "name");
                if (name.empty()) fail(f, c, "<" + tag + "> needs a name attribute");
                name = canonical_name(name);
                for (auto& q : p.items)
                    if (q.name == name) fail(f, c, "parameter '" + name + "' is given twice");
                p.items.push_back({tag, name, c, false});
            } else if (nested_tags.count(tag)) {
                p.nested.push_back(c);
            } else {
                fail(f, c, "unknown element <" + tag + "> inside <" + std::string(el.name()) + ">");
            }
        }
        return p;
    }
    // whether a value parameter of this name is there (without marking it used)
    bool find_unmarked(Props& p, const std::string& name) {
        for (auto& q : p.items) if (q.name == name) return true;
        return false;
    }
    Prop* find(Props& p, const std::string& name) {
        for (auto& q : p.items) if (q.name == name) { q.used = true; return &q; }
        return nullptr;
    }
    void check_unused(const SourceFile& f, Props& p, const std::string& owner,
                      const std::set<std::string>& ignored_with_warning = {}) {
        for (auto& q : p.items) {
            if (q.used) continue;
            if (ignored_with_warning.count(q.name)) {
                warn(f, q.node, owner + ": parameter '" + q.name + "' is not supported and is ignored");
                continue;
            }
            fail(f, q.node, owner + " has no parameter '" + q.name + "' (<" + q.tag + " name=\"" + q.name + "\">)");
        }
    }

    double get_float(const SourceFile& f, Props& p, const std::string& name, double def) {
        Prop* q = find(p, name);
        if (!q) return def;
        if (q->tag != "float" && q->tag != "integer") fail(f, q->node, "'" + name + "' must be a <float>");
        return parse_number(f, q->node, attr(f, q->node, "value"), "'" + name + "'");
    }
    int get_int(const SourceFile& f, Props& p, const std::string& name, int def) {
        Prop* q = find(p, name);
        if (!q) return def;
        if (q->tag != "integer") fail(f, q->node, "'" + name + "' must be an <integer>");
        std::string s = attr(f, q->node, "value");
        char* e = nullptr;
        long long v = std::strtoll(s.c_str(), &e, 10);
        if (s.empty() || *e != '\0') fail(f, q->node, "'" + name + "': '" + s + "' is not an integer");
        if (v > 2147483647ll || v < -2147483648ll) fail(f, q->node, "'" + name + "': " + s + " does not fit in 32 bits");
        return (int)v;
    }
    bool get_bool(const SourceFile& f, Props& p, const std::string& name, bool def) {
        Prop* q = find(p, name);
        if (!q) return def;
        if (q->tag != "boolean") fail(f, q->node, "'" + name + "' must be a <boolean>");
        std::string s = attr(f, q->node, "value");
        if (s == "true" || s == "1") return true;
        if (s == "false" || s == "0") return false;
        fail(f, q->node, "'" + name + "': '" + s + "' is not true or false");
    }
    std::string get_string(const SourceFile& f, Props& p, const std::string& name, const std::string& def) {
        Prop* q = find(p, name);
        if (!q) return def;
        if (q->tag != "string") fail(f, q->node, "'" + name + "' must be a <string>");
        return attr(f, q->node, "value");
    }
    glm::dvec3 get_point(const SourceFile& f, Props& p, const std::string& name, glm::dvec3 def) {
        Prop* q = find(p, name);
        if (!q) return def;
        if (q->tag != "point" && q->tag != "vector") fail(f, q->node, "'" + name + "' must be a <point> or <vector>");
        return read_xyz(f, q->node, 0.0);
    }
    glm::dvec3 read_xyz(const SourceFile& f, const pugi::xml_node& n, double missing) {
        if (n.attribute("value")) {
            auto v = parse_list(f, n, attr(f, n, "value"), std::string("<") + n.name() + "> value");
            if (v.size() == 1) return glm::dvec3(v[0]);
            if (v.size() != 3) fail(f, n, std::string("<") + n.name() + "> value needs 3 numbers");
            return {v[0], v[1], v[2]};
        }
        glm::dvec3 r(missing);
        const char* axes[3] = {"x", "y", "z"};
        for (int i = 0; i < 3; ++i)
            if (n.attribute(axes[i])) r[i] = parse_number(f, n, attr(f, n, axes[i]), std::string("<") + n.name() + "> " + axes[i]);
        return r;
    }
    // An RGB value: <rgb>, <float> (grey), or <spectrum> (one number, wavelength:value pairs, or
    // a .spd file), a spectrum turned into RGB as Mitsuba's RGB variants do for its role
    glm::vec3 get_rgb(const SourceFile& f, Props& p, const std::string& name, glm::vec3 def,
                      SpectrumRole role = SpectrumRole::Reflectance) {
        Prop* q = find(p, name);
        if (!q) return def;
        std::string what = "'" + name + "'";
        if (q->tag == "float") return glm::vec3((float)parse_number(f, q->node, attr(f, q->node, "value"), what));
        if (q->tag == "spectrum") return get_spectrum(f, q->node, what, role);
        if (q->tag != "rgb" && q->tag != "color") fail(f, q->node, what + " must be an <rgb>, <spectrum> or <float>");
        auto v = parse_list(f, q->node, attr(f, q->node, "value"), what);
        if (v.size() == 1) return glm::vec3((float)v[0]);
        if (v.size() != 3) fail(f, q->node, what + ": <rgb> needs 1 or 3 numbers");
        return {(float)v[0], (float)v[1], (float)v[2]};
    }
    glm::vec3 get_spectrum(const SourceFile& f, const pugi::xml_node& n, const std::string& what, SpectrumRole role) {
        SampledSpectrum sp;
        std::string from;  // " (in FILE)" for a file's values
        if (n.attribute("filename")) {
            if (n.attribute("value")) fail(f, n, what + ": a <spectrum> has a value or a filename, not both");
            std::string path = (fs::path(f.path).parent_path() / attr(f, n, "filename")).lexically_normal().string();
            if (!scene_file_exists(path)) fail(f, n, what + ": spectrum file not found: " + path);
            from = " (in " + path + ")";
            try {
                sp = read_spd_file(path);
            } catch (const InputError& e) {
                fail(f, n, what + ": " + e.what());  // both places: the scene's line and the file's
            }
        } else {
            std::string text = attr(f, n, "value");
            if (text.find(':') == std::string::npos)
                return glm::vec3(uniform_spectrum_rgb(parse_number(f, n, text, what), role));
            std::string problem = parse_spectrum_pairs(text, sp);
            if (!problem.empty()) fail(f, n, what + ": " + problem);
        }
        // the values' own range (a reflectance's within [0, 1], nothing negative), as for <rgb>
        for (double v : sp.values) {
            if (role == SpectrumRole::Reflectance && (v < 0.0 || v > 1.0))
                fail(f, n, what + ": a reflectance spectrum's values must lie in [0, 1] (got " + std::to_string(v) + ")" + from);
            if (v < 0.0) fail(f, n, what + ": a spectrum's values must not be negative (got " + std::to_string(v) + ")" + from);
        }
        bool clamped = false;
        glm::dvec3 rgb = spectrum_to_rgb(sp, role, &clamped);
        if (clamped)
            warn(f, n, what + ": the spectrum's colour lies outside sRGB and was clamped to (" + std::to_string(rgb.x) + ", " +
                           std::to_string(rgb.y) + ", " + std::to_string(rgb.z) + "), as Mitsuba clamps it");
        return glm::vec3(rgb);
    }
    glm::vec3 get_reflectance(const SourceFile& f, Props& p, const std::string& name, glm::vec3 def) {
        Prop* q = nullptr;
        for (auto& it : p.items) if (it.name == name) q = &it;
        glm::vec3 v = get_rgb(f, p, name, def);
        for (int i = 0; i < 3; ++i)
            if (v[i] < 0.0f || v[i] > 1.0f)
                fail(f, q->node, "'" + name + "' must lie in [0, 1] (got " + std::to_string(v[i]) + ")");
        return v;
    }
    // a non-negative RGB value: an emitter's (role Emission) or a conductor's eta and k (Unbounded)
    glm::vec3 get_emission(const SourceFile& f, Props& p, const std::string& name, glm::vec3 def,
                           SpectrumRole role = SpectrumRole::Emission) {
        Prop* q = nullptr;
        for (auto& it : p.items) if (it.name == name) q = &it;
        glm::vec3 v = get_rgb(f, p, name, def, role);
        for (int i = 0; i < 3; ++i)
            if (v[i] < 0.0f) fail(f, q->node, "'" + name + "' must not be negative");
        return v;
    }
    float get_ior(const SourceFile& f, Props& p, const std::string& name, float def) {
        Prop* q = find(p, name);
        if (!q) return def;
        float v;
        if (q->tag == "string") {
            static Named named;
            std::string s = attr(f, q->node, "value");
            auto it = named.ior.find(s);
            if (it == named.ior.end()) fail(f, q->node, "'" + name + "': unknown material '" + s + "'");
            v = it->second;
        } else {
            q->used = false;
            v = (float)get_float(f, p, name, def);
        }
        if (!(v > 0.0f)) fail(f, q->node, "'" + name + "' must be positive");
        return v;
    }

    // roughconductor / roughdielectric: Mitsuba's distribution (beckmann by default, or ggx) and
    // roughness: alpha (0.1 by default) for both tangents, or alpha_u and alpha_v, each a value or a
    // texture (textures: this bsdf's, by parameter name)
    void get_roughness(const SourceFile& f, const pugi::xml_node& n, Props& p, const std::map<std::string, int>& textures,
                       const std::map<std::string, pugi::xml_node>& texture_nodes, const std::string& owner, SceneMaterial& m) {
        Prop* d = find(p, "distribution");
        std::string dist = get_string(f, p, "distribution", "beckmann");
        if (dist != "ggx" && dist != "beckmann")
            fail(f, d->node, owner + ": unknown distribution '" + dist + "' (beckmann or ggx)");
        m.distribution = dist == "ggx" ? SceneMaterial::GGX : SceneMaterial::Beckmann;
        get_bool(f, p, "sample_visible", true);  // caustic always samples the visible normals
        auto given = [&](const char* name) { return find(p, name) != nullptr || textures.count(name) > 0; };
        auto node_of = [&](const char* name) { Prop* q = find(p, name); return q ? q->node : texture_nodes.at(name); };
        auto texture_of = [&](const char* name) { return textures.count(name) ? textures.at(name) : -1; };
        if (given("alpha") && (given("alpha_u") || given("alpha_v")))
            fail(f, node_of(given("alpha_u") ? "alpha_u" : "alpha_v"), owner + ": give alpha, or alpha_u and alpha_v, not both");
        if (given("alpha_u") != given("alpha_v"))
            fail(f, node_of(given("alpha_u") ? "alpha_u" : "alpha_v"), owner + ": give both alpha_u and alpha_v, or alpha");
        const char* names[2] = {"alpha_u", "alpha_v"};
        if (given("alpha")) names[0] = names[1] = "alpha";
        float* values[2] = {&m.alpha, &m.alpha_v};
        int* texs[2] = {&m.alpha_texture, &m.alpha_v_texture};
        for (int i = 0; i < 2; ++i) {
            *texs[i] = texture_of(names[i]);
            if (*texs[i] >= 0) { *values[i] = 0.1f; continue; }
            Prop* q = find(p, names[i]);
            double a = get_float(f, p, names[i], 0.1);
            if (!(a > 0.0 && a <= 1.0))
                fail(f, q ? q->node : n, owner + ": " + names[i] + " must lie in (0, 1] (got " + std::to_string(a) + ")");
            *values[i] = (float)std::max(a, 1e-4);  // clamped as Mitsuba clamps every microfacet alpha
        }
    }

    glm::dmat4 get_transform(const SourceFile& f, Props& p, const std::string& name) {
        Prop* q = find(p, name);
        if (!q) return glm::dmat4(1.0);
        if (q->tag != "transform") fail(f, q->node, "'" + name + "' must be a <transform>");
        return read_transform(f, q->node);
    }
    glm::dmat4 read_transform(const SourceFile& f, const pugi::xml_node& t) {
        glm::dmat4 m(1.0);
        for (pugi::xml_node c = t.first_child(); c; c = c.next_sibling()) {
            if (c.type() != pugi::node_element) continue;
            std::string tag = c.name();
            glm::dmat4 op(1.0);
            if (tag == "translate") {
                op = glm::translate(glm::dmat4(1.0), read_xyz(f, c, 0.0));
            } else if (tag == "scale") {
                op = glm::scale(glm::dmat4(1.0), read_xyz(f, c, 1.0));
            } else if (tag == "rotate") {
                glm::dvec3 axis = read_xyz(f, c, 0.0);
                if (c.attribute("value")) {
                    auto v = parse_list(f, c, attr(f, c, "value"), "<rotate> value");
                    if (v.size() != 3) fail(f, c, "<rotate> value needs 3 numbers");
                    axis = {v[0], v[1], v[2]};
                }
                if (glm::length(axis) == 0.0) fail(f, c, "<rotate> needs a non-zero axis (x, y, z)");
                double angle = parse_number(f, c, attr(f, c, "angle"), "<rotate> angle");
                op = glm::rotate(glm::dmat4(1.0), glm::radians(angle), glm::normalize(axis));
            } else if (tag == "matrix") {
                auto v = parse_list(f, c, attr(f, c, "value"), "<matrix> value");
                if (v.size() != 16 && v.size() != 9) fail(f, c, "<matrix> needs 16 (or 9) numbers, row-major");
                if (v.size() == 16) {
                    for (int r = 0; r < 4; ++r) for (int col = 0; col < 4; ++col) op[col][r] = v[r * 4 + col];
                } else {
                    for (int r = 0; r < 3; ++r) for (int col = 0; col < 3; ++col) op[col][r] = v[r * 3 + col];
                }
            } else if (tag == "lookat") {
                auto vec = [&](const char* a) {
                    auto v = parse_list(f, c, attr(f, c, a), std::string("<lookat> ") + a);
                    if (v.size() != 3) fail(f, c, std::string("<lookat> ") + a + " needs 3 numbers");
                    return glm::dvec3(v[0], v[1], v[2]);
                };
                glm::dvec3 o = vec("origin"), target = vec("target");
                glm::dvec3 up = c.attribute("up") ? vec("up") : glm::dvec3(0, 1, 0);
                glm::dvec3 dir = target - o;
                if (glm::length(dir) == 0.0) fail(f, c, "<lookat> origin and target coincide");
                dir = glm::normalize(dir);
                glm::dvec3 left = glm::cross(up, dir);
                if (glm::length(left) < 1e-12) fail(f, c, "<lookat> up is parallel to the viewing direction");
                left = glm::normalize(left);
                glm::dvec3 new_up = glm::cross(dir, left);
                op = glm::dmat4(glm::dvec4(left, 0), glm::dvec4(new_up, 0), glm::dvec4(dir, 0), glm::dvec4(o, 1));
            } else {
                fail(f, c, "unknown transform <" + tag + "> (translate, rotate, scale, matrix, lookat)");
            }
            m = op * m;  // document order: each new tag applies after those before it
        }
        return m;
    }

    // ---------------------------------------------------------------- elements
    void scene_children(const SourceFile& f, const pugi::xml_node& root) {
        for (pugi::xml_node c = root.first_child(); c; c = c.next_sibling()) {
            if (c.type() == pugi::node_pcdata && std::string(c.value()).find_first_not_of(" \t\r\n") != std::string::npos)
                fail(f, c, "unexpected text inside <scene>");
            if (c.type() != pugi::node_element) continue;
            std::string tag = c.name();
            if (tag == "default") {
                std::string name = c.attribute("name").value();
                if (name.empty() || !c.attribute("value")) fail(f, c, "<default> needs name and value");
                if (!overrides_.count(name)) defaults_[name] = c.attribute("value").value();
                scene_.default_names.insert(name);
                default_nodes_.emplace(name, std::make_pair(&f, c));
            } else if (tag == "bsdf") {
                std::string id = attr(f, c, "id");
                if (id.empty()) fail(f, c, "a top-level <bsdf> needs an id, to be used by <ref id=\"...\"/>");
                if (bsdf_ids_.count(id)) fail(f, c, "a <bsdf> with id '" + id + "' exists already");
                bsdf_ids_[id] = parse_bsdf(f, c);
            } else if (tag == "texture") {
                std::string id = attr(f, c, "id");
                if (id.empty()) fail(f, c, "a top-level <texture> needs an id, to be used by <ref name=\"...\" id=\"...\"/>");
                if (texture_ids_.count(id)) fail(f, c, "a <texture> with id '" + id + "' exists already");
                texture_ids_[id] = parse_texture(f, c);
                texture_nodes_.emplace(id, std::make_pair(&f, c));
            } else if (tag == "shape") {
                parse_shape(f, c);
            } else if (tag == "emitter") {
                parse_emitter(f, c);
            } else if (tag == "sensor") {
                if (sensor_seen_) fail(f, c, "only one <sensor> is supported");
                sensor_seen_ = true;
                parse_sensor(f, c);
            } else if (tag == "integrator") {
                if (integrator_seen_) fail(f, c, "only one <integrator> is allowed");
                integrator_seen_ = true;
                parse_integrator(f, c);
            } else if (tag == "include") {
                std::string name = attr(f, c, "filename");
                if (name.empty()) fail(f, c, "<include> needs a filename");
                std::string path = (fs::path(f.path).parent_path() / name).lexically_normal().string();
                std::error_code ec;
                std::string canon = fs::weakly_canonical(path, ec).string();
                if (std::find(include_stack_.begin(), include_stack_.end(), canon) != include_stack_.end() ||
                    canon == fs::weakly_canonical(scene_.path, ec).string())
                    fail(f, c, "recursive <include> of " + name);
                if (include_stack_.size() >= 16) fail(f, c, "<include> nested more than 16 deep");
                include_stack_.push_back(canon);
                if (!scene_file_exists(path)) fail(f, c, "<include>: cannot open " + path);
                SourceFile& inc = open(path);
                pugi::xml_node r = inc.doc.document_element();
                if (std::string(r.name()) != "scene") fail(inc, r, "an included file must have a <scene> root");
                scene_children(inc, r);
                include_stack_.pop_back();
            } else {
                fail(f, c, "unknown element <" + tag + "> (expected default, bsdf, texture, shape, emitter, sensor, integrator, include)");
            }
        }
    }

    // <texture type="bitmap|checkerboard">: Mitsuba 3's parameters and defaults
    int parse_texture(const SourceFile& f, const pugi::xml_node& n) {
        std::string type = attr(f, n, "type");
        Props p = collect(f, n);
        std::string owner = "<texture type=\"" + type + "\">";
        for (auto& c : p.nested) fail(f, c, "<" + std::string(c.name()) + "> is not allowed in " + owner);
        SceneTexture t;
        t.origin = f.path + ":" + std::to_string(f.line_at(n.offset_debug()));
        // a 4x4 to_uv acts on (u, v) by its upper-left 2x2 and the translation (as Mitsuba reduces it)
        glm::dmat4 m = get_transform(f, p, "to_uv");
        t.to_uv = glm::dmat3(1.0);
        for (int r = 0; r < 2; ++r) {
            t.to_uv[0][r] = m[0][r];
            t.to_uv[1][r] = m[1][r];
            t.to_uv[2][r] = m[3][r];
        }
        if (type == "bitmap") {
            t.type = SceneTexture::Bitmap;
            std::string file = get_string(f, p, "filename", "");
            if (file.empty()) fail(f, n, "bitmap texture needs <string name=\"filename\" value=\"...\"/>");
            std::string filter = get_string(f, p, "filter_type", "bilinear");
            if (filter != "bilinear" && filter != "nearest") fail(f, n, "bitmap: filter_type '" + filter + "' (bilinear, nearest)");
            t.bilinear = filter == "bilinear";
            std::string wrap = get_string(f, p, "wrap_mode", "repeat");
            if (wrap == "repeat") t.wrap = SceneTexture::Repeat;
            else if (wrap == "mirror") t.wrap = SceneTexture::Mirror;
            else if (wrap == "clamp") t.wrap = SceneTexture::Clamp;
            else fail(f, n, "bitmap: wrap_mode '" + wrap + "' (repeat, mirror, clamp)");
            bool raw = get_bool(f, p, "raw", false);
            std::string path = (fs::path(f.path).parent_path() / file).lexically_normal().string();
            if (!scene_file_exists(path)) fail(f, n, "texture file not found: " + path);
            read_texture_image(path, raw, t);
            check_unused(f, p, owner, {"accel", "format"});
        } else if (type == "checkerboard") {
            t.type = SceneTexture::Checkerboard;
            // in [0, 1] wherever it is used, a radiance too: Mitsuba 3.9.1 reads the colours as
            // reflectances
            t.color0 = get_reflectance(f, p, "color0", glm::vec3(0.4f));
            t.color1 = get_reflectance(f, p, "color1", glm::vec3(0.2f));
            check_unused(f, p, owner);
        } else {
            fail(f, n, "unknown texture type '" + type + "' (bitmap, checkerboard)");
        }
        scene_.textures.push_back(std::move(t));
        return (int)scene_.textures.size() - 1;
    }

    // The parameters of a bsdf type that take a texture, as Mitsuba 3 takes them.
    static std::vector<std::string> texture_parameter_list(const std::string& type) {
        if (type == "diffuse") return {"reflectance"};
        if (type == "plastic" || type == "roughplastic") return {"diffuse_reflectance", "specular_reflectance"};
        if (type == "conductor") return {"specular_reflectance", "eta", "k"};
        if (type == "roughconductor") return {"specular_reflectance", "eta", "k", "alpha", "alpha_u", "alpha_v"};
        if (type == "dielectric" || type == "thindielectric") return {"specular_reflectance", "specular_transmittance"};
        if (type == "roughdielectric") return {"specular_reflectance", "specular_transmittance", "alpha", "alpha_u", "alpha_v"};
        if (type == "principled") {
            std::vector<std::string> list = {"base_color"};
            for (const char* name : kPrincipledParamNames) list.push_back(name);
            return list;
        }
        return {};
    }
    static bool texture_parameter(const std::string& type, const std::string& name) {
        auto list = texture_parameter_list(type);
        return std::find(list.begin(), list.end(), name) != list.end();
    }
    static std::string texture_parameters(const std::string& type) {
        auto list = texture_parameter_list(type);
        if (list.empty()) return "a " + type + " bsdf takes none";
        std::string out = "a " + type + " bsdf's textures: ";
        for (size_t i = 0; i < list.size(); ++i) out += (i ? ", " : "") + list[i];
        return out;
    }

    int parse_bsdf(const SourceFile& f, const pugi::xml_node& n) {
        std::string type = attr(f, n, "type");
        Props p = collect(f, n);
        SceneMaterial m;
        m.origin = f.path + ":" + std::to_string(f.line_at(n.offset_debug()));
        std::string owner = "<bsdf type=\"" + type + "\">";
        if (type == "twosided") {
            int count = 0, inner = -1;
            for (auto& c : p.nested) {
                if (std::string(c.name()) == "bsdf") { inner = parse_bsdf(f, c); ++count; }
                else if (std::string(c.name()) == "ref") { inner = resolve_ref(f, c); ++count; }
                else fail(f, c, "<" + std::string(c.name()) + "> is not allowed in a twosided bsdf");
            }
            if (count != 1) fail(f, n, "twosided wraps exactly one bsdf");
            m = scene_.materials[inner];
            bool principled_transmits = m.type == SceneMaterial::Principled && (m.principled[3] != 0.0f || m.principled_texture[3] >= 0);
            if (m.type == SceneMaterial::Dielectric || m.type == SceneMaterial::ThinDielectric || m.type == SceneMaterial::Mixture ||
                m.type == SceneMaterial::RoughDielectric || principled_transmits)
                fail(f, n, "twosided may not wrap a transmissive bsdf (dielectrics are two-sided by nature)");
            m.twosided = true;
            check_unused(f, p, owner);
            scene_.materials.push_back(m);
            return (int)scene_.materials.size() - 1;
        }
        if (type == "normalmap" || type == "bumpmap") return parse_normalmap(f, n, p, owner, type == "bumpmap");
        if (type == "mask") return parse_mask(f, n, p, owner);
        // textures, nested or by <ref name="..." id="..."/>, by the parameter they stand for
        std::map<std::string, int> textures;
        std::map<std::string, pugi::xml_node> texture_nodes;
        for (auto& c : p.nested) {
            std::string tag = c.name();
            std::string id = c.attribute("id").value();
            if (tag == "ref" && !texture_ids_.count(id))
                fail(f, c, "<ref id=\"" + id + "\"/> in " + owner + " names no <texture> declared before it");
            if (tag != "texture" && tag != "ref") fail(f, c, "<" + tag + "> is not allowed in " + owner);
            std::string name = canonical_name(attr(f, c, "name"));
            if (name.empty()) fail(f, c, "a texture in " + owner + " needs the name of the parameter it gives");
            if (!texture_parameter(type, name))
                fail(f, c, owner + ": '" + name + "' cannot be a texture (" + texture_parameters(type) + ")");
            if (textures.count(name) || find_unmarked(p, name)) fail(f, c, "parameter '" + name + "' is given twice");
            if (tag == "ref") used_textures_.insert(id);
            textures[name] = tag == "texture" ? parse_texture(f, c) : texture_ids_[id];
            texture_nodes[name] = c;
        }
        auto texture_of = [&](const char* name) { return textures.count(name) ? textures[name] : -1; };
        if (type == "diffuse") {
            m.type = SceneMaterial::Diffuse;
            m.diffuse = get_reflectance(f, p, "reflectance", glm::vec3(0.5f));
            m.reflectance_texture = texture_of("reflectance");
        } else if (type == "conductor" || type == "roughconductor") {
            m.type = type == "conductor" ? SceneMaterial::Conductor : SceneMaterial::RoughConductor;
            if (m.type == SceneMaterial::RoughConductor) get_roughness(f, n, p, textures, texture_nodes, owner, m);
            // Mitsuba's rule: eta and k (defaults 0 and 1: the perfect mirror), or a named
            // material, whose eta and k are its measured ones (conductor_iors.cpp)
            Prop* mat = find(p, "material");
            std::string material = get_string(f, p, "material", "none");
            Prop* eta = find(p, "eta");
            Prop* k = find(p, "k");
            // eta and k may each be a texture (an EXR's texels: they pass 1), read per channel
            m.eta_texture = texture_of("eta");
            m.k_texture = texture_of("k");
            bool textured = m.eta_texture >= 0 || m.k_texture >= 0;
            if ((eta || k || textured) && material != "none")
                fail(f, eta || k ? (eta ? eta : k)->node : texture_nodes[m.eta_texture >= 0 ? "eta" : "k"],
                     owner + ": give either eta and k or a named 'material', not both");
            if (material != "none") {
                const ConductorIor* c = find_conductor_ior(material);
                if (!c) fail(f, mat->node, owner + ": unknown material '" + material + "' (none, " + conductor_ior_names() + ")");
                m.complex_ior = true;
                m.eta = c->eta;
                m.k = c->k;
                m.conductor_name = material;
            } else if (eta || k || textured) {
                m.complex_ior = true;
                m.eta = get_emission(f, p, "eta", glm::vec3(0.0f), SpectrumRole::Unbounded);
                m.k = get_emission(f, p, "k", glm::vec3(1.0f), SpectrumRole::Unbounded);
                // the Fresnel formula squares eta^2 k^2 in float: far beyond any material's
                for (int c = 0; c < 3; ++c)
                    if (m.eta[c] > 1e4f || m.k[c] > 1e4f)
                        fail(f, (m.eta[c] > 1e4f ? eta : k)->node, owner + ": eta and k must be at most 10^4");
            }
            m.specular = get_reflectance(f, p, "specular_reflectance", glm::vec3(1.0f));
            m.specular_texture = texture_of("specular_reflectance");
        } else if (type == "dielectric" || type == "thindielectric" || type == "roughdielectric") {
            m.type = type == "dielectric" ? SceneMaterial::Dielectric : type == "thindielectric" ? SceneMaterial::ThinDielectric : SceneMaterial::RoughDielectric;
            if (m.type == SceneMaterial::RoughDielectric) get_roughness(f, n, p, textures, texture_nodes, owner, m);
            m.int_ior = get_ior(f, p, "int_ior", 1.5046f);
            m.ext_ior = get_ior(f, p, "ext_ior", 1.000277f);
            m.specular = get_reflectance(f, p, "specular_reflectance", glm::vec3(1.0f));
            m.transmit = get_reflectance(f, p, "specular_transmittance", glm::vec3(1.0f));
            m.specular_texture = texture_of("specular_reflectance");
            m.transmit_texture = texture_of("specular_transmittance");
        } else if (type == "plastic" || type == "roughplastic") {
            // Mitsuba 3's plastic and roughplastic and their defaults: polypropylene in air, a
            // base of 0.5; the rough coat's microfacets isotropic, as Mitsuba requires
            m.type = type == "plastic" ? SceneMaterial::Plastic : SceneMaterial::RoughPlastic;
            if (m.type == SceneMaterial::RoughPlastic) {
                get_roughness(f, n, p, textures, texture_nodes, owner, m);
                if (m.alpha != m.alpha_v)
                    fail(f, find(p, "alpha_v") ? find(p, "alpha_v")->node : n,
                         owner + ": alpha_u and alpha_v differ, and roughplastic's coat must be isotropic (as in Mitsuba 3)");
            }
            m.diffuse = get_reflectance(f, p, "diffuse_reflectance", glm::vec3(0.5f));
            m.reflectance_texture = texture_of("diffuse_reflectance");
            m.specular = get_reflectance(f, p, "specular_reflectance", glm::vec3(1.0f));
            m.specular_texture = texture_of("specular_reflectance");
            m.int_ior = get_ior(f, p, "int_ior", 1.49f);
            m.ext_ior = get_ior(f, p, "ext_ior", 1.000277f);
            m.nonlinear = get_bool(f, p, "nonlinear", false);
            // Mitsuba's fit of the coat's inner diffuse reflectance reaches 1 near eta 3.8 (the
            // base's closed form then divides by 0); below 0.5 the preview's hit points could
            // not carry the coat (cl/photon/hit_point.h)
            double ratio = (double)m.int_ior / m.ext_ior;
            if (!(ratio >= 0.5 && ratio <= 3.5))
                fail(f, n, type + ": int_ior / ext_ior = " + std::to_string(ratio) + " (it must lie in [0.5, 3.5])");
        } else if (type == "principled") {
            parse_principled(f, n, p, textures, owner, m);
        } else if (type == "mixture") {
            m.type = SceneMaterial::Mixture;
            m.diffuse = get_reflectance(f, p, "diffuse", glm::vec3(0.5f));
            m.specular = get_reflectance(f, p, "reflect", glm::vec3(0.0f));
            m.transmit = get_reflectance(f, p, "transmit", glm::vec3(0.0f));
            m.int_ior = get_ior(f, p, "int_ior", 1.5046f);
            m.ext_ior = get_ior(f, p, "ext_ior", 1.000277f);
            glm::vec3 sum = m.diffuse + m.specular + m.transmit;
            for (int i = 0; i < 3; ++i)
                if (sum[i] > 1.0f + 1e-6f) fail(f, n, "mixture: diffuse + reflect + transmit exceeds 1 (channel " + std::to_string(i) + ")");
        } else {
            fail(f, n, "unknown bsdf type '" + type + "' (diffuse, plastic, roughplastic, principled, conductor, roughconductor, dielectric, thindielectric, roughdielectric, twosided, normalmap, bumpmap, mask, mixture)");
        }
        check_unused(f, p, owner);
        scene_.materials.push_back(m);
        return (int)scene_.materials.size() - 1;
    }

    // Mitsuba 3's principled and its defaults: base_color 0.5, roughness 0.5, the other scalars 0,
    // each a constant or a texture (a constant <rgb> read as its channels' mean, as Mitsuba's
    // eval_1 reads it); eta, or the specular that gives it (never both, as in Mitsuba); the
    // sampling rates. Values Mitsuba leaves unchecked but documents within [0, 1] must lie there.
    void parse_principled(const SourceFile& f, const pugi::xml_node& n, Props& p, std::map<std::string, int>& textures,
                          const std::string& owner, SceneMaterial& m) {
        m.type = SceneMaterial::Principled;
        m.distribution = SceneMaterial::GGX;
        m.diffuse = get_reflectance(f, p, "base_color", glm::vec3(0.5f));
        m.reflectance_texture = textures.count("base_color") ? textures["base_color"] : -1;
        for (int i = 0; i < SceneMaterial::kPrincipledParams; ++i) {
            const char* name = kPrincipledParamNames[i];
            Prop* q = find(p, name);
            glm::vec3 v = get_rgb(f, p, name, glm::vec3(i == 0 ? 0.5f : 0.0f));
            float mean = (v.x + v.y + v.z) / 3.0f;
            if (!(mean >= 0.0f && mean <= 1.0f))
                fail(f, q->node, owner + ": '" + name + "' must lie in [0, 1] (got " + std::to_string(mean) + ")");
            m.principled[i] = mean;
            m.principled_texture[i] = textures.count(name) ? textures[name] : -1;
        }
        // spec_trans is "there" when given as a texture or a non-zero constant (Mitsuba's flag)
        bool transmits = m.principled_texture[3] >= 0 || m.principled[3] != 0.0f;
        Prop* eta = find(p, "eta");
        Prop* specular = find(p, "specular");
        if (eta && specular) fail(f, specular->node, owner + ": give either 'eta' or 'specular', not both (as in Mitsuba 3)");
        float e;
        if (eta) {
            e = (float)get_float(f, p, "eta", 1.5);
            if (!(e > 0.0f && e <= 10.0f)) fail(f, eta->node, owner + ": 'eta' must lie in (0, 10] (got " + std::to_string(e) + ")");
            if (transmits && e == 1.0f) e = 1.001f;  // Mitsuba's: a refraction needs an interface
        } else {
            float sp = (float)get_float(f, p, "specular", 0.5);
            // (8: an eta of 9.5, within eta's own bound)
            if (!(sp >= 0.0f && sp <= 8.0f))
                fail(f, specular->node, owner + ": 'specular' must lie in [0, 8] (got " + std::to_string(sp) + ")");
            if (transmits && sp == 0.0f) sp = 1e-3f;
            // the index whose normal reflectance ((eta - 1) / (eta + 1))^2 is 0.08 specular
            e = 2.0f / (1.0f - std::sqrt(0.08f * sp)) - 1.0f;
        }
        m.int_ior = e;
        m.ext_ior = 1.0f;
        const char* rates[3] = {"main_specular_sampling_rate", "clearcoat_sampling_rate", "diffuse_reflectance_sampling_rate"};
        for (int i = 0; i < 3; ++i) {
            Prop* q = find(p, rates[i]);
            double r = get_float(f, p, rates[i], 1.0);
            if (!(r >= 0.0 && r <= 1e6)) fail(f, q->node, owner + ": '" + rates[i] + "' must not be negative");
            m.sampling_rates[i] = (float)r;
        }
    }

    // Mitsuba 3's normalmap: one nested bsdf (or a <ref id>) and a texture named "normalmap" whose
    // RGB in [0, 1] is a tangent-space normal (2 c - 1): x along dp/du, z the shading normal. Its
    // bumpmap (bump): one nested texture of any name, heights (their luminance) in units of the
    // surface's parameterisation, times `scale`.
    int parse_normalmap(const SourceFile& f, const pugi::xml_node& n, Props& p, const std::string& owner, bool bump) {
        int inner = -1, count = 0, texture = -1;
        const pugi::xml_node* texture_node = nullptr;
        for (auto& c : p.nested) {
            std::string tag = c.name();
            std::string name = c.attribute("name").value();
            std::string id = c.attribute("id").value();
            // what the child gives: normalmap's texture is named "normalmap"; bumpmap's may have
            // any name, or be a <ref id> of no name that names a texture (as its bsdf's may)
            bool is_texture = (tag == "texture" || tag == "ref") &&
                              (bump ? !name.empty() || tag == "texture" || texture_ids_.count(id) : canonical_name(name) == "normalmap");
            bool is_bsdf = tag == "bsdf" || (tag == "ref" && name.empty() && !is_texture);
            if (is_bsdf) {
                inner = tag == "bsdf" ? parse_bsdf(f, c) : resolve_ref(f, c);
                ++count;
            } else if (is_texture) {
                if (texture >= 0) fail(f, c, owner + (bump ? ": takes one texture" : ": parameter 'normalmap' is given twice"));
                if (tag == "ref" && !texture_ids_.count(id)) fail(f, c, "<ref id=\"" + id + "\"/> in " + owner + " names no <texture> declared before it");
                if (tag == "ref") used_textures_.insert(id);
                texture = tag == "texture" ? parse_texture(f, c) : texture_ids_[id];
                texture_node = &c;
            } else {
                fail(f, c, "<" + tag + (name.empty() ? "" : " name=\"" + name + "\"") + "> is not allowed in " + owner +
                               (bump ? " (a bsdf and a texture)" : " (a bsdf and a texture named normalmap)"));
            }
        }
        if (count != 1) fail(f, n, owner + " wraps exactly one bsdf");
        if (texture < 0)
            fail(f, n, owner + (bump ? " needs a <texture type=\"bitmap\"> of heights"
                                     : " needs <texture name=\"normalmap\"> (the tangent-space normals, a bitmap as a rule)"));
        SceneMaterial m = scene_.materials[inner];
        if (m.normal_texture >= 0) fail(f, n, owner + " wraps a bsdf that has a normal or bump map already");
        if (m.type == SceneMaterial::Mixture) fail(f, n, owner + " cannot wrap caustic's mixture bsdf");
        const SceneTexture& t = scene_.textures[texture];
        if (bump && t.type != SceneTexture::Bitmap) fail(f, *texture_node, owner + ": the heights must be a bitmap (its gradient is read)");
        if (bump && !t.bilinear)
            warn(f, *texture_node, owner + ": a nearest-filtered height map has no gradient: the surface stays flat, as in Mitsuba");
        if (t.type == SceneTexture::Bitmap && t.srgb)
            warn(f, *texture_node, owner + ": the map's texels are sRGB-decoded before use (raw is false), as Mitsuba "
                                           "does; normals and heights are linear data: give the bitmap <boolean name=\"raw\" value=\"true\"/>");
        m.normal_texture = texture;
        m.bump = bump;
        m.bump_scale = bump ? (float)get_float(f, p, "scale", 1.0) : 1.0f;
        m.normal_flip_invalid = get_bool(f, p, "flip_invalid_normals", true);
        m.normal_shadowing = get_bool(f, p, "use_shadowing_function", true);
        check_unused(f, p, owner);
        scene_.materials.push_back(m);
        return (int)scene_.materials.size() - 1;
    }

    // Mitsuba 3's mask: one nested bsdf (or a <ref id>) that is there with probability `opacity`
    // (default 0.5): a <float>, an <rgb> (its luminance) or a texture named opacity (its luminance,
    // clipped to [0, 1]); elsewhere rays pass as if the surface were not there.
    int parse_mask(const SourceFile& f, const pugi::xml_node& n, Props& p, const std::string& owner) {
        int inner = -1, count = 0, texture = -1;
        for (auto& c : p.nested) {
            std::string tag = c.name();
            std::string name = canonical_name(c.attribute("name").value());
            std::string id = c.attribute("id").value();
            bool is_texture = (tag == "texture" || tag == "ref") && name == "opacity";
            if (tag == "bsdf" || (tag == "ref" && name.empty())) {
                inner = tag == "bsdf" ? parse_bsdf(f, c) : resolve_ref(f, c);
                ++count;
            } else if (is_texture) {
                if (texture >= 0 || find_unmarked(p, "opacity")) fail(f, c, "parameter 'opacity' is given twice");
                if (tag == "ref" && !texture_ids_.count(id)) fail(f, c, "<ref id=\"" + id + "\"/> in " + owner + " names no <texture> declared before it");
                if (tag == "ref") used_textures_.insert(id);
                texture = tag == "texture" ? parse_texture(f, c) : texture_ids_[id];
            } else {
                fail(f, c, "<" + tag + (name.empty() ? "" : " name=\"" + name + "\"") + "> is not allowed in " + owner +
                               " (a bsdf, and the opacity as a value or a texture named opacity)");
            }
        }
        if (count != 1) fail(f, n, owner + " wraps exactly one bsdf");
        SceneMaterial m = scene_.materials[inner];
        if (m.masked()) fail(f, n, owner + " wraps a bsdf that has a mask already");
        glm::vec3 rgb = get_reflectance(f, p, "opacity", glm::vec3(0.5f));
        m.opacity = texture >= 0 ? 1.0f : 0.212671f * rgb.x + 0.715160f * rgb.y + 0.072169f * rgb.z;
        m.opacity_texture = texture;
        check_unused(f, p, owner);
        scene_.materials.push_back(m);
        return (int)scene_.materials.size() - 1;
    }

    int resolve_ref(const SourceFile& f, const pugi::xml_node& n) {
        std::string id = attr(f, n, "id");
        auto it = bsdf_ids_.find(id);
        if (it == bsdf_ids_.end()) fail(f, n, "<ref id=\"" + id + "\"/> names no bsdf declared before it");
        return it->second;
    }

    int default_material() {
        static const char* key = "__default_diffuse";
        auto it = bsdf_ids_.find(key);
        if (it != bsdf_ids_.end()) return it->second;
        scene_.materials.push_back(SceneMaterial{});
        return bsdf_ids_[key] = (int)scene_.materials.size() - 1;
    }

    // Mitsuba's texture coordinates of its rectangle and cube, by the object-space position: the
    // rectangle ((x + 1) / 2, (y + 1) / 2); each face of the cube its own map (src/shapes/cube.cpp)
    static glm::vec2 builtin_uv(glm::dvec3 p, glm::dvec3 n) {
        auto h = [](double x) { return (float)((x + 1.0) * 0.5); };
        if (n.y < -0.5) return {h(p.z), h(p.x)};
        if (n.y > 0.5) return {h(-p.x), h(-p.z)};
        if (n.x > 0.5) return {h(p.y), h(-p.z)};
        if (n.x < -0.5) return {h(p.y), h(p.z)};
        if (n.z < -0.5) return {h(-p.y), h(p.x)};
        if (n.z > 0.5 && p.z > 0.5) return {h(p.y), h(p.x)};  // the cube's +z face
        return {h(p.x), h(p.y)};                                 // the rectangle
    }
    static void add_quad(SceneShape& s, const glm::dmat4& m, glm::dvec3 a, glm::dvec3 b, glm::dvec3 c, glm::dvec3 d) {
        uint32_t base = (uint32_t)s.positions.size();
        glm::dvec3 n = glm::normalize(glm::cross(b - a, c - a));
        for (auto v : {a, b, c, d}) {
            s.positions.push_back(glm::dvec3(m * glm::dvec4(v, 1.0)));
            s.uvs.push_back(builtin_uv(v, n));
        }
        s.triangles.push_back({base, base + 1, base + 2});
        s.triangles.push_back({base, base + 2, base + 3});
    }

    // Mitsuba 3's shapegroup (an id, its shapes: no emitters, no groups or instances inside) and
    // instance (one <ref> of a group declared before it, and to_world).
    void parse_shapegroup(const SourceFile& f, const pugi::xml_node& n, const std::string& owner) {
        std::string id = attr(f, n, "id");
        if (id.empty()) fail(f, n, "a shapegroup needs an id, for its instances' <ref id=\"...\"/>");
        if (group_ids_.count(id)) fail(f, n, "a shapegroup with id '" + id + "' exists already");
        int g = (int)scene_.groups.size();
        scene_.groups.push_back(SceneGroup{id, f.path + ":" + std::to_string(f.line_at(n.offset_debug())), {}});
        for (pugi::xml_node c = n.first_child(); c; c = c.next_sibling()) {
            if (c.type() != pugi::node_element) continue;
            std::string tag = c.name();
            if (tag != "shape") fail(f, c, "<" + tag + "> is not allowed in " + owner + " (shapes only)");
            std::string type = attr(f, c, "type");
            if (type == "shapegroup") fail(f, c, "a shapegroup inside a shapegroup is not permitted (as in Mitsuba)");
            if (type == "instance") fail(f, c, "an instance inside a shapegroup is not permitted: nested instancing (as in Mitsuba)");
            parse_shape(f, c, g);
            if (scene_.shapes.back().emitter) fail(f, c, "instancing of emitters is not supported (as in Mitsuba): an area light cannot be in a shapegroup");
            scene_.groups[g].shapes.push_back((int)scene_.shapes.size() - 1);
        }
        if (scene_.groups[g].shapes.empty()) fail(f, n, owner + " holds no shapes");
        group_ids_[id] = g;
    }
    void parse_instance(const SourceFile& f, const pugi::xml_node& n, Props& p, const std::string& owner) {
        SceneInstance in;
        in.origin = f.path + ":" + std::to_string(f.line_at(n.offset_debug()));
        in.to_world = get_transform(f, p, "to_world");
        int refs = 0;
        for (auto& c : p.nested) {
            std::string tag = c.name();
            if (tag != "ref") fail(f, c, "<" + tag + "> is not allowed in " + owner + " (one <ref id=\"...\"/> of a shapegroup)");
            std::string id = attr(f, c, "id");
            if (!group_ids_.count(id)) fail(f, c, "<ref id=\"" + id + "\"/> in " + owner + " names no shapegroup declared before it");
            in.group = group_ids_[id];
            ++refs;
        }
        if (refs != 1) fail(f, n, owner + " takes exactly one <ref id=\"...\"/> of a shapegroup");
        check_unused(f, p, owner);
        glm::dmat3 m(in.to_world);
        // singular, or so nearly that its inverse (the way into the group) is not representable
        double scale = glm::length(m[0]) * glm::length(m[1]) * glm::length(m[2]);
        if (!(std::fabs(glm::determinant(m)) > 1e-9 * scale) || !(scale > 1e-30 && scale < 1e30))
            fail(f, n, owner + ": to_world is singular, or nearly");
        // spheres stay spheres only under a similarity (rotation, mirror, uniform scale)
        glm::dmat3 mtm = glm::transpose(m) * m;
        double s2 = (mtm[0][0] + mtm[1][1] + mtm[2][2]) / 3.0;
        bool similar = true;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) similar &= std::fabs(mtm[i][j] - (i == j ? s2 : 0.0)) <= 1e-6 * s2;
        for (int si : scene_.groups[in.group].shapes)
            if (scene_.shapes[si].kind == SceneShape::Sphere && !similar)
                fail(f, n, owner + ": its shapegroup holds a sphere, and to_world scales non-uniformly or shears (a sphere takes a uniform scale only)");
        scene_.instances.push_back(in);
    }

    void parse_shape(const SourceFile& f, const pugi::xml_node& n, int group = -1) {
        std::string type = attr(f, n, "type");
        std::string owner = "<shape type=\"" + type + "\">";
        if (type == "shapegroup") return parse_shapegroup(f, n, owner);  // (parse_shapegroup refuses one inside)
        Props p = collect(f, n);
        if (type == "instance") return parse_instance(f, n, p, owner);
        SceneShape s;
        s.type = type;
        s.group = group;
        s.origin = f.path + ":" + std::to_string(f.line_at(n.offset_debug()));
        glm::dmat4 m = get_transform(f, p, "to_world");
        s.flip_normals = get_bool(f, p, "flip_normals", false);
        s.material = -1;
        for (auto& c : p.nested) {
            std::string tag = c.name();
            if (tag == "bsdf" || tag == "ref") {
                if (s.material >= 0) fail(f, c, owner + " has more than one bsdf");
                s.material = tag == "bsdf" ? parse_bsdf(f, c) : resolve_ref(f, c);
            } else if (tag == "emitter") {
                std::string et = attr(f, c, "type");
                if (et != "area") fail(f, c, "only an area emitter can be nested in a shape (got '" + et + "')");
                if (s.emitter) fail(f, c, owner + " has more than one emitter");
                Props ep = collect(f, c);
                s.emitter = true;
                // the radiance as a texture, nested or by <ref name="radiance" id="..."/>
                for (auto& cc : ep.nested) {
                    std::string ctag = cc.name(), id = cc.attribute("id").value();
                    if (ctag != "texture" && ctag != "ref") fail(f, cc, "<" + ctag + "> is not allowed in an area emitter");
                    if (ctag == "ref" && !texture_ids_.count(id))
                        fail(f, cc, "<ref id=\"" + id + "\"/> in an area emitter names no <texture> declared before it");
                    std::string pname = canonical_name(attr(f, cc, "name"));
                    if (pname != "radiance") fail(f, cc, "an area emitter's texture must be its 'radiance' (got '" + pname + "')");
                    if (s.radiance_texture >= 0 || find_unmarked(ep, "radiance")) fail(f, cc, "parameter 'radiance' is given twice");
                    if (ctag == "ref") used_textures_.insert(id);
                    s.radiance_texture = ctag == "texture" ? parse_texture(f, cc) : texture_ids_[id];
                }
                s.radiance = get_emission(f, ep, "radiance", glm::vec3(1.0f));
                check_unused(f, ep, "<emitter type=\"area\">");
            } else {
                fail(f, c, "<" + tag + "> is not allowed in " + owner);
            }
        }
        if (s.material < 0) s.material = default_material();
        // a light seen through its own mask would have to shine where its surface is absent
        if (s.emitter && scene_.materials[s.material].masked())
            fail(f, n, owner + ": an area light with a mask bsdf is not supported");
        if (type == "obj" || type == "ply" || type == "serialized") {
            std::string file = get_string(f, p, "filename", "");
            if (file.empty()) fail(f, n, type + " shape needs <string name=\"filename\" value=\"...\"/>");
            bool face_normals = get_bool(f, p, "face_normals", false);
            // Mitsuba's defaults: obj true (v = 1 - v), ply false; serialized has no such flag
            bool flip_uv = type == "serialized" ? false : get_bool(f, p, "flip_tex_coords", type == "obj");
            int shape_index = type == "serialized" ? get_int(f, p, "shape_index", 0) : 0;
            if (shape_index < 0) fail(f, n, "serialized: shape_index must be 0 or more (got " + std::to_string(shape_index) + ")");
            std::string path = (fs::path(f.path).parent_path() / file).lexically_normal().string();
            if (!scene_file_exists(path)) fail(f, n, "mesh file not found: " + path);
            ObjMesh mesh;
            if (type == "obj") {
                mesh = read_obj(path, false);
                s.uvs = mesh.uvs;
                if (flip_uv) for (auto& uv : s.uvs) uv.y = 1.0f - uv.y;
            } else {
                MeshFile data = type == "ply" ? read_ply(path) : read_serialized(path, shape_index);
                s.uvs = std::move(data.uvs);
                if (flip_uv) for (auto& uv : s.uvs) uv.y = 1.0f - uv.y;
                mesh.positions = std::move(data.positions);
                mesh.normals = std::move(data.normals);
                mesh.triangles = std::move(data.triangles);
                for (auto& note : data.notes) mesh.warnings.push_back(path + ": note: " + note);
            }
            for (auto& w : mesh.warnings) scene_.warnings.push_back(w);
            s.kind = SceneShape::Mesh;
            s.positions.reserve(mesh.positions.size());
            for (auto& v : mesh.positions) s.positions.push_back(glm::dvec3(m * glm::dvec4(v, 1.0)));
            if (!face_normals && !mesh.normals.empty()) {
                glm::dmat3 nm = glm::transpose(glm::inverse(glm::dmat3(m)));
                s.normals.reserve(mesh.normals.size());
                for (auto& nn : mesh.normals) {
                    glm::dvec3 w = nm * glm::dvec3(nn);
                    double l = glm::length(w);
                    s.normals.push_back(l > 0 ? glm::vec3(w / l) : glm::vec3(0.0f));
                }
            }
            s.triangles = std::move(mesh.triangles);
            if (s.triangles.empty()) fail(f, n, "mesh " + path + " has no faces");
            if (!face_normals && mesh.normals.empty()) {
                // Mitsuba smooths a mesh file without normals unless face_normals is set
                size_t zero = 0;
                s.normals = angle_weighted_normals(s.positions, s.triangles, &zero);
                std::vector<char> used(s.positions.size(), 0);
                for (auto& t : s.triangles) used[t.x] = used[t.y] = used[t.z] = 1;
                size_t unused = s.positions.size() - std::count(used.begin(), used.end(), 1);
                if (zero > unused)
                    warn(f, n, path + ": " + std::to_string(zero - unused) +
                                   " vertices lie only on degenerate or cancelling triangles: their normal is (1, 0, 0), as in Mitsuba");
            }
        } else if (type == "rectangle") {
            s.kind = SceneShape::Mesh;
            add_quad(s, m, {-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0});
        } else if (type == "cube") {
            s.kind = SceneShape::Mesh;
            // six faces, counter-clockwise seen from outside
            add_quad(s, m, {-1, -1, 1}, {1, -1, 1}, {1, 1, 1}, {-1, 1, 1});      // +z
            add_quad(s, m, {1, -1, -1}, {-1, -1, -1}, {-1, 1, -1}, {1, 1, -1});  // -z
            add_quad(s, m, {1, -1, 1}, {1, -1, -1}, {1, 1, -1}, {1, 1, 1});      // +x
            add_quad(s, m, {-1, -1, -1}, {-1, -1, 1}, {-1, 1, 1}, {-1, 1, -1});  // -x
            add_quad(s, m, {-1, 1, 1}, {1, 1, 1}, {1, 1, -1}, {-1, 1, -1});      // +y
            add_quad(s, m, {-1, -1, -1}, {1, -1, -1}, {1, -1, 1}, {-1, -1, 1});  // -y
        } else if (type == "sphere") {
            s.kind = SceneShape::Sphere;
            glm::dvec3 c = get_point(f, p, "center", glm::dvec3(0.0));
            double r = get_float(f, p, "radius", 1.0);
            if (r < 0) fail(f, n, "sphere: negative radius " + std::to_string(r));
            if (r == 0) fail(f, n, "sphere: radius 0");
            glm::dvec3 cx = glm::dvec3(m[0]), cy = glm::dvec3(m[1]), cz = glm::dvec3(m[2]);
            double sx = glm::length(cx), sy = glm::length(cy), sz = glm::length(cz);
            double tol = 1e-6 * std::max(sx, std::max(sy, sz));
            if (std::fabs(sx - sy) > tol || std::fabs(sx - sz) > tol || std::fabs(glm::dot(cx, cy)) > tol * sx ||
                std::fabs(glm::dot(cx, cz)) > tol * sx || std::fabs(glm::dot(cy, cz)) > tol * sx)
                fail(f, n, "sphere: to_world may not scale non-uniformly or shear");
            s.centre = glm::dvec3(m * glm::dvec4(c, 1.0));
            s.radius = r * sx;
            s.axis_u = cx / sx;
            s.axis_v = cy / sy;
            s.mirrored = glm::determinant(glm::dmat3(m)) < 0;
        } else if (type == "disk") {
            s.kind = SceneShape::Disk;
            s.centre = glm::dvec3(m * glm::dvec4(0, 0, 0, 1));
            s.axis_u = glm::dvec3(m * glm::dvec4(1, 0, 0, 0));
            s.axis_v = glm::dvec3(m * glm::dvec4(0, 1, 0, 0));
            // a mirroring transform flips the disk's normal, as it would the mesh's winding
            if (glm::determinant(glm::dmat3(m)) < 0) s.flip_normals = !s.flip_normals;
        } else {
            fail(f, n, "unknown shape type '" + type + "' (obj, ply, serialized, rectangle, cube, sphere, disk, shapegroup, instance)");
        }
        check_unused(f, p, owner);
        if (s.kind == SceneShape::Mesh && glm::determinant(glm::dmat3(m)) < 0) {
            // a mirroring transform reverses the winding: keep normals pointing outwards
            for (auto& t : s.triangles) std::swap(t.y, t.z);
            s.mirrored = true;
        }
        scene_.shapes.push_back(std::move(s));
    }

    // <emitter type="envmap">: Mitsuba 3's parameters (filename, scale, to_world, mis_compensation)
    void parse_envmap(const SourceFile& f, const pugi::xml_node& n, Props& p, const std::string& owner) {
        if (scene_.envmap.texture >= 0 || glm::length(scene_.env_radiance) > 0)
            fail(f, n, "only one environment emitter per scene, as in Mitsuba");
        SceneEnvmap e;
        e.origin = f.path + ":" + std::to_string(f.line_at(n.offset_debug()));
        std::string file = get_string(f, p, "filename", "");
        if (file.empty()) fail(f, n, "envmap needs <string name=\"filename\" value=\"...\"/>");
        double scale = get_float(f, p, "scale", 1.0);
        if (!(scale >= 0) || !std::isfinite(scale)) fail(f, n, "envmap: scale must be finite and not negative");
        e.scale = (float)scale;
        // sampling only: Mitsuba's MIS compensation changes no expected value
        get_bool(f, p, "mis_compensation", false);
        glm::dmat3 r(get_transform(f, p, "to_world"));
        // directions turn by the linear part; only a rotation (or a mirror) keeps them unit
        glm::dmat3 rtr = glm::transpose(r) * r;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                if (std::fabs(rtr[i][j] - (i == j ? 1.0 : 0.0)) > 1e-4)
                    fail(f, n, "envmap: to_world must be a rotation (no scale or shear: it turns directions)");
        e.to_world = r;
        SceneTexture t;
        t.origin = e.origin;
        std::string path = (fs::path(f.path).parent_path() / file).lexically_normal().string();
        if (!scene_file_exists(path)) fail(f, n, "envmap file not found: " + path);
        // the image's problem named beside the element that reads it
        try {
            read_texture_image(path, false, t);
        } catch (const InputError& e) {
            fail(f, n, std::string("envmap: ") + e.what());
        }
        if (t.width < 2 || t.height < 3)
            fail(f, n, "envmap " + path + ": " + std::to_string(t.width) + " x " + std::to_string(t.height) + " pixels (at least 2 x 3)");
        if (t.width != 2 * t.height)
            warn(f, n, "envmap " + path + ": " + std::to_string(t.width) + " x " + std::to_string(t.height) +
                           " pixels, not twice as wide as high: a latitude-longitude map is (it is read as one)");
        check_unused(f, p, owner);
        bool dark = true;
        for (size_t i = 0; i < t.rgba32f.size() && dark; ++i) dark = i % 4 == 3 || t.rgba32f[i] == 0.0f;
        for (size_t i = 0; i < t.rgba8.size() && dark; ++i) dark = i % 4 == 3 || t.rgba8[i] == 0;
        if (dark || scale == 0) {
            warn(f, n, "envmap " + path + " emits nothing (all its pixels are black, or scale is 0): dropped");
            return;
        }
        scene_.textures.push_back(std::move(t));
        e.texture = (int)scene_.textures.size() - 1;
        scene_.envmap = e;
    }

    void parse_emitter(const SourceFile& f, const pugi::xml_node& n) {
        std::string type = attr(f, n, "type");
        Props p = collect(f, n);
        for (auto& c : p.nested) fail(f, c, "<" + std::string(c.name()) + "> is not allowed in an emitter");
        std::string owner = "<emitter type=\"" + type + "\">";
        SceneLight l;
        l.origin = f.path + ":" + std::to_string(f.line_at(n.offset_debug()));
        if (type == "area") fail(f, n, "an area emitter must be nested inside a <shape>");
        if (type == "point") {
            l.type = SceneLight::Point;
            bool has_pos = find(p, "position") != nullptr;
            bool has_tw = find(p, "to_world") != nullptr;
            if (has_pos && has_tw) fail(f, n, "point: give either 'position' or 'to_world', not both");
            for (auto& q : p.items) if (q.name == "position" || q.name == "to_world") q.used = false;
            if (has_pos) l.position = get_point(f, p, "position", glm::dvec3(0.0));
            else l.position = glm::dvec3(get_transform(f, p, "to_world") * glm::dvec4(0, 0, 0, 1));
            l.intensity = get_emission(f, p, "intensity", glm::vec3(1.0f));
        } else if (type == "spot") {
            l.type = SceneLight::Spot;
            glm::dmat4 m = get_transform(f, p, "to_world");
            l.position = glm::dvec3(m * glm::dvec4(0, 0, 0, 1));
            glm::dvec3 axis = glm::dvec3(m * glm::dvec4(0, 0, 1, 0));
            if (glm::length(axis) == 0) fail(f, n, "spot: to_world has no +z direction");
            l.axis = glm::normalize(axis);
            l.intensity = get_emission(f, p, "intensity", glm::vec3(1.0f));
            l.cutoff_deg = (float)get_float(f, p, "cutoff_angle", 20.0);
            l.beam_width_deg = (float)get_float(f, p, "beam_width", l.cutoff_deg * 0.75);
            if (!(l.cutoff_deg > 0 && l.cutoff_deg <= 180)) fail(f, n, "spot: cutoff_angle must lie in (0, 180]");
            if (!(l.beam_width_deg > 0 && l.beam_width_deg <= l.cutoff_deg))
                fail(f, n, "spot: beam_width must lie in (0, cutoff_angle]");
        } else if (type == "directional") {
            l.type = SceneLight::Directional;
            Prop* d = find(p, "direction");
            glm::dvec3 dir;
            if (d) { d->used = false; dir = get_point(f, p, "direction", glm::dvec3(0, 0, 1)); }
            else dir = glm::dvec3(get_transform(f, p, "to_world") * glm::dvec4(0, 0, 1, 0));
            if (glm::length(dir) == 0) fail(f, n, "directional: zero direction");
            l.axis = glm::normalize(dir);
            l.intensity = get_emission(f, p, "irradiance", glm::vec3(1.0f));
        } else if (type == "constant") {
            if (scene_.envmap.texture >= 0) fail(f, n, "only one environment emitter per scene, as in Mitsuba (an envmap came first)");
            scene_.env_radiance += get_emission(f, p, "radiance", glm::vec3(1.0f));
            check_unused(f, p, owner);
            return;
        } else if (type == "envmap") {
            parse_envmap(f, n, p, owner);
            return;
        } else {
            fail(f, n, "unknown emitter type '" + type + "' (area, point, spot, directional, constant, envmap)");
        }
        check_unused(f, p, owner);
        scene_.lights.push_back(l);
    }

    void parse_sensor(const SourceFile& f, const pugi::xml_node& n) {
        std::string type = attr(f, n, "type");
        if (type != "perspective" && type != "thinlens")
            fail(f, n, "unknown sensor type '" + type + "' (perspective, thinlens)");
        Props p = collect(f, n);
        SceneCamera& cam = scene_.camera;
        cam.defined = true;
        cam.thin_lens = type == "thinlens";
        glm::dmat4 m = get_transform(f, p, "to_world");
        cam.origin = glm::dvec3(m * glm::dvec4(0, 0, 0, 1));
        cam.left = glm::normalize(glm::dvec3(m * glm::dvec4(1, 0, 0, 0)));
        cam.up = glm::normalize(glm::dvec3(m * glm::dvec4(0, 1, 0, 0)));
        cam.forward = glm::normalize(glm::dvec3(m * glm::dvec4(0, 0, 1, 0)));
        cam.fov_deg = get_float(f, p, "fov", 39.3077);
        if (!(cam.fov_deg > 0 && cam.fov_deg < 180)) fail(f, n, "fov must lie in (0, 180) degrees");
        cam.fov_axis = get_string(f, p, "fov_axis", "x");
        if (cam.fov_axis != "x" && cam.fov_axis != "y" && cam.fov_axis != "smaller" && cam.fov_axis != "larger" &&
            cam.fov_axis != "diagonal")
            fail(f, n, "fov_axis '" + cam.fov_axis + "' is not x, y, smaller, larger or diagonal");
        cam.near_clip = get_float(f, p, "near_clip", 1e-2);
        if (cam.near_clip < 0) fail(f, n, "near_clip must not be negative");
        cam.far_clip = get_float(f, p, "far_clip", 1e4);  // Mitsuba's default
        if (!(cam.far_clip > cam.near_clip)) fail(f, n, "far_clip must be larger than near_clip");
        if (cam.thin_lens) {
            cam.aperture_radius = get_float(f, p, "aperture_radius", 0.0);
            cam.focus_distance = get_float(f, p, "focus_distance", 0.0);
            if (cam.aperture_radius < 0) fail(f, n, "aperture_radius must not be negative");
            if (!(cam.focus_distance > 0)) fail(f, n, "thinlens needs a positive focus_distance");
        } else {
            find(p, "focus_distance");  // a pinhole has no focus: the image is the same
        }
        for (auto& c : p.nested) {
            std::string tag = c.name();
            if (tag == "film") parse_film(f, c);
            else if (tag == "sampler") parse_sampler(f, c);
            else fail(f, c, "<" + tag + "> is not allowed in a <sensor>");
        }
        check_unused(f, p, "<sensor type=\"" + type + "\">");
    }

    void parse_film(const SourceFile& f, const pugi::xml_node& n) {
        std::string type = attr(f, n, "type");
        if (type != "hdrfilm") fail(f, n, "unknown film type '" + type + "' (hdrfilm)");
        Props p = collect(f, n);
        int w = get_int(f, p, "width", 768), h = get_int(f, p, "height", 576);
        if (w <= 0 || h <= 0) fail(f, n, "film width and height must be positive");
        if (w > kMaxFilmSide || h > kMaxFilmSide || (long long)w * h > kMaxFilmPixels)
            fail(f, n, "film " + std::to_string(w) + " x " + std::to_string(h) + " is too large (at most " +
                           std::to_string(kMaxFilmSide) + " a side and " + std::to_string(kMaxFilmPixels) + " pixels)");
        scene_.width = w;
        scene_.height = h;
        // the image is the same whatever these say (outputs are float RGB, or sRGB PNG): read silently
        for (const char* same : {"pixel_format", "component_format"}) find(p, same);
        // these would change the image in Mitsuba: caustic ignores them, and says so
        for (const char* ignored : {"banner", "crop_offset_x", "crop_offset_y", "crop_width", "crop_height", "rfilter",
                                    "high_quality_edges"})
            if (Prop* q = find(p, ignored)) warn(f, q->node, std::string("hdrfilm: '") + ignored + "' is ignored");
        for (auto& c : p.nested) {
            if (std::string(c.name()) != "rfilter") fail(f, c, "<" + std::string(c.name()) + "> is not allowed in a <film>");
            std::string ft = attr(f, c, "type");
            if (ft != "box") warn(f, c, "rfilter '" + ft + "' is not supported: a box filter is used");
        }
        check_unused(f, p, "<film>");
    }

    void parse_sampler(const SourceFile& f, const pugi::xml_node& n) {
        std::string type = attr(f, n, "type");
        if (type != "independent") warn(f, n, "sampler '" + type + "' is treated as independent");
        Props p = collect(f, n);
        int spp = get_int(f, p, "sample_count", 4);
        if (spp <= 0) fail(f, n, "sample_count must be positive");
        scene_.spp = spp;
        for (auto& q : p.items) q.used = true;  // other sampler parameters do not change an independent sampler
        for (auto& c : p.nested) fail(f, c, "<" + std::string(c.name()) + "> is not allowed in a <sampler>");
    }

    void parse_integrator(const SourceFile& f, const pugi::xml_node& n) {
        std::string type = attr(f, n, "type");
        scene_.integrator = type;
        Props p = collect(f, n);
        for (auto& c : p.nested) fail(f, c, "<" + std::string(c.name()) + "> is not allowed in an <integrator>");
        for (auto& q : p.items) {
            if (q.tag == "transform" || q.tag == "point" || q.tag == "vector" || q.tag == "rgb")
                fail(f, q.node, "integrator parameter '" + q.name + "' must be a number, boolean or string");
            scene_.integrator_params[q.name] = attr(f, q.node, "value");
            scene_.integrator_param_lines[q.name] = {f.path, f.line_at(q.node.offset_debug())};
            q.used = true;
        }
    }
};

}  // namespace

Scene load_xml_scene(const std::string& path, const std::map<std::string, std::string>& defines) {
    Scene scene;
    scene.path = path;
    scene.name = fs::path(path).stem().string();
    SceneFileScope files;
    XmlLoader loader(scene, defines);
    loader.load_root(path);
    scene.files = files.paths();
    if (!scene.camera.defined) throw InputError(path, 0, "the scene has no <sensor>");
    validate_scene(scene);
    return scene;
}

Scene load_scene(const std::string& path, const std::map<std::string, std::string>& defines) {
    std::string ext = fs::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    std::error_code ec;
    if (fs::is_directory(path, ec)) throw InputError(path, 0, "is a folder, not a scene file");
    if (!scene_file_exists(path)) throw InputError(path, 0, "no such file");
    if (ext == ".obj") return load_obj_scene(path);
    if (ext == ".xml") return load_xml_scene(path, defines);
    throw InputError(path, 0, "unknown scene format '" + ext + "' (a .xml scene or an .obj mesh)");
}

}  // namespace caustic
