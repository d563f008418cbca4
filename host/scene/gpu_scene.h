// gpu_scene.h - the scene flattened into the arrays the kernels read (cl/types.h), its
// feature mask, and the BVH over its primitives.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "common/prelude_cpp.h"
#include "cl/features.h"
#include "cl/types.h"
#include "scene.h"

namespace caustic {

struct GpuScene {
    SceneInfo info{};
    std::vector<BvhNode> nodes;
    std::vector<Prim> prims;          // BVH leaf order
    std::vector<PrimNormals> normals; // by primitive id (one dummy entry when unused)
    std::vector<PrimUVs> uvs;         // by primitive id (one dummy entry without FEATURE_TEXTURES)
    std::vector<Shape> shapes;
    std::vector<Material> materials;
    std::vector<Light> lights;        // area lights first, then point/spot/directional
    std::vector<float> light_cdf;     // over the area lights, by power (one dummy entry when none),
                                      // then the textured lights' sampling grids (Light::grid_offset),
                                      // the envmap's tables and the roughplastic coats' tables
    std::vector<int32_t> light_of_prim; // area light of each primitive (leaf order), -1 for none
    std::vector<Texture> textures;    // one dummy entry when none
    std::vector<uint32_t> texels;     // the bitmaps' texels (one dummy word when none)
    std::vector<Instance> instances;  // shapegroup instances (empty when none: a dummy is uploaded)
    std::vector<int32_t> material_textures; // principled: each textured one's scalar textures (cl/principled.h)
    std::vector<char> instance_specular; // per instance: whether its group holds a specular shape
    std::vector<double> instance_area;   // per instance: its surface area (its group's, scaled)
    uint32_t features = 0;
    double bvh_build_seconds = 0;
    // Every position the kernels see is relative to this point: the camera's position when the
    // scene was flattened, subtracted in double (pbrt-v4's camera-world space), so that what the
    // camera sees nearby has the float32 precision of the origin wherever the scene lies. A later
    // camera move (the preview) keeps it.
    glm::dvec3 world_offset{0.0};
};

// Whether a material reflects or transmits specularly or through rough lobes (a mirror, glass, a
// mixture with a specular part, a plastic's coat, the rough types): what the caustic photons aim
// at (photon_map.cpp's projection targets).
bool material_is_specular(const Material& m);

// The hemispherical average of a dielectric interface's Fresnel reflectance for relative index
// eta, by Mitsuba 3's polynomial fits (what its plastic divides its base by).
double fresnel_diffuse_reflectance(double eta);

// A primitive's surface area (0 for an instance's box).
double prim_area(const Prim& p);

// What the scene needs (FEATURE_* bits of cl/features.h).
uint32_t analyse_features(const Scene& scene);
std::string describe_features(uint32_t mask);
// -D flags for a mask: CS_FEATURE_<NAME>=0|1 for every feature.
std::vector<std::string> feature_defines(uint32_t mask);

// Flattens the scene for a film of width x height (the camera's fov is resolved for it), relative
// to the camera's position; the tests that trace rays of their own in world coordinates pass a
// world_offset of 0.
GpuScene build_gpu_scene(const Scene& scene, int width, int height, int max_depth);
GpuScene build_gpu_scene(const Scene& scene, int width, int height, int max_depth, glm::dvec3 world_offset);

// The camera part of SceneInfo for a film of width x height, its position relative to
// world_offset (GpuScene).
void fill_camera(const SceneCamera& camera, int width, int height, glm::dvec3 world_offset, SceneInfo& info);

// What a device holds of the scene: the SceneInfo, then each array of CS_SCENE_ARRAYS
// (cl/scene_refs.h) in its order, at least one element each (DeviceScene uploads these).
struct SceneArrayBytes { const char* name; size_t bytes; };
std::vector<SceneArrayBytes> scene_device_bytes(const GpuScene& g);

// Binned SAH BVH over primitive bounds; reorders prims into leaf order. Exposed for tests. Big
// nodes are binned, and big subtrees built, on `threads` threads (0: one per core); the tree is
// the same for any number of them.
struct BvhStats { int nodes = 0, leaves = 0, max_depth = 0, max_leaf = 0; };
BvhStats build_bvh(std::vector<Prim>& prims, std::vector<BvhNode>& nodes, int threads = 0);

}  // namespace caustic
