// Instancing (Mitsuba 3.9.1's shapegroup and instance): a group's shapes stored once and shown by
// each instance through its transform. An instanced scene renders as its flattened copy (every
// instance's shapes written out with the composed transforms) for every algorithm; mirrored
// instances keep their normals outwards; a thousand instances of a big mesh cost the mesh once;
// what Mitsuba refuses is refused with the file and the line.
#include <catch2/catch.hpp>

#include <cmath>

#include "common/input_error.h"
#include "render/algorithms.h"
#include "render/metrics.h"
#include "render/session.h"
#include "scene/gpu_scene.h"
#include "scene/scene.h"
#include "test_support.h"

using namespace caustic;

namespace {

// A group's shapes: a cube, a sphere and a disk, each with its own transform (operations inside
// <transform name="to_world">), diffuse, or the sphere glass and the disk a mirror; and four
// instances: moved, turned and scaled, mirrored (a negative determinant) and upside down. No face
// ends up perpendicular to z: there the tangent frame a BSDF is sampled in (make_basis) flips with
// the sign of the normal's z, which rounding decides, and the two copies would draw other
// directions from the same numbers (both right, but not the same paths).
struct Member { std::string open, ops, diffuse, specular; };
const Member kMembers[] = {
    {"<shape type=\"cube\">", "<scale value=\"0.3\"/><rotate y=\"1\" angle=\"20\"/><translate y=\"0.3\"/>",
     "<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0.7, 0.5, 0.3\"/></bsdf>", ""},
    {"<shape type=\"sphere\">", "<scale value=\"0.25\"/><translate x=\"0.55\" y=\"0.25\"/>",
     "<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0.3, 0.6, 0.4\"/></bsdf>", "<bsdf type=\"dielectric\"/>"},
    {"<shape type=\"disk\">", "<scale x=\"0.3\" y=\"0.2\"/><rotate x=\"1\" angle=\"-70\"/><translate x=\"-0.5\" y=\"0.2\"/>",
     "<bsdf type=\"twosided\"><bsdf type=\"diffuse\"/></bsdf>", "<bsdf type=\"conductor\"/>"},
};
const char* kInstances[] = {
    "<translate x=\"-0.6\" y=\"-1\" z=\"0.2\"/>",
    "<rotate y=\"1\" angle=\"65\"/><scale value=\"0.8\"/><translate x=\"0.5\" y=\"-1\" z=\"-0.3\"/>",
    "<scale x=\"-1\"/><rotate y=\"1\" angle=\"-25\"/><translate x=\"0.1\" y=\"-1\" z=\"0.6\"/>",
    "<rotate z=\"1\" angle=\"180\"/><scale value=\"0.6\"/><translate x=\"-0.2\" y=\"0.9\" z=\"-0.4\"/>",
};

// A closed box with a disk light (one primitive: a light's primitives are listed in the BVH's leaf
// order, which differs between the two copies and would change which one a sample picks), and a
// small glass ball and mirror in a corner outside any group, so that every variant of the test
// compiles the same kernels (their features: a build per algorithm, not four).
std::string box_scene(const std::string& name, const std::string& shapes, int size) {
    return write_temp_file(name, "<scene version=\"3.0.0\">\n"
                                 "<sensor type=\"perspective\"><float name=\"fov\" value=\"80\"/><transform name=\"to_world\">"
                                 "<lookat origin=\"0,0,0.98\" target=\"0,0,0\" up=\"0,1,0\"/></transform>"
                                 "<film type=\"hdrfilm\"><integer name=\"width\" value=\"" + std::to_string(size) +
                                 "\"/><integer name=\"height\" value=\"" + std::to_string(size) + "\"/></film></sensor>\n"
                                 "<shape type=\"cube\"><boolean name=\"flip_normals\" value=\"true\"/><transform name=\"to_world\"><scale value=\"1.01\"/></transform>"
                                 "<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0.6\"/></bsdf></shape>\n"
                                 "<shape type=\"disk\"><transform name=\"to_world\"><scale value=\"0.3\"/><rotate x=\"1\" angle=\"90\"/>"
                                 "<translate y=\"0.99\"/></transform><emitter type=\"area\"><rgb name=\"radiance\" value=\"15\"/></emitter></shape>\n"
                                 "<shape type=\"sphere\"><point name=\"center\" x=\"0.85\" y=\"0.85\" z=\"-0.85\"/><float name=\"radius\" value=\"0.1\"/>"
                                 "<bsdf type=\"dielectric\"/></shape>\n"
                                 "<shape type=\"disk\"><transform name=\"to_world\"><scale value=\"0.1\"/><translate x=\"-0.85\" y=\"0.85\" z=\"-1\"/></transform>"
                                 "<bsdf type=\"conductor\"/></shape>\n" +
                                 shapes + "</scene>\n");
}

const std::string& material(const Member& m, bool specular) { return specular && !m.specular.empty() ? m.specular : m.diffuse; }

// The scene with a shapegroup and its instances, and its flattened copy.
std::string instanced(int size, bool specular) {
    std::string group = "<shape type=\"shapegroup\" id=\"g\">\n";
    for (const Member& m : kMembers)
        group += "  " + m.open + "<transform name=\"to_world\">" + m.ops + "</transform>" + material(m, specular) + "</shape>\n";
    group += "</shape>\n";
    for (const char* t : kInstances)
        group += "<shape type=\"instance\"><ref id=\"g\"/><transform name=\"to_world\">" + std::string(t) + "</transform></shape>\n";
    return box_scene(std::string("instanced-") + (specular ? "s" : "d") + ".xml", group, size);
}
std::string flattened(int size, bool specular) {
    std::string shapes;
    for (const char* t : kInstances)
        for (const Member& m : kMembers)
            shapes += m.open + "<transform name=\"to_world\">" + m.ops + t + "</transform>" + material(m, specular) + "</shape>\n";
    return box_scene(std::string("flattened-") + (specular ? "s" : "d") + ".xml", shapes, size);
}

}  // namespace

