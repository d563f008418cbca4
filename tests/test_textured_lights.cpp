// Area lights whose radiance is a texture (Mitsuba 3's area emitter with a texture as its
// radiance): the sample-space map inverted for every primitive kind; light sampling's stated pdf
// is the pdf a ray that hits the point finds, and its radiance the one the ray sees; its points
// follow the texture; a plane under a textured light matches the brute-force integral of the
// texture; a one-colour texture renders as the constant; every algorithm sees the texture as the
// path tracer does; bad ones are refused with the file, the line and the problem.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "common/prelude_cpp.h"
#include "cl/lights.h"
#include "common/input_error.h"
#include "render/algorithms.h"
#include "render/device_scene.h"
#include "render/session.h"
#include "scene/gpu_scene.h"
#include "test_support.h"

using namespace caustic;

namespace {

std::string texture_file(const std::string& name) { return test_source_dir() + "/scenes/textures/" + name; }

std::string bitmap_radiance(const std::string& file) {
    return "<texture type=\"bitmap\" name=\"radiance\"><string name=\"filename\" value=\"" + texture_file(file) + "\"/></texture>";
}
std::string checker_texture(const std::string& name, double c0, double c1, double repeats) {
    return "<texture type=\"checkerboard\" name=\"" + name + "\"><rgb name=\"color0\" value=\"" + std::to_string(c0) +
           "\"/><rgb name=\"color1\" value=\"" + std::to_string(c1) + "\"/><transform name=\"to_uv\"><scale value=\"" +
           std::to_string(repeats) + "\"/></transform></texture>";
}
std::string checker_radiance(double c0, double c1, double repeats) { return checker_texture("radiance", c0, c1, repeats); }
// A shape of `type` under `transform` that emits `radiance` (an <rgb> or a texture).
std::string emitter(const std::string& type, const std::string& transform, const std::string& radiance) {
    return "  <shape type=\"" + type + "\"><transform name=\"to_world\">" + transform +
           "</transform><bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0\"/></bsdf><emitter type=\"area\">" + radiance +
           "</emitter></shape>\n";
}
const char* kFloor = "  <shape type=\"rectangle\"><bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0.8\"/></bsdf></shape>\n";
// a unit square facing down at z = 1 beside the top-down view (x in [0.7, 1.7]: out of the
// camera's view, which spans |x| < 2/3 there), lighting the floor's right side
const char* kBesideView = "<scale value=\"0.5\"/><rotate x=\"1\" angle=\"180\"/><translate x=\"1.2\" y=\"0\" z=\"1\"/>";

// The point at sample-space (u1, u2) of area light li of g, its normal and its radiance (the
// texture looked up there), as the kernels map and look them up.
struct LightPoint { glm::dvec3 p, n; double area; float3 radiance; };
LightPoint light_point(const GpuScene& g, int li, float u1, float u2) {
    const Light& l = g.lights[li];
    const Prim& pr = g.prims[l.prim];
    const Shape& sh = g.shapes[cs_as_int(pr.a.w)];
    float3 p, err, n;
    float area, hu, hv, u, v;
    sample_prim_area(pr, sh.flags, u1, u2, &p, &err, &n, &area, &hu, &hv);
    hit_uv(g.prims.data(), g.shapes.data(), g.uvs.data(), l.prim, p, hu, hv, &u, &v);
    float3 L = sh.radiance_texture >= 0 ? texture_eval(&g.textures[sh.radiance_texture], g.texels.data(), u, v) : f3(sh.radiance);
    return {glm::dvec3(p.x, p.y, p.z), glm::dvec3(n.x, n.y, n.z), area, L};
}

// The irradiance at floor point x (normal +z) from every area light of g, by brute force: k x k
// points uniform by area on each light's primitive, the radiance looked up at each.
double brute_force_irradiance(const GpuScene& g, glm::dvec3 x, int k) {
    double E = 0;
    for (int li = 0; li < g.info.num_area_lights; ++li)
        for (int j = 0; j < k; ++j)
            for (int i = 0; i < k; ++i) {
                LightPoint q = light_point(g, li, (i + 0.5f) / k, (j + 0.5f) / k);
                glm::dvec3 d = q.p - x;
                double r2 = glm::dot(d, d), r = std::sqrt(r2);
                double cos_x = d.z / r, cos_l = -glm::dot(q.n, d) / r;
                if (cos_x > 0 && cos_l > 0) E += q.radiance.x * cos_x * cos_l / r2 * q.area / (k * k);
            }
    return E;
}

Image render(const std::string& path, const std::string& algo, int n, uint32_t spp, uint64_t photons = 60000) {
    return render_image(test_device(), load_scene(path),
                        render_settings(algo).size(n).spp(spp).passes(spp).photons(photons).max_depth(2));
}

}  // namespace

