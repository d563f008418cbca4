// Scene loading: the shipped scenes, Mitsuba semantics (transform order, camera frame,
// spellings of 0.6 and 3), defaults and -D, includes, plain OBJ scenes, feature analysis.
#include <catch2/catch.hpp>

#include "render/surface_pick.h"
#include "scene/gpu_scene.h"
#include "scene/material_description.h"
#include "scene/scene.h"
#include "test_support.h"

using namespace caustic;

static std::string scene_path(const std::string& name) { return test_source_dir() + "/scenes/" + name; }

TEST_CASE("the shipped Cornell box loads as Mitsuba's", "[scene]") {
    Scene s = load_scene(scene_path("cornell-box.xml"));
    CHECK(s.width == 512);
    CHECK(s.height == 512);
    CHECK(s.spp == 64);
    CHECK(s.integrator == "whitted");
    CHECK(s.integrator_params.at("max_depth") == "8");
    CHECK(s.shapes.size() == 8);
    CHECK(s.triangle_count() == 6 * 2 + 2 * 12);
    // the camera at z = 3.9 looks down -z; image left (+x of the camera) is world -x
    CHECK(s.camera.origin.z == Approx(3.9));
    CHECK(s.camera.forward.z == Approx(-1.0));
    CHECK(s.camera.left.x == Approx(-1.0));
    CHECK(s.camera.fov_axis == "smaller");
    // the light: scale, then rotate 90 about x, then translate: a 0.46 x 0.38 rectangle at y=0.99 facing down
    const SceneShape& light = s.shapes[0];
    REQUIRE(light.emitter);
    CHECK(light.radiance.x == Approx(18.387f));
    glm::dvec3 lo(1e9), hi(-1e9);
    for (auto& p : light.positions) { lo = glm::min(lo, p); hi = glm::max(hi, p); }
    CHECK(hi.x - lo.x == Approx(0.46));
    CHECK(hi.z - lo.z == Approx(0.38));
    CHECK(lo.y == Approx(0.99));
    CHECK(hi.y == Approx(0.99));
    glm::dvec3 n = glm::cross(light.positions[1] - light.positions[0], light.positions[2] - light.positions[0]);
    CHECK(n.y < 0);
    // red at x = -1 faces +x
    const SceneShape& red = s.shapes[5];
    glm::dvec3 rn = glm::cross(red.positions[1] - red.positions[0], red.positions[2] - red.positions[0]);
    CHECK(red.positions[0].x == Approx(-1.0));
    CHECK(rn.x > 0);
    CHECK(s.materials[red.material].diffuse.x == Approx(0.570068f));
    CHECK(analyse_features(s) == FEATURE_AREA_LIGHT);
}

TEST_CASE("the default scene has a mirror sphere and a glass sphere", "[scene]") {
    Scene s = load_scene(scene_path("cornell-spheres.xml"));
    int spheres = 0;
    for (auto& sh : s.shapes)
        if (sh.kind == SceneShape::Sphere) {
            ++spheres;
            CHECK(sh.radius == Approx(0.35));
        }
    CHECK(spheres == 2);
    uint32_t f = analyse_features(s);
    CHECK((f & FEATURE_DIELECTRIC));
    CHECK((f & FEATURE_CONDUCTOR));
    CHECK((f & FEATURE_ANALYTIC));
    CHECK_FALSE((f & FEATURE_DELTA_LIGHT));
}

TEST_CASE("the glass bunny loads the closed mesh", "[scene]") {
    Scene s = load_scene(scene_path("glass-bunny.xml"));
    CHECK(s.triangle_count() == 2038 + 4);
    CHECK(s.lights.size() == 1);
    CHECK(s.lights[0].type == SceneLight::Spot);
    uint32_t f = analyse_features(s);
    CHECK((f & FEATURE_DIELECTRIC));
    CHECK((f & FEATURE_DELTA_LIGHT));
    CHECK((f & FEATURE_ENV_LIGHT));
    CHECK_FALSE((f & FEATURE_VERTEX_NORMALS));
}

