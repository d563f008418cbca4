// One render over several devices (render/unit_render.h): two PoCL contexts in one process give
// the one-device image of the same units bit for bit, a device that fails loses no unit, ppm and
// sppm average a chain a device; the fixed-point film; --devices on the command line.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/input_error.h"
#include "render/fixed_film.h"
#include "render/session.h"
#include "render/unit_render.h"
#include "scene/scene.h"
#include "test_support.h"

using namespace caustic;
namespace fs = std::filesystem;

namespace {

std::string scene_path(const std::string& name) { return test_source_dir() + "/scenes/" + name; }
std::string cache() { return test_temp_dir() + "/devices-cache"; }

DeviceChoice cpu() { return {"opencl", test_device().info().index}; }

struct UnitResult {
    Image image;
    std::vector<WorkerReport> reports;
    uint64_t units = 0, done = 0;
};

UnitResult render_on(const Scene& scene, const RenderSettings& settings, std::vector<DeviceChoice> devices, int fail_worker = -1,
                     uint64_t fail_at = 0) {
    UnitRenderOptions o;
    o.devices = std::move(devices);
    o.cache_dir = cache();
    o.fail_worker = fail_worker;
    o.fail_at_unit = fail_at;
    UnitRender r(scene, settings, o);
    r.prepare();
    r.start(false, {});
    while (r.wait(0.05)) {}
    return {r.image(), r.reports(), r.plan().units, r.units_done()};
}

double rel_mse(const Image& a, const Image& b) {
    double s = 0;
    for (size_t i = 0; i < a.rgb.size(); ++i) {
        double d = a.rgb[i] - b.rgb[i];
        s += d * d / (b.rgb[i] * b.rgb[i] + 1e-4);
    }
    return s / a.rgb.size();
}

}  // namespace

TEST_CASE("two contexts on one device give the one-device image of the same units, bit for bit", "[devices]") {
    Scene scene = load_scene(scene_path("cornell-spheres.xml"));
    for (const char* algo : {"path", "ptracer", "pm", "pppm"}) {
        DYNAMIC_SECTION(algo) {
            RenderSettings s = render_settings(algo).size(24).spp(6).photons(4000).default_depth().settings;
            s.unit_samples = 1;  // six units (ptracer: its passes)
            UnitResult one = render_on(scene, s, {cpu()});
            UnitResult two = render_on(scene, s, {cpu(), cpu()});
            REQUIRE(one.done == one.units);
            REQUIRE(two.done == two.units);
            CHECK(two.image.rgb == one.image.rgb);
            // both workers took units, and every unit was rendered once
            REQUIRE(two.reports.size() == 2);
            std::vector<uint64_t> all = two.reports[0].units;
            all.insert(all.end(), two.reports[1].units.begin(), two.reports[1].units.end());
            std::sort(all.begin(), all.end());
            for (size_t i = 0; i < all.size(); ++i) CHECK(all[i] == i);
            CHECK(all.size() == two.units);
            // and the image is the one-device render's, but for the order of its sums
            Image plain = render_image(test_device(), scene, s, nullptr, cache());
            CHECK(rel_mse(one.image, plain) < 1e-10);
        }
    }
}

TEST_CASE("a device that fails inside a unit loses no unit", "[devices]") {
    Scene scene = load_scene(scene_path("cornell-spheres.xml"));
    RenderSettings s = render_settings("path").size(24).spp(8).default_depth().settings;
    s.unit_samples = 1;
    UnitResult whole = render_on(scene, s, {cpu()});
    UnitResult failed = render_on(scene, s, {cpu(), cpu()}, 1, 1);  // worker 1 inside its second unit
    REQUIRE(failed.reports.size() == 2);
    CHECK(failed.reports[1].failure.find("test hook") != std::string::npos);
    CHECK(failed.reports[0].failure.empty());
    CHECK(failed.done == failed.units);
    CHECK(failed.image.rgb == whole.image.rgb);
}