TEST_CASE("a primitive's sample space: prim_sample_coords inverts sample_prim_area for triangles, spheres and disks", "[unit]") {
    Prim tri{float4{0.2f, -0.1f, 0.3f, 0.0f}, float4{1.1f, 0.2f, 0.0f, cs_as_float((int32_t)PRIM_TRIANGLE)},
             float4{-0.3f, 0.9f, 0.4f, 0.0f}};
    Prim sphere{float4{0.5f, -0.2f, 0.1f, 0.0f}, float4{0.7f, 0.0f, 0.0f, cs_as_float((int32_t)PRIM_SPHERE)}, float4{}};
    Prim disk{float4{0.1f, 0.2f, 0.3f, 0.0f}, float4{0.6f, 0.0f, 0.2f, cs_as_float((int32_t)PRIM_DISK)},
              float4{0.0f, 0.5f, 0.0f, 0.0f}};
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> U(0.0f, 1.0f);
    for (const Prim& pr : {tri, sphere, disk}) {
        int worst = 0;
        double worst_error = 0;
        for (int i = 0; i < 20000; ++i) {
            float u1 = U(rng), u2 = U(rng);
            float3 p, err, n;
            float area, hu, hv, v1, v2;
            sample_prim_area(pr, 0, u1, u2, &p, &err, &n, &area, &hu, &hv);
            prim_sample_coords(pr, p, hu, hv, &v1, &v2);
            // u2 is an angle on the sphere and the disk: 0 and 1 are one point
            double e1 = std::fabs(v1 - u1), e2 = std::fabs(v2 - u2);
            e2 = std::min(e2, 1.0 - e2);
            // where the map squeezes a whole row into a point (a triangle's vertex v1, a sphere's
            // poles, a disk's centre) u2 is not defined
            bool degenerate = cs_as_int(pr.b.w) == PRIM_TRIANGLE ? u1 < 1e-4 : cs_as_int(pr.b.w) == PRIM_SPHERE ? (u1 < 1e-4 || u1 > 1 - 1e-4)
                                                                                                                : std::fabs(u1 - 0.5) + std::fabs(u2 - 0.5) < 1e-3;
            if (degenerate) continue;
            if (std::max(e1, e2) > worst_error) worst_error = std::max(e1, e2);
            worst += std::max(e1, e2) > 2e-5;
        }
        INFO("primitive kind " << cs_as_int(pr.b.w) << ": worst error " << worst_error);
        CHECK(worst == 0);
    }
}