static const char* kMini = R"(<scene version="3.0.0">
  <default name="spp" value="5"/>
  <sensor type="perspective"><float name="fov" value="45"/>
    <transform name="to_world"><lookat origin="0,0,5" target="0,0,0" up="0,1,0"/></transform>
    <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
    <film type="hdrfilm"><integer name="width" value="32"/><integer name="height" value="16"/></film>
  </sensor>
  <shape type="rectangle">
    <transform name="to_world"><scale value="2"/><translate x="1"/></transform>
  </shape>
  <emitter type="point"><point name="position" value="0, 0, 3"/><rgb name="intensity" value="1"/></emitter>
</scene>)";

TEST_CASE("defaults are substituted and -D overrides them; transforms apply in document order", "[scene]") {
    std::string p = write_temp_file("mini.xml", kMini);
    Scene a = load_scene(p);
    CHECK(a.spp == 5);
    CHECK(a.width == 32);
    Scene b = load_scene(p, {{"spp", "9"}});
    CHECK(b.spp == 9);
    // scale 2 first, then translate 1: x spans [-1, 3]
    glm::dvec3 lo(1e9), hi(-1e9);
    for (auto& v : a.shapes[0].positions) { lo = glm::min(lo, v); hi = glm::max(hi, v); }
    CHECK(lo.x == Approx(-1.0));
    CHECK(hi.x == Approx(3.0));
}

TEST_CASE("Mitsuba 0.6 camelCase names and named iors are accepted", "[scene]") {
    std::string p = write_temp_file("old.xml", R"(<scene version="0.6.0">
  <sensor type="perspective"><float name="fov" value="45"/><string name="fovAxis" value="y"/>
    <float name="nearClip" value="0.5"/>
    <transform name="toWorld"><lookat origin="0,0,5" target="0,0,0" up="0,1,0"/></transform>
    <sampler type="independent"><integer name="sampleCount" value="3"/></sampler>
    <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
  </sensor>
  <shape type="sphere"><float name="radius" value="1"/>
    <bsdf type="dielectric"><string name="intIOR" value="diamond"/><string name="extIOR" value="water"/></bsdf>
  </shape>
  <shape type="sphere"><point name="center" x="3" y="0" z="0"/><boolean name="flipNormals" value="true"/>
    <emitter type="area"><spectrum name="radiance" value="2"/></emitter>
  </shape>
</scene>)");
    Scene s = load_scene(p);
    CHECK(s.spp == 3);
    CHECK(s.camera.fov_axis == "y");
    CHECK(s.camera.near_clip == Approx(0.5));
    CHECK(s.materials[s.shapes[0].material].int_ior == Approx(2.419f));
    CHECK(s.materials[s.shapes[0].material].ext_ior == Approx(1.3330f));
    CHECK(s.shapes[1].flip_normals);
    // a one-number <spectrum> on an emitter: a flat spectrum under sRGB's D65 white, as in Mitsuba
    // 3's RGB variants (2 x (1.205, 0.948, 0.909))
    CHECK(s.shapes[1].radiance.y == Approx(1.89658201f).epsilon(1e-5));
}

TEST_CASE("includes, references and twosided", "[scene]") {
    write_temp_file("inc/materials.xml", R"(<scene version="3.0.0">
  <bsdf type="twosided" id="two"><bsdf type="diffuse"><rgb name="reflectance" value="0.2, 0.3, 0.4"/></bsdf></bsdf>
</scene>)");
    std::string p = write_temp_file("inc/main.xml", R"(<scene version="3.0.0">
  <include filename="materials.xml"/>
  <sensor type="thinlens"><float name="aperture_radius" value="0.1"/><float name="focus_distance" value="4"/>
    <transform name="to_world"><lookat origin="0,0,5" target="0,0,0"/></transform></sensor>
  <shape type="disk"><ref id="two"/></shape>
  <emitter type="constant"><rgb name="radiance" value="1"/></emitter>
</scene>)");
    Scene s = load_scene(p);
    REQUIRE(s.shapes.size() == 1);
    const SceneMaterial& m = s.materials[s.shapes[0].material];
    CHECK(m.twosided);
    CHECK(m.diffuse.y == Approx(0.3f));
    CHECK(s.camera.thin_lens);
    uint32_t f = analyse_features(s);
    CHECK((f & FEATURE_THINLENS));
    CHECK((f & FEATURE_ENV_LIGHT));
    CHECK((f & FEATURE_ANALYTIC));
}

