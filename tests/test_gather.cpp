// Final gathering: pm_accurate (direct light sampled, the caustic map at the eye's diffuse hits,
// indirect light from gather rays reading the global map) and fg1 (the same gather rays, each a
// path-traced bounce with next-event estimation), against the path tracer (the white furnace: tests/test_photon.cpp).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>

#include "common/prelude_cpp.h"
#include "render/image_io.h"
#include "render/integrators/accurate.h"
#include "cl/photon/photon.h"
#include "cl/math.h"
#include "cl/rng.h"
#include "cl/integrators/gather_sampling.h"
#include "render/session.h"
#include "test_support.h"

using namespace caustic;

namespace {

RenderSettings gather_settings(const std::string& algo, int size, uint32_t spp, uint64_t photons, uint32_t rays,
                               uint32_t seed = 1) {
    RenderSettingsBuilder s = render_settings(algo).size(size).spp(spp).photons(photons).seed(seed);
    if (rays) s.param("final_gather_rays", std::to_string(rays));
    return s;
}

// Mean of img over mean of ref where the reference is below 1: without the lamp and its edge,
// whose pixels' jittered coverage at a few samples per pixel moves the whole image's mean by
// percents.
double mean_ratio_without_lamp(const Image& img, const Image& ref) {
    double a = 0, b = 0;
    for (size_t p = 0; p < (size_t)ref.width * ref.height; ++p) {
        if (ref.rgb[3 * p] + ref.rgb[3 * p + 1] + ref.rgb[3 * p + 2] > 3.0f) continue;
        for (int c = 0; c < 3; ++c) { a += img.rgb[3 * p + c]; b += ref.rgb[3 * p + c]; }
    }
    return b > 0 ? a / b : 0;
}

}  // namespace

TEST_CASE("fg1 equals the path tracer with one indirect bounce (max_depth 3) on cornell-box", "[photon][render]") {
    // the same light transport: emission, direct light at the eye's hit and one bounce with
    // next-event estimation; fg1 samples the light only (no MIS), so the lamp's edges give it
    // heavy tails: stratified gathers and a 2% bound on the mean (measured: 0.6% low at 64^2)
    Scene s = load_scene(test_source_dir() + "/scenes/cornell-box.xml");
    RenderSettings p = gather_settings("path", 32, 256, 0, 0);
    p.max_depth = 3;
    Image path = render_image(test_device(), s, p);
    RenderSettings g = gather_settings("fg1", 32, 16, 0, 64);
    g.params["gather_sampling"] = "stratified";
    Image fg1 = render_image(test_device(), s, g);
    INFO("path (max_depth 3) mean " << mean_value(path) << ", fg1 mean " << mean_value(fg1));
    CHECK(mean_value(fg1) == Approx(mean_value(path)).epsilon(0.02));
}

TEST_CASE("pm_accurate is closer to the path tracer's cornell-box than pm with the same photons", "[photon][render]") {
    // the final gather moves the photon map's blur one bounce away from the eye (measured at
    // 64^2, 4 spp, 100,000 photons: relMSE 0.0078 against pm's 0.0116)
    Scene s = load_scene(test_source_dir() + "/scenes/cornell-box.xml");
    Image ref = read_image(test_source_dir() + "/scenes/refs/cornell-box-64.exr");
    RefError pm = reference_error(render_image(test_device(), s, gather_settings("pm", 64, 4, 100000, 0)), ref);
    RenderSettings a = gather_settings("pm_accurate", 64, 4, 100000, 32);
    Image img = render_image(test_device(), s, a);
    RefError acc = reference_error(img, ref);
    double ratio = mean_ratio_without_lamp(img, ref);
    INFO("relMSE pm " << pm.relmse << ", pm_accurate " << acc.relmse << "; mean ratio without the lamp " << ratio);
    CHECK(acc.relmse < 0.8 * pm.relmse);
    // measured 0.997 (1.004 before its photons were held to max_depth - 2 hits: 9-segment light)
    CHECK(ratio == Approx(1.0).epsilon(0.015));
}

