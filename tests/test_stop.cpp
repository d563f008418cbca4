// Stopping on time and on Ctrl-C, and nothing written to a place that cannot take it. These check
// the mechanism by counts (launches after the stop, launches in flight, exit codes, images), not
// by timings, so a busy machine cannot fail them; the wall-clock smoke tests have bounds ten
// times what the work takes.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "render/image_io.h"
#include "render/session.h"
#include "scene/scene.h"
#include "test_support.h"

using namespace caustic;
namespace fs = std::filesystem;

namespace {

std::string scene_path(const std::string& name) { return test_source_dir() + "/scenes/" + name; }
std::string cache_flag() { return " --kernel-cache " + test_temp_dir() + "/stop-cache"; }

std::string read_file(const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// A number of --stats-json's flat object ("key": value); NaN when absent.
double json_number(const std::string& json, const std::string& key) {
    auto at = json.find("\"" + key + "\": ");
    if (at == std::string::npos) return NAN;
    return std::atof(json.c_str() + at + key.size() + 4);
}

bool finite_image(const Image& img) {
    if (img.rgb.empty()) return false;
    for (float v : img.rgb)
        if (!std::isfinite(v)) return false;
    return true;
}

const char* const kAlgorithms[] = {"whitted", "path", "pm", "pm_direct", "pm_accurate", "fg1", "ptracer", "ppm", "sppm", "pppm"};

}  // namespace

TEST_CASE("every algorithm stops at --time: no launch after the deadline, at most two in flight", "[stop]") {
    // at 64^2 none of them is done in 0.5 s (--time alone renders until the time is up)
    std::string dir = test_temp_dir() + "/stop-time";
    fs::create_directories(dir);
    for (const char* algo : kAlgorithms) {
        std::string out, json = dir + "/" + algo + ".json", exr = dir + "/" + algo + ".exr";
        std::string extra = std::string(algo) == "ptracer" ? "" : " --photons 20000";  // ptracer's --photons: its paths in all
        if (std::string(algo) == "pm_accurate" || std::string(algo) == "fg1") extra += " -D final_gather_rays=16";
        int rc = run_caustic("render " + scene_path("cornell-spheres.xml") + " --width 64 --height 64 --time 0.5 --quiet --algo " + algo +
                                 extra + " --stats-json " + json + " -o " + exr + cache_flag(),
                             &out);
        INFO(algo << ": " << out);
        REQUIRE(rc == 0);
        std::string stats = read_file(json);
        INFO(stats);
        CHECK(json_number(stats, "launches_after_deadline") <= 1);
        CHECK(json_number(stats, "max_in_flight") <= 2);
        CHECK(json_number(stats, "max_in_flight") >= 1);
        CHECK(json_number(stats, "launches") >= 1);
        CHECK(json_number(stats, "longest_launch_seconds") >= 0);
        CHECK(json_number(stats, "seconds") >= 0.5);
        CHECK(finite_image(read_image(exr)));
    }
}

TEST_CASE("--stats-json counts the photon paths of every photon algorithm; pppm's are passes x --photons", "[stop]") {
    std::string dir = test_temp_dir() + "/stop-photons";
    fs::create_directories(dir);
    struct Case { const char* algo; const char* args; uint64_t photons; };
    // pm_accurate traces its global map and its caustic map (caustic_photons 0: as many)
    for (const Case& c : {Case{"pppm", "--passes 3 --photons 5000", 15000}, Case{"ppm", "--passes 2 --photons 3000", 6000},
                          Case{"sppm", "--passes 2 --photons 3000", 6000}, Case{"pm", "--spp 1 --photons 4000", 4000},
                          Case{"pm_direct", "--spp 1 --photons 4000", 4000},
                          Case{"pm_accurate", "--spp 1 --photons 4000 -D final_gather_rays=4", 8000},
                          Case{"ptracer", "--photons 4096", 4096}}) {
        std::string out, json = dir + "/" + c.algo + ".json";
        int rc = run_caustic("render " + scene_path("cornell-spheres.xml") + " --width 32 --height 32 --quiet --algo " + c.algo + " " +
                                 c.args + " --stats-json " + json + " -o " + dir + "/" + c.algo + ".png" + cache_flag(),
                             &out);
        INFO(c.algo << ": " << out);
        REQUIRE(rc == 0);
        CHECK(json_number(read_file(json), "photons") == (double)c.photons);
    }
}

TEST_CASE("a stage split into chunks gives the image of one launch, bit for bit", "[stop]") {
    // pixels (the camera integrators, the eye pass, the estimates, the final gather) and photon
    // paths (photon maps, ppm's and sppm's passes, the light tracer) in launches of 100 items,
    // against launches of every item at once
    Scene scene = load_scene(scene_path("cornell-spheres.xml"), {});
    struct Case { const char* algo; std::map<std::string, std::string> params; };
    for (const Case& c : {Case{"path", {}}, Case{"pm", {}}, Case{"pm_accurate", {{"final_gather_rays", "8"}}}, Case{"ppm", {}},
                          Case{"sppm", {}}, Case{"pppm", {}}, Case{"ptracer", {}}}) {
        RenderSettings s = render_settings(c.algo).size(24).passes(2).photons(3000).params(c.params).default_depth();
        s.launch_items = 1u << 30;
        Image whole = render_image(test_device(), scene, s, nullptr, test_temp_dir() + "/stop-chunk-cache");
        s.launch_items = 100;
        Image chunked = render_image(test_device(), scene, s, nullptr, test_temp_dir() + "/stop-chunk-cache");
        INFO(c.algo);
        REQUIRE(whole.rgb.size() == chunked.rgb.size());
        CHECK(whole.rgb == chunked.rgb);
        CHECK(mean_value(whole) > 0.0);
    }
}

TEST_CASE("a reset in the middle of a chunked stage starts the sample over (the preview's camera moved)", "[stop]") {
    // stop in the middle of the stage named, reset the camera, render to the end: the image of a
    // render that was never reset
    Scene scene = load_scene(scene_path("cornell-spheres.xml"), {});
    struct Case { const char* algo; const char* stage; };
    for (const Case& c : {Case{"path", "render_camera"}, Case{"pm", "hit_point_estimate"}, Case{"pm_accurate", "final_gather"},
                          Case{"pm_accurate", "caustic_estimate"}, Case{"sppm", "ppm_photons"}, Case{"ptracer", "light_trace"}}) {
        RenderSettingsBuilder b = render_settings(c.algo).size(24).passes(2).photons(3000);
        if (std::string(c.algo) == "pm_accurate") b.param("final_gather_rays", "4");
        RenderSettings s = b.default_depth();
        s.launch_items = 64;
        std::string cache = test_temp_dir() + "/stop-chunk-cache";
        Image straight = render_image(test_device(), scene, s, nullptr, cache);
        RenderSession session(test_device(), scene, s, cache);
        session.prepare();
        Integrator& integ = session.integrator();
        bool reached = false;
        for (int i = 0; i < 10000 && !reached; ++i) {
            reached = integ.progress().stage == c.stage;
            integ.iterate();  // the stage's first chunk, when reached
        }
        INFO(c.algo << " at " << c.stage);
        REQUIRE(reached);
        integ.iterate();  // a second chunk: the stage is under way
        integ.reset(ResetScope::Camera);
        while (integ.iterate()) {}
        CHECK(integ.image().rgb == straight.rgb);
    }
}

TEST_CASE("a render cut short by a stop is the render of the samples and passes it completed, bit for bit", "[stop]") {
    // what is written after a stop must be what a render of the completed samples or passes writes:
    // no part of a pass cut short counts
    Scene scene = load_scene(scene_path("cornell-spheres.xml"), {});
    std::string cache = test_temp_dir() + "/stop-chunk-cache";
    for (const char* algo : kAlgorithms) {
        RenderSettingsBuilder b = render_settings(algo).size(24).passes(4).photons(3000);
        if (std::string(algo) == "pm_accurate" || std::string(algo) == "fg1") b.param("final_gather_rays", "4");
        if (std::string(algo) == "ptracer") b.photons(0);  // --spp passes of the film
        RenderSettings s = b.default_depth();
        s.launch_items = 64;
        // once the first sample or pass is in, a stop some launches later: inside the next one,
        // early (its first stage) or later (photons traced, an estimate under way)
        for (uint64_t later : {3u, 15u, 30u}) {
            RenderSession cut(test_device(), scene, s, cache);
            cut.prepare();
            LaunchWindow& window = cut.device().launches();
            window.reset_stats();
            uint64_t stop_at = ~0ull;
            window.set_stop([&] { return window.stats().launches >= stop_at; });
            bool cancelled = false;
            try {
                while (cut.integrator().iterate())
                    if (stop_at == ~0ull && cut.integrator().progress().spp >= 1) stop_at = window.stats().launches + later;
            } catch (const LaunchCancelled&) {
                cancelled = true;
            }
            window.set_stop(nullptr);
            Progress p = cut.integrator().progress();
            Image image = cut.integrator().image();
            INFO(algo << ": stopped after " << window.stats().launches << " launches, " << p.spp << " spp, " << p.passes << " passes");
            if (!cancelled) continue;  // the render ended first: nothing cut
            CHECK(window.stats().after_stop <= 1);  // the launch that made the count stops the next
            REQUIRE(p.spp > 0);
            REQUIRE(p.spp < 4);
            RenderSettings done = s;
            done.spp = (uint32_t)p.spp;
            done.passes = p.passes ? (uint32_t)p.passes : 0u;
            Image same = render_image(test_device(), scene, done, nullptr, cache);
            CHECK(image.rgb == same.rgb);
        }
    }
}

TEST_CASE("a debug view between two chunks leaves the image as it is", "[stop]") {
    Scene scene = load_scene(scene_path("cornell-spheres.xml"), {});
    RenderSettings s = render_settings("path").size(24).spp(2).default_depth();
    s.launch_items = 64;
    std::string cache = test_temp_dir() + "/stop-chunk-cache";
    Image straight = render_image(test_device(), scene, s, nullptr, cache);
    RenderSession session(test_device(), scene, s, cache);
    session.prepare();
    while (session.integrator().iterate()) session.integrator().debug_view(1);  // the BVH heat map
    CHECK(session.integrator().image().rgb == straight.rgb);
}

TEST_CASE("a place that cannot be written is refused before any kernel is built or launched", "[stop]") {
    std::string dir = test_temp_dir() + "/stop-unwritable";
    fs::create_directories(dir);
    // root passes every permission check of a folder, not the creation of a file in /proc
    std::string bad = "/proc/caustic-x.png";
    if (geteuid() != 0) {
        fs::create_directories(dir + "/ro");
        fs::permissions(dir + "/ro", fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read | fs::perms::group_exec |
                                          fs::perms::others_read | fs::perms::others_exec);
        bad = dir + "/ro/x.png";
    }
    std::string bad_dir = fs::path(bad).parent_path().string();
    std::string good = dir + "/good.exr";
    {
        std::ofstream f(good);
        f << "left alone";
    }
    std::string ref = test_temp_dir() + "/stop-ref.exr";
    write_image(ref, Image{16, 16, std::vector<float>(16 * 16 * 3, 0.5f)}, {}, 0.0);
    std::string base = "render " + scene_path("cornell-box.xml") + " --width 16 --height 16 --spp 1 --kernel-cache " + dir + "/cache ";
    for (const std::string& args : {"-o " + good + " -o " + bad, "-o " + good + " --stats-json " + bad_dir + "/x.json",
                                    "-o " + good + " --reference " + ref + " --error-log " + bad_dir + "/x.csv"}) {
        std::string out;
        int rc = run_caustic(base + args, &out);
        INFO(args << ": " << out);
        CHECK(rc == 2);
        CHECK(out.find(bad_dir) != std::string::npos);             // names the file
        CHECK(out.find("cannot be written: ") != std::string::npos);  // and the OS's reason
        CHECK(out.find("compiling kernels") == std::string::npos);
        CHECK(out.find("caustic render:") == std::string::npos);  // no summary: nothing rendered
        CHECK(read_file(good) == "left alone");
        CHECK((!fs::exists(dir + "/cache") || fs::is_empty(dir + "/cache")));
    }
    for (auto& e : fs::directory_iterator(dir)) CHECK(e.path().filename().string().find(".tmp") == std::string::npos);
    // the other commands' files likewise
    std::string out;
    CHECK(run_caustic("compare " + ref + " " + ref + " --map " + bad, &out) == 2);
    CHECK(run_caustic("bench tables " + scene_path("cornell-box.xml") + " --tables 1 --csv " + bad_dir + "/t.csv", &out) == 2);
    CHECK(out.find("cannot be written: ") != std::string::npos);
    CHECK(run_caustic("bench convergence " + scene_path("cornell-box.xml") + " --algos path --time 1 --reference " + ref + " --out " +
                          bad_dir + "/conv",
                      &out) == 2);
    CHECK(out.find("compiling kernels") == std::string::npos);
}

namespace {

// Runs `args` in the background (with `env` in front), sends the signal after `after` seconds and
// waits: the exit code and the seconds from the signal to the exit.
std::pair<int, double> interrupt_after(const std::string& args, double after, std::string* out, const std::string& signal = "INT",
                                       const std::string& env = "") {
    std::string script = "exec 2>&1; " + env + caustic_binary() + " " + args + " & pid=$!; sleep " + std::to_string(after) +
                         "; s=$(date +%s%N); kill -" + signal + " $pid; wait $pid; rc=$?; e=$(date +%s%N); echo \"rc=$rc ns=$((e - s))\"";
    run_shell(script, out);
    auto at = out->rfind("rc=");
    if (at == std::string::npos) return {-1, 1e9};
    int rc = std::atoi(out->c_str() + at + 3);
    auto ns = out->find("ns=", at);
    return {rc, ns == std::string::npos ? 1e9 : std::atof(out->c_str() + ns + 3) * 1e-9};
}

}  // namespace

TEST_CASE("--time and Ctrl-C end a render promptly, one algorithm of each family (wall clock, loose bounds)", "[stop]") {
    std::string dir = test_temp_dir() + "/stop-smoke";
    fs::create_directories(dir);
    for (const char* algo : {"path", "pm", "sppm", "ptracer"}) {
        std::string args = "render " + scene_path("cornell-spheres.xml") + " --width 64 --height 64 --quiet --algo " + algo +
                           (std::string(algo) == "ptracer" ? "" : " --photons 20000") + cache_flag();
        std::string out;
        // the kernels are built (and cached) first: the bounds are for the render
        REQUIRE(run_caustic(args + " --spp 1 --passes 1 -o " + dir + "/warm.png", &out) == 0);
        auto t0 = std::chrono::steady_clock::now();
        int rc = run_caustic(args + " --time 1 -o " + dir + "/t.png", &out);
        double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        INFO(algo << ": " << out);
        CHECK(rc == 0);
        CHECK(wall < 10.0);
        std::string json = dir + "/" + std::string(algo) + "-int.json", exr = dir + "/" + std::string(algo) + "-int.exr";
        auto [code, seconds] = interrupt_after(args + " --time 600 --stats-json " + json + " -o " + exr, 2.0, &out);
        INFO(out);
        CHECK(code == 130);
        CHECK(seconds < 5.0);
        std::string stats = read_file(json);
        CHECK(stats.find("\"interrupted\": true") != std::string::npos);
        CHECK(json_number(stats, "launches_after_deadline") <= 1);
        CHECK(json_number(stats, "max_in_flight") <= 2);
        CHECK(finite_image(read_image(exr)));
    }
    // SIGTERM: the process ends at once, and the files it had claimed leave no temporary behind
    std::string out, term = dir + "/term";
    fs::create_directories(term);
    auto [code, seconds] = interrupt_after("render " + scene_path("cornell-spheres.xml") + " --width 64 --height 64 --quiet --time 600" +
                                               cache_flag() + " -o " + term + "/x.png --stats-json " + term + "/x.json",
                                           2.0, &out, "TERM");
    CHECK(code == 143);
    CHECK(seconds < 5.0);
    CHECK(fs::is_empty(term));
    // Ctrl-C while the kernels compile: nothing has accumulated, so nothing is written, and an
    // earlier image of that name stays as it was
    std::string keep = dir + "/keep.png";
    {
        std::ofstream f(keep);
        f << "an earlier image";
    }
    std::tie(code, seconds) = interrupt_after("render " + scene_path("cornell-box.xml") + " --width 16 --height 16 --kernel-cache off -o " +
                                                  keep,
                                              0.3, &out, "INT", "POCL_CACHE_DIR=$(mktemp -d) ");
    INFO(out);
    CHECK(code == 130);
    CHECK(out.find("no output written") != std::string::npos);
    CHECK(read_file(keep) == "an earlier image");
}

TEST_CASE("--time with an error log renders for the time given, the errors' time left out", "[stop]") {
    std::string dir = test_temp_dir() + "/stop-errorlog";
    fs::create_directories(dir);
    std::string ref = dir + "/ref.exr", json = dir + "/s.json", out;
    write_image(ref, Image{128, 128, std::vector<float>(128 * 128 * 3, 0.5f)}, {}, 0.0);
    int rc = run_caustic("render " + scene_path("cornell-box.xml") + " --width 128 --height 128 --algo path --time 1 --quiet --reference " +
                             ref + " --error-log " + dir + "/e.csv --stats-json " + json + " -o " + dir + "/x.png" + cache_flag(),
                         &out);
    INFO(out);
    REQUIRE(rc == 0);
    std::string stats = read_file(json);
    CHECK(json_number(stats, "seconds") >= 1.0);
    CHECK(json_number(stats, "launches_after_deadline") <= 1);
    CHECK(read_file(dir + "/e.csv").rfind("seconds,passes", 0) == 0);
}