TEST_CASE("a plain OBJ with its MTL is a scene", "[scene]") {
    write_temp_file("objscene/box.mtl", "newmtl white\nKd 0.8 0.8 0.8\nnewmtl lamp\nKd 0 0 0\nKe 5 5 5\n"
                                         "newmtl glass\nillum 7\nNi 1.33\nnewmtl mirror\nillum 3\nKs 0.9 0.9 0.9\n");
    std::string p = write_temp_file("objscene/box.obj",
        "mtllib box.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\n"
        "usemtl white\nf 1 2 3\nusemtl lamp\nf 1 3 4\nusemtl glass\nf 1 2 6\nusemtl mirror\nf 1 6 5\n");
    Scene s = load_scene(p);
    REQUIRE(s.shapes.size() == 4);
    int emitters = 0, glass = 0, mirrors = 0;
    for (auto& sh : s.shapes) {
        emitters += sh.emitter;
        glass += s.materials[sh.material].type == SceneMaterial::Dielectric;
        mirrors += s.materials[sh.material].type == SceneMaterial::Conductor;
    }
    CHECK(emitters == 1);
    CHECK(glass == 1);
    CHECK(mirrors == 1);
    CHECK(s.lights.empty());
    // the automatic camera looks from +z at everything
    CHECK(s.camera.forward.z == Approx(-1.0));
    CHECK(s.camera.origin.z > 1.0);
}

TEST_CASE("an OBJ without materials or lights gets defaults and a light at the camera", "[scene]") {
    std::string p = write_temp_file("plain.obj", "mtllib missing.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl nothing\nf 1 2 3\n");
    Scene s = load_scene(p);
    REQUIRE(s.lights.size() == 1);
    CHECK(s.lights[0].position.z == Approx(s.camera.origin.z));
    bool warned_mtl = false;
    for (auto& w : s.warnings) warned_mtl |= w.find("missing.mtl") != std::string::npos;
    CHECK(warned_mtl);
}

TEST_CASE("OBJ polygons are triangulated and vertex normals kept", "[scene]") {
    std::string obj = "";
    const int k = 1000;
    for (int i = 0; i < k; ++i) obj += "v " + std::to_string(std::cos(2 * M_PI * i / k)) + " " + std::to_string(std::sin(2 * M_PI * i / k)) + " 0\n";
    obj += "vn 0 0 1\nf";
    for (int i = 1; i <= k; ++i) obj += " " + std::to_string(i) + "//1";
    obj += "\n";
    ObjMesh m = read_obj(write_temp_file("poly.obj", obj), false);
    CHECK(m.triangles.size() == k - 2);
    CHECK(m.normals.size() == m.positions.size());
}

TEST_CASE("--camera overrides the camera", "[scene]") {
    Scene s = load_scene(scene_path("cornell-box.xml"));
    apply_camera_override(s, "1,2,3;1,2,0;0,1,0;50");
    CHECK(s.camera.origin.y == Approx(2.0));
    CHECK(s.camera.forward.z == Approx(-1.0));
    CHECK(s.camera.fov_deg == Approx(50.0));
    CHECK(s.camera.fov_axis == "x");
}

