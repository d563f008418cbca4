// scene.h - the host's scene model, as loaded from Mitsuba-style XML or a plain OBJ: shapes as
// triangle meshes or analytic spheres and disks, materials, lights, camera, film, integrator.
#pragma once
#include <glm/glm.hpp>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "common/input_error.h"

namespace caustic {

// principled's scalar parameters, in the order SceneMaterial::principled and cl/principled.h keep them
inline constexpr const char* kPrincipledParamNames[10] = {"roughness", "anisotropic", "metallic", "spec_trans", "spec_tint",
                                                          "sheen", "sheen_tint", "flatness", "clearcoat", "clearcoat_gloss"};

struct SceneMaterial {
    enum Type { Diffuse, Conductor, Dielectric, ThinDielectric, Mixture, RoughConductor, RoughDielectric, Plastic, RoughPlastic, Principled } type = Diffuse;
    std::string origin;  // "file:line" of its <bsdf> (the wrapped one's under twosided, normalmap, bumpmap, mask); empty for defaults
    bool twosided = false;
    glm::vec3 diffuse{0.5f}, specular{1.0f}, transmit{1.0f};
    float int_ior = 1.5046f, ext_ior = 1.000277f;
    // roughconductor, roughdielectric, roughplastic: the microfacet distribution (Mitsuba's default Beckmann)
    // and the roughness along the shading frame's two tangents (alpha_u, alpha_v; alpha gives both)
    enum Distribution { Beckmann, GGX } distribution = Beckmann;
    float alpha = 0.1f, alpha_v = 0.1f;
    // conductor, roughconductor: the complex index of refraction eta + i k where complex_ior (eta
    // and k given, or a named material); without it the perfect mirror (Mitsuba's material "none")
    bool complex_ior = false;
    glm::vec3 eta{0.0f}, k{1.0f};
    std::string conductor_name;  // the named material ("Au"), or empty for eta and k given
    int eta_texture = -1, k_texture = -1;  // eta and k as textures (Scene::textures), or -1
    bool nonlinear = false;  // plastic, roughplastic: Mitsuba's nonlinear (the base's internal reflections tint it)
    // textured parameters (Scene::textures indices, -1: the constant above): diffuse's reflectance,
    // specular_reflectance, specular_transmittance, and the rough types' alpha_u and alpha_v
    int reflectance_texture = -1, specular_texture = -1, transmit_texture = -1, alpha_texture = -1, alpha_v_texture = -1;
    // principled (Mitsuba 3's, cl/principled.h): base_color in diffuse (its texture
    // reflectance_texture), eta in int_ior (ext_ior 1), and its scalars in kPrincipledParamNames'
    // order, each a constant or a texture (Scene::textures, -1: the constant); the sampling rates
    // of its main specular, clearcoat and diffuse lobes
    static constexpr int kPrincipledParams = 10;
    std::array<float, kPrincipledParams> principled{0.5f, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    std::array<int, kPrincipledParams> principled_texture{-1, -1, -1, -1, -1, -1, -1, -1, -1, -1};
    glm::vec3 sampling_rates{1.0f};
    bool principled_textured() const {
        for (int t : principled_texture) if (t >= 0) return true;
        return false;
    }
    // normalmap or bumpmap wrapping this material: its texture (-1: none), whether it holds heights
    // (bumpmap) and their scale, and the options (Mitsuba 3.9.1's defaults)
    int normal_texture = -1;
    bool bump = false;
    float bump_scale = 1.0f;
    bool normal_flip_invalid = true, normal_shadowing = true;
    // mask wrapping this material: present with probability opacity (its texture's luminance when
    // opacity_texture >= 0); 1 without a mask
    float opacity = 1.0f;
    int opacity_texture = -1;
    bool masked() const { return opacity < 1.0f || opacity_texture >= 0; }
    // whether any parameter is a texture (its shapes' hits then read texture coordinates)
    bool reads_texture() const {
        return reflectance_texture >= 0 || specular_texture >= 0 || transmit_texture >= 0 || alpha_texture >= 0 ||
               alpha_v_texture >= 0 || eta_texture >= 0 || k_texture >= 0 || normal_texture >= 0 || opacity_texture >= 0 ||
               principled_textured();
    }
    bool rough() const { return type == RoughConductor || type == RoughDielectric || type == RoughPlastic || type == Principled; }
    // a rough type whose roughness differs along the two tangents (or may: two textures)
    bool anisotropic() const {
        if (type == Principled) return principled[1] != 0.0f || principled_texture[1] >= 0;
        return rough() && (alpha != alpha_v || alpha_texture != alpha_v_texture);
    }
    // whether its shapes' hits need texture coordinates: for textures, or for the tangent frame
    // of an anisotropic roughness (dp/du)
    bool reads_uvs() const { return reads_texture() || anisotropic(); }
};

// A texture as Mitsuba 3's `bitmap` and `checkerboard` define it, over a shape's uv coordinates.
struct SceneTexture {
    enum Type { Bitmap, Checkerboard } type = Bitmap;
    std::string origin;  // "file:line" of its element
    // to_uv: uv' = to_uv * (u, v, 1), a 2D affine map (rows 0 and 1 of a 3x3)
    glm::dmat3 to_uv{1.0};
    // bitmap: width x height texels, top row first (uv (0, 0) is the image's top-left corner)
    int width = 0, height = 0;
    std::vector<uint8_t> rgba8;   // 8-bit images, RGBA per texel (alpha unused)
    std::vector<float> rgba32f;   // float images (EXR, HDR), RGBA per texel
    bool srgb = false;            // 8-bit values are sRGB-encoded: decoded per texel, before filtering
    bool bilinear = true;         // filter_type bilinear (else nearest)
    enum Wrap { Repeat, Mirror, Clamp } wrap = Repeat;
    // checkerboard: color0 where frac(u') and frac(v') are on the same side of 0.5
    glm::vec3 color0{0.4f}, color1{0.2f};
};

// Mitsuba 3's envmap emitter: a latitude-longitude image of the radiance at infinity (cl/envmap.h).
struct SceneEnvmap {
    int texture = -1;              // Scene::textures entry holding its image, or -1: no envmap
    float scale = 1.0f;
    glm::dmat3 to_world{1.0};      // a rotation (the loader refuses other maps)
    std::string origin;            // "file:line" of its element
};

struct SceneShape {
    enum Kind { Mesh, Sphere, Disk } kind = Mesh;
    std::string type;                  // as written: obj, rectangle, cube, sphere, disk
    std::string origin;                // "file:line" for messages
    int material = 0;
    bool flip_normals = false;
    bool emitter = false;
    glm::vec3 radiance{0.0f};
    int radiance_texture = -1;  // Scene::textures entry of a textured radiance, or -1 for radiance
    // whether its hits read texture coordinates (its material's textures, or its radiance's)
    bool reads_uvs(const std::vector<SceneMaterial>& materials) const {
        return materials[material].reads_uvs() || (emitter && radiance_texture >= 0);
    }
    // Mesh: world-space positions, optional normals and texture coordinates (one per position),
    // triangles
    std::vector<glm::dvec3> positions;
    std::vector<glm::vec3> normals;
    std::vector<glm::vec2> uvs;
    std::vector<glm::uvec3> triangles;
    // Sphere: centre, radius; Disk: centre + s U + t V
    glm::dvec3 centre{0.0};
    double radius = 1.0;
    glm::dvec3 axis_u{1, 0, 0}, axis_v{0, 1, 0};
    // Sphere: its object frame's x and y axes (unit, world space) and whether to_world mirrors,
    // for Mitsuba's texture coordinates; Mesh: whether to_world mirrors (its winding reversed)
    bool mirrored = false;
    // the shapegroup holding it (its coordinates are then the group's, and only instances show
    // it), or -1
    int group = -1;
};

// Mitsuba 3's shapegroup: shapes (Scene::shapes indices) that only its instances show.
struct SceneGroup {
    std::string id, origin;
    std::vector<int> shapes;
};
// An instance: group `group` placed by to_world (camera-independent world coordinates).
struct SceneInstance {
    int group = 0;
    glm::dmat4 to_world{1.0};
    std::string origin;
};

struct SceneLight {
    enum Type { Point, Spot, Directional } type = Point;
    glm::dvec3 position{0.0}, axis{0, 0, 1};
    glm::vec3 intensity{1.0f};  // W/sr, or irradiance for directional
    float cutoff_deg = 20.0f, beam_width_deg = 15.0f;
    std::string origin;
};

struct SceneCamera {
    glm::dvec3 origin{0, 0, 0}, left{1, 0, 0}, up{0, 1, 0}, forward{0, 0, 1};
    double fov_deg = 39.3077;
    std::string fov_axis = "x";
    double near_clip = 1e-2;
    double far_clip = INFINITY;  // XML sensors: Mitsuba's 1e4 unless given
    bool thin_lens = false;
    double aperture_radius = 0.0, focus_distance = 1.0;
    bool defined = false;
};

struct Scene {
    std::string path;  // the file it came from
    std::string name;  // file stem: default output names
    int width = 768, height = 576;
    int spp = 16;
    std::string integrator;  // <integrator type>; empty: the registry's default algorithm
    std::map<std::string, std::string> integrator_params;  // name -> value as written
    // name -> (file, line) of the element that wrote it, for errors; absent for -D values
    std::map<std::string, std::pair<std::string, int>> integrator_param_lines;
    std::set<std::string> default_names;  // the <default>s the file declares (-D may set them)
    SceneCamera camera;
    std::vector<SceneMaterial> materials;
    std::vector<SceneTexture> textures;
    std::vector<SceneShape> shapes;
    std::vector<SceneGroup> groups;
    std::vector<SceneInstance> instances;
    std::vector<SceneLight> lights;
    glm::vec3 env_radiance{0.0f};  // the constant emitter's radiance (0: none)
    SceneEnvmap envmap;             // the envmap emitter (texture -1: none)
    std::vector<std::string> warnings;
    // every file the scene read, in order: itself, its includes, meshes, textures, spectra (a
    // checkpoint's key hashes their bytes)
    std::vector<std::string> files;