TEST_CASE("pm_accurate builds a caustic map only where something is specular, and it holds the caustic", "[photon][render]") {
    RenderSettings rs = gather_settings("pm_accurate", 16, 1, 20000, 4);
    {
        RenderSession box(test_device(), load_scene(test_source_dir() + "/scenes/cornell-box.xml"), rs, "");
        box.prepare();
        while (box.integrator().iterate()) {}
        bool none = false;
        for (const auto& l : box.integrator().summary()) none |= l.find("caustic photon map: none") != std::string::npos;
        CHECK(none);
    }
    RenderSession spheres(test_device(), load_scene(test_source_dir() + "/scenes/cornell-spheres.xml"), rs, "");
    spheres.prepare();
    while (spheres.integrator().iterate()) {}
    auto& integ = dynamic_cast<AccurateIntegrator&>(spheres.integrator());
    REQUIRE(integ.caustic_map() != nullptr);
    auto photons = integ.caustic_map()->download_photons();
    REQUIRE(photons.size() > 100);
    for (const auto& p : photons) CHECK((p.dir_flags & PHOTON_CAUSTIC) != 0u);
}

TEST_CASE("the gather's direction sampling: stratified covers every cell once, linear repeats itself", "[photon][unit]") {
    const uint32_t n = 16, cols = 4;
    RngStream a = rng_stream(1, 7, 0), b = rng_stream(2, 7, 0);
    for (uint32_t sampling : {GATHER_STRATIFIED, GATHER_LINEAR}) {
        std::vector<int> cells(n, 0);
        bool same = true;
        for (uint32_t j = 0; j < n; ++j) {
            float u1, u2, v1, v2;
            gather_sample(j, n, sampling, a, &u1, &u2);
            gather_sample(j, n, sampling, b, &v1, &v2);
            REQUIRE((u1 >= 0.0f && u1 < 1.0f && u2 >= 0.0f && u2 < 1.0f));
            ++cells[(int)(u2 * cols) * cols + (int)(u1 * cols)];
            same &= u1 == v1 && u2 == v2;
        }
        for (int c : cells) CHECK(c == 1);            // one point in each of the 4x4 cells
        CHECK(same == (sampling == GATHER_LINEAR));    // only the stratified pattern moves with the gather
    }
    // random: independent uniform points, different for different gathers
    double mean = 0;
    float first_a, first_b, dummy;
    gather_sample(0, n, GATHER_RANDOM, a, &first_a, &dummy);
    gather_sample(0, n, GATHER_RANDOM, b, &first_b, &dummy);
    CHECK(first_a != first_b);
    for (uint32_t j = 0; j < 4096; ++j) {
        float u1, u2;
        gather_sample(j, 4096, GATHER_RANDOM, a, &u1, &u2);
        mean += (u1 + u2) / 2.0;
    }
    CHECK(mean / 4096 == Approx(0.5).margin(0.01));
}

TEST_CASE("stratified gathers are less noisy than random ones", "[photon][render]") {
    // fg1 on cornell-box's ceiling, which the lamp does not light: all of its light comes through
    // the gather, so the gather's directions are most of its noise there
    Scene s = load_scene(test_source_dir() + "/scenes/cornell-box.xml");
    RenderSettings p = gather_settings("path", 32, 1024, 0, 0, 11);
    p.max_depth = 3;  // fg1's light transport
    Image path = render_image(test_device(), s, p);
    auto ceiling_relmse = [&](const Image& img) {
        double e = 0;
        size_t n = 0;
        for (int y = 0; y < 6; ++y)
            for (int x = 4; x < 28; ++x)
                for (int c = 0; c < 3; ++c) {
                    size_t i = 3 * ((size_t)y * img.width + x) + c;
                    if (path.rgb[3 * ((size_t)y * img.width + x) + 1] > 0.5f) continue;  // the lamp (and its jittered edge)
                    double d = img.rgb[i] - path.rgb[i], r = path.rgb[i];
                    e += d * d / (r * r + 0.01);
                    ++n;
                }
        return e / n;
    };
    double err[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
        RenderSettings g = gather_settings("fg1", 32, 1, 0, 64, 3);
        g.params["gather_sampling"] = k ? "stratified" : "random";
        err[k] = ceiling_relmse(render_image(test_device(), s, g));
    }
    INFO("ceiling relMSE: random " << err[0] << ", stratified " << err[1]);
    CHECK(err[1] < 0.8 * err[0]);
}

