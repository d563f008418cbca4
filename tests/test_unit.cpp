// Unit tests of the cl/ helpers, called as plain C++ through host/common/prelude_cpp.h: the
// very code the kernels run.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "common/prelude_cpp.h"
#include "test_support.h"
#include "render/algorithms.h"
#include "render/metrics.h"
#include "common/input_error.h"
#include "app/image_fit.h"
#include "app/overlay_text.h"
#include "cl/features.h"
#include "cl/math.h"
#include "cl/types.h"
#include "cl/rng.h"
#include "cl/sampling.h"
#include "cl/ray.h"
#include "cl/intersect.h"
#include "cl/surface.h"
#include "cl/util/pixel_tiles.h"
#include "cl/microfacet.h"
#include "cl/materials.h"

TEST_CASE("rng: uniform in [0,1), chi-square over 64 bins", "[unit]") {
    const int bins = 64, n = 200000;
    std::vector<int> count(bins, 0);
    for (int i = 0; i < n; ++i) {
        RngStream s = rng_stream(7u, (uint32_t)i, 3u);
        float u = rng_uniform(s, 5u);
        REQUIRE(u >= 0.0f);
        REQUIRE(u < 1.0f);
        count[(int)(u * bins)]++;
    }
    double chi2 = 0, e = (double)n / bins;
    for (int c : count) chi2 += (c - e) * (c - e) / e;
    CHECK(chi2_p_value(chi2, bins - 1) > 1e-3);
}

TEST_CASE("rng: dimensions, pixels, samples and branches are uncorrelated", "[unit]") {
    const int n = 100000;
    auto corr = [&](auto fa, auto fb) {
        double sa = 0, sb = 0, sab = 0, saa = 0, sbb = 0;
        for (int i = 0; i < n; ++i) {
            double a = fa(i), b = fb(i);
            sa += a; sb += b; sab += a * b; saa += a * a; sbb += b * b;
        }
        double cov = sab / n - sa / n * sb / n;
        return cov / std::sqrt((saa / n - sa * sa / n / n) * (sbb / n - sb * sb / n / n));
    };
    // |r| of independent samples is about 1/sqrt(n) = 0.003: 0.015 is five sigma
    CHECK(std::fabs(corr([](int i) { return rng_uniform(rng_stream(0, i, 0), 0); },
                         [](int i) { return rng_uniform(rng_stream(0, i, 0), 1); })) < 0.015);
    CHECK(std::fabs(corr([](int i) { return rng_uniform(rng_stream(0, i, 0), 0); },
                         [](int i) { return rng_uniform(rng_stream(0, i + 1, 0), 0); })) < 0.015);
    CHECK(std::fabs(corr([](int i) { return rng_uniform(rng_stream(0, i, 0), 0); },
                         [](int i) { return rng_uniform(rng_stream(0, i, 1), 0); })) < 0.015);
    CHECK(std::fabs(corr([](int i) { return rng_uniform(rng_stream(0, i, 0), 0); },
                         [](int i) { return rng_uniform(rng_stream(1, i, 0), 0); })) < 0.015);
    CHECK(std::fabs(corr([](int i) { return rng_uniform(rng_stream(0, i, 0), 2); },
                         [](int i) { return rng_uniform(rng_branch(rng_stream(0, i, 0), 1), 2); })) < 0.015);
    // a stream is a pure function of its inputs
    CHECK(rng_uniform(rng_stream(3, 4, 5), 6) == rng_uniform(rng_stream(3, 4, 5), 6));
}

TEST_CASE("sampling: cosine hemisphere matches its pdf (chi-square over cos theta and phi)", "[unit]") {
    const int nt = 16, np = 16, n = 200000;
    std::vector<int> hist(nt * np, 0);
    for (int i = 0; i < n; ++i) {
        RngStream s = rng_stream(1, i, 0);
        float3 d = sample_cosine_hemisphere(rng_uniform(s, 0), rng_uniform(s, 1));
        REQUIRE(std::fabs(length(d) - 1.0f) < 1e-5f);
        REQUIRE(d.z >= 0.0f);
        double ct = d.z, phi = std::atan2(d.y, d.x) + M_PI;
        int a = std::min(nt - 1, (int)(ct * ct * nt));  // cos^2 is uniform under cosine weighting
        int b = std::min(np - 1, (int)(phi / (2 * M_PI) * np));
        hist[a * np + b]++;
    }
    double chi2 = 0, e = (double)n / (nt * np);
    for (int c : hist) chi2 += (c - e) * (c - e) / e;
    CHECK(chi2_p_value(chi2, nt * np - 1) > 1e-3);
}

