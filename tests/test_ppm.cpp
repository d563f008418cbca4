// Progressive photon mapping: the lookup structures against brute force, the statistics'
// recurrence against a double model, and analytic scenes (the white furnace, a back-lit plane).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <random>

#include <glm/gtc/matrix_transform.hpp>

#include "common/prelude_cpp.h"
#include "common/process_memory.h"
#include "render/image_io.h"
#include "render/integrators/progressive.h"
#include "render/session.h"
#include "cl/math.h"
#include "cl/progressive/ppm_types.h"
#include "cl/progressive/ppm_fold.h"
#include "test_support.h"

using namespace caustic;

namespace {

RenderSettings ppm_settings(int size, uint32_t passes, uint64_t photons, uint32_t seed = 1) {
    return render_settings("ppm").size(size).passes(passes).photons(photons).seed(seed);
}

// One pass of photons traced, not folded: the per-pass sums of every statistic.
// After `before` whole passes (the radii shrunk, the lookups bounded by the pass's largest).
std::vector<uint64_t> one_pass_sums(const Scene& s, const char* algo, const char* structure, const char* aggregate = "on",
                                    uint32_t before = 0) {
    RenderSettings rs = ppm_settings(24, before + 1, 20000);
    rs.set_algorithm(algo);
    rs.params["structure"] = structure;
    rs.params["aggregate"] = aggregate;
    RenderSession session(test_device(), s, rs, "");
    session.prepare();
    auto& ppm = dynamic_cast<PpmIntegrator&>(session.integrator());
    while (ppm.progress().passes < before) ppm.iterate();
    ppm.trace_pass_only();
    return ppm.pass_sums();
}

// The recurrence as the thesis states it, in long double, for one hit point.
struct Model {
    long double r2, n = 0, tau = 0;
    void pass(long double m, long double phi, long double alpha) {
        if (m <= 0) return;
        long double r2_new = r2 * (n + alpha * m) / (n + m);
        tau = (tau + phi) * r2_new / r2;
        n += alpha * m;
        r2 = r2_new;
    }
};

}  // namespace

TEST_CASE("ppm and sppm: the grid, the hash grid and the KD-tree give the per-pass sums of brute force, photon for photon", "[ppm]") {
    // brute force without the work-group's sums (aggregate=off) is the reference; the first pass,
    // and the sixth (after five have shrunk the radii: the lookups narrowed to the largest)
    Scene s = load_scene(test_source_dir() + "/scenes/cornell-box.xml");
    for (const char* algo : {"ppm", "sppm"})
    for (uint32_t before : {0u, 5u}) {
    std::vector<uint64_t> grid = one_pass_sums(s, algo, "grid", "on", before), hash = one_pass_sums(s, algo, "hashgrid", "on", before),
                          kd = one_pass_sums(s, algo, "kdtree", "on", before),
                          brute = one_pass_sums(s, algo, "brute_photons", "off", before),
                          aggregated = one_pass_sums(s, algo, "brute_photons", "on", before);
    REQUIRE(grid.size() == brute.size());
    REQUIRE(hash.size() == brute.size());
    REQUIRE(kd.size() == brute.size());
    REQUIRE(aggregated.size() == brute.size());
    uint64_t photons = 0, differ = 0;
    for (size_t i = 0; i < grid.size(); i += 4) {
        photons += brute[i];
        for (int c = 0; c < 4; ++c)
            differ += (grid[i + c] != brute[i + c]) + (hash[i + c] != brute[i + c]) + (kd[i + c] != brute[i + c]) +
                      (aggregated[i + c] != brute[i + c]);
    }
    INFO(algo << ", pass " << before + 1 << ": " << photons << " photon deposits by brute force, " << differ << " sums differ");
    CHECK(photons > 1000);
    CHECK(differ == 0);  // fixed-point sums: exact in any order
    }
}