TEST_CASE("textured light sampling: the pdf it states is the pdf a ray to the point finds, its radiance the one the ray sees", "[unit]") {
    // three textured lights above the origin, none in front of another from there
    std::string body = emitter("rectangle", "<scale x=\"0.5\" y=\"0.4\"/><rotate x=\"1\" angle=\"180\"/><translate z=\"1\"/>",
                               bitmap_radiance("glow-f.exr")) +
                       emitter("sphere", "<rotate x=\"1\" angle=\"50\"/><scale value=\"0.2\"/><translate x=\"1.2\" z=\"0.5\"/>",
                               checker_radiance(1.0, 0.05, 3.0)) +
                       emitter("disk", "<scale value=\"0.3\"/><rotate x=\"1\" angle=\"180\"/><translate x=\"-1.2\" z=\"0.8\"/>",
                               bitmap_radiance("letter-f.png"));
    Scene s = load_scene(write_top_down_scene("tl-probe.xml", body, 8));
    GpuScene g = build_gpu_scene(s, 8, 8, 8, glm::dvec3(0.0));
    REQUIRE(g.info.num_area_lights > 3);
    int grids = 0;
    for (int i = 0; i < g.info.num_area_lights; ++i) grids += g.lights[i].grid_offset >= 0;
    CHECK(grids == g.info.num_area_lights);  // every one covers more than a texel
    const uint32_t n = 100000;
    auto r = sampling_probe(g, 3u, n, glm::vec3(0.0f), 0u);
    int traced = 0, pdf_mismatch = 0, radiance_mismatch = 0;
    for (const auto& v : r) {
        if (!(v.x > 0.0f)) continue;
        ++traced;
        pdf_mismatch += std::fabs(v.y / v.x - 1.0) > 1e-3;
        radiance_mismatch += std::fabs(v.z - v.w) > 1e-3 * std::max(v.w, 0.01f);
    }
    INFO(traced << " samples reached their light; pdf differs at " << pdf_mismatch << ", radiance at " << radiance_mismatch);
    CHECK(traced > (int)n * 3 / 4);  // the sphere's far side is drawn too, and refused
    // a point on a grid cell's edge may be given to its neighbour by rounding
    CHECK(pdf_mismatch <= traced / 10000);
    CHECK(radiance_mismatch <= traced / 10000);
}

TEST_CASE("textured light sampling follows the texture: radiance / pdf barely spreads where uniform draws spread widely", "[unit]") {
    // glow-f.exr's F is fifty times brighter than its ground. radiance / (pdf per unit area) of
    // a sample estimates the light's integrated radiance: a sampler that followed the texture
    // exactly would make it constant; drawn uniformly it spreads by more than its mean
    std::string body = emitter("rectangle", "<scale x=\"0.5\" y=\"0.4\"/><rotate x=\"1\" angle=\"180\"/><translate z=\"1\"/>",
                               bitmap_radiance("glow-f.exr"));
    Scene s = load_scene(write_top_down_scene("tl-follow.xml", body, 8));
    GpuScene g = build_gpu_scene(s, 8, 8, 8, glm::dvec3(0.0));
    const uint32_t n = 50000;
    auto r = sampling_probe(g, 3u, n, glm::vec3(0.1f, -0.1f, -3.0f), 0u);
    double sum = 0, sum2 = 0, uniform_sum = 0, uniform_sum2 = 0;
    int count = 0;
    for (const auto& v : r) {
        REQUIRE(v.x > 0.0f);
        double w = v.w / v.x;  // radiance / pdf: the light sample's estimate
        sum += w;
        sum2 += w * w;
        ++count;
    }
    // the texture's own spread over the light's area: what uniform sampling would see
    for (int li = 0; li < g.info.num_area_lights; ++li)
        for (int j = 0; j < 64; ++j)
            for (int i = 0; i < 64; ++i) {
                double L = texture_luminance(light_point(g, li, (i + 0.5f) / 64, (j + 0.5f) / 64).radiance);
                uniform_sum += L;
                uniform_sum2 += L * L;
            }
    double mean = sum / count, cv = std::sqrt(std::max(0.0, sum2 / count - mean * mean)) / mean;
    double um = uniform_sum / (2 * 64 * 64), ucv = std::sqrt(uniform_sum2 / (2 * 64 * 64) - um * um) / um;
    INFO("coefficient of variation: " << cv << " drawn by the texture, " << ucv << " uniformly");
    CHECK(ucv > 1.0);
    CHECK(cv < 0.1);
}

