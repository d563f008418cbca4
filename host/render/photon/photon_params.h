// photon_params.h - the photon map's parameters, one table for every family that builds a map
// and reads it at the eye's hit points (pm, pm_direct, pm_accurate; pppm, which reads every
// photon within a fixed radius instead of the k nearest), their typed values
// (choices.h) and what they set in a PhotonMapSettings. A family appends its own parameters to
// this table and adjusts the settings for its use of the map (which photons it stores, how deep).
#pragma once
#include <vector>

#include "render/algorithms.h"
#include "render/photon/photon_map.h"

namespace caustic {

struct RenderContext;

#define CS_MAP_STRUCTURES(X) X(Grid, "grid") X(Brute, "brute") X(KdTree, "kdtree") X(HashGrid, "hashgrid")
CS_CHOICES(MapStructure, CS_MAP_STRUCTURES)
#define CS_DENSITY_FILTERS(X) X(None, "none") X(Cone, "cone") X(Gaussian, "gaussian")  // FILTER_* order
CS_CHOICES(DensityFilter, CS_DENSITY_FILTERS)
#define CS_PHOTON_STORES(X) X(EveryHit, "every_hit") X(Absorbed, "absorbed")
CS_CHOICES(PhotonStore, CS_PHOTON_STORES)  // ppm's store too
#define CS_STORED_FLUXES(X) X(Incoming, "incoming") X(Outgoing, "outgoing")
CS_CHOICES(StoredFlux, CS_STORED_FLUXES)
#define CS_PHOTON_SAMPLINGS(X) X(Random, "random") X(Linear, "linear")
CS_CHOICES(PhotonSampling, CS_PHOTON_SAMPLINGS)
#define CS_GRID_EXPANSIONS(X) X(Neighbour, "neighbour") X(Block, "block")
CS_CHOICES(GridExpansion, CS_GRID_EXPANSIONS)
#define CS_KNN_SUMS(X) X(Auto, "auto") X(Indices, "indices") X(Rescan, "rescan")
CS_CHOICES(KnnSum, CS_KNN_SUMS)
#define CS_KD_SPLIT_AXES(X) X(NodeBox, "node") X(PhotonBox, "photons")
CS_CHOICES(KdSplitAxis, CS_KD_SPLIT_AXES)
#define CS_KD_SPLITS(X) X(Centre, "center") X(Average, "average") X(Median, "median")
CS_CHOICES(KdSplit, CS_KD_SPLITS)
#define CS_HASH_CELLS(X) X(Radius, "r") X(TwiceRadius, "2r")
CS_CHOICES(HashCell, CS_HASH_CELLS)

// The map's parameters (photon_count, k, structure, filter, ...) and their rules (k within
// knn_max_k).
std::vector<ParamSpec> photon_map_params();
std::vector<ParamRule> photon_map_rules();

// The settings of a map as those parameters give them: the photons every hit stores but the
// direct ones (a family that reads direct light from the map adds TRACE_STORE_DIRECT), at most
// max_depth - 1 hits (a photon stored at its (d+1)-th hit ends a path of d + 2 segments when seen
// directly, as the path tracer counts).
PhotonMapSettings photon_map_settings(const RenderContext& ctx);

// knn_max_k as compiled: the parameter, or k when it is 0.
int knn_max_k(const RenderContext& ctx);

}  // namespace caustic
