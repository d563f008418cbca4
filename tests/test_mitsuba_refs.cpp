// caustic's path tracer against Mitsuba 3.9.1's images of the same scene files (tests/data/mitsuba/,
// 32 x 32, made by scripts/mitsuba-refs.py: Mitsuba is not run here). The thorough comparisons,
// at 128 x 128 with the noise of both renderers measured, are docs/accuracy.md's; this holds every
// later change to what they found: the image mean, and the mean of each 8 x 8-pixel tile.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "render/algorithms.h"
#include "render/image_io.h"
#include "render/session.h"
#include "scene/scene.h"
#include "test_support.h"

using namespace caustic;

TEST_CASE("the path tracer renders each shipped scene as Mitsuba 3 does: image and tile means against its references", "[render]") {
    namespace fs = std::filesystem;
    std::vector<fs::path> refs;
    for (const auto& e : fs::directory_iterator(test_source_dir() + "/tests/data/mitsuba"))
        if (e.path().extension() == ".exr") refs.push_back(e.path());
    std::sort(refs.begin(), refs.end());
    REQUIRE(refs.size() >= 11);
    const int n = 32, tile = 8;
    for (const fs::path& ref_path : refs) {
        std::string name = ref_path.stem().string() + ".xml";
        INFO(name);
        Image ref = read_image(ref_path.string());
        REQUIRE((ref.width == n && ref.height == n));
        Scene scene = load_scene(test_source_dir() + "/scenes/" + name);
        // 2,048 spp (the worst tile of 1,024 was 5% off in conductors.xml; at 2,048 every scene's
        // worst is within 1.7%); envmap.xml's sun reaches the floor through the glass by BSDF
        // samples alone, and its image mean swung by 5% at 1,024 spp: 16,384 there (worst tile 4.8%)
        uint32_t spp = name == "envmap.xml" ? 16384 : 2048;
        Image img = render_image(test_device(), scene, render_settings(reference_algorithm().name).size(n).spp(spp).seed(3));
        // per channel over the image, then over each tile's pixels and channels
        glm::dvec3 mean = image_mean(img), ref_mean = image_mean(ref);
        for (int c = 0; c < 3; ++c) {
            INFO("channel " << c << ": " << mean[c] << " against Mitsuba's " << ref_mean[c]);
            CHECK(mean[c] == Approx(ref_mean[c]).epsilon(0.02));
        }
        double image = (ref_mean.x + ref_mean.y + ref_mean.z) / 3.0, worst = 0.0;
        for (int ty = 0; ty < n / tile; ++ty)
            for (int tx = 0; tx < n / tile; ++tx) {
                double a = 0.0, b = 0.0;
                for (int y = ty * tile; y < (ty + 1) * tile; ++y)
                    for (int x = tx * tile; x < (tx + 1) * tile; ++x)
                        for (int c = 0; c < 3; ++c) {
                            size_t i = ((size_t)y * n + x) * 3 + c;
                            a += img.rgb[i];
                            b += ref.rgb[i];
                        }
                a /= tile * tile * 3;
                b /= tile * tile * 3;
                // relative, or against 5% of the image's mean where a tile is darker than that
                worst = std::max(worst, std::fabs(a - b) / std::max(b, 0.05 * image));
            }
        INFO("the worst 8 x 8 tile is " << worst * 100 << "% off");
        CHECK(worst < 0.06);
    }
}