TEST_CASE("a plane under a textured area light matches the brute-force integral of its texture", "[render]") {
    const int size = 32;
    std::string path = write_top_down_scene("tl-plane.xml", std::string(kFloor) + emitter("rectangle", kBesideView, checker_radiance(1.0, 0.05, 2.0)), size);
    Scene scene = load_scene(path);
    GpuScene g = build_gpu_scene(scene, size, size, 2, glm::dvec3(0.0));
    Image img = render_image(test_device(), scene, render_settings(reference_algorithm().name).size(size).spp(256).max_depth(2));
    // each 8 x 8 tile's mean against the floor's rho / pi E at its pixels' centres
    double worst = 0, sum = 0, expect_sum = 0;
    for (int ty = 0; ty < size / 8; ++ty)
        for (int tx = 0; tx < size / 8; ++tx) {
            double got = 0, expect = 0;
            for (int y = ty * 8; y < ty * 8 + 8; ++y)
                for (int x = tx * 8; x < tx * 8 + 8; ++x) {
                    glm::dvec3 p(-1.0 + (x + 0.5) * 2.0 / size, 1.0 - (y + 0.5) * 2.0 / size, 0.0);
                    expect += 0.8 / M_PI * brute_force_irradiance(g, p, 96);
                    got += img.rgb[((size_t)y * size + x) * 3];
                }
            sum += got;
            expect_sum += expect;
            worst = std::max(worst, std::fabs(got / expect - 1.0));
        }
    INFO("image mean ratio " << sum / expect_sum << ", worst 8x8 tile " << worst);
    CHECK(sum / expect_sum == Approx(1.0).epsilon(0.01));
    CHECK(worst < 0.04);
}

TEST_CASE("every algorithm sees a textured light as the path tracer does; a one-colour texture is the constant", "[render]") {
    const int n = 32;
    // a checkerboard radiance of 1 and 0, its quadrants' light on the floor apart; and a
    // one-colour one
    std::string textured = write_top_down_scene("tl-algos.xml", std::string(kFloor) + emitter("rectangle", kBesideView, checker_radiance(1.0, 0.0, 1.0)), n);
    std::string flat = write_top_down_scene("tl-flat.xml", std::string(kFloor) + emitter("rectangle", kBesideView, checker_radiance(0.5, 0.5, 1.0)), n);
    std::string constant = write_top_down_scene("tl-const.xml", std::string(kFloor) + emitter("rectangle", kBesideView, "<rgb name=\"radiance\" value=\"0.5\"/>"), n);
    // 2 x 4 cells over x in [0.25, 0.75], y in [-0.75, 0.75] of the floor (a density estimate
    // darkens the floor's edges: left out); their pattern (each cell's share of their sum) and
    // their sum
    auto cells = [&](auto pixel) {
        std::vector<double> c(8, 0.0);
        for (int y = n / 8; y < n - n / 8; ++y)
            for (int x = n / 2 + n / 8; x < n - n / 8; ++x) c[((y - n / 8) * 4 / (n - n / 4)) * 2 + (x - n / 2 - n / 8) * 2 / (n / 4)] += pixel(x, y);
        return c;
    };
    auto image_cells = [&](const Image& img) { return cells([&](int x, int y) { return (double)img.rgb[((size_t)y * n + x) * 3 + 1]; }); };
    auto sum = [](const std::vector<double>& c) { double t = 0; for (double v : c) t += v; return t; };
    // the test can tell a light that ignores its texture: the same light, uniform (its mean), on
    // the floor by brute force, has another pattern
    {
        GpuScene g = build_gpu_scene(load_scene(textured), n, n, 2, glm::dvec3(0.0));
        GpuScene uniform = g;
        for (Shape& sh : uniform.shapes) sh.radiance_texture = -1;
        auto floor_point = [&](int x, int y) { return glm::dvec3(-1.0 + (x + 0.5) * 2.0 / n, 1.0 - (y + 0.5) * 2.0 / n, 0.0); };
        auto t = cells([&](int x, int y) { return brute_force_irradiance(g, floor_point(x, y), 48); });
        auto u = cells([&](int x, int y) { return brute_force_irradiance(uniform, floor_point(x, y), 48); });
        double apart = 0;
        for (int i = 0; i < 8; ++i) apart = std::max(apart, std::fabs((u[i] / sum(u)) / (t[i] / sum(t)) - 1.0));
        INFO("a uniform light's pattern differs by up to " << apart);
        REQUIRE(apart > 0.15);
    }
    const std::string ref_algo = reference_algorithm().name;
    std::vector<double> ref = image_cells(render(textured, ref_algo, n, 256));
    for (const AlgorithmInfo& alg : algorithms()) {
        const std::string algo = alg.name;
        INFO(algo);
        // pm's one map of 60,000 photons moved a cell's share by up to 19% from seed to seed
        uint64_t photons = alg.light_paths_to_camera ? 400000 : 600000;
        std::vector<double> c = image_cells(render(textured, algo, n, 16, photons));
        // the pattern within 6% (the density estimates' bias is mostly a common factor: the
        // floor's edge), the total within 10%
        for (int i = 0; i < 8; ++i) {
            INFO("cell " << i << ": share " << c[i] / sum(c) << " against " << ref[i] / sum(ref));
            CHECK(std::fabs((c[i] / sum(c)) / (ref[i] / sum(ref)) - 1.0) < 0.06);
        }
        CHECK(std::fabs(sum(c) / sum(ref) - 1.0) < 0.10);
        // the same samples and photons from a uniform texture as from the constant
        Image a = render(flat, algo, n, 4, photons / 4), k = render(constant, algo, n, 4, photons / 4);
        RefError e = reference_error(a, k);
        INFO("one-colour texture against the constant: mean ratio " << e.mean_ratio << ", relMSE " << e.relmse);
        CHECK(e.mean_ratio == Approx(1.0).epsilon(1e-3));
        CHECK(e.relmse < 1e-4);
    }
}

