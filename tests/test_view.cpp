// caustic-view: under Xvfb with Mesa, the window's framebuffer after N frames shows what the
// CLI renders with the same settings; the camera controls move the camera as documented; the
// BVH heat map debug view shows the traversal cost.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stb_image.h>

#include "render/algorithms.h"
#include "render/camera_control.h"
#include "render/image_io.h"
#include "render/session.h"
#include "test_support.h"

using namespace caustic;

TEST_CASE("the preview window shows what the CLI renders (Xvfb)", "[gui][may-skip][gui-window]") {
#ifndef CAUSTIC_VIEW_BINARY
    std::cout << "SKIP: caustic-view was not built (CAUSTIC_GUI=OFF)\n";
#else
    std::string dir = test_temp_dir() + "/view";
    std::filesystem::create_directories(dir);
    std::string scene = test_source_dir() + "/scenes/cornell-spheres.xml";
    std::string common = " --width 64 --height 48 --spp 4 --seed 2 --kernel-cache " + test_temp_dir() + "/view-cache";
    std::string out;
    int rc = run_shell("xvfb-run -a -s '-screen 0 1024x768x24' " + std::string(CAUSTIC_VIEW_BINARY) + " " + scene +
                           " --backend opencl --frames 200 --screenshot " + dir + "/view.png" + common,
                       &out);
    INFO(out);
    REQUIRE(rc == 0);
    REQUIRE(run_caustic("render " + scene + " --backend opencl --quiet -o " + dir + "/cli.png" + common, &out) == 0);
    int w1, h1, c1, w2, h2, c2;
    unsigned char* a = stbi_load((dir + "/view.png").c_str(), &w1, &h1, &c1, 3);
    unsigned char* b = stbi_load((dir + "/cli.png").c_str(), &w2, &h2, &c2, 3);
    REQUIRE(a);
    REQUIRE(b);
    REQUIRE(w1 == w2);
    REQUIRE(h1 == h2);
    double diff = 0, mean = 0;
    size_t n = (size_t)w1 * h1 * 3;
    for (size_t i = 0; i < n; ++i) {
        diff += std::abs((int)a[i] - (int)b[i]);
        mean += a[i];
    }
    stbi_image_free(a);
    stbi_image_free(b);
    CHECK(mean / n > 20.0);  // not blank
    CHECK(diff / n < 1.0);   // the same image, to within 8-bit rounding
    // --pick: the overlay's line naming the surface under a pixel, printed at exit
    rc = run_shell("xvfb-run -a -s '-screen 0 1024x768x24' " + std::string(CAUSTIC_VIEW_BINARY) + " " + scene +
                       " --backend opencl --frames 1 --pick 20 34" + common,
                   &out);
    INFO(out);
    CHECK(rc == 0);
    CHECK(out.find("under the cursor: sphere (" + scene + ":97): conductor perfect mirror (" + scene + ":100)") != std::string::npos);
#endif
}

TEST_CASE("camera controls: orbit keeps the distance, pan moves along the image plane, zoom approaches", "[gui]") {
    SceneCamera c;
    c.origin = {0, 0, 4};
    c.forward = {0, 0, -1};
    c.left = {-1, 0, 0};
    c.up = {0, 1, 0};
    c.fov_deg = 40;
    CameraControl cc(c, 4.0);
    glm::dvec3 target(0, 0, 0);
    cc.orbit(100, 30);
    CHECK(glm::length(cc.camera().origin - target) == Approx(4.0));
    CHECK(glm::dot(cc.camera().forward, glm::normalize(target - cc.camera().origin)) == Approx(1.0));
    CHECK(glm::dot(cc.camera().left, cc.camera().up) == Approx(0.0).margin(1e-9));
    cc.reset();
    cc.pan(10, 0, 100);
    CHECK(cc.camera().origin.x < 0);  // dragging right moves the camera left: the scene follows the mouse
    CHECK(cc.camera().origin.z == Approx(4.0));
    cc.reset();
    cc.zoom(1);
    CHECK(cc.camera().origin.z == Approx(3.6));
    cc.change_fov(1);
    CHECK(cc.camera().fov_deg < 40);
    cc.reset();
    cc.fly(0, 0, 1, 0.5);
    CHECK(cc.camera().origin.z < 4.0);
}

TEST_CASE("whitted offers the BVH heat map as a debug view", "[render]") {
    Scene s = load_scene(test_source_dir() + "/scenes/glass-bunny.xml");
    RenderSettings rs = render_settings("whitted").size(32, 24).spp(1);
    RenderSession session(test_device(), s, rs, "");
    session.prepare();
    auto views = session.integrator().debug_views();
    REQUIRE(views.size() == 2);
    CHECK(views[1] == "BVH heat map");
    Image heat = session.integrator().debug_view(1);
    float lo = 1, hi = 0;
    for (size_t i = 0; i < heat.rgb.size(); i += 3) { lo = std::min(lo, heat.rgb[i]); hi = std::max(hi, heat.rgb[i]); }
    CHECK(hi == Approx(1.0f));  // the costliest pixel is red
    CHECK(lo < 0.5f);           // and cheap ones are not
}

