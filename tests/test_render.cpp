// Renders on PoCL with analytic answers: diffuse planes under point, spot, directional and area
// lights; a mirror shows what the direct view shows; glass in a uniform environment passes the
// environment through; same seed, same image; specialised kernels equal all-features kernels.
#include <catch2/catch.hpp>

#include <chrono>
#include <functional>
#include <filesystem>
#include <glm/gtc/matrix_transform.hpp>

#include "render/session.h"
#include "render/stage.h"
#include "scene/gpu_scene.h"
#include "common/prelude_cpp.h"
#include "cl/math.h"
#include "cl/photon/photon_types.h"
#include "cl/photon/photon.h"
#include "test_support.h"
#include "cl/math.h"
#include "cl/photon/photon_types.h"
#include "cl/photon/photon.h"

using namespace caustic;

namespace {

double rel_mse(const Image& a, const Image& b) {
    double s = 0;
    for (size_t i = 0; i < a.rgb.size(); ++i) {
        double d = a.rgb[i] - b.rgb[i];
        s += d * d / ((double)b.rgb[i] * b.rgb[i] + 0.01);
    }
    return s / a.rgb.size();
}

RenderSettings settings(int w, int h, uint32_t spp) {
    return render_settings("whitted").size(w, h).spp(spp);
}

// The point of z = 0 seen through film position (fx, fy), by the camera model of cl/camera.h.
bool film_to_plane(const Scene& s, int w, int h, double fx, double fy, glm::dvec3& x) {
    const SceneCamera& c = s.camera;
    double tx = std::tan(glm::radians(c.fov_deg) * 0.5), ty = tx * h / w;
    glm::dvec3 d = glm::normalize(c.left * ((1 - 2 * fx) * tx) + c.up * ((1 - 2 * fy) * ty) + c.forward);
    if (d.z >= 0) return false;
    double t = -c.origin.z / d.z;
    x = c.origin + d * t;
    return true;
}

// Expected pixel values: the pixel's average of f(x) over an 8x8 grid of film positions; NaN
// where a film position's view of the plane is blocked (blocked(x) is true).
template <class F>
std::vector<double> expected_image(const Scene& s, int w, int h, F f, std::function<bool(glm::dvec3)> blocked = {}) {
    std::vector<double> out((size_t)w * h, 0.0);
    for (int py = 0; py < h; ++py)
        for (int px = 0; px < w; ++px) {
            double sum = 0;
            for (int j = 0; j < 8; ++j)
                for (int i = 0; i < 8; ++i) {
                    glm::dvec3 x;
                    if (film_to_plane(s, w, h, (px + (i + 0.5) / 8) / w, (py + (j + 0.5) / 8) / h, x)) {
                        if (blocked && blocked(x)) sum = NAN;
                        sum += f(x);
                    }
                }
            out[(size_t)py * w + px] = sum / 64;
        }
    return out;
}

Scene plane_scene(double albedo) {
    Scene s = test_scene(64, 64, {0.3, -0.4, 3.0}, {0.0, 0.0, 0.0}, 50);
    int m = add_diffuse(s, glm::vec3((float)albedo));
    add_rectangle(s, glm::scale(glm::dmat4(1.0), glm::dvec3(20.0)), m);
    return s;
}

}  // namespace

TEST_CASE("a diffuse plane under a point light matches the irradiance formula within 1%", "[render]") {
    const double rho = 0.6, I = 5.0, h = 1.5;
    Scene s = plane_scene(rho);
    const SceneLight l = add_point_light(s, {0.2, 0.1, h}, glm::vec3((float)I));
    Image img = render_image(test_device(), s, settings(64, 64, 32));
    auto expect = expected_image(s, 64, 64, [&](glm::dvec3 x) {
        glm::dvec3 d = l.position - x;
        double r = glm::length(d);
        return rho / M_PI * I * (d.z / r) / (r * r);
    });
    double worst = 0;
    for (size_t i = 0; i < expect.size(); ++i)
        for (int c = 0; c < 3; ++c) worst = std::max(worst, std::fabs(img.rgb[3 * i + c] / expect[i] - 1.0));
    INFO("worst pixel's relative error " << worst);
    CHECK(worst < 0.01);
}