TEST_CASE("a mesh without texture coordinates keeps Mitsuba's barycentric uvs when caustic reverses its winding", "[unit]") {
    // a triangle read as written, with flip_normals, mirrored by to_world, and both: at the same
    // point each reads the uv of the triangle as written (Mitsuba keeps the winding and flips the
    // normal instead)
    std::string obj = write_temp_file("tl-tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    auto uv_at = [&](const std::string& name, const std::string& shape_extra, double px, double py) {
        Scene s = load_scene(write_temp_file(name, "<scene version=\"3.0.0\"><shape type=\"obj\"><string name=\"filename\" value=\"" + obj +
                                                       "\"/>" + shape_extra + "<bsdf type=\"diffuse\">" + checker_texture("reflectance", 1, 0, 1) +
                                                       "</bsdf></shape><emitter type=\"constant\"/><sensor type=\"perspective\"/></scene>"));
        GpuScene g = build_gpu_scene(s, 8, 8, 2, glm::dvec3(0.0));
        const Prim& pr = g.prims[0];
        // the point's barycentrics in the primitive's own vertex order
        glm::dvec3 a(pr.a.x, pr.a.y, pr.a.z), b(pr.b.x, pr.b.y, pr.b.z), c(pr.c.x, pr.c.y, pr.c.z), p(px, py, 0.0);
        glm::dvec3 mirror = glm::dvec3(a.x + b.x + c.x < 0 ? -1.0 : 1.0, 1.0, 1.0);  // the mirrored copy lies at -x
        p *= mirror;
        double area = glm::cross(b - a, c - a).z;
        double b1 = glm::cross(p - a, c - a).z / area, b2 = glm::cross(b - a, p - a).z / area;
        float u, v;
        hit_uv(g.prims.data(), g.shapes.data(), g.uvs.data(), 0, MAKE_FLOAT3((float)p.x, (float)p.y, 0.0f), (float)b1, (float)b2, &u, &v);
        return glm::dvec2(u, v);
    };
    glm::dvec2 plain = uv_at("tl-plain.xml", "", 0.2, 0.5);
    CHECK(plain.x == Approx(0.2));
    CHECK(plain.y == Approx(0.5));
    for (const auto& variant : {std::string("<boolean name=\"flip_normals\" value=\"true\"/>"),
                                std::string("<transform name=\"to_world\"><scale x=\"-1\"/></transform>"),
                                std::string("<boolean name=\"flip_normals\" value=\"true\"/><transform name=\"to_world\"><scale x=\"-1\"/></transform>")}) {
        INFO(variant);
        glm::dvec2 uv = uv_at("tl-variant.xml", variant, 0.2, 0.5);
        CHECK(uv.x == Approx(plain.x).margin(1e-5));
        CHECK(uv.y == Approx(plain.y).margin(1e-5));
    }
}

