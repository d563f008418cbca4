// The photon mappers' debug views: each is drawn (not blank, not the image) and changes with the
// option it shows.
#include <catch2/catch.hpp>

#include <algorithm>

#include "common/prelude_cpp.h"
#include "render/image_io.h"
#include "render/photon/photon_mapper.h"
#include "render/session.h"
#include "test_support.h"

using namespace caustic;

namespace {

// Renders cornell-spheres at 48x48 with the given parameters and returns the named view (of
// pixel (x, y) where the view has one; the image itself in *image).
Image view_of(const std::string& algo, const std::string& view, std::map<std::string, std::string> params, int x = -1,
              int y = -1, Image* image = nullptr) {
    RenderSettings s = render_settings(algo).size(48).spp(1).photons(20000);
    s.params = params;
    bool gathers = algo == "pm_accurate" || algo == "fg1";
    if (gathers && !s.params.count("final_gather_rays")) s.params["final_gather_rays"] = "4";
    RenderSession session(test_device(), load_scene(test_source_dir() + "/scenes/cornell-spheres.xml"), s, "");
    session.prepare();
    Integrator& integ = session.integrator();
    while (integ.iterate()) {}
    std::vector<std::string> views = integ.debug_views();
    auto it = std::find(views.begin(), views.end(), view);
    REQUIRE(it != views.end());
    integ.set_debug_pixel(x, y);
    if (image) *image = integ.image();
    return integ.debug_view((int)(it - views.begin()));
}

double difference(const Image& a, const Image& b) {
    double d = 0;
    for (size_t i = 0; i < a.rgb.size(); ++i) d += std::fabs(a.rgb[i] - b.rgb[i]);
    return d / a.rgb.size();
}

int count_colour(const Image& img, float r, float g, float b) {
    int n = 0;
    for (size_t p = 0; p < img.rgb.size() / 3; ++p)
        n += img.rgb[3 * p] == r && img.rgb[3 * p + 1] == g && img.rgb[3 * p + 2] == b;
    return n;
}

}  // namespace

TEST_CASE("debug views: photons, density and structure are drawn and follow their options", "[photon][render]") {
    // photons: the global map's against the caustic map's (fewer, under the glass sphere)
    Image global = view_of("pm_accurate", "photons", {{"debug_map", "global"}});
    Image caustic = view_of("pm_accurate", "photons", {{"debug_map", "caustic"}});
    int bright_global = 0, bright_caustic = 0;
    for (size_t p = 0; p < global.rgb.size() / 3; ++p) {
        bright_global += std::max({global.rgb[3 * p], global.rgb[3 * p + 1], global.rgb[3 * p + 2]}) == 1.0f;
        bright_caustic += std::max({caustic.rgb[3 * p], caustic.rgb[3 * p + 1], caustic.rgb[3 * p + 2]}) == 1.0f;
    }
    INFO("pixels with a photon: global " << bright_global << ", caustic " << bright_caustic);
    CHECK(bright_global > 500);
    CHECK(bright_caustic > 10);
    CHECK(bright_caustic < bright_global);
    // density: a small search radius leaves most of k unfound (red), a large one finds it (green)
    Image tight = view_of("pm", "density", {{"max_radius", "0.005"}});
    Image wide = view_of("pm", "density", {{"max_radius", "0.5"}});
    CHECK(count_colour(tight, 1, 0, 0) > 1000);
    CHECK(count_colour(wide, 0, 1, 0) > 1000);
    CHECK(count_colour(wide, 1, 0, 0) < count_colour(tight, 1, 0, 0));
    // structure: finer grids draw more cell edges; the KD-tree draws its leaves
    Image coarse = view_of("pm", "structure", {{"grid_cells", "8"}});
    Image fine = view_of("pm", "structure", {{"grid_cells", "64"}});
    Image kd = view_of("pm", "structure", {{"structure", "kdtree"}});
    Image plain = view_of("pm", "image", {{"grid_cells", "8"}});
    CHECK(difference(coarse, plain) > 0.01);
    CHECK(difference(fine, coarse) > 0.01);
    CHECK(difference(kd, plain) > 0.01);
}

TEST_CASE("caustic render --debug-view writes the view, refuses an unknown one", "[cli]") {
    std::string out, dir = test_temp_dir();
    std::string base = "render " + test_source_dir() + "/scenes/cornell-spheres.xml --width 24 --height 24 --spp 1 --photons 5000 --quiet ";
    CHECK(run_caustic(base + "--algo pm --debug-view voronoi -o " + dir + "/voronoi.exr", &out) == 0);
    CHECK(run_caustic(base + "--algo pm --debug-view structure -o " + dir + "/structure.exr", &out) == 0);
    Image v = read_image(dir + "/voronoi.exr"), s = read_image(dir + "/structure.exr");
    CHECK(v.width == 24);
    CHECK(v.rgb != s.rgb);
    CHECK(run_caustic(base + "--algo pm --debug-view nonsense -o " + dir + "/n.exr", &out) == 2);
    CHECK(out.find("'nonsense' is not a view of pm (photons, density, structure, or voronoi)") != std::string::npos);
    CHECK(run_caustic(base + "--algo path --debug-view voronoi -o " + dir + "/n.exr", &out) == 2);
}

TEST_CASE("debug views: gather draws the gather rays of the chosen pixel and follows the sampling", "[photon][render]") {
    auto gather_view = [](const std::string& algo, int x, int y, const std::string& sampling) {
        Image image;
        Image view = view_of(algo, "gather", {{"final_gather_rays", "16"}, {"gather_sampling", sampling}}, x, y, &image);
        return std::make_pair(view, image);
    };
    auto [left, image] = gather_view("pm_accurate", 12, 30, "random");
    // drawn: the rays (green where they met a diffuse surface) over the dimmed image
    int green = 0;
    for (size_t p = 0; p < left.rgb.size() / 3; ++p) green += left.rgb[3 * p + 1] == 1.0f && left.rgb[3 * p] < 0.2f;
    INFO(green << " green pixels");
    CHECK(green > 20);
    CHECK(difference(left, image) > 0.01);
    // another pixel, another fan of rays; another sampling, other directions from the same pixel
    Image right = gather_view("pm_accurate", 36, 30, "random").first;
    Image stratified = gather_view("pm_accurate", 12, 30, "stratified").first;
    CHECK(difference(left, right) > 0.01);
    CHECK(difference(left, stratified) > 0.005);
    // fg1 has the view too (no photon map)
    Image fg1 = gather_view("fg1", 12, 30, "random").first;
    CHECK(difference(fg1, image) > 0.01);
}