TEST_CASE("ppm and sppm: the pass's photons stored and gathered per hit point give the deposits' sums", "[ppm]") {
    // brute_hitpoints traces the same photon paths into a photon map's arrays: the same photons
    // reach the same hit points; the flux went through rgb9e5 (1/512 at most per photon)
    Scene s = load_scene(test_source_dir() + "/scenes/cornell-box.xml");
    for (const char* algo : {"ppm", "sppm"}) {
        std::vector<uint64_t> stored = one_pass_sums(s, algo, "brute_hitpoints"), deposited = one_pass_sums(s, algo, "brute_photons");
        REQUIRE(stored.size() == deposited.size());
        double m_s = 0, m_d = 0, f_s = 0, f_d = 0;
        for (size_t i = 0; i < stored.size(); i += 4) {
            m_s += stored[i]; m_d += deposited[i];
            f_s += (double)stored[i + 2]; f_d += (double)deposited[i + 2];
        }
        INFO(algo << ": photons " << m_s << " stored-and-gathered, " << m_d << " deposited; green flux " << f_s << " / " << f_d);
        CHECK(m_d > 1000);
        CHECK(m_s == Approx(m_d).epsilon(0.002));
        CHECK(f_s == Approx(f_d).epsilon(0.005));
    }
}

TEST_CASE("ppm: the statistics follow the double-precision recurrence", "[ppm]") {
    // the device's fold (cl/progressive/ppm_fold.h, compiled here by the host prelude) over 1e6
    // passes of random photon counts against the same recurrence in long double
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> flux(0.0, 2.0);
    PpmStat st{};
    st.r2 = 0.25;
    Model model;
    model.r2 = 0.25;
    const double alpha = 0.7;
    for (int pass = 0; pass < 1000000; ++pass) {
        // photons spread evenly: a pass brings 3 into the first radius, fewer as it shrinks
        int m = std::poisson_distribution<int>(3.0 * model.r2 / 0.25)(rng);
        double phi = 0;
        for (int i = 0; i < m; ++i) phi += flux(rng);
        st = ppm_fold(st, m, phi, phi, phi, alpha);
        model.pass(m, phi, alpha);
    }
    INFO("after 1e6 passes: N " << st.n << " (model " << (double)model.n << "), R^2 " << st.r2 << " (" << (double)model.r2 << "), tau "
                               << st.tau_r << " (" << (double)model.tau << ")");
    CHECK(st.n > 1e3);
    CHECK(st.n == Approx((double)model.n).epsilon(1e-12));
    CHECK(st.r2 == Approx((double)model.r2).epsilon(1e-9));
    CHECK(st.tau_r == Approx((double)model.tau).epsilon(1e-9));
    // the estimate tau / (pi R^2 passes) converges to the density: 3 photons of mean flux 1 a pass
    // over the first radius's area
    double L = st.tau_r / (M_PI * st.r2 * 1e6);
    CHECK(L == Approx(3.0 / (M_PI * 0.25)).epsilon(0.01));
}

TEST_CASE("ppm: the statistics on the device after passes match the host's fold of the same sums", "[ppm]") {
    Scene s = load_scene(test_source_dir() + "/scenes/cornell-box.xml");
    RenderSettings rs = ppm_settings(16, 1, 20000);
    RenderSession session(test_device(), s, rs, "");
    session.prepare();
    auto& ppm = dynamic_cast<PpmIntegrator&>(session.integrator());
    ppm.trace_pass_only();
    std::vector<uint64_t> sums = ppm.pass_sums();
    std::vector<PpmStat> before = ppm.statistics();
    // the pass as the integrator runs it: traced again (the same pass index: the same photons,
    // so its sums are twice those read) and folded
    while (session.integrator().iterate()) {}
    std::vector<PpmStat> after = ppm.statistics();
    size_t checked = 0;
    for (size_t i = 0; i < before.size(); ++i) {
        if (sums[4 * i] == 0) continue;
        const double inv = 1.0 / 4294967296.0;
        PpmStat want = ppm_fold(before[i], 2.0 * sums[4 * i], 2.0 * sums[4 * i + 1] * inv, 2.0 * sums[4 * i + 2] * inv,
                                2.0 * sums[4 * i + 3] * inv, (double)0.7f);
        CHECK(after[i].n == Approx(want.n));
        CHECK(after[i].r2 == Approx(want.r2).epsilon(1e-12));
        CHECK(after[i].tau_g == Approx(want.tau_g).epsilon(1e-12));
        if (++checked > 200) break;
    }
    CHECK(checked > 50);
}