TEST_CASE("a chain whose device fails is run by another device: the image of no failure", "[devices]") {
    Scene scene = load_scene(scene_path("cornell-spheres.xml"));
    for (const char* algo : {"ppm", "sppm"}) {
        INFO(algo);
        RenderSettings s = render_settings(algo).size(24).passes(20).photons(2000).default_depth().settings;
        UnitResult whole = render_on(scene, s, {cpu(), cpu()});
        UnitResult failed = render_on(scene, s, {cpu(), cpu()}, 1, 0);  // worker 1's chain fails at its start
        REQUIRE(failed.reports.size() == 2);
        CHECK(failed.reports[1].failure.find("test hook") != std::string::npos);
        CHECK(failed.reports[1].given_back == 1);
        CHECK(failed.reports[0].units.size() == 2);  // its own chain and the one given back
        CHECK(failed.done == 2);
        CHECK(failed.image.rgb == whole.image.rgb);
    }
}

TEST_CASE("ppm and sppm over two devices average two chains by their passes", "[devices]") {
    Scene scene = load_scene(scene_path("cornell-spheres.xml"));
    for (const char* algo : {"ppm", "sppm"}) {
        DYNAMIC_SECTION(algo) {
            RenderSettings s = render_settings(algo).size(24).passes(5).photons(4000).seed(4).default_depth().settings;
            UnitResult two = render_on(scene, s, {cpu(), cpu()});
            REQUIRE(two.done == 2);
            // chain 0: the render's seed and 3 passes; chain 1: chain_seed(4, 1) and 2
            RenderSettings c0 = s, c1 = s;
            c0.passes = c0.spp = 3;
            c1.passes = c1.spp = 2;
            c1.seed = chain_seed(4, 1);
            CHECK(chain_seed(4, 0) == 4u);
            Image a = render_image(test_device(), scene, c0, nullptr, cache()), b = render_image(test_device(), scene, c1, nullptr, cache());
            Image mean = a;
            for (size_t i = 0; i < mean.rgb.size(); ++i) mean.rgb[i] = (float)((3.0 * a.rgb[i] + 2.0 * b.rgb[i]) / 5.0);
            CHECK(rel_mse(two.image, mean) < 1e-12);
            // one device: its one chain is the plain render
            UnitResult one = render_on(scene, s, {cpu()});
            Image plain = render_image(test_device(), scene, s, nullptr, cache());
            CHECK(rel_mse(one.image, plain) < 1e-12);
        }
    }
}

TEST_CASE("the fixed-point film: sums in any order, the limit held, the means", "[unit]") {
    const int w = 2, h = 1;
    std::vector<double> u1 = {1.5, 0.25, 0.0, 3.0, 1e-9, 7.0}, u2 = {0.125, 2.0, 1e3, 0.5, 0.0, 1.0};
    std::vector<uint32_t> k1 = {2, 1}, k2 = {2, 2};
    FixedFilm a(w, h, FixedFilm::Mean::PerPixel), b(w, h, FixedFilm::Mean::PerPixel);
    a.add_pixel_sums(u1, k1, 2);
    a.add_pixel_sums(u2, k2, 2);
    b.add_pixel_sums(u2, k2, 2);
    b.add_pixel_sums(u1, k1, 2);
    Image ia = a.image(), ib = b.image();
    CHECK(ia.rgb == ib.rgb);
    CHECK(ia.rgb[0] == Approx((1.5 + 0.125) / 4));
    CHECK(ia.rgb[3] == Approx((3.0 + 0.5) / 3));  // the second pixel kept 3 of 4 samples
    CHECK(a.discarded() == 1);
    CHECK(a.saturated() == 0);
    // a sum past 2^32 is held at the limit and counted, never wrapped
    FixedFilm big(1, 1, FixedFilm::Mean::PerPixel);
    big.add_pixel_sums({3e9, 1.0, 1.0}, {1}, 1);
    big.add_pixel_sums({3e9, 1.0, 1.0}, {1}, 1);
    CHECK(big.saturated() == 1);
    CHECK(big.image().rgb[0] == Approx(4294967296.0 / 2).epsilon(1e-6));  // the limit over 2 samples
    big.add_pixel_sums({3e9, 1.0, 1.0}, {1}, 1);
    CHECK(big.saturated() == 1);  // counted once, when it got there
    CHECK(big.image().rgb[0] == Approx(4294967296.0 / 3).epsilon(1e-6));
    uint64_t v;
    CHECK_FALSE(to_fixed_64(5e9, v));
    CHECK(to_fixed_64(0.5, v));
    CHECK(v == (uint64_t)1 << 31);
    // the light tracer's passes: over the paths, in full passes
    FixedFilm light(1, 1, FixedFilm::Mean::PerPass);
    light.add_pass_film({(uint64_t)1 << 32, 0, (uint64_t)1 << 33}, 50, 100);
    CHECK(light.image().rgb[0] == Approx(2.0));
    CHECK(light.image().rgb[2] == Approx(4.0));
    // chains: weighted by their passes
    FixedFilm chains(1, 1, FixedFilm::Mean::PerWeight);
    chains.add_weighted_image(Image{1, 1, {1.0f, 2.0f, 0.0f}}, 3);
    chains.add_weighted_image(Image{1, 1, {2.0f, 2.0f, 4.0f}}, 1);
    CHECK(chains.image().rgb[0] == Approx(1.25));
    CHECK(chains.image().rgb[2] == Approx(1.0));
}