TEST_CASE("spot and directional lights follow Mitsuba's definitions", "[render]") {
    const double rho = 0.5;
    Scene s = plane_scene(rho);
    SceneLight spot;
    spot.type = SceneLight::Spot;
    spot.position = {0.0, 0.0, 2.0};
    spot.axis = glm::normalize(glm::dvec3(0.1, 0.0, -1.0));
    spot.intensity = glm::vec3(6.0f);
    spot.cutoff_deg = 25.0f;
    spot.beam_width_deg = 15.0f;
    s.lights.push_back(spot);
    SceneLight sun;
    sun.type = SceneLight::Directional;
    sun.axis = glm::normalize(glm::dvec3(0.3, 0.2, -1.0));
    sun.intensity = glm::vec3(0.5f);
    s.lights.push_back(sun);
    Image img = render_image(test_device(), s, settings(64, 64, 8));
    auto expect = expected_image(s, 64, 64, [&](glm::dvec3 x) {
        glm::dvec3 d = spot.position - x;
        double r = glm::length(d);
        glm::dvec3 wi = d / r;
        double theta = std::acos(glm::dot(-wi, spot.axis));
        double cut = glm::radians(25.0), beam = glm::radians(15.0);
        double fall = theta <= beam ? 1.0 : (theta >= cut ? 0.0 : (cut - theta) / (cut - beam));
        double E = 6.0 * fall * wi.z / (r * r) + 0.5 * -sun.axis.z;
        return rho / M_PI * E;
    });
    // the beam's edge is a kink: compare where the falloff is smooth across the pixel, and the mean
    double worst = 0, se = 0, sx = 0;
    int compared = 0;
    for (size_t i = 0; i < expect.size(); ++i) {
        se += expect[i];
        sx += img.rgb[3 * i + 1];
        double e = std::fabs(img.rgb[3 * i + 1] / expect[i] - 1.0);
        if (e < 0.05) ++compared;
        worst = std::max(worst, e);
    }
    CHECK(sx / se == Approx(1.0).epsilon(0.003));
    CHECK(compared > (int)expect.size() * 9 / 10);
}

// A plane of albedo rho under a 0.8 x 0.6 rectangle of radiance Le at height 1, facing down
// (its back is black), and the expected image by Lambert's polygon formula (NaN where the light
// hides the plane from the camera).
struct AreaLitPlane {
    Scene scene;
    std::vector<double> expect;
};
AreaLitPlane area_lit_plane(double rho, glm::vec3 Le, int w, int h) {
    AreaLitPlane r;
    Scene& s = r.scene;
    s = plane_scene(rho);
    int lm = add_diffuse(s, glm::vec3(0.0f));
    glm::dmat4 m = glm::translate(glm::dmat4(1.0), glm::dvec3(0.1, -0.1, 1.0)) *
                   glm::rotate(glm::dmat4(1.0), M_PI, glm::dvec3(1, 0, 0)) * glm::scale(glm::dmat4(1.0), glm::dvec3(0.4, 0.3, 1.0));
    add_rectangle(s, m, lm);
    last_shape(s).emitter = true;
    last_shape(s).radiance = Le;
    std::vector<glm::dvec3> corners;
    for (auto v : {glm::dvec3(-1, -1, 0), glm::dvec3(1, -1, 0), glm::dvec3(1, 1, 0), glm::dvec3(-1, 1, 0)})
        corners.push_back(glm::dvec3(m * glm::dvec4(v, 1)));
    r.expect = expected_image(s, w, h, [&](glm::dvec3 x) {
        // Lambert: E = L/2 sum_i angle(r_i, r_i+1) * (normalize(r_i x r_i+1) . n)
        double E = 0;
        for (int i = 0; i < 4; ++i) {
            glm::dvec3 a = glm::normalize(corners[i] - x), b = glm::normalize(corners[(i + 1) % 4] - x);
            glm::dvec3 c = glm::cross(a, b);
            E += std::acos(glm::clamp(glm::dot(a, b), -1.0, 1.0)) * glm::normalize(c).z;
        }
        return rho / M_PI * Le.x * 0.5 * std::fabs(E);
    }, [&](glm::dvec3 x) {
        // the light's (black) back hides part of the plane from the camera
        glm::dvec3 o = s.camera.origin, d = x - o;
        double t = (1.0 - o.z) / d.z;
        glm::dvec3 q = o + d * t;
        return t > 0 && t < 1 && std::fabs(q.x - 0.1) <= 0.4 && std::fabs(q.y + 0.1) <= 0.3;
    });
    return r;
}