TEST_CASE("ppm and sppm give L = 1 in the white furnace, with every photon policy", "[ppm]") {
    struct Case { const char* algo; const char* end; const char* store; const char* light_vertex; };
    for (Case c : {Case{"ppm", "terminate", "every_hit", "off"}, Case{"sppm", "terminate", "every_hit", "off"},
                   Case{"sppm", "reshoot", "every_hit", "off"}, Case{"sppm", "terminate", "absorbed", "off"},
                   Case{"ppm", "terminate", "every_hit", "on"}}) {
        RenderSettings rs = ppm_settings(16, 32, 20000);
        rs.set_algorithm(c.algo);
        rs.max_depth = -1;
        rs.params["photon_end"] = c.end;
        rs.params["store"] = c.store;
        rs.params["light_vertex"] = c.light_vertex;
        Image img = render_image(test_device(), photon_furnace_scene(), rs);
        INFO(c.algo << " photon_end=" << c.end << " store=" << c.store << " light_vertex=" << c.light_vertex << ": mean " << mean_value(img));
        CHECK(mean_value(img) == Approx(1.0).epsilon(0.02));
    }
}

TEST_CASE("sppm: reshooting keeps the image of terminating where paths are lost (a box open at the front)", "[ppm]") {
    // cornell-box loses paths through its open side and on the lamp's black housing: reshoot
    // emits them again and counts them; the two estimates agree (measured at 64^2, 64 passes of
    // 16,384: relMSE 0.0045 reshoot, 0.0047 terminate against the reference)
    Scene s = load_scene(test_source_dir() + "/scenes/cornell-box.xml");
    auto render = [&](const char* end) {
        RenderSettings rs = ppm_settings(32, 32, 16384, 3);
        rs.set_algorithm("sppm");
        rs.params["photon_end"] = end;
        return render_image(test_device(), s, rs);
    };
    Image t = render("terminate"), r = render("reshoot");
    INFO("means: terminate " << mean_value(t) << ", reshoot " << mean_value(r));
    CHECK(mean_value(r) == Approx(mean_value(t)).epsilon(0.02));
}

TEST_CASE("sppm converges on cornell-box: relMSE falls with passes at a steady log-log slope", "[ppm]") {
    // against the committed 4096-spp path reference (noise about 2e-4); 16,384 photons a pass,
    // alpha 2/3. Measured: 0.0082 at 16 passes, 0.0046 at 64, 0.0025 at 256: slopes -0.41 and
    // -0.44, flatter than the asymptotic -2/3 this early (the first radii's blur still shrinks)
    Scene s = load_scene(test_source_dir() + "/scenes/cornell-box.xml");
    Image ref = read_image(test_source_dir() + "/scenes/refs/cornell-box-64.exr");
    std::vector<double> err;
    for (uint32_t passes : {16u, 64u, 256u}) {
        RenderSettings rs = ppm_settings(64, passes, 16384, 3);
        rs.set_algorithm("sppm");
        rs.params["alpha"] = "0.6667";
        err.push_back(reference_error(render_image(test_device(), s, rs), ref).relmse);
    }
    double slope1 = std::log(err[1] / err[0]) / std::log(4.0), slope2 = std::log(err[2] / err[1]) / std::log(4.0);
    INFO("relMSE " << err[0] << " / " << err[1] << " / " << err[2] << "; slopes " << slope1 << ", " << slope2);
    CHECK(slope1 < -0.3);
    CHECK(slope1 > -0.8);
    CHECK(slope2 < -0.3);
    CHECK(slope2 > -0.8);
    CHECK(err[2] < 0.004);
}