TEST_CASE("--devices all takes every GPU once, CUDA's entry of a card", "[unit]") {
    auto dev = [](BackendKind b, int index, bool gpu, const char* pci) {
        DeviceInfo d;
        d.backend = b;
        d.index = index;
        d.is_gpu = gpu;
        d.pci = pci;
        return d;
    };
    std::vector<DeviceInfo> listed = {dev(BackendKind::CUDA, 0, true, "0000:1b:00.0"), dev(BackendKind::CUDA, 1, true, "0000:3d:00.0"),
                                      dev(BackendKind::OpenCL, 0, true, "0000:3d:00.0"), dev(BackendKind::OpenCL, 1, true, "0000:1b:00.0"),
                                      dev(BackendKind::OpenCL, 2, false, ""), dev(BackendKind::OpenCL, 3, true, "0000:81:00.0")};
    std::vector<DeviceChoice> all = every_gpu_once(listed, "auto");
    REQUIRE(all.size() == 3);
    CHECK((all[0].backend == "cuda" && all[0].index == 0));
    CHECK((all[1].backend == "cuda" && all[1].index == 1));
    CHECK((all[2].backend == "opencl" && all[2].index == 3));  // another vendor's card; the CPU left out
    std::vector<DeviceChoice> cl = every_gpu_once(listed, "opencl");
    CHECK(cl.size() == 3);
    // names and indices, a device twice; one this host does not have is bad input
    std::string cpu_index = std::to_string(test_device().info().index);
    std::vector<DeviceChoice> list = parse_device_list("opencl", "opencl:" + cpu_index + "," + cpu_index);
    REQUIRE(list.size() == 2);
    CHECK((list[0].index == test_device().info().index && list[1].index == test_device().info().index));
    CHECK_THROWS_AS(parse_device_list("auto", "opencl:99"), InputError);
    CHECK_THROWS_AS(parse_device_list("auto", "cuda:99"), InputError);
    CHECK_THROWS_AS(parse_device_list("auto", "0"), InputError);
    CHECK_THROWS_AS(parse_device_list("auto", "opencl:0,,opencl:0"), InputError);
    CHECK_THROWS_AS(parse_device_list("cuda", "opencl:0"), InputError);
    CHECK_THROWS_AS(parse_device_list("auto", "gpu0"), InputError);
}