TEST_CASE("sampling: uniform triangle and concentric disk are uniform", "[unit]") {
    const int n = 100000, bins = 4;
    // triangle: the four sub-triangles of the midpoint subdivision get equal shares
    std::vector<int> tri(bins, 0);
    for (int i = 0; i < n; ++i) {
        RngStream s = rng_stream(2, i, 0);
        float b1, b2;
        sample_uniform_triangle(rng_uniform(s, 0), rng_uniform(s, 1), &b1, &b2);
        float b0 = 1.0f - b1 - b2;
        REQUIRE(b0 >= -1e-6f);
        int k = b0 > 0.5f ? 0 : (b1 > 0.5f ? 1 : (b2 > 0.5f ? 2 : 3));
        tri[k]++;
    }
    for (int c : tri) CHECK(std::fabs(c - n / 4.0) < 5 * std::sqrt(n * 0.25 * 0.75));
    // disk: the share inside radius 1/sqrt(2) is one half
    int inner = 0;
    for (int i = 0; i < n; ++i) {
        RngStream s = rng_stream(3, i, 0);
        float x, y;
        sample_concentric_disk(rng_uniform(s, 0), rng_uniform(s, 1), &x, &y);
        REQUIRE(x * x + y * y <= 1.0f + 1e-6f);
        inner += x * x + y * y < 0.5f;
    }
    CHECK(std::fabs(inner - n / 2.0) < 5 * std::sqrt(n * 0.25));
}

TEST_CASE("fresnel: normal incidence, Brewster angle, total internal reflection", "[unit]") {
    float cos_t;
    float eta = 1.5f;
    CHECK(fresnel_dielectric(1.0f, eta, &cos_t) == Approx(std::pow((eta - 1) / (eta + 1), 2)).epsilon(1e-5));
    CHECK(cos_t == Approx(1.0f));
    // at Brewster's angle the p-polarised part vanishes: R = Rs / 2
    float tb = std::atan(eta), ci = std::cos(tb);
    float R = fresnel_dielectric(ci, eta, &cos_t);
    float st = std::sin(tb) / eta, ct = std::sqrt(1 - st * st);
    float rs = (ci - eta * ct) / (ci + eta * ct);
    CHECK(R == Approx(0.5f * rs * rs).epsilon(1e-4));
    // glass to air beyond the critical angle (41.8 degrees)
    CHECK(fresnel_dielectric(std::cos(0.8f), 1.0f / 1.5f, &cos_t) == 1.0f);
    CHECK(fresnel_dielectric(std::cos(0.7f), 1.0f / 1.5f, &cos_t) < 1.0f);
    // grazing incidence reflects everything
    CHECK(fresnel_dielectric(1e-6f, eta, &cos_t) == Approx(1.0f).epsilon(1e-4));
    // refraction obeys Snell's law
    float3 n = MAKE_FLOAT3(0, 0, 1);
    float3 wo = normalize(MAKE_FLOAT3(0.5f, 0.0f, 1.0f));
    fresnel_dielectric(wo.z, eta, &cos_t);
    float3 wt = refract_dir(wo, n, eta, cos_t);
    float sin_i = std::sqrt(1 - wo.z * wo.z), sin_t = std::sqrt(1 - wt.z * wt.z);
    CHECK(sin_i == Approx(eta * sin_t).epsilon(1e-5));
    CHECK(wt.z < 0.0f);
    CHECK(wt.x < 0.0f);
}