TEST_CASE("ppm: a back-lit thin plane's unlit side stays black and its radii do not shrink", "[ppm]") {
    // a one-sided-lit square: the light above it, the camera below looking up at its underside
    Scene s = test_scene(16, 16, {0, 0, -2}, {0, 0, 0}, 40);
    int m = add_diffuse(s, glm::vec3(0.8f), true);
    add_rectangle(s, glm::scale(glm::dmat4(1.0), glm::dvec3(1.0)), m);
    add_point_light(s, {0, 0, 1}, glm::vec3(10.0f));
    RenderSettings rs = ppm_settings(16, 8, 20000);
    RenderSession session(test_device(), s, rs, "");
    session.prepare();
    Integrator& integ = session.integrator();
    while (integ.iterate()) {}
    Image img = integ.image();
    auto& ppm = dynamic_cast<PpmIntegrator&>(integ);
    CHECK(ppm.hit_points() > 100);
    CHECK(mean_value(img) == 0.0);
    size_t shrunk = 0;
    for (const PpmStat& st : ppm.statistics()) shrunk += st.n > 0;
    CHECK(shrunk == 0);
}

TEST_CASE("pppm: L = 1 in the furnace, error falls with passes, a pass depends on its index alone", "[ppm]") {
    RenderSettings fs = ppm_settings(16, 16, 20000);
    fs.set_algorithm("pppm");
    fs.max_depth = -1;
    Image furnace_img = render_image(test_device(), photon_furnace_scene(), fs);
    INFO("furnace mean " << mean_value(furnace_img));
    CHECK(mean_value(furnace_img) == Approx(1.0).epsilon(0.02));
    // cornell-box 64^2, 16,384 photons a pass, alpha 2/3 (measured: relMSE 0.0121 at 16 passes,
    // 0.0086 at 64, 0.0058 at 256: slopes -0.24 and -0.29)
    Scene s = load_scene(test_source_dir() + "/scenes/cornell-box.xml");
    Image ref = read_image(test_source_dir() + "/scenes/refs/cornell-box-64.exr");
    auto render = [&](uint32_t passes, uint32_t seed) {
        RenderSettings rs = ppm_settings(64, passes, 16384, seed);
        rs.set_algorithm("pppm");
        rs.params["alpha"] = "0.6667";
        return render_image(test_device(), s, rs);
    };
    Image a = render(16, 3), b = render(64, 3);
    double e16 = reference_error(a, ref).relmse, e64 = reference_error(b, ref).relmse;
    INFO("relMSE at 16 passes " << e16 << ", at 64 " << e64);
    CHECK(e64 < 0.85 * e16);
    // the same seed, the same passes: the same image, bit for bit (each pass a pure function of
    // the scene, the seed and its index)
    Image again = render(16, 3);
    CHECK(reference_error(again, a).relmse == 0.0);
}

namespace {
// The process's resident memory in KiB (Linux), or -1.
long resident_kib() { return process_memory_kib(); }
}  // namespace