TEST_CASE("an instanced scene renders as its flattened copy, mirrored instances included, for every algorithm", "[render]") {
    // diffuse members: the same paths from the same seed but for the transforms' rounding, which
    // moves a sample only where a ray grazes an edge; glass and a mirror: a path through them
    // that rounding sends the other way may carry a caustic (a heavy-tailed difference), so
    // those are held to the means and a looser relMSE
    const int n = 24;
    for (bool specular : {false, true}) {
        INFO((specular ? "a glass sphere and a mirror disk" : "diffuse members"));
        Scene a = load_scene(instanced(n, specular)), b = load_scene(flattened(n, specular));
        REQUIRE(a.instances.size() == 4);
        REQUIRE(b.instances.empty());
        // the group's shapes are stored once
        CHECK(a.shapes.size() == 4 + 3);
        CHECK(b.shapes.size() == 4 + 12);
        for (const AlgorithmInfo& alg : algorithms()) {
            INFO(alg.name);
            RenderSettings s = render_settings(alg.name).size(n).spp(8).passes(8).photons(20000).max_depth(6);
            Image ia = render_image(test_device(), a, s), ib = render_image(test_device(), b, s);
            double ma = mean_value(ia), mb = mean_value(ib);
            ErrorMetrics e = compute_metrics(ia, ib);
            INFO("means " << ma << " and " << mb << ", relMSE " << e.relmse);
            REQUIRE(mb > 0.01);
            CHECK(std::fabs(ma / mb - 1.0) < (specular ? 3e-3 : 1e-3));
            // the photon methods' searches may swap a photon at the edge of a k-nearest set, which
            // rounding decides too: a little looser for them than for the path tracer
            bool reference = alg.name == std::string(reference_algorithm().name);
            CHECK(e.relmse < (specular ? 1e-3 : reference ? 1e-5 : 5e-5));
        }
    }
}

TEST_CASE("a thousand instances of a big mesh cost the mesh once, their records and the top-level BVH", "[scene]") {
    // a 100,000-triangle grid in a group, and 1,000 instances of it
    Scene s = test_scene(16, 16, {0, 0, 60}, {0, 0, 0}, 40);
    int mat = add_diffuse(s, glm::vec3(0.5f));
    SceneShape grid;
    grid.origin = "grid";
    grid.type = "grid";
    grid.material = mat;
    const int w = 250, h = 200;  // 2 x 250 x 200 triangles
    for (int y = 0; y <= h; ++y)
        for (int x = 0; x <= w; ++x) grid.positions.push_back({x / (double)w, y / (double)h, 0.01 * std::sin(x * 0.3 + y * 0.2)});
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            unsigned i = y * (w + 1) + x;
            grid.triangles.push_back({i, i + 1, i + w + 2});
            grid.triangles.push_back({i, i + w + 2, i + w + 1});
        }
    Scene flat = s;
    flat.shapes.push_back(grid);
    add_point_light(flat, {0, 0, 5}, glm::vec3(1.0f));
    grid.group = 0;
    s.shapes.push_back(grid);
    s.groups.push_back(SceneGroup{"grid", "grid", {(int)s.shapes.size() - 1}});
    for (int i = 0; i < 1000; ++i) {
        SceneInstance in;
        in.group = 0;
        in.to_world = glm::dmat4(1.0);
        in.to_world[3] = glm::dvec4((i % 40) * 1.1 - 22, (i / 40) * 1.1 - 14, 0, 1);
        s.instances.push_back(in);
    }
    add_point_light(s, {0, 0, 5}, glm::vec3(1.0f));
    auto total = [](const GpuScene& g) {
        size_t sum = 0;
        for (const auto& a : scene_device_bytes(g)) sum += a.bytes;
        return sum;
    };
    GpuScene one = build_gpu_scene(flat, 16, 16, 8), many = build_gpu_scene(s, 16, 16, 8);
    CHECK(one.prims.size() == 100000);
    CHECK(many.prims.size() == 100000 + 1000);
    size_t top_bvh = 0;
    for (size_t i = 0; i < many.nodes.size() - one.nodes.size(); ++i) top_bvh += sizeof(BvhNode);
    size_t records = 1000 * (sizeof(Instance) + sizeof(Prim) + sizeof(int32_t));  // record, box, light_of_prim
    INFO("the mesh alone " << total(one) << " bytes, 1000 instances " << total(many) << ", their records " << records
                           << ", the top-level BVH " << top_bvh);
    CHECK(top_bvh < 1000 * sizeof(BvhNode));
    CHECK(total(many) <= 1.05 * (total(one) + records + top_bvh));
    CHECK(many.features & FEATURE_INSTANCES);
}