TEST_CASE("caustic render --devices: the summary, the stats, a failed device, bad input", "[cli]") {
    std::string dir = test_temp_dir() + "/devices";
    fs::create_directories(dir);
    std::string cpu_name = "opencl:" + std::to_string(test_device().info().index);
    std::string common = " --width 24 --height 24 --spp 4 --unit-samples 1 --quiet --kernel-cache " + cache() + " ";
    std::string out;
    int rc = run_caustic("render " + scene_path("cornell-spheres.xml") + common + "--algo path --devices " + cpu_name + "," + cpu_name + " -o " +
                             dir + "/two.exr --stats-json " + dir + "/two.json",
                         &out);
    INFO(out);
    REQUIRE(rc == 0);
    CHECK(out.find("4 spp in 4 of 4 units of 1, on 2 devices") != std::string::npos);
    CHECK(out.find("worker 1") != std::string::npos);
    std::string js = read_text(dir + "/two.json");
    CHECK(js.find("\"devices\": [") != std::string::npos);
    CHECK(js.find("\"units_done\": 4") != std::string::npos);
    rc = run_caustic("render " + scene_path("cornell-spheres.xml") + common + "--algo path --devices " + cpu_name + " -o " + dir + "/one.exr", &out);
    REQUIRE(rc == 0);
    CHECK(read_image(dir + "/one.exr").rgb == read_image(dir + "/two.exr").rgb);

    // --write-every: the films read back from the devices while they render; the last image the same
    rc = run_caustic("render " + scene_path("cornell-spheres.xml") + common + "--algo path --devices " + cpu_name + "," + cpu_name +
                         " --write-every 1 -o " + dir + "/every.exr",
                     &out);
    REQUIRE(rc == 0);
    CHECK(out.find("--write-every 1: outputs also written after") != std::string::npos);
    CHECK(read_image(dir + "/every.exr").rgb == read_image(dir + "/two.exr").rgb);

    // a device that fails: a warning that names it, its unit rendered by the other, exit 0
    rc = run_shell("CAUSTIC_TEST_FAIL_DEVICE=1:0 " + caustic_binary() + " render " + scene_path("cornell-spheres.xml") + common +
                       "--algo path --devices " + cpu_name + "," + cpu_name + " -o " + dir + "/failed.exr 2>&1",
                   &out);
    CHECK(rc == 0);
    CHECK(out.find("warning: " + cpu_name) != std::string::npos);
    CHECK(out.find("(1 unit given back to the others)") != std::string::npos);
    CHECK(read_image(dir + "/failed.exr").rgb == read_image(dir + "/two.exr").rgb);
    // none left before a unit was done: exit 1, and an earlier output is not replaced
    rc = run_shell("CAUSTIC_TEST_FAIL_DEVICE=0:0 " + caustic_binary() + " render " + scene_path("cornell-spheres.xml") + common +
                       "--algo path --devices " + cpu_name + " -o " + dir + "/one.exr 2>&1",
                   &out);
    CHECK(rc == 1);
    CHECK(out.find("no output written") != std::string::npos);
    CHECK(read_image(dir + "/one.exr").rgb == read_image(dir + "/two.exr").rgb);

    // bad input: exit 2, before any kernel is built
    for (const std::string& bad : {std::string("--devices foo"), std::string("--devices 0"), "--devices " + cpu_name + " --debug-view structure",
                                   "--devices " + cpu_name + " --device 0", "--devices " + cpu_name + " --stage-times",
                                   "--devices " + cpu_name + " --algo sppm --write-every 2", std::string("--devices all --backend opencl")}) {
        if (bad == "--devices all --backend opencl" && test_device().info().is_gpu) continue;
        rc = run_caustic("render " + scene_path("cornell-spheres.xml") + common + bad + " -o " + dir + "/bad.exr", &out);
        INFO(bad << ": " << out);
        CHECK(rc == 2);
        CHECK(out.find("--devices") != std::string::npos);
        CHECK_FALSE(fs::exists(dir + "/bad.exr"));
    }
}