TEST_CASE("ppm: memory stays bounded from 1e6 to 1e8 photons", "[ppm][may-skip][ppm-memory]") {
    // a lit square seen from above: photon paths of one or two rays, so 1e8 of them take seconds
    // on PoCL, whose device memory is this process's memory: what the resident size does not
    // gain, the device did not allocate
    long rss0 = resident_kib();
    if (rss0 < 0) {
        std::cout << "SKIP: no /proc/self/status here\n";
        return;
    }
    Scene s = test_scene(8, 8, {0, 0, 2}, {0, 0, 0}, 40);
    add_rectangle(s, glm::scale(glm::dmat4(1.0), glm::dvec3(1.0)), add_diffuse(s, glm::vec3(0.5f)));
    add_point_light(s, {0, 0, 1}, glm::vec3(5.0f));
    RenderSettings rs = ppm_settings(8, 100, 1000000);
    RenderSession session(test_device(), s, rs, "");
    session.prepare();
    Integrator& integ = session.integrator();
    while (integ.progress().passes < 1) integ.iterate();
    session.device().finish();
    Image first = integ.image();
    long rss1 = resident_kib();
    size_t dev1 = session.device().memory_in_use();
    while (integ.iterate()) {}
    session.device().finish();
    Image last = integ.image();
    long rss2 = resident_kib();
    size_t dev2 = session.device().memory_in_use();
    INFO("resident memory: " << rss1 / 1024 << " MiB after 1e6 photons, " << rss2 / 1024 << " MiB after " << integ.progress().photons
                             << "; mean " << mean_value(first) << " then " << mean_value(last));
    CHECK(integ.progress().photons == 100000000u);
    INFO("device buffers: " << dev1 << " bytes after 1e6 photons, " << dev2 << " after 1e8");
    CHECK(dev1 > 0);
    CHECK(dev2 == dev1);
    CHECK(rss2 - rss1 < 16 * 1024);
    CHECK(mean_value(last) > 0.0);
    CHECK(mean_value(last) == Approx(mean_value(first)).epsilon(0.2));
}

TEST_CASE("ppm: millions of photons into one hit point keep tau = N f, with and without the work-group's sums", "[ppm]") {
    // the GPU machine runs the same with 5e9 photons (tests/test_cuda.cpp)
    for (bool aggregate : {true, false}) {
        OnePointResult r = ppm_one_hit_point(test_device(), 3000000, 1000000, aggregate);
        double p = 1.0 / 6.0, sigma = std::sqrt(p * (1 - p) / r.emitted);
        INFO("aggregate " << aggregate << ": " << r.emitted << " photons, " << r.deposits << " deposits, |tau / (N f) - 1| = "
                          << r.tau_error);
        CHECK(r.emitted == 3000000.0);
        CHECK(r.tau_error < 1e-9);
        CHECK(std::fabs(r.deposits / r.emitted - p) < 5 * sigma);
    }
}

TEST_CASE("ppm and sppm: light_vertex=on estimates an area light's radiance from its photons' origins", "[ppm]") {
    // the camera faces an emitting square (radiance 1, albedo 0.5) that fills the film; nothing
    // else is there to reflect light, so a pixel sees L_e = 1: from the eye pass (off), or from the
    // density of the photons' light vertices, exitance pi L_e, times 1 / pi (on)
    Scene s = test_scene(24, 24, {0, 0, 2}, {0, 0, 0}, 40);
    add_rectangle(s, glm::scale(glm::dmat4(1.0), glm::dvec3(1.5)), add_diffuse(s, glm::vec3(0.5f)));
    SceneShape& sh = last_shape(s);
    sh.emitter = true;
    sh.radiance = glm::vec3(1.0f);
    for (const char* algo : {"ppm", "sppm"})
        for (const char* lv : {"off", "on"}) {
            RenderSettings rs = ppm_settings(24, 8, 100000);
            rs.set_algorithm(algo);
            rs.params["light_vertex"] = lv;
            Image img = render_image(test_device(), s, rs);
            double sum = 0, n = 0;
            for (int y = 4; y < 20; ++y)  // away from the film's border, where radii reach past the square
                for (int x = 4; x < 20; ++x)
                    for (int c = 0; c < 3; ++c) { sum += img.rgb[3 * (y * 24 + x) + c]; n += 1; }
            INFO(algo << " light_vertex=" << lv << ": mean " << sum / n);
            CHECK(sum / n == Approx(1.0).epsilon(std::string(lv) == "on" ? 0.01 : 1e-6));
        }
}