    size_t triangle_count() const;  // as stored: a group's once, however many instances show it
    void bounds(glm::dvec3& lo, glm::dvec3& hi) const;  // of what the scene shows, instances included
};

// Film limits: a film beyond these is bad input, refused while parsing.
constexpr int kMaxFilmSide = 16384;
constexpr long long kMaxFilmPixels = 1ll << 26;  // 8192 x 8192

// Loads an XML scene or a plain .obj. defines: -D key=value overrides of <default>.
Scene load_scene(const std::string& path, const std::map<std::string, std::string>& defines = {});
Scene load_xml_scene(const std::string& path, const std::map<std::string, std::string>& defines);
Scene load_obj_scene(const std::string& path);

// Reads an OBJ mesh (positions world = transform * file, validated line by line).
struct ObjMesh {
    std::vector<glm::dvec3> positions;
    std::vector<glm::vec3> normals;  // per position, empty when the file has none
    std::vector<glm::vec2> uvs;      // per position (vt as written), empty when the file has none
    std::vector<glm::uvec3> triangles;
    std::vector<int> material_ids;   // per triangle, -1 = none
    struct Material { std::string name; glm::vec3 kd{0.5f}, ks{0.0f}, ke{0.0f}; float ni = 1.5f, d = 1.0f; int illum = 2; };
    std::vector<Material> materials;
    std::vector<std::string> warnings;
};
ObjMesh read_obj(const std::string& path, bool with_materials);

// A triangle mesh as a mesh file holds it (PLY, Mitsuba's serialized format), before to_world.
struct MeshFile {
    std::vector<glm::dvec3> positions;  // as in the file
    std::vector<glm::vec3> normals;     // per position, empty when the file has none
    std::vector<glm::vec2> uvs;         // per position, empty when the file has none
    std::vector<glm::uvec3> triangles;
    std::vector<std::string> notes;     // what was read past (colours, other elements, fanned faces)
};
// Reads a PLY mesh (ply_loader.cpp: ASCII or binary of either byte order; polygons fanned into
// triangles). Throws InputError naming the file and the header line, data line (ASCII) or byte
// (binary) of the problem.
MeshFile read_ply(const std::string& path);
// Reads mesh shape_index of a Mitsuba serialized file (serialized_loader.cpp: versions 3 and 4,
// each mesh a zlib stream, float32 or float64). Throws InputError naming the file, the mesh and
// the byte of the problem.
MeshFile read_serialized(const std::string& path, int shape_index);

// Reads an image file into a bitmap texture's texels (texture_image.cpp): PNG, JPEG, BMP, TGA
// (8-bit, stb_image: sRGB-encoded unless raw), EXR (tinyexr) and HDR (float, linear). Throws
// InputError naming the file.
void read_texture_image(const std::string& path, bool raw, SceneTexture& texture);
// The sRGB curve's linear value of c in [0, 1] (the exact curve, as Mitsuba decodes texels).
double srgb_to_linear(double c);

// Smooth vertex normals for a mesh without them, Mitsuba 3's way (vertex_normals.cpp): unit face
// normals weighted by the corner angles, over the given (world-space) positions; a vertex with
// nothing to average gets (1, 0, 0) and is counted in zero_normals (which may be null; unused
// vertices count too).
std::vector<glm::vec3> angle_weighted_normals(const std::vector<glm::dvec3>& positions,
                                              const std::vector<glm::uvec3>& triangles, size_t* zero_normals);

// The box of a shapegroup's shapes (its own coordinates), and of an instance of it (the world's).
void group_bounds(const Scene& scene, int group, glm::dvec3& lo, glm::dvec3& hi);
void instance_bounds(const Scene& scene, const SceneInstance& in, glm::dvec3& lo, glm::dvec3& hi);

// Checks what every loader must: finite numbers, shapes representable in float32, a light and
// something to see. Drops degenerate triangles (with a warning). Throws InputError.
void validate_scene(Scene& scene);
// Refuses shapes too small for float32 at their distance from the camera (and with warn, warns
// about those that are close to it).
void check_float32_extents(Scene& scene, bool warn);

// The camera for a plain OBJ: looks at the bounds from +z, 40 degrees on x, all in view.
void frame_camera(Scene& scene);
// "ox,oy,oz;tx,ty,tz;ux,uy,uz;fov" (the --camera flag)
void apply_camera_override(Scene& scene, const std::string& spec);

}  // namespace caustic