TEST_CASE("shapegroups and instances Mitsuba refuses are refused with the file, the line and the problem", "[badinput]") {
    auto error_of = [](const std::string& name, const std::string& body) {
        std::string path = write_temp_file(name, "<scene version=\"3.0.0\">\n" + body +
                                                     "\n<emitter type=\"constant\"/><sensor type=\"perspective\"/>\n</scene>\n");
        try {
            load_scene(path);
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    const std::string group = "<shape type=\"shapegroup\" id=\"g\"><shape type=\"sphere\"/></shape>\n";
    CHECK_THAT(error_of("i1.xml", "<shape type=\"shapegroup\" id=\"g\">\n<shape type=\"sphere\"><emitter type=\"area\"/></shape></shape>"),
               Catch::Contains("i1.xml:3") && Catch::Contains("instancing of emitters is not supported"));
    CHECK_THAT(error_of("i2.xml", "<shape type=\"shapegroup\" id=\"g\">\n<shape type=\"shapegroup\" id=\"h\"/></shape>"),
               Catch::Contains("i2.xml:3") && Catch::Contains("a shapegroup inside a shapegroup"));
    CHECK_THAT(error_of("i3.xml", group + "<shape type=\"shapegroup\" id=\"h\">\n<shape type=\"instance\"><ref id=\"g\"/></shape></shape>"),
               Catch::Contains("i3.xml:4") && Catch::Contains("nested instancing"));
    CHECK_THAT(error_of("i4.xml", "<shape type=\"instance\"/>"), Catch::Contains("i4.xml:2") && Catch::Contains("exactly one <ref"));
    CHECK_THAT(error_of("i5.xml", "<shape type=\"instance\"><ref id=\"nothing\"/></shape>"),
               Catch::Contains("names no shapegroup declared before it"));
    CHECK_THAT(error_of("i6.xml", group + "<shape type=\"instance\"><ref id=\"g\"/><transform name=\"to_world\"><scale x=\"2\"/></transform></shape>"),
               Catch::Contains("i6.xml:3") && Catch::Contains("a sphere takes a uniform scale only"));
    CHECK_THAT(error_of("i7.xml", "<shape type=\"shapegroup\"><shape type=\"sphere\"/></shape>"), Catch::Contains("needs an id"));
    CHECK_THAT(error_of("i8.xml", group), Catch::Contains("empty scene"));  // a group alone shows nothing
    CHECK_THAT(error_of("i9.xml", group + "<shape type=\"instance\"><ref id=\"g\"/><bsdf type=\"diffuse\"/></shape>"),
               Catch::Contains("<bsdf> is not allowed"));
    CHECK_THAT(error_of("i10.xml", group + "<shape type=\"instance\"><ref id=\"g\"/><transform name=\"to_world\"><scale value=\"0\"/></transform></shape>"),
               Catch::Contains("singular"));
    // a uniformly scaled, turned and mirrored instance of a sphere is a sphere: accepted
    Scene ok = load_scene(write_temp_file("i-ok.xml", "<scene version=\"3.0.0\">\n" + group +
                                                          "<shape type=\"instance\"><ref id=\"g\"/><transform name=\"to_world\"><scale x=\"-2\" y=\"2\" z=\"2\"/>"
                                                          "<rotate x=\"1\" angle=\"30\"/></transform></shape>\n"
                                                          "<emitter type=\"constant\"/><sensor type=\"perspective\"/>\n</scene>\n"));
    CHECK(ok.instances.size() == 1);
    CHECK(ok.shapes[0].group == 0);
}
