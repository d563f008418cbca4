// layout_check.cpp - the host-shared structs of cl/types.h have the same layout on the host as
// in OpenCL and CUDA: only float4 and 32-bit scalars, sizes multiples of 16 where they hold
// float4s. (The tests also ask each device compiler for its sizes: layout_probe.)
#include <cstddef>

#include "common/prelude_cpp.h"
#include "cl/types.h"
#include "cl/photon/photon_types.h"
#include "cl/math.h"
#include "cl/photon/photon.h"

static_assert(sizeof(float4) == 16 && alignof(float4) == 16, "float4 must be 16 bytes, 16-aligned");
static_assert(sizeof(BvhNode) == 64, "BvhNode");
static_assert(sizeof(Prim) == 48, "Prim");
static_assert(sizeof(PrimNormals) == 48, "PrimNormals");
static_assert(sizeof(Shape) == 32 && offsetof(Shape, radiance) == 16, "Shape");
static_assert(sizeof(Material) == 160 && offsetof(Material, eta) == 112 && offsetof(Material, diffuse) == 16 && offsetof(Material, reflectance_texture) == 64, "Material");
static_assert(sizeof(PrimUVs) == 32, "PrimUVs");
static_assert(sizeof(Texture) == 96 && offsetof(Texture, to_u) == 32, "Texture");
static_assert(sizeof(Light) == 96 && offsetof(Light, grid_offset) == 16 && offsetof(Light, position) == 32, "Light");
static_assert(sizeof(SceneInfo) == 9 * 16 + 48 + 16 + 48 && offsetof(SceneInfo, width) == 144 && offsetof(SceneInfo, env_frame) == 208, "SceneInfo");
static_assert(sizeof(Hit) == 20, "Hit");
static_assert(sizeof(Instance) == 112 && offsetof(Instance, root) == 96, "Instance");
static_assert(sizeof(RayRecord) == 32, "RayRecord");
static_assert(sizeof(Photon) == 20, "Photon: the 20-byte record");
static_assert(sizeof(PhotonEmitter) == 32 && offsetof(PhotonEmitter, first) == 16, "PhotonEmitter");
static_assert(sizeof(PhotonTraceParams) == 64 + 16 * PHOTON_MAX_TARGETS && offsetof(PhotonTraceParams, scene_centre) == 32 &&
                  offsetof(PhotonTraceParams, targets) == 64, "PhotonTraceParams");
static_assert(sizeof(PhotonMapInfo) == 80 && offsetof(PhotonMapInfo, k) == 32, "PhotonMapInfo");
