/* scene_refs.h - the scene arrays every shading kernel receives, listed once. The kernel
   parameter list (SCENE_PARAMS), the struct the helpers take (SceneRefs), the call that fills it
   (SCENE_REFS) and the host's binding order (DeviceScene::bind, which includes this file) are all
   expanded from CS_SCENE_ARRAYS, so they cannot disagree. The SceneInfo comes first, always. */
#ifndef CS_SCENE_REFS_H
#define CS_SCENE_REFS_H

#include "types.h"

/* X(element type, name): every array after the SceneInfo, in binding order */
#define CS_SCENE_ARRAYS(X)                  \
    X(BvhNode, nodes)                       \
    X(Prim, prims)                          \
    X(PrimNormals, normals)                 \
    X(PrimUVs, uvs)         /* texture coordinates, by primitive id (FEATURE_TEXTURES) */ \
    X(Shape, shapes)                        \
    X(Material, materials)                  \
    X(Light, lights)                        \
    X(float, light_cdf)     /* inclusive cdf over the area lights, by power; then the grids of textured lights (Light.grid_offset), the envmap's tables (SceneInfo.env_table), the roughplastic coats' tables (SceneInfo.coat_tables) */ \
    X(int, light_of_prim)   /* area light index of each primitive (leaf order), or -1 */ \
    X(Texture, textures)                    \
    X(uint32_t, texels)     /* the bitmaps' texels (Texture.offset) */ \
    X(int, material_textures) /* principled: each textured one's PRINCIPLED_TEXTURE_COUNT textures[] entries (or -1), from its eta.z */ \
    X(Instance, instances)  /* shapegroup instances (FEATURE_INSTANCES); the last (DeviceScene::instances) */

#define CS_SCENE_FIELD_(T, name) CS_GLOBAL const T *name;
#define CS_SCENE_PARAM_(T, name) , CS_GLOBAL const T *name
#define CS_SCENE_ARG_(T, name) , name
#define CS_SCENE_ASSIGN_(T, name) sr.name = name;

typedef struct {
    CS_GLOBAL const SceneInfo *info;
    CS_SCENE_ARRAYS(CS_SCENE_FIELD_)
} SceneRefs;

/* The scene parameters of an entry point: CS_KERNEL k(SCENE_PARAMS, ...) */
#define SCENE_PARAMS CS_GLOBAL const SceneInfo *info CS_SCENE_ARRAYS(CS_SCENE_PARAM_)

CS_INLINE SceneRefs scene_refs(SCENE_PARAMS) {
    SceneRefs sr;
    sr.info = info;
    CS_SCENE_ARRAYS(CS_SCENE_ASSIGN_)
    return sr;
}
/* Inside an entry point declared with SCENE_PARAMS: its SceneRefs. */
#define SCENE_REFS scene_refs(info CS_SCENE_ARRAYS(CS_SCENE_ARG_))

#endif