TEST_CASE("materials: dielectric lobes conserve energy; one-sided surfaces are black from behind", "[unit]") {
    Material glass{};
    glass.type = MAT_DIELECTRIC;
    glass.int_ior = 1.5f;
    glass.ext_ior = 1.0f;
    glass.specular = MAKE_FLOAT4(1, 1, 1, 0);
    glass.transmit = MAKE_FLOAT4(1, 1, 1, 0);
    Surface s{};
    s.ng = s.ns = MAKE_FLOAT3(0, 0, 1);
    for (float c : {1.0f, 0.7f, 0.3f, 0.05f}) {
        float3 wo = MAKE_FLOAT3(std::sqrt(1 - c * c), 0.0f, c);
        Scattering sc = material_scatter(glass, s, wo, 0);  // importance mode: no eta^2 scaling
        REQUIRE(sc.count == 2);
        CHECK(sc.lobe[0].weight.x + sc.lobe[1].weight.x == Approx(1.0f).epsilon(1e-6));
        Scattering rad = material_scatter(glass, s, wo, 1);  // radiance: refraction scaled by 1/eta^2
        CHECK(rad.lobe[1].weight.x == Approx(sc.lobe[1].weight.x / (1.5f * 1.5f)).epsilon(1e-5));
    }
    Material diffuse{};
    diffuse.type = MAT_DIFFUSE;
    diffuse.diffuse = MAKE_FLOAT4(0.5f, 0.5f, 0.5f, 0);
    float3 back = MAKE_FLOAT3(0, 0, -1);
    CHECK(f3_is_black(material_scatter(diffuse, s, back, 1).diffuse));
    diffuse.twosided = 1;
    Scattering two = material_scatter(diffuse, s, back, 1);
    CHECK(two.diffuse.x == 0.5f);
    CHECK(two.n.z == -1.0f);
}

TEST_CASE("watertight triangles: a ray through a shared edge or vertex hits", "[unit]") {
    // a fan of triangles around the origin in z = 0; rays down through the edges and the centre
    std::vector<float3> ring;
    const int k = 7;
    for (int i = 0; i < k; ++i) ring.push_back(MAKE_FLOAT3(std::cos(2 * M_PI * i / k), std::sin(2 * M_PI * i / k), 0));
    float3 c = MAKE_FLOAT3(0, 0, 0);
    int misses = 0;
    for (int j = 0; j < 2000; ++j) {
        int e = j % k;
        float t = (float)(j / k) / (2000.0f / k);
        // points on the edge from the centre to ring[e], and the centre itself
        float3 target = ring[e] * t;
        float3 o = MAKE_FLOAT3(0.123f, -0.0456f, 3.0f);
        Ray r = make_ray(o, normalize(target - o), 0.0f, CS_INF);
        RayPre pre = ray_precompute(r);
        bool any = false;
        for (int i = 0; i < k; ++i) {
            float tt, b1, b2;
            any |= intersect_triangle(r, pre, c, ring[i], ring[(i + 1) % k], &tt, &b1, &b2) != 0;
        }
        misses += !any;
    }
    CHECK(misses == 0);
}

TEST_CASE("offset_ray_origin moves a point outside its error box, on the requested side", "[unit]") {
    for (float scale : {1e-4f, 1.0f, 1e4f}) {
        float3 p = MAKE_FLOAT3(0.3f * scale, 0.2f * scale, 0.1f * scale);
        float3 err = fabs(p) * cs_gamma(7);
        float3 n = MAKE_FLOAT3(0, 0, 1);
        float3 up = offset_ray_origin(p, err, n, n);
        float3 down = offset_ray_origin(p, err, n, -n);
        CHECK((double)up.z - p.z >= (double)err.z);
        CHECK((double)p.z - down.z >= (double)err.z);
        CHECK(up.x == p.x);
    }
}