TEST_CASE("a plane under a rectangular area light matches the polygon irradiance formula", "[render]") {
    const double rho = 0.7;
    const glm::vec3 Le(3.0f);
    AreaLitPlane p = area_lit_plane(rho, Le, 64, 64);
    Scene& s = p.scene;
    auto& expect = p.expect;
    uint32_t spp = 64;
    Image img = render_image(test_device(), s, settings(64, 64, spp));
    double se = 0, sx = 0;
    int used = 0;
    for (size_t i = 0; i < expect.size(); ++i)
        if (std::isfinite(expect[i])) { se += expect[i]; sx += img.rgb[3 * i]; ++used; }
    CHECK(used > 3000);
    // 64x64 pixels x 64 samples: the image mean is known to about 0.2% (one sample per light
    // visit); 1% is five standard errors
    CHECK(sx / se == Approx(1.0).epsilon(0.01));
}

TEST_CASE("a mirror shows exactly what the direct view shows", "[render]") {
    // Camera A looks straight down at the mirror z = 0; beside and below it, outside its view, two
    // objects lit from below. Camera B is A reflected through the plane (a mirrored frame), with
    // the mirror removed: it sees the objects directly, and its image must equal A's.
    auto objects = [](Scene& s) {
        int red = add_diffuse(s, glm::vec3(0.8f, 0.2f, 0.1f)), blue = add_diffuse(s, glm::vec3(0.1f, 0.3f, 0.9f));
        add_sphere(s, {1.2, 0.4, 3.0}, 0.6, red);
        add_cube(s, glm::translate(glm::dmat4(1.0), glm::dvec3(-1.3, -0.6, 3.0)) * glm::rotate(glm::dmat4(1.0), 0.6, glm::dvec3(0, 0, 1)) *
                        glm::scale(glm::dmat4(1.0), glm::dvec3(0.4)), blue);
        add_point_light(s, {0.0, 0.0, 1.5}, glm::vec3(8.0f));
    };
    Scene a = test_scene(64, 64, {0.0, 0.0, 4.0}, {0.0, 0.0, 0.0}, 40);
    objects(a);
    SceneMaterial mirror;
    mirror.type = SceneMaterial::Conductor;
    int mm = add_material(a, mirror);
    add_rectangle(a, glm::scale(glm::dmat4(1.0), glm::dvec3(10.0)), mm);
    Scene b = a;
    b.shapes.pop_back();
    auto reflect = [](glm::dvec3 v) { return glm::dvec3(v.x, v.y, -v.z); };
    b.camera.origin = reflect(a.camera.origin);
    b.camera.up = reflect(a.camera.up);
    b.camera.left = reflect(a.camera.left);
    b.camera.forward = reflect(a.camera.forward);
    Image ia = render_image(test_device(), a, settings(64, 64, 16));
    Image ib = render_image(test_device(), b, settings(64, 64, 16));
    glm::dvec3 ma = image_mean(ia), mb = image_mean(ib);
    CHECK(ma.x > 0.002);
    CHECK(ma.z > 0.002);
    for (int c = 0; c < 3; ++c) CHECK(ma[c] == Approx(mb[c]).epsilon(0.01));
    CHECK(rel_mse(ia, ib) < 1e-3);
}

