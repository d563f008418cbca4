// The numerical stress suite (ctest label stress): transformed scenes render the same image,
// degenerate and hostile values give finite images without crashing, and say so.
#include <catch2/catch.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include "render/session.h"
#include "test_support.h"

using namespace caustic;

namespace {

RenderSettings rs(const std::string& algo, int w, int h, uint32_t spp) {
    return render_settings(algo).size(w, h).spp(spp);
}

int non_finite(const Image& im) {
    int n = 0;
    for (float v : im.rgb) n += !std::isfinite(v) || v < 0.0f;
    return n;
}

// Renders with whitted and path: no NaN, Inf or negative pixel either way. Returns the images.
std::vector<Image> render_both(const Scene& s, uint32_t spp, std::vector<uint64_t>* discarded = nullptr) {
    std::vector<Image> out;
    for (const char* algo : {"whitted", "path"}) {
        uint64_t d = 0;
        out.push_back(render_image(test_device(), s, rs(algo, 32, 32, spp), &d));
        INFO(algo);
        CHECK(non_finite(out.back()) == 0);
        if (discarded) discarded->push_back(d);
    }
    return out;
}

bool warned(const Scene& s, const std::string& what) {
    for (const auto& w : s.warnings) if (w.find(what) != std::string::npos) return true;
    return false;
}

}  // namespace

TEST_CASE("cornell-box moved to (1e5, -1e5, 1e5), camera included, renders the image it renders at the origin", "[stress]") {
    // positions reach the kernels relative to the camera, subtracted in double: the moved box's
    // float32 geometry is the near one's to within double rounding, so the same seed gives the
    // same samples (before, in world space, float steps of 1/128 of the box made it visibly off)
    Scene a = load_scene(test_source_dir() + "/scenes/cornell-box.xml");
    Scene b = a;
    const glm::dvec3 t(1e5, -1e5, 1e5);
    for (auto& s : b.shapes) {
        for (auto& p : s.positions) p += t;
        s.centre += t;
    }
    for (auto& l : b.lights) l.position += t;
    b.camera.origin += t;
    validate_scene(b);
    for (const char* algo : {"path", "pm"}) {
        RenderSettings r = rs(algo, 32, 32, 16);
        r.photons = 50000;
        Image ia = render_image(test_device(), a, r);
        Image ib = render_image(test_device(), b, r);
        double diff = 0;
        for (size_t i = 0; i < ia.rgb.size(); ++i) diff = std::max(diff, (double)std::fabs(ia.rgb[i] - ib.rgb[i]));
        INFO(algo << ": mean " << mean_value(ia) << " vs " << mean_value(ib) << ", largest pixel difference " << diff);
        CHECK(non_finite(ib) == 0);
        CHECK(mean_value(ib) == Approx(mean_value(ia)).epsilon(0.002));
        CHECK(diff < 0.05 * std::max(1e-3, mean_value(ia)));
    }
}

TEST_CASE("cornell-spheres scaled by 1e3 and moved to (1e5, -1e5, 1e5), camera included, renders the same image", "[stress]") {
    Scene a = load_scene(test_source_dir() + "/scenes/cornell-spheres.xml");
    Scene b = a;
    glm::dmat4 m = glm::translate(glm::dmat4(1.0), glm::dvec3(1e5, -1e5, 1e5)) * glm::scale(glm::dmat4(1.0), glm::dvec3(1e3));
    for (auto& s : b.shapes) {
        for (auto& p : s.positions) p = glm::dvec3(m * glm::dvec4(p, 1.0));
        s.centre = glm::dvec3(m * glm::dvec4(s.centre, 1.0));
        s.radius *= 1e3;
        s.axis_u *= 1e3;
        s.axis_v *= 1e3;
    }
    b.camera.origin = glm::dvec3(m * glm::dvec4(b.camera.origin, 1.0));
    b.camera.near_clip *= 1e3;
    b.camera.far_clip *= 1e3;
    validate_scene(b);
    for (const char* algo : {"whitted", "path"}) {
        Image ia = render_image(test_device(), a, rs(algo, 32, 32, 64));
        Image ib = render_image(test_device(), b, rs(algo, 32, 32, 64));
        INFO(algo << ": mean " << mean_value(ia) << " vs " << mean_value(ib));
        CHECK(non_finite(ib) == 0);
        // both are 65536-sample estimates of the same image: the means agree within noise
        CHECK(mean_value(ib) == Approx(mean_value(ia)).epsilon(0.02));
    }
}

TEST_CASE("degenerate geometry: zero-area and sliver triangles, coincident faces, a sphere of radius 1e-5", "[stress]") {
    Scene s = test_scene(32, 32, {0, 0, 3}, {0, 0, 0}, 40);
    int m = add_diffuse(s, glm::vec3(0.7f));
    SceneShape mesh;
    mesh.type = "obj";
    mesh.origin = "stress mesh";
    mesh.material = m;
    mesh.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}, {0, 0, 0}, {1e-7, 0, 0}, {2e-7, 0, 0}, {0.5, 0.5, 1e-9}};
    mesh.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 2, 1}, {4, 5, 6}, {4, 4, 5}, {0, 2, 7}};  // coincident, zero-area, sliver
    s.shapes.push_back(mesh);
    // 3 from the camera (positions reach the kernels relative to it) float32 holds a sphere of
    // radius 1e-5, 8 float steps across (64 needed); one of radius 1e-6 is refused
    add_sphere(s, {0.0, 0.0, 2e-5}, 1e-5, m);
    add_point_light(s, {0.2, 0.1, 2.0}, glm::vec3(3.0f));
    Scene tiny = s;
    tiny.shapes.back().radius = 1e-6;
    CHECK_THROWS_WITH(validate_scene(tiny), Catch::Contains("from the camera cannot be represented in float32"));
    validate_scene(s);
    CHECK(warned(s, "degenerate"));
    std::vector<uint64_t> discarded;
    for (const Image& im : render_both(s, 8, &discarded)) CHECK(mean_value(im) > 0.01);
    for (uint64_t d : discarded) CHECK(d == 0);
}

TEST_CASE("grazing rays, ior 1, albedo 1, a light of power 1e30 and one of power 0", "[stress]") {
    Scene s = test_scene(32, 32, {0, -3, 0.02}, {0, 0, 0}, 60);  // the camera looks along the plane
    int white = add_diffuse(s, glm::vec3(1.0f));
    add_rectangle(s, glm::scale(glm::dmat4(1.0), glm::dvec3(5.0)), white);
    SceneMaterial clear;
    clear.type = SceneMaterial::Dielectric;
    clear.int_ior = 1.0f;
    clear.ext_ior = 1.0f;
    add_sphere(s, {0, 0, 0.4}, 0.3, add_material(s, clear));
    add_point_light(s, {0.5, 0.0, 1.0}, glm::vec3(1e30f));
    add_point_light(s, {-0.5, 0.0, 1.0}, glm::vec3(0.0f));
    validate_scene(s);
    CHECK(warned(s, "1e+30"));
    CHECK(warned(s, "zero"));
    render_both(s, 4);  // 1e30 may overflow float32 sums: such samples are discarded, never a NaN pixel
}