TEST_CASE("caustic render --devices --time: the units finished by the time", "[cli]") {
    std::string dir = test_temp_dir() + "/devices-time";
    fs::create_directories(dir);
    std::string cpu_name = "opencl:" + std::to_string(test_device().info().index);
    std::string out;
    int rc = run_caustic("render " + scene_path("cornell-spheres.xml") + " --algo path --width 64 --height 64 --unit-samples 1 --time 1 " +
                             "--quiet --kernel-cache " + cache() + " --devices " + cpu_name + "," + cpu_name + " -o " + dir +
                             "/t.exr --stats-json " + dir + "/t.json",
                         &out);
    INFO(out);
    REQUIRE(rc == 0);
    std::string js = read_text(dir + "/t.json");
    INFO(js);
    // seconds: the render's (the kernel builds before its clock), within a unit of the budget
    size_t at = js.find("\"seconds\": ");
    REQUIRE(at != std::string::npos);
    double seconds = std::stod(js.substr(at + 11));
    CHECK(seconds >= 1.0);
    CHECK(seconds < 3.0);
    at = js.find("\"units_done\": ");
    REQUIRE(at != std::string::npos);
    CHECK(std::stoull(js.substr(at + 14)) >= 2);
    auto meta = read_exr_metadata(dir + "/t.exr");
    CHECK(std::stoull(meta["caustic.spp"]) == std::stoull(js.substr(at + 14)));
}

TEST_CASE("caustic render --devices: Ctrl-C writes the finished units and exits 130", "[cli]") {
    std::string dir = test_temp_dir() + "/devices-int";
    fs::create_directories(dir);
    std::string cpu_name = "opencl:" + std::to_string(test_device().info().index);
    std::string out;
    int rc = run_shell("timeout --preserve-status -s INT 4 " + caustic_binary() + " render " + scene_path("cornell-spheres.xml") +
                           " --algo path --width 32 --height 32 --spp 1000000 --unit-samples 1 --quiet --kernel-cache " + cache() +
                           " --devices " + cpu_name + "," + cpu_name + " -o " + dir + "/i.exr",
                       &out);
    INFO(out);
    CHECK(rc == 130);
    REQUIRE(fs::exists(dir + "/i.exr"));
    CHECK(std::stoull(read_exr_metadata(dir + "/i.exr")["caustic.units"]) >= 1);
}

TEST_CASE("--checkpoint then --resume ends with the image of an uninterrupted render; another render's checkpoint is refused", "[cli]") {
    std::string dir = test_temp_dir() + "/checkpoint";
    fs::create_directories(dir);
    std::string base = "render " + scene_path("cornell-spheres.xml") + " --algo path --width 48 --height 48 --unit-samples 1 --quiet " +
                       "--kernel-cache " + cache() + " ";
    auto units_done = [](const std::string& json) {
        std::string js = read_text(json);
        size_t at = js.find("\"units_done\": ");
        return at == std::string::npos ? 0ull : std::stoull(js.substr(at + 14));
    };
    std::string out;
    // one device: its units are finished in order, so two timed runs hold units 0 .. m - 1
    int rc = run_caustic(base + "--time 0.5 --checkpoint " + dir + "/c.bin -o " + dir + "/a.exr --stats-json " + dir + "/a.json", &out);
    INFO(out);
    REQUIRE(rc == 0);
    uint64_t first = units_done(dir + "/a.json");
    REQUIRE(first >= 1);
    rc = run_caustic(base + "--time 0.5 --resume " + dir + "/c.bin --checkpoint " + dir + "/c.bin -o " + dir + "/b.exr --stats-json " + dir +
                         "/b.json",
                     &out);
    REQUIRE(rc == 0);
    CHECK(out.find("resumed                    " + std::to_string(first) + " units") != std::string::npos);
    uint64_t both = units_done(dir + "/b.json");
    CHECK(both > first);
    rc = run_caustic(base + "--spp " + std::to_string(both) + " --devices opencl:" + std::to_string(test_device().info().index) + " -o " +
                         dir + "/whole.exr",
                     &out);
    REQUIRE(rc == 0);
    CHECK(read_image(dir + "/b.exr").rgb == read_image(dir + "/whole.exr").rgb);

    // refused, exit 2, the checkpoint left as it was: another seed, a corrupt file
    std::string before = read_text(dir + "/c.bin");
    rc = run_caustic(base + "--time 0.5 --seed 5 --resume " + dir + "/c.bin --checkpoint " + dir + "/c.bin -o " + dir + "/x.exr", &out);
    CHECK(rc == 2);
    CHECK(out.find("the seed: '0' in the checkpoint, '5' here") != std::string::npos);
    CHECK(read_text(dir + "/c.bin") == before);
    std::string corrupt = before;
    corrupt[corrupt.size() / 2] ^= 0x5a;
    { std::ofstream(dir + "/bad.bin", std::ios::binary) << corrupt; }
    rc = run_caustic(base + "--time 0.5 --resume " + dir + "/bad.bin -o " + dir + "/x.exr", &out);
    CHECK(rc == 2);
    CHECK(out.find("corrupt") != std::string::npos);
    { std::ofstream(dir + "/short.bin", std::ios::binary) << before.substr(0, 30); }
    rc = run_caustic(base + "--time 0.5 --resume " + dir + "/short.bin -o " + dir + "/x.exr", &out);
    CHECK(rc == 2);
    CHECK_FALSE(fs::exists(dir + "/x.exr"));
}