TEST_CASE("glass in a uniform environment passes the environment through", "[render]") {
    for (int type = 0; type < 2; ++type) {
        Scene s = test_scene(64, 64, {0.0, 0.0, 3.0}, {0.0, 0.0, 0.0}, 40);
        SceneMaterial glass;
        glass.type = type == 0 ? SceneMaterial::Dielectric : SceneMaterial::ThinDielectric;
        glass.int_ior = 1.5f;
        glass.ext_ior = 1.0f;
        int g = add_material(s, glass);
        add_sphere(s, {0, 0, 0}, 0.8, g);
        s.env_radiance = glm::vec3(1.0f);
        RenderSettings rs = settings(64, 64, 4);
        rs.max_depth = 24;
        Image img = render_image(test_device(), s, rs);
        glm::dvec3 m = image_mean(img);
        INFO((type == 0 ? "dielectric" : "thindielectric"));
        CHECK(m.x == Approx(1.0).epsilon(0.005));
        int off = 0;
        for (float v : img.rgb) off += std::fabs(v - 1.0f) > 0.01f;
        CHECK(off < (int)img.rgb.size() / 100);
    }
}

TEST_CASE("same seed, same image; another seed, another image", "[render]") {
    Scene s = load_scene(test_source_dir() + "/scenes/cornell-spheres.xml");
    RenderSettings rs = settings(32, 32, 4);
    Image a = render_image(test_device(), s, rs);
    Image b = render_image(test_device(), s, rs);
    CHECK(a.rgb == b.rgb);
    rs.seed = 1;
    Image c = render_image(test_device(), s, rs);
    CHECK(a.rgb != c.rgb);
    // another estimate of the same image: equal means (1024 pixels x 4 samples: a few % noise)
    CHECK(image_mean(a).x == Approx(image_mean(c).x).epsilon(0.05));
}

TEST_CASE("specialised kernels render what the all-features build renders", "[render]") {
    Scene s = load_scene(test_source_dir() + "/scenes/cornell-spheres.xml");
    RenderSettings rs = settings(64, 64, 16);
    Image spec = render_image(test_device(), s, rs);
    rs.specialise = false;
    Image all = render_image(test_device(), s, rs);
    glm::dvec3 ms = image_mean(spec), ma = image_mean(all);
    for (int c = 0; c < 3; ++c) CHECK(std::fabs(ms[c] - ma[c]) / ma[c] < 1e-3);
    CHECK(rel_mse(spec, all) < 1e-3);
}

TEST_CASE("no NaN and no negative pixel in the shipped scenes", "[render]") {
    for (const char* name : {"cornell-box.xml", "glass-bunny.xml"}) {
        Scene s = load_scene(test_source_dir() + "/scenes/" + name);
        uint64_t discarded = 0;
        Image img = render_image(test_device(), s, settings(32, 24, 2), &discarded);
        int bad = 0;
        for (float v : img.rgb) bad += !(std::isfinite(v) && v >= 0.0f);
        INFO(name);
        CHECK(bad == 0);
        CHECK(discarded == 0);
        CHECK(image_mean(img).x > 0.01);
    }
}

TEST_CASE("host and device agree on the layout of shared structs", "[kernels]") {
    Device& dev = test_device();
    auto out = dev.alloc(16 * sizeof(uint32_t));
    auto k = test_program(FEATURE_ALL, kProbeProgram).kernel("layout_probe");
    k->set_buffer(0, *out);
    k->launch(1);
    uint32_t sizes[16];
    dev.download(*out, sizes, sizeof sizes);
    CHECK(sizes[0] == sizeof(BvhNode));
    CHECK(sizes[1] == sizeof(Prim));
    CHECK(sizes[2] == sizeof(PrimNormals));
    CHECK(sizes[3] == sizeof(Shape));
    CHECK(sizes[4] == sizeof(Material));
    CHECK(sizes[5] == sizeof(Light));
    CHECK(sizes[6] == sizeof(SceneInfo));
    CHECK(sizes[7] == sizeof(Hit));
    CHECK(sizes[8] == sizeof(RayRecord));
    CHECK(sizes[9] == sizeof(Photon));
    CHECK(sizes[10] == sizeof(PhotonEmitter));
    CHECK(sizes[11] == sizeof(PhotonTraceParams));
    CHECK(sizes[12] == sizeof(PhotonMapInfo));
    CHECK(sizes[13] == sizeof(PrimUVs));
    CHECK(sizes[14] == sizeof(Texture));
    CHECK(sizes[15] == offsetof(Material, reflectance_texture));
}

