// scene_validate.cpp - checks shared by every loader, and camera framing.
#include <cmath>
#include <sstream>

#include "scene.h"

namespace caustic {

size_t Scene::triangle_count() const {
    size_t n = 0;
    for (const auto& s : shapes) n += s.triangles.size();
    return n;
}

static void shape_bounds(const SceneShape& s, glm::dvec3& lo, glm::dvec3& hi) {
    lo = glm::dvec3(INFINITY);
    hi = glm::dvec3(-INFINITY);
    if (s.kind == SceneShape::Mesh) {
        for (const auto& t : s.triangles)
            for (int k = 0; k < 3; ++k) { lo = glm::min(lo, s.positions[t[k]]); hi = glm::max(hi, s.positions[t[k]]); }
    } else if (s.kind == SceneShape::Sphere) {
        lo = s.centre - glm::dvec3(s.radius);
        hi = s.centre + glm::dvec3(s.radius);
    } else {
        glm::dvec3 e = glm::abs(s.axis_u) + glm::abs(s.axis_v);
        lo = s.centre - e;
        hi = s.centre + e;
    }
}

// The box of the 8 corners of [lo, hi] through m.
static void transform_bounds(const glm::dmat4& m, glm::dvec3& lo, glm::dvec3& hi) {
    glm::dvec3 a(INFINITY), b(-INFINITY);
    for (int k = 0; k < 8; ++k) {
        glm::dvec3 c(k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z);
        glm::dvec3 w = glm::dvec3(m * glm::dvec4(c, 1.0));
        a = glm::min(a, w);
        b = glm::max(b, w);
    }
    lo = a;
    hi = b;
}

void group_bounds(const Scene& scene, int group, glm::dvec3& lo, glm::dvec3& hi) {
    lo = glm::dvec3(INFINITY);
    hi = glm::dvec3(-INFINITY);
    for (int si : scene.groups[group].shapes) {
        glm::dvec3 a, b;
        shape_bounds(scene.shapes[si], a, b);
        lo = glm::min(lo, a);
        hi = glm::max(hi, b);
    }
}

void instance_bounds(const Scene& scene, const SceneInstance& in, glm::dvec3& lo, glm::dvec3& hi) {
    group_bounds(scene, in.group, lo, hi);
    transform_bounds(in.to_world, lo, hi);
}

void Scene::bounds(glm::dvec3& lo, glm::dvec3& hi) const {
    lo = glm::dvec3(INFINITY);
    hi = glm::dvec3(-INFINITY);
    auto grow = [&](glm::dvec3 a, glm::dvec3 b) {
        lo = glm::min(lo, a);
        hi = glm::max(hi, b);
    };
    for (const auto& s : shapes) {
        if (s.group >= 0) continue;
        glm::dvec3 a, b;
        shape_bounds(s, a, b);
        grow(a, b);
    }
    for (const auto& in : instances) {
        glm::dvec3 a, b;
        instance_bounds(*this, in, a, b);
        grow(a, b);
    }
}

void check_float32_extents(Scene& scene, bool warn) {
    // The kernels see positions relative to the camera (build_gpu_scene), in float32: a shape
    // must span at least 64 float steps at its distance from the camera, or its surface cannot
    // be told apart from rounding (e.g. 1e-4 wide at 1e5 away)
    const glm::dvec3 eye = scene.camera.origin;
    struct Extent { std::string type, origin; glm::dvec3 lo, hi; };
    std::vector<Extent> extents;
    for (const auto& s : scene.shapes) {
        if (s.group >= 0) continue;  // seen through its instances
        Extent e{s.type, s.origin, {}, {}};
        shape_bounds(s, e.lo, e.hi);
        extents.push_back(e);
    }
    for (const auto& in : scene.instances) {
        Extent e{"instance", in.origin, {}, {}};
        instance_bounds(scene, in, e.lo, e.hi);
        extents.push_back(e);
    }
    for (const auto& s : extents) {
        glm::dvec3 lo = s.lo, hi = s.hi;
        lo -= eye;
        hi -= eye;
        double extent = glm::length(hi - lo);
        double far = std::max(glm::length(glm::abs(lo)), glm::length(glm::abs(hi)));
        double ulp = far * std::ldexp(1.0, -23);
        if (extent < 64.0 * ulp) {
            std::ostringstream m;
            m << s.type << " shape of size " << extent << " at distance " << far
              << " from the camera cannot be represented in float32 (it must be at least " << 64.0 * ulp
              << " across there: 64 float steps); move the camera nearer or scale the shape up";
            throw InputError(s.origin, 0, m.str());
        }
        if (warn && extent < far * 1e-4 * 2.0) {
            std::ostringstream m;
            m << s.origin << ": warning: " << s.type << " shape of size " << extent << " lies " << far
              << " from the camera: float32 positions there resolve only 1/" << (long long)(extent / ulp)
              << " of it, and light transport loses about 3 float steps / size (2.5% at 1e5 for size 1)";
            scene.warnings.push_back(m.str());
        }
    }
}

void validate_scene(Scene& scene) {
    bool shown = !scene.instances.empty();
    for (const auto& s : scene.shapes) shown |= s.group < 0;
    if (!shown) throw InputError(scene.path, 0, "empty scene: it has no shapes");
    for (auto& s : scene.shapes) {
        if (s.kind == SceneShape::Mesh) {
            // zero-area triangles can never be hit reliably and have no normal: drop them
            std::vector<glm::uvec3> kept;
            kept.reserve(s.triangles.size());
            size_t dropped = 0;
            for (const auto& t : s.triangles) {
                glm::dvec3 a = s.positions[t.x], b = s.positions[t.y], c = s.positions[t.z];
                glm::dvec3 cr = glm::cross(b - a, c - a);
                glm::vec3 fa(a), fb(b), fc(c);  // degenerate once rounded to float, too
                glm::vec3 fcr = glm::cross(fb - fa, fc - fa);
                if (t.x == t.y || t.y == t.z || t.x == t.z || glm::length(cr) == 0.0 || glm::length(fcr) == 0.0f) ++dropped;
                else kept.push_back(t);
            }
            if (dropped) {
                scene.warnings.push_back(s.origin + ": warning: " + std::to_string(dropped) +
                                         " degenerate (zero-area) triangle" + (dropped > 1 ? "s" : "") + " dropped");
            }
            if (kept.empty()) throw InputError(s.origin, 0, "every triangle of the " + s.type + " shape is degenerate (zero area)");
            s.triangles.swap(kept);
        } else if (s.kind == SceneShape::Disk) {
            if (glm::length(glm::cross(s.axis_u, s.axis_v)) == 0.0)
                throw InputError(s.origin, 0, "disk: to_world collapses the disk to zero area");
        }
    }
    check_float32_extents(scene, true);
    // suspicious but legal light values: say so
    auto check_power = [&](const std::string& where, glm::vec3 v, const char* what) {
        float mx = std::max(v.x, std::max(v.y, v.z));
        if (mx == 0.0f) scene.warnings.push_back(where + ": warning: " + what + " is zero: this light adds nothing");
        else if (mx > 1e20f) {
            std::ostringstream m;
            m << where << ": warning: " << what << " of " << mx << " is enormous; float32 sums overflow above 3.4e38";
            scene.warnings.push_back(m.str());
        }
    };
    for (const auto& l : scene.lights) check_power(l.origin, l.intensity, l.type == SceneLight::Directional ? "irradiance" : "intensity");
    // a textured radiance: its texture's brightest value
    auto texture_max = [&](const SceneTexture& t) {
        if (t.type == SceneTexture::Checkerboard) return glm::max(t.color0, t.color1);
        float m = 0.0f;
        if (!t.rgba8.empty()) {
            for (size_t i = 0; i < t.rgba8.size(); ++i)
                if (i % 4 != 3) m = std::max(m, t.rgba8[i] / 255.0f);
        } else {
            for (size_t i = 0; i < t.rgba32f.size(); ++i)
                if (i % 4 != 3) m = std::max(m, t.rgba32f[i]);
        }
        return glm::vec3(m);
    };
    for (const auto& s : scene.shapes)
        if (s.emitter) check_power(s.origin, s.radiance_texture >= 0 ? texture_max(scene.textures[s.radiance_texture]) : s.radiance, "radiance");
    for (const auto& m : scene.materials)
        if ((m.type == SceneMaterial::Dielectric || m.type == SceneMaterial::ThinDielectric) && m.int_ior == m.ext_ior)
            scene.warnings.push_back(scene.path + ": warning: a dielectric with int_ior = ext_ior is invisible (no refraction, no reflection)");
    bool lit = glm::length(scene.env_radiance) > 0.0f || scene.envmap.texture >= 0 || !scene.lights.empty();
    for (const auto& s : scene.shapes) lit |= s.emitter;
    if (!lit) scene.warnings.push_back(scene.path + ": warning: the scene has no light: the image will be black");
}

void frame_camera(Scene& scene) {
    glm::dvec3 lo, hi;
    scene.bounds(lo, hi);
    glm::dvec3 centre = (lo + hi) * 0.5;
    double radius = std::max(glm::length(hi - lo) * 0.5, 1e-6);
    SceneCamera& cam = scene.camera;
    cam.defined = true;
    cam.fov_deg = 40.0;
    cam.fov_axis = "x";
    double tan_x = std::tan(glm::radians(cam.fov_deg) * 0.5);
    double tan_y = tan_x * scene.height / scene.width;
    double half = std::atan(std::min(tan_x, tan_y));
    double dist = radius / std::sin(half);
    cam.origin = centre + glm::dvec3(0, 0, dist);
    cam.forward = {0, 0, -1};
    cam.up = {0, 1, 0};
    cam.left = glm::normalize(glm::cross(cam.up, cam.forward));
    cam.near_clip = std::max(dist - radius, 0.0) * 1e-3;
}

void apply_camera_override(Scene& scene, const std::string& spec) {
    std::string s = spec;
    for (char& c : s) if (c == ';' || c == ',') c = ' ';
    std::istringstream ss(s);
    double v[10];
    int n = 0;
    std::string tok;
    while (ss >> tok && n < 11) {
        char* e = nullptr;
        double x = std::strtod(tok.c_str(), &e);
        if (*e != '\0' || !std::isfinite(x)) throw InputError("--camera", 0, "'" + tok + "' is not a finite number");
        if (n < 10) v[n] = x;
        ++n;
    }
    if (n != 10) throw InputError("--camera", 0, "expected \"ox,oy,oz;tx,ty,tz;ux,uy,uz;fov\" (10 numbers), got " + std::to_string(n));
    glm::dvec3 o(v[0], v[1], v[2]), t(v[3], v[4], v[5]), up(v[6], v[7], v[8]);
    glm::dvec3 dir = t - o;
    if (glm::length(dir) == 0) throw InputError("--camera", 0, "origin and target coincide");
    dir = glm::normalize(dir);
    glm::dvec3 left = glm::cross(up, dir);
    if (glm::length(left) < 1e-12) throw InputError("--camera", 0, "up is parallel to the viewing direction");
    if (!(v[9] > 0 && v[9] < 180)) throw InputError("--camera", 0, "fov must lie in (0, 180) degrees");
    SceneCamera& cam = scene.camera;
    cam.origin = o;
    cam.forward = dir;
    cam.left = glm::normalize(left);
    cam.up = glm::cross(dir, cam.left);
    cam.fov_deg = v[9];
    cam.fov_axis = "x";
    cam.defined = true;
    check_float32_extents(scene, false);  // the same shapes seen from the new camera
}

}  // namespace caustic