TEST_CASE("sppm's chains over two devices stop at --time with their finished passes", "[cli]") {
    std::string dir = test_temp_dir() + "/chains-time";
    fs::create_directories(dir);
    std::string cpu_name = "opencl:" + std::to_string(test_device().info().index);
    std::string out;
    int rc = run_caustic("render " + scene_path("cornell-spheres.xml") + " --algo sppm --width 32 --height 32 --photons 2000 --time 1 " +
                             "--quiet --kernel-cache " + cache() + " --devices " + cpu_name + "," + cpu_name + " -o " + dir +
                             "/s.exr --stats-json " + dir + "/s.json",
                         &out);
    INFO(out);
    REQUIRE(rc == 0);
    std::string js = read_text(dir + "/s.json");
    CHECK(js.find("\"units_done\": 2") != std::string::npos);
    CHECK(std::stoull(read_exr_metadata(dir + "/s.exr")["caustic.passes"]) >= 2);
}

TEST_CASE("ppm and sppm: a checkpoint holds their chains' states; --resume ends with the uninterrupted image", "[cli]") {
    std::string dir = test_temp_dir() + "/chains-checkpoint";
    fs::create_directories(dir);
    std::string cpu_name = "opencl:" + std::to_string(test_device().info().index);
    for (const char* algo : {"ppm", "sppm"}) {
        INFO(algo);
        const std::string d = dir + "/" + algo;
        std::string out, base;
        // stopped with both chains under way: the checkpoint holds their states (taken every
        // twentieth of a second); twice the passes where a fast machine finished them first
        int rc = 0;
        uint64_t passes = 2000, first = 0;
        for (int round = 0; round < 5; ++round, passes *= 2) {
            base = "render " + scene_path("cornell-spheres.xml") + " --algo " + algo + " --width 24 --height 24 --photons 1000 --passes " +
                   std::to_string(passes) + " --quiet --kernel-cache " + cache() + " --devices " + cpu_name + "," + cpu_name + " ";
            rc = run_caustic(base + "--time 0.3 --checkpoint-every 0.05 --checkpoint " + d + "-c.bin -o " + d + "-a.exr", &out);
            REQUIRE(rc == 0);
            first = std::stoull(read_exr_metadata(d + "-a.exr")["caustic.passes"]);
            if (first < passes) break;
        }
        INFO(out);
        REQUIRE(first < passes);
        // the resume takes --time as the checkpoint's render did (the key holds the sample count
        // --time sets); the chains end at their passes. The uninterrupted render needs none.
        rc = run_caustic(base + "--time 100 --resume " + d + "-c.bin -o " + d + "-resumed.exr", &out);
        REQUIRE(rc == 0);
        CHECK(out.find("2 chains under way") != std::string::npos);
        CHECK(read_exr_metadata(d + "-resumed.exr")["caustic.passes"] == std::to_string(passes));
        rc = run_caustic(base + "-o " + d + "-whole.exr", &out);
        REQUIRE(rc == 0);
        CHECK(read_image(d + "-resumed.exr").rgb == read_image(d + "-whole.exr").rgb);
    }
}