TEST_CASE("compiled kernels are cached on disk and reused", "[kernels]") {
    std::string dir = test_temp_dir() + "/kcache";
    std::filesystem::remove_all(dir);  // counted below: nothing of an earlier run
    BuildOptions o;
    o.cache_dir = dir;
    o.defines = feature_defines(FEATURE_AREA_LIGHT);
    auto p1 = test_device().build(o);
    size_t files = 0;
    for (auto& e : std::filesystem::directory_iterator(dir)) files += e.path().extension() == ".bin";
    CHECK(files == 1);
    auto t0 = std::chrono::steady_clock::now();
    auto p2 = test_device().build(o);
    double second = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    CHECK(p2->kernel("render_camera") != nullptr);
    files = 0;
    for (auto& e : std::filesystem::directory_iterator(dir)) files += e.path().extension() == ".bin";
    CHECK(files == 1);
    WARN("second build (from the cache) took " << second << " s");
    // another option set is another entry
    o.defines = feature_defines(FEATURE_DELTA_LIGHT);
    test_device().build(o);
    files = 0;
    for (auto& e : std::filesystem::directory_iterator(dir)) files += e.path().extension() == ".bin";
    CHECK(files == 2);
}

TEST_CASE("a thin lens focused on a plane sees it as the pinhole does", "[render]") {
    // every lens sample of a pixel meets the focus plane at the same point, so a plane at the
    // focus distance, facing the camera, renders as through a pinhole
    Scene s = test_scene(48, 48, {0.0, 0.0, 2.0}, {0.0, 0.0, 0.0}, 50);
    int m = add_diffuse(s, glm::vec3(0.7f));
    add_rectangle(s, glm::scale(glm::dmat4(1.0), glm::dvec3(5.0)), m);
    add_point_light(s, {0.3, 0.2, 1.0}, glm::vec3(2.0f));
    Image pin = render_image(test_device(), s, settings(48, 48, 16));
    s.camera.thin_lens = true;
    s.camera.aperture_radius = 0.2;
    s.camera.focus_distance = 2.0;
    REQUIRE((analyse_features(s) & FEATURE_THINLENS));
    Image lens = render_image(test_device(), s, settings(48, 48, 16));
    CHECK(rel_mse(lens, pin) < 1e-4);
    // focused elsewhere, the lens blurs: the same plane is no longer the pinhole's image
    s.camera.focus_distance = 0.7;
    Image blurred = render_image(test_device(), s, settings(48, 48, 16));
    CHECK(rel_mse(blurred, pin) > 1e-3);
}

TEST_CASE("pm on a plane under an area light: the central half's mean within 2% of E rho / pi", "[photon][render]") {
    AreaLitPlane p = area_lit_plane(0.7, glm::vec3(3.0f), 64, 64);
    RenderSettings rs = settings(64, 64, 4);
    rs.set_algorithm("pm");
    rs.photons = 1000000;
    rs.params["max_radius"] = "0.2";
    Image img = render_image(test_device(), p.scene, rs);
    double se = 0, sx = 0;
    int used = 0;
    for (int y = 16; y < 48; ++y)
        for (int x = 16; x < 48; ++x) {
            size_t i = (size_t)y * 64 + x;
            if (!std::isfinite(p.expect[i])) continue;
            se += p.expect[i];
            sx += img.rgb[3 * i];
            ++used;
        }
    CHECK(used > 400);
    INFO("pm / analytic over the central half: " << sx / se);
    CHECK(sx / se == Approx(1.0).epsilon(0.02));
}