TEST_CASE("compare's metrics: PSNR's peak is the reference's maximum unless given; the error map's legend", "[unit]") {
    using caustic::Image;
    Image ref{4, 2, std::vector<float>(24, 0.5f)}, x = ref;
    ref.rgb[0] = 2.0f;  // the peak
    x.rgb[3] = 0.6f;    // one channel off by 0.1
    double mse = 0.01 / 24 + (2.0 - 0.5) * (2.0 - 0.5) / 24;
    caustic::ErrorMetrics m = caustic::compute_metrics(x, ref);
    CHECK(m.psnr == Approx(10.0 * std::log10(4.0 / mse)));
    CHECK(caustic::compute_metrics(x, ref, 1.0).psnr == Approx(10.0 * std::log10(1.0 / mse)));
    // the map keeps the image's pixels on top; the legend below runs blue to red with white text
    Image a = caustic::error_map(x, ref), b = caustic::error_map(x, ref, true);
    REQUIRE(a.height == 2);
    REQUIRE(b.height > a.height + 8);
    for (size_t i = 0; i < a.rgb.size(); ++i) CHECK(a.rgb[i] == b.rgb[i]);
    size_t bar = (size_t)(a.height + 4) * b.width;  // a row of the colour bar
    CHECK(b.rgb[3 * bar + 2] == 1.0f);                        // left end: blue
    CHECK(b.rgb[3 * (bar + b.width - 1)] == 1.0f);            // right end: red
    Image wide = caustic::error_map(Image{200, 10, std::vector<float>(6000, 0.5f)}, Image{200, 10, std::vector<float>(6000, 0.5f)}, true);
    int white = 0;
    for (int y = 10 + 12; y < wide.height; ++y)
        for (int px = 0; px < wide.width; ++px) white += wide.rgb[3 * ((size_t)y * wide.width + px)] == 1.0f;
    CHECK(white > 100);  // the values and the caption
}

TEST_CASE("the preview's overlay: lines wrap to the window; frames/s stays right when frames are slow", "[unit]") {
    auto chars = [](const std::string& s) { return (double)s.size(); };  // one unit a character
    auto lines = caustic::wrap_words("cornell-spheres path opencl / pthread-skylake-avx512-Intel(R) Xeon(R) Processor", 30, chars);
    REQUIRE(lines.size() == 3);
    for (const auto& l : lines) CHECK((l.size() <= 30 || l.find(' ') == std::string::npos));
    CHECK(lines[0] == "cornell-spheres path opencl /");
    CHECK(caustic::wrap_words("short", 30, chars) == std::vector<std::string>{"short"});
    CHECK(caustic::wrap_words("", 30, chars) == std::vector<std::string>{""});
    // frames of 2 s: never 0 between them, about 0.5 frames/s once they come
    using namespace std::chrono;
    auto t0 = caustic::FrameRate::Clock::time_point{};
    caustic::FrameRate fr(t0);
    CHECK(fr.update(10, t0 + milliseconds(1000), false) == Approx(10.0));  // 10 fast frames in 1 s
    double seen_min = 1e9;
    for (int ms = 1100; ms <= 5000; ms += 100) {
        uint64_t frames = 10 + (ms - 1000) / 2000;  // then one frame every 2 s
        double fps = fr.update(frames, t0 + milliseconds(ms), false);
        seen_min = std::min(seen_min, fps);
        if (ms == 3000 || ms == 5000) CHECK(fps == Approx(0.5));
    }
    CHECK(seen_min > 0.4);  // at most one frame over the time waited, never 0
}

TEST_CASE("the preview's image fit: centred, aspect kept, the cursor's pixel found back", "[unit]") {
    // a 200 x 100 image in an 800 x 600 window: scale 4, bars of 100 above and below
    caustic::ImageFit f = caustic::fit_image(200, 100, 800, 600);
    CHECK(f.scale == Approx(4.0));
    CHECK(f.x0 == Approx(0.0));
    CHECK(f.y0 == Approx(100.0));
    int px = -1, py = -1;
    REQUIRE(caustic::window_to_pixel(f, 200, 100, 0.5, 100.5, &px, &py));
    CHECK((px == 0 && py == 0));
    REQUIRE(caustic::window_to_pixel(f, 200, 100, 799.9, 499.9, &px, &py));
    CHECK((px == 199 && py == 99));
    CHECK(!caustic::window_to_pixel(f, 200, 100, 400, 50, &px, &py));  // on the bar above
    CHECK(!caustic::window_to_pixel(f, 200, 100, 400, 550, &px, &py));
}

namespace {
// The InputError's text of check_params, or "" when the values pass.
std::string param_error(const std::string& algo, const std::map<std::string, std::string>& params) {
    try {
        caustic::check_params(*caustic::find_algorithm(algo), params);
    } catch (const caustic::InputError& e) {
        return e.what();
    }
    return "";
}
}  // namespace