TEST_CASE("sppm: depth of field converges to the path tracer's (a thin lens on cornell-box)", "[ppm]") {
    // the eye pass's new lens sample every pass is what lets sppm blur; ppm's one sample cannot
    Scene s = load_scene(test_source_dir() + "/scenes/cornell-box.xml");
    s.camera.thin_lens = true;
    s.camera.aperture_radius = 0.15;
    s.camera.focus_distance = 2.5;  // the tall box sharp, the front of the small one and the walls blurred
    RenderSettings path = ppm_settings(32, 1, 0, 2);
    path.set_algorithm("path");
    path.spp = 1024;
    RenderSettings sppm = ppm_settings(32, 256, 20000, 3);
    sppm.set_algorithm("sppm");
    Image ref = render_image(test_device(), s, path), img = render_image(test_device(), s, sppm);
    RefError e = reference_error(img, ref);
    INFO("sppm with a thin lens against path: mean ratio " << e.mean_ratio << ", relMSE " << e.relmse);
    CHECK(e.mean_ratio == Approx(1.0).epsilon(0.02));
    CHECK(e.relmse < 0.01);
    // the control: the same sppm through a pinhole is far from the blurred reference
    Scene pinhole = s;
    pinhole.camera.thin_lens = false;
    RefError sharp = reference_error(render_image(test_device(), pinhole, sppm), ref);
    INFO("sppm through a pinhole against the thin lens's path: relMSE " << sharp.relmse);
    CHECK(sharp.relmse > 3 * e.relmse);
}

TEST_CASE("ppm: eye_samples traces each pixel that many times, each sample with hit points of its own, the image their mean", "[ppm]") {
    // the furnace: every pixel sample has one hit point, so E samples keep E times as many, and
    // L stays 1
    RenderSettings fs = ppm_settings(16, 16, 20000);
    fs.max_depth = -1;
    auto furnace = [&](const char* samples) {
        RenderSettings rs = fs;
        rs.params["eye_samples"] = samples;
        RenderSession session(test_device(), photon_furnace_scene(), rs, "");
        session.prepare();
        Integrator& integ = session.integrator();
        while (integ.iterate()) {}
        return std::make_pair(dynamic_cast<PpmIntegrator&>(integ).hit_points(), mean_value(integ.image()));
    };
    auto one = furnace("1"), four = furnace("4");
    INFO("hit points " << one.first << " / " << four.first << "; means " << one.second << " / " << four.second);
    CHECK(one.first == 16u * 16u);
    CHECK(four.first == 4 * one.first);
    CHECK(four.second == Approx(1.0).epsilon(0.02));
    // a thin lens: one sample a pixel cannot blur (each pixel keeps its one lens position), 64
    // of them approach the path tracer's depth of field as sppm does. Measured at 64 passes:
    // relMSE 0.095 at one sample, 0.0073 at 64; the image's mean 2.1% high at 64 (the blurred
    // lamp's edges: the path tracer at 64 spp is 2.3% off its 1024-spp self)
    Scene s = load_scene(test_source_dir() + "/scenes/cornell-box.xml");
    s.camera.thin_lens = true;
    s.camera.aperture_radius = 0.15;
    s.camera.focus_distance = 2.5;
    RenderSettings path = ppm_settings(32, 1, 0, 2);
    path.set_algorithm("path");
    path.spp = 1024;
    Image ref = render_image(test_device(), s, path);
    auto lens = [&](const char* samples) {
        RenderSettings rs = ppm_settings(32, 64, 20000, 3);
        rs.params["eye_samples"] = samples;
        return reference_error(render_image(test_device(), s, rs), ref);
    };
    RefError e1 = lens("1"), e64 = lens("64");
    INFO("ppm with a thin lens against path: relMSE " << e1.relmse << " at 1 eye sample, " << e64.relmse << " at 64 (mean ratio "
                                                        << e64.mean_ratio << ", " << e1.mean_ratio << " at 1)");
    CHECK(e64.mean_ratio == Approx(1.0).epsilon(0.04));
    CHECK(e64.relmse < 0.012);
    CHECK(e1.relmse > 3 * e64.relmse);
}