TEST_CASE("importance-sampled gathers: the mixture pdf is normalised and sampled as stated", "[photon][unit]") {
    float w[GI_CELLS] = {0};
    w[3] = 5.0f;
    w[17] = 1.0f;
    w[30] = 2.0f;
    float total = 8.0f;
    // over the cosine measure (uniform in the cells) the pdf ratio averages 1
    double mean_ratio = 0;
    std::vector<int> hits(GI_CELLS, 0);
    int below = 0;
    const int n = 200000;
    RngStream rs = rng_stream(3, 1, 0);
    for (int i = 0; i < n; ++i) {
        RngStream s = rng_branch(rs, (uint32_t)i + 1u);
        float a, b, ratio;
        gather_importance_sample(w, total, rng_uniform(s, 0), rng_uniform(s, 1), rng_uniform(s, 2), rng_uniform(s, 3), &a, &b, &ratio);
        float3 l = gather_square_to_local(a, b);
        below += !(l.z > 0.0f);
        ++hits[gather_cell_of_local(l)];
    }
    CHECK(below == 0);
    for (int c = 0; c < GI_CELLS; ++c) {
        double share = GATHER_MIX / GI_CELLS + (1.0 - GATHER_MIX) * w[c] / total;  // the stated probability
        mean_ratio += (GATHER_MIX + (1.0 - GATHER_MIX) * GI_CELLS * w[c] / total) / GI_CELLS;
        INFO("cell " << c);
        CHECK(hits[c] / (double)n == Approx(share).margin(4.0 * std::sqrt(share / n) + 1e-4));
    }
    CHECK(mean_ratio == Approx(1.0));
}

TEST_CASE("importance-sampled gathers keep the mean of cosine gathers", "[photon][render]") {
    // the same seed builds the same map: only the gather directions differ (measured: 0.1%)
    Scene s = load_scene(test_source_dir() + "/scenes/cornell-box.xml");
    RenderSettings g = gather_settings("pm_accurate", 32, 2, 50000, 32, 4);
    Image random = render_image(test_device(), s, g);
    g.params["gather_sampling"] = "importance_weighted";
    Image importance = render_image(test_device(), s, g);
    INFO("mean random " << mean_ratio_without_lamp(random, random) << " importance/random " << mean_ratio_without_lamp(importance, random));
    CHECK(mean_ratio_without_lamp(importance, random) == Approx(1.0).epsilon(0.015));
}

namespace {

// Pixel-wise sum of images of one size.
Image sum_images(const std::vector<Image>& parts) {
    Image out = parts.at(0);
    for (size_t i = 1; i < parts.size(); ++i)
        for (size_t j = 0; j < out.rgb.size(); ++j) out.rgb[j] += parts[i].rgb[j];
    return out;
}

}  // namespace

TEST_CASE("pm_accurate's four components add up to the full image (cornell-spheres)", "[photon][render]") {
    // one seed, one set of photon maps: each component masks what the full render adds, so the
    // sum equals it but for float rounding and the hit points a full sample has to drop (slots)
    Scene s = load_scene(test_source_dir() + "/scenes/cornell-spheres.xml");
    RenderSettings rs = gather_settings("pm_accurate", 32, 2, 30000, 8);
    Image all = render_image(test_device(), s, rs);
    std::vector<Image> parts;
    std::vector<double> means;
    for (const char* c : {"direct", "specular", "caustic", "indirect"}) {
        RenderSettings p = rs;
        p.params["components"] = c;
        parts.push_back(render_image(test_device(), s, p));
        means.push_back(mean_value(parts.back()));
        CHECK(means.back() > 0.0);  // each part is there in this scene
    }
    RefError e = reference_error(sum_images(parts), all);
    INFO("component means direct " << means[0] << ", specular " << means[1] << ", caustic " << means[2] << ", indirect "
                                   << means[3] << "; full " << mean_value(all) << "; sum vs full relMSE " << e.relmse);
    CHECK(e.relmse < 1e-6);
    CHECK(mean_value(sum_images(parts)) == Approx(mean_value(all)).epsilon(1e-4));
}