TEST_CASE("the registry's parameter ranges: defaults inside, bounds inclusive or not as written, ints within int", "[unit]") {
    using namespace caustic;
    // every default is a value its own range takes (so a parameter left out never throws)
    for (const auto& a : algorithms())
        for (const auto& p : a.params) {
            INFO(a.name << " " << p.name << "=" << p.def);
            if (p.type == ParamSpec::Int) CHECK_NOTHROW(param_int(a, {}, p.name));
            if (p.type == ParamSpec::Float) CHECK_NOTHROW(param_float(a, {}, p.name));
            if (p.type == ParamSpec::Choice) CHECK_NOTHROW(param_choice_index(a, {}, p.name, p.choices));
        }
    CHECK(param_error("ppm", {{"alpha", "0.999"}, {"max_hit_points_per_pixel", "64"}, {"footprint", "1e-6"}}).empty());
    CHECK(param_error("ppm", {{"alpha", "1"}}) == "integrator: parameter alpha=1 for ppm must be in (0, 1)");
    CHECK(param_error("pppm", {{"alpha", "0"}}) == "integrator: parameter alpha=0 for pppm must be in (0, 1)");
    CHECK(param_error("sppm", {{"max_hit_points_per_pixel", "65"}}) ==
          "integrator: parameter max_hit_points_per_pixel=65 for sppm must be 1 .. 64");
    CHECK(param_error("ppm", {{"footprint", "0"}}) == "integrator: parameter footprint=0 for ppm must be positive");
    CHECK(param_error("ppm", {{"eye_samples", "1025"}}) == "integrator: parameter eye_samples=1025 for ppm must be 1 .. 1024");
    CHECK(param_error("pm", {{"max_radius", "-0.5"}}) == "integrator: parameter max_radius=-0.5 for pm must not be negative");
    CHECK(param_error("pm", {{"ellipsoid", "0.9"}}) == "integrator: parameter ellipsoid=0.9 for pm must be at least 1");
    CHECK(param_error("pm", {{"photon_count", "67108865"}}) ==
          "integrator: parameter photon_count=67108865 for pm must be 1 .. 67108864");
    CHECK(param_error("path", {{"max_depth", "-2"}}) == "integrator: parameter max_depth=-2 for path must be -1 .. 2147483647");
    // an Int past int is refused, not wrapped (param_int returns int)
    CHECK(param_error("pm", {{"hash_table_size", "4294967297"}}) ==
          "integrator: parameter hash_table_size=4294967297 for pm must be 0 .. 268435456");
    CHECK(param_error("path", {{"rr_depth", "99999999999999999999"}}) ==
          "integrator: parameter rr_depth=99999999999999999999 for path must be 1 .. 2147483647");
    // a flag that sets a parameter is held to its range, named as the flag
    CHECK_THROWS_WITH(check_range(*find_algorithm("sppm"), "photon_count", 1e8, "--photons"),
                      "--photons: photon_count=100000000 for sppm must be 1 .. 67108864");
    CHECK_NOTHROW(check_range(*find_algorithm("path"), "photon_count", 1e8, "--photons"));  // path has none
    CHECK(strictly_between(0, 1).requirement() == "be in (0, 1)");
    CHECK(ParamRange{0, 2.5, false, true}.requirement() == "be in [0, 2.5)");
    CHECK(ParamRange{-HUGE_VAL, 3, false, false}.requirement() == "be at most 3");
    CHECK(above(0.25).requirement() == "be greater than 0.25");
}