TEST_CASE("roughconductor and roughdielectric: distribution (Beckmann by default), alpha or alpha_u and alpha_v, iors", "[scene]") {
    Scene s = load_scene(test_source_dir() + "/scenes/cornell-rough.xml");
    int conductor = -1, dielectric = -1;
    for (const auto& sh : s.shapes) {
        const SceneMaterial& m = s.materials[sh.material];
        if (m.type == SceneMaterial::RoughConductor) conductor = sh.material;
        if (m.type == SceneMaterial::RoughDielectric) dielectric = sh.material;
    }
    REQUIRE(conductor >= 0);
    REQUIRE(dielectric >= 0);
    CHECK(s.materials[conductor].alpha == Approx(0.15f));
    CHECK(s.materials[conductor].alpha_v == Approx(0.15f));
    CHECK(s.materials[conductor].distribution == SceneMaterial::GGX);
    CHECK(s.materials[dielectric].alpha == Approx(0.2f));
    CHECK(s.materials[dielectric].int_ior == Approx(1.5f));
    CHECK(s.warnings.empty());
    uint32_t f = analyse_features(s);
    CHECK((f & FEATURE_ROUGH));
    CHECK((f & FEATURE_CONDUCTOR));
    CHECK((f & FEATURE_DIELECTRIC));
    CHECK(!(f & FEATURE_BECKMANN));
    CHECK(!(f & FEATURE_ANISOTROPIC));
    // no distribution: Mitsuba's default, Beckmann; alpha_u and alpha_v apart: anisotropic, whose
    // tangents come from the texture coordinates; alpha_v as a texture
    std::string p = write_temp_file("rough-default.xml", R"(<scene version="3.0.0">
  <sensor type="perspective"><transform name="to_world"><lookat origin="0,0,5" target="0,0,0"/></transform></sensor>
  <shape type="sphere"><bsdf type="roughconductor"><float name="alpha_u" value="0.3"/><float name="alpha_v" value="0.3"/>
    <rgb name="specular_reflectance" value="0.9"/></bsdf></shape>
  <shape type="sphere"><point name="center" x="3" y="0" z="0"/><bsdf type="roughconductor"><float name="alpha_u" value="0.1"/>
    <texture type="checkerboard" name="alpha_v"/><string name="distribution" value="ggx"/></bsdf></shape>
  <emitter type="constant"/>
</scene>)");
    Scene d = load_scene(p);
    const SceneMaterial& iso = d.materials[d.shapes[0].material];
    CHECK(iso.alpha == Approx(0.3f));
    CHECK(iso.alpha_v == Approx(0.3f));
    CHECK(iso.distribution == SceneMaterial::Beckmann);
    CHECK(!iso.anisotropic());
    const SceneMaterial& aniso = d.materials[d.shapes[1].material];
    CHECK(aniso.alpha == Approx(0.1f));
    CHECK(aniso.alpha_texture < 0);
    CHECK(aniso.alpha_v_texture >= 0);
    CHECK(aniso.distribution == SceneMaterial::GGX);
    CHECK(aniso.anisotropic());
    CHECK(d.warnings.empty());
    uint32_t g = analyse_features(d);
    CHECK((g & FEATURE_BECKMANN));
    CHECK((g & FEATURE_ANISOTROPIC));
    CHECK((g & FEATURE_TEXTURES));
}

TEST_CASE("the surface under a pixel and its material in words (the preview's overlay, caustic-view --pick)", "[scene]") {
    Scene s = load_scene(test_source_dir() + "/scenes/anisotropic.xml");
    GpuScene g = build_gpu_scene(s, 64, 64, 8);
    auto at = [&](int x, int y) {
        SurfacePick p = pick_surface(g, x, y);
        return p.hit ? s.shapes[p.shape].type + ": " + describe_material(s.materials[p.material]) : std::string("nothing");
    };
    std::string path = test_source_dir() + "/scenes/anisotropic.xml";
    CHECK(at(44, 40) == "sphere: roughconductor Al, beckmann, alpha_u 0.05, alpha_v 0.35 (" + path + ":104)");
    CHECK(at(20, 40) == "cube: roughdielectric, int_ior 1.5, ext_ior 1, ggx, alpha_u 0.3, alpha_v textured (" + path + ":130)");
    CHECK(at(40, 22) == "disk: roughconductor Cu, ggx, alpha_u 0.4, alpha_v 0.04 (" + path + ":149)");
    CHECK(at(32, 2).find("rectangle: diffuse, reflectance (0.886, 0.699, 0.666)") == 0);
    CHECK(at(64, 0) == "nothing");  // off the film
    SurfacePick p = pick_surface(g, 44, 40);
    CHECK(p.distance > 3.0);  // the camera is 3.9 from the box's centre, the sphere in front of it
    CHECK(p.distance < 3.9);
    // the wrappers and the named parameters
    SceneMaterial m;
    m.type = SceneMaterial::Conductor;
    m.twosided = true;
    m.opacity = 0.5f;
    m.normal_texture = 0;
    CHECK(describe_material(m) == "twosided conductor perfect mirror; under a normalmap; under a mask (opacity 0.5)");
    m = SceneMaterial{};
    m.reflectance_texture = 2;
    CHECK(describe_material(m) == "diffuse, reflectance textured");
    m = SceneMaterial{};
    m.type = SceneMaterial::Conductor;
    m.complex_ior = true;
    m.eta_texture = 0;
    m.k = glm::vec3(2.0f);
    CHECK(describe_material(m) == "conductor eta textured, k 2");
}