TEST_CASE("pm_accurate's direct component is Whitted's image where nothing is specular (cornell-box)", "[photon][render]") {
    Scene s = load_scene(test_source_dir() + "/scenes/cornell-box.xml");
    RenderSettings d = gather_settings("pm_accurate", 32, 64, 20000, 1);
    d.params["components"] = "direct";
    Image direct = render_image(test_device(), s, d);
    RenderSettings w = gather_settings("whitted", 32, 64, 0, 0, 7);
    Image whitted = render_image(test_device(), s, w);
    RefError e = reference_error(direct, whitted);
    double ratio = mean_ratio_without_lamp(direct, whitted);
    INFO("means: pm_accurate direct " << mean_value(direct) << ", whitted " << mean_value(whitted) << "; without the lamp "
                                      << ratio << "; relMSE " << e.relmse);
    CHECK(ratio == Approx(1.0).epsilon(0.01));
    CHECK(e.relmse < 0.01);
}

TEST_CASE("the path tracer's components add up to its full image", "[render]") {
    Scene s = load_scene(test_source_dir() + "/scenes/cornell-spheres.xml");
    RenderSettings rs = gather_settings("path", 32, 8, 0, 0);
    Image all = render_image(test_device(), s, rs);
    std::vector<Image> parts;
    for (const char* c : {"direct", "specular", "caustic", "indirect"}) {
        RenderSettings p = rs;
        p.params["components"] = c;
        parts.push_back(render_image(test_device(), s, p));
        CHECK(mean_value(parts.back()) > 0.0);
    }
    RefError e = reference_error(sum_images(parts), all);
    INFO("sum vs full relMSE " << e.relmse);
    CHECK(e.relmse < 1e-6);
}

TEST_CASE("pm_accurate's caustic component approaches the path tracer's E D S+ L paths as caustic photons grow", "[photon][render]") {
    // reference: caustic render scenes/cornell-spheres.xml --algo path --width 64 --height 64
    // --spp 32768 --seed 1 -D components=caustic (another seed differs from it by relMSE 1.8e-4,
    // so each carries about 0.9e-4 of noise)
    Scene s = load_scene(test_source_dir() + "/scenes/cornell-spheres.xml");
    Image ref = read_image(test_source_dir() + "/scenes/refs/cornell-spheres-caustic-64.exr");
    auto caustic = [&](int paths, const char* projection, int k = 50) {
        RenderSettings rs = gather_settings("pm_accurate", 64, 16, 50000, 1);
        rs.params["k"] = std::to_string(k);
        rs.params["components"] = "caustic";
        rs.params["caustic_photons"] = std::to_string(paths);
        rs.params["caustic_projection"] = projection;
        return render_image(test_device(), s, rs);
    };
    // emitted in every direction (measured: 0.0066 / 0.0021 / 0.00091)
    std::vector<double> err, mean_off;
    for (int paths : {25000, 100000, 400000}) {
        Image img = caustic(paths, "off");
        err.push_back(reference_error(img, ref).relmse);
        mean_off.push_back(mean_value(img));
    }
    INFO("means without: " << mean_off[0] << " / " << mean_off[1] << " / " << mean_off[2]);
    INFO("without the projection map, relMSE at 25,000 / 100,000 / 400,000 caustic paths: " << err[0] << " / " << err[1] << " / " << err[2]);
    CHECK(err[1] < 0.7 * err[0]);
    CHECK(err[2] < 0.7 * err[1]);
    CHECK(err[2] < 0.0012);
    // aimed at the spheres (the default): 13 times the stored photons a path, the same light
    // (measured: relMSE 0.00105 at 25,000 paths, 0.00057 at 100,000)
    Image aimed = caustic(25000, "on");
    double e_aimed = reference_error(aimed, ref).relmse, e_more = reference_error(caustic(100000, "on"), ref).relmse;
    INFO("with it: " << e_aimed << " at 25,000, " << e_more << " at 100,000; mean " << mean_value(aimed) << " against the reference's "
                      << mean_value(ref));
    CHECK(e_aimed < 0.25 * err[0]);
    CHECK(e_more < 0.7 * e_aimed);
    // the light is the path tracer's: the mean comes within 1.5% with a small k (measured: 0.5%
    // at k 5, 1.5% at 10, 2.5% at 20, 7% at 50 with either emission: the blur of the k nearest
    // carries the caustic's light from under the sphere, where the camera cannot see, into view)
    Image sharp = caustic(400000, "on", 10);
    INFO("k 10, 400,000 aimed paths: mean " << mean_value(sharp) << ", relMSE " << reference_error(sharp, ref).relmse);
    CHECK(mean_value(sharp) == Approx(mean_value(ref)).epsilon(0.03));
}