TEST_CASE("tiled pixel order: every pixel once, a warp's 32 items one 8 x 4 tile, any image size", "[unit]") {
    for (auto [w, h] : std::vector<std::pair<uint32_t, uint32_t>>{{64, 64}, {1024, 1024}, {13, 7}, {7, 3}, {8, 4}, {1, 1}, {100, 37}, {3, 100}}) {
        std::vector<int> seen(w * h, 0);
        for (uint32_t i = 0; i < w * h; ++i) {
            uint32_t p = tiled_pixel(i, w, h);
            REQUIRE(p < w * h);
            ++seen[p];
        }
        for (int s : seen) REQUIRE(s == 1);
    }
    // item 32 t .. 32 t + 31 of a 64-wide image: one tile, 8 columns by 4 rows
    for (uint32_t t = 0; t < 32; ++t) {
        uint32_t x0 = 64, y0 = 64, x1 = 0, y1 = 0;
        for (uint32_t i = 32 * t; i < 32 * t + 32; ++i) {
            uint32_t p = tiled_pixel(i, 64, 64), x = p % 64, y = p / 64;
            x0 = std::min(x0, x); x1 = std::max(x1, x); y0 = std::min(y0, y); y1 = std::max(y1, y);
        }
        REQUIRE(x1 - x0 == PIXEL_TILE_W - 1);
        REQUIRE(y1 - y0 == PIXEL_TILE_H - 1);
        REQUIRE(x0 % PIXEL_TILE_W == 0);
        REQUIRE(y0 % PIXEL_TILE_H == 0);
    }
}

TEST_CASE("sincos_quarter: sin and cos within 1.3 ulp over [-pi/4, pi/4]; the concentric map stays on the unit disk", "[unit]") {
    double worst_sin = 0, worst_cos = 0;
    const int n = 200000;
    for (int i = 0; i <= n; ++i) {
        float x = (float)(-M_PI / 4 + (M_PI / 2) * i / n), s, c;
        sincos_quarter(x, &s, &c);
        float fs = (float)std::sin((double)x), fc = (float)std::cos((double)x);
        double ulp_s = std::nextafter(std::fabs(fs), 2.0f) - std::fabs(fs), ulp_c = std::nextafter(fc, 2.0f) - fc;
        if (fs != 0.0f) worst_sin = std::max(worst_sin, std::fabs(s - std::sin((double)x)) / ulp_s);
        worst_cos = std::max(worst_cos, std::fabs(c - std::cos((double)x)) / ulp_c);
    }
    INFO("worst error: sin " << worst_sin << " ulp, cos " << worst_cos << " ulp");
    CHECK(worst_sin < 1.3);
    CHECK(worst_cos < 1.3);
    // the map's points on the disk, its boundary reached, its quadrants covered alike
    double r_max = 0;
    int quadrant[4] = {0, 0, 0, 0};
    for (int i = 0; i < 256; ++i)
        for (int j = 0; j < 256; ++j) {
            float x, y;
            sample_concentric_disk((i + 0.5f) / 256, (j + 0.5f) / 256, &x, &y);
            r_max = std::max(r_max, std::sqrt((double)x * x + (double)y * y));
            ++quadrant[(x >= 0 ? 0 : 1) + (y >= 0 ? 0 : 2)];
        }
    CHECK(r_max <= 1.0 + 1e-6);
    CHECK(r_max > 0.99);
    for (int q : quadrant) CHECK(q == 256 * 256 / 4);
}

TEST_CASE("device names and PCI locations: cuda:N and opencl:N, domain:bus:device.function as lspci writes it", "[unit]") {
    CHECK(caustic::pci_location(0, 0x1b, 0, 0) == "0000:1b:00.0");
    CHECK(caustic::pci_location(0x10, 0xc1, 0x1f, 7) == "0010:c1:1f.7");
    caustic::DeviceInfo d;
    d.backend = caustic::BackendKind::CUDA;
    d.index = 3;
    CHECK(caustic::device_name(d) == "cuda:3");
    caustic::DeviceChoice c = caustic::parse_device_choice("auto", "opencl:2");
    CHECK(c.backend == "opencl");
    CHECK(c.index == 2);
    c = caustic::parse_device_choice("cuda", "1");
    CHECK(c.backend == "cuda");
    CHECK(c.index == 1);
    c = caustic::parse_device_choice("auto", "");
    CHECK(c.backend == "auto");
    CHECK(c.index == -1);
    CHECK_THROWS_AS(caustic::parse_device_choice("auto", "vulkan:0"), caustic::InputError);
    CHECK_THROWS_AS(caustic::parse_device_choice("cuda", "opencl:0"), caustic::InputError);
}