TEST_CASE("the preview answers its keys and mouse: orbit, V, 2, 3, 0, ], [, P saves, Esc quits (Xvfb + xdotool)", "[gui][may-skip][gui-keys]") {
#ifndef CAUSTIC_VIEW_BINARY
    std::cout << "SKIP: caustic-view was not built (CAUSTIC_GUI=OFF)\n";
#else
    std::string dir = test_temp_dir() + "/keys";
    std::filesystem::create_directories(dir);
    std::string out;
    int rc = run_shell("xvfb-run -a -s '-screen 0 1024x768x24' bash " + test_source_dir() + "/tests/view_keys.sh " +
                           std::string(CAUSTIC_VIEW_BINARY) + " " + test_source_dir() + "/scenes/cornell-spheres.xml " + dir + " " +
                           test_temp_dir() + "/view-cache",
                       &out);
    INFO(out);
    CHECK(rc == 0);
    auto meta = read_exr_metadata(dir + "/cornell-spheres-view-1.exr");
    CHECK(meta["caustic.algorithm"] == "path");  // key 2 switched the algorithm before P saved
    CHECK(read_exr_metadata(dir + "/cornell-spheres-view-2.exr")["caustic.algorithm"] == "pm");       // key 3
    CHECK(read_exr_metadata(dir + "/cornell-spheres-view-3.exr")["caustic.algorithm"] == "ptracer");  // key 0
    // ] after the last of the registry's order wraps to the first, [ back to the last
    CHECK(read_exr_metadata(dir + "/cornell-spheres-view-4.exr")["caustic.algorithm"] == caustic::algorithms().front().name);
    CHECK(read_exr_metadata(dir + "/cornell-spheres-view-5.exr")["caustic.algorithm"] == caustic::algorithms().back().name);
#endif
}

TEST_CASE("caustic-view refuses a reference of another size", "[gui][may-skip][gui-reference]") {
#ifndef CAUSTIC_VIEW_BINARY
    std::cout << "SKIP: caustic-view was not built (CAUSTIC_GUI=OFF)\n";
#else
    std::string out;
    int rc = run_shell(std::string(CAUSTIC_VIEW_BINARY) + " " + test_source_dir() + "/scenes/cornell-box.xml --width 32 --height 32 --reference " +
                           test_source_dir() + "/scenes/refs/cornell-box-64.exr 2>&1",
                       &out);
    CHECK(rc == 2);
    CHECK(out.find("the reference is 64x64, the render 32x32") != std::string::npos);
#endif
}

TEST_CASE("the preview stays responsive with every algorithm: frame intervals at 256^2 on PoCL (Xvfb)", "[gui][may-skip][gui-frames]") {
#ifndef CAUSTIC_VIEW_BINARY
    std::cout << "SKIP: caustic-view was not built (CAUSTIC_GUI=OFF)\n";
#else
    // a frame is one launch of about 30 ms (a chunk of pixels or photon paths): what the window
    // waits for before it sees a camera move. The bound is loose (a busy machine); the figures go
    // to docs/benchmarks.md. A whole pass per frame took seconds here.
    std::string dir = test_temp_dir() + "/view-frames";
    std::filesystem::create_directories(dir);
    std::string scene = test_source_dir() + "/scenes/cornell-spheres.xml";
    for (const char* algo : {"whitted", "path", "pm", "pm_direct", "pm_accurate", "fg1", "ptracer", "ppm", "sppm", "pppm"}) {
        std::string log = dir + "/" + algo + ".csv", out;
        int rc = run_shell("xvfb-run -a -s '-screen 0 1024x768x24' " + std::string(CAUSTIC_VIEW_BINARY) + " " + scene +
                               " --backend opencl --algo " + algo + " --width 256 --height 256 --spp 100000 --passes 100000" +
                               " --frames 24 --frame-log " + log + " --no-warnings --kernel-cache " + test_temp_dir() + "/view-cache",
                           &out);
        INFO(algo << ": " << out);
        REQUIRE(rc == 0);
        std::ifstream in(log);
        std::string line;
        std::getline(in, line);
        CHECK(line == "frame,seconds,interval_ms,stage");
        std::vector<double> intervals;
        while (std::getline(in, line)) {
            auto b = line.find(',', line.find(',') + 1);
            double ms = std::atof(line.substr(b + 1).c_str());
            if (std::atoi(line.c_str()) > 0) intervals.push_back(ms);
        }
        REQUIRE(intervals.size() >= 20);
        std::sort(intervals.begin(), intervals.end());
        double p95 = intervals[(size_t)(0.95 * intervals.size())];
        WARN(algo << ": 95th percentile of " << intervals.size() << " frame intervals " << p95 << " ms, median "
                  << intervals[intervals.size() / 2] << " ms");
        CHECK(p95 < 250.0);
    }
#endif
}