TEST_CASE("precomputed irradiance keeps the gather's accuracy (cornell-box)", "[photon][render]") {
    // measured at 64^2, 4 spp, 100,000 photons, 32 gather rays: relMSE 0.00777 precomputed
    // (every 4th photon, nearest one) against 0.00778 with an estimate per gather ray
    Scene s = load_scene(test_source_dir() + "/scenes/cornell-box.xml");
    Image ref = read_image(test_source_dir() + "/scenes/refs/cornell-box-64.exr");
    RenderSettings rs = gather_settings("pm_accurate", 64, 4, 100000, 32);
    Image pre = render_image(test_device(), s, rs);
    rs.params["gather_lookup"] = "estimate";
    Image est = render_image(test_device(), s, rs);
    RefError ep = reference_error(pre, ref), ee = reference_error(est, ref);
    double ratio = mean_ratio_without_lamp(pre, est);
    INFO("relMSE precomputed " << ep.relmse << ", estimate " << ee.relmse << "; mean ratio " << ratio);
    CHECK(ep.relmse < 1.15 * ee.relmse);
    CHECK(ratio == Approx(1.0).epsilon(0.01));
    // about one photon in four became a precomputed point
    RenderSession session(test_device(), s, gather_settings("pm_accurate", 16, 1, 20000, 4), "");
    session.prepare();
    while (session.integrator().iterate()) {}
    auto& integ = dynamic_cast<AccurateIntegrator&>(session.integrator());
    REQUIRE(integ.irradiance_map() != nullptr);
    uint64_t stored = integ.photon_map().stats().stored, points = integ.irradiance_map()->stats().stored;
    // 1 in 4 by a hash of the position: binomial, within 4 standard deviations
    double expect = stored / 4.0, sigma = std::sqrt(stored * 0.25 * 0.75);
    INFO(stored << " photons stored, " << points << " precomputed");
    CHECK(std::abs((double)points - expect) < 4 * sigma);
}

TEST_CASE("a pixel's gather rays in chunks give the image of one item a pixel, up to rounding", "[photon][render]") {
    // final_gather with chunks > 1 (cl/integrators/accurate.h, CAUSTIC_GATHER_CHUNKS): the same
    // rays, their shares summed in chunk order by final_gather_sum. Glass gives pixels several
    // hit points; 64 chunks of 16 rays clamp to one ray a chunk.
    Scene s = load_scene(test_source_dir() + "/scenes/cornell-spheres.xml");
    struct Case { const char* algo; const char* sampling; };
    for (Case c : {Case{"pm_accurate", "random"}, Case{"pm_accurate", "stratified"}, Case{"fg1", "random"}}) {
        RenderSettings g = gather_settings(c.algo, 24, 2, c.algo[0] == 'p' ? 20000 : 0, 16);
        g.params["gather_sampling"] = c.sampling;
        auto with_chunks = [&](const char* n) {
            struct Unset { ~Unset() { unsetenv("CAUSTIC_GATHER_CHUNKS"); } } unset;  // also if the render throws
            setenv("CAUSTIC_GATHER_CHUNKS", n, 1);
            return render_image(test_device(), s, g);
        };
        Image one = with_chunks("1"), three = with_chunks("3"), each_ray = with_chunks("64");
        for (const Image* img : {&three, &each_ray}) {
            double worst = 0, top = 0;
            size_t moved = 0;  // pixels whose rounding differs: the chunks did run
            for (size_t i = 0; i < one.rgb.size(); ++i) {
                worst = std::max(worst, (double)std::fabs(img->rgb[i] - one.rgb[i]));
                top = std::max(top, (double)std::fabs(one.rgb[i]));
                moved += img->rgb[i] != one.rgb[i];
            }
            INFO(c.algo << ", " << c.sampling << ": largest difference " << worst << " of values up to " << top << ", "
                        << moved << " values moved");
            CHECK(top > 0.0);
            CHECK(moved > 0);
            CHECK(worst <= 1e-5 * top);
        }
    }
}