TEST_CASE("the sensor's far clip plane hides what lies beyond it, as in Mitsuba", "[render]") {
    Scene s = plane_scene(0.5);
    add_point_light(s, {0.0, 0.0, 2.0}, glm::vec3(4.0f));
    s.camera.far_clip = 10.0;  // the plane is about 3 away
    Image seen = render_image(test_device(), s, settings(16, 16, 1));
    s.camera.far_clip = 2.0;
    Image hidden = render_image(test_device(), s, settings(16, 16, 1));
    double a = 0, b = 0;
    for (size_t i = 0; i < seen.rgb.size(); ++i) { a += seen.rgb[i]; b += hidden.rgb[i]; }
    CHECK(a > 0.01 * seen.rgb.size());
    CHECK(b == 0.0);
    // an XML sensor without far_clip gets Mitsuba's 10^4
    Scene x = load_scene(test_source_dir() + "/scenes/glass-bunny.xml");
    CHECK(x.camera.far_clip == 1e4);
}

TEST_CASE("--time: adaptive launches grow under their target, and none is planned past the deadline", "[render]") {
    Scene s = plane_scene(0.5);
    add_point_light(s, {0.0, 0.0, 2.0}, glm::vec3(4.0f));
    RenderSettings rs = settings(16, 16, 1000);
    rs.adaptive_launches = true;
    rs.launch_target_ms = 1e6;  // every launch is far under the target: the next one doubles
    {
        RenderSession session(test_device(), s, rs, "");
        session.prepare();
        std::vector<uint64_t> spp;
        for (int i = 0; i < 4; ++i) { session.integrator().iterate(); spp.push_back(session.integrator().progress().spp); }
        CHECK(spp == std::vector<uint64_t>{1, 3, 7, 15});
    }
    {
        // a deadline already passed: the launches that follow are one sample each, whatever the
        // schedule says
        RenderSession session(test_device(), s, rs, "");
        session.prepare();
        session.integrator().iterate();  // measures the cost of a sample
        session.set_deadline(std::chrono::steady_clock::now());
        for (int i = 0; i < 3; ++i) session.integrator().iterate();
        CHECK(session.integrator().progress().spp == 4);
    }
}

TEST_CASE("prepare() launches every kernel a render then uses", "[render]") {
    // in each of PoCL's grid classes it will use (stage.h): 20,000 photons make a photon map of
    // a large grid's capacity, ppm's 70,000 photon paths a pass several chunked launches
    // (chunked_launch.h, each at most kCpuMaxItemsPerLaunch), and at 512^2 sppm's grid over the
    // hit points, fitted after the first pass, has a large scan
    Scene s = load_scene(test_source_dir() + "/scenes/cornell-spheres.xml");
    struct Case { const char* algo; const char* structure; uint32_t photons; uint32_t passes; int size; };
    for (Case c : {Case{"whitted", "", 0, 0, 16}, Case{"path", "", 0, 0, 16}, Case{"pm", "grid", 5000, 0, 16},
                   Case{"pm", "grid", 20000, 0, 16}, Case{"pm", "kdtree", 5000, 0, 16}, Case{"pm_direct", "hashgrid", 5000, 0, 16},
                   Case{"pm_accurate", "grid", 5000, 0, 16}, Case{"ppm", "grid", 70000, 2, 16}, Case{"sppm", "hashgrid", 5000, 2, 16},
                   Case{"sppm", "grid", 1000, 1, 512}, Case{"pppm", "grid", 5000, 2, 16}, Case{"ptracer", "", 0, 0, 16}}) {
        RenderSettings rs = settings(c.size, c.size, 2);
        rs.set_algorithm(c.algo);
        if (c.photons) rs.photons = c.photons;
        if (c.passes) rs.passes = c.passes;
        if (*c.structure) rs.params["structure"] = c.structure;
        if (rs.algo().name == "pm_accurate") rs.params["final_gather_rays"] = "4";
        RenderSession session(test_device(), s, rs, "");
        session.prepare();
        size_t before = kernel_classes_launched();
        while (session.integrator().iterate()) {}
        session.integrator().image();
        INFO(c.algo << " " << c.structure << " " << c.photons << " photons at " << c.size << "^2");
        CHECK(kernel_classes_launched() == before);  // nothing launched for the first time after prepare()
    }
}