TEST_CASE("textured radiance is read as Mitsuba reads it, and bad ones are refused with the file, the line and the problem", "[badinput]") {
    auto scene_with = [](const std::string& name, const std::string& emitter_body, const std::string& extra = "") {
        return write_temp_file(name, "<scene version=\"3.0.0\">\n" + extra + "<shape type=\"sphere\">\n<emitter type=\"area\">" + emitter_body +
                                         "</emitter>\n</shape>\n<sensor type=\"perspective\"><transform name=\"to_world\">"
                                         "<lookat origin=\"0,0,5\" target=\"0,0,0\" up=\"0,1,0\"/></transform></sensor>\n</scene>\n");
    };
    auto error_of = [&](const std::string& name, const std::string& body, const std::string& extra = "") {
        try {
            load_scene(scene_with(name, body, extra));
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    Scene nested = load_scene(scene_with("r-nested.xml", checker_radiance(0.5, 0.0, 1.0)));
    CHECK(nested.shapes[0].radiance_texture == 0);
    CHECK(nested.shapes[0].emitter);
    Scene ref = load_scene(scene_with("r-ref.xml", "<ref name=\"radiance\" id=\"t\"/>", "<texture type=\"checkerboard\" id=\"t\"/>\n"));
    CHECK(ref.shapes[0].radiance_texture == 0);
    CHECK((analyse_features(ref) & FEATURE_TEXTURES) != 0);
    // a texture that is black everywhere: the light adds nothing, and says so
    Scene black = load_scene(scene_with("r-black.xml", checker_radiance(0.0, 0.0, 1.0)));
    bool warned = false;
    for (const auto& w : black.warnings) warned |= w.find("radiance is zero") != std::string::npos;
    CHECK(warned);

    CHECK_THAT(error_of("r1.xml", "<texture type=\"checkerboard\" name=\"irradiance\"/>"),
               Catch::Contains("r1.xml:3") && Catch::Contains("must be its 'radiance'"));
    CHECK_THAT(error_of("r2.xml", "<rgb name=\"radiance\" value=\"1\"/>" + checker_radiance(1, 0, 1)), Catch::Contains("'radiance' is given twice"));
    CHECK_THAT(error_of("r3.xml", "<ref name=\"radiance\" id=\"nope\"/>"), Catch::Contains("r3.xml:3") && Catch::Contains("names no <texture>"));
    CHECK_THAT(error_of("r4.xml", "<bsdf type=\"diffuse\"/>"), Catch::Contains("<bsdf> is not allowed in an area emitter"));
    CHECK_THAT(error_of("r5.xml", "<rgb name=\"radiance\" value=\"1, -1, 0\"/>"),
               Catch::Contains("r5.xml:3") && Catch::Contains("must not be negative"));
    // Mitsuba 3.9.1 reads a checkerboard's colours as reflectances, a radiance's too
    CHECK_THAT(error_of("r6.xml", "<texture type=\"checkerboard\" name=\"radiance\"><rgb name=\"color0\" value=\"2\"/></texture>"),
               Catch::Contains("r6.xml:3") && Catch::Contains("'color0' must lie in [0, 1]"));
}
