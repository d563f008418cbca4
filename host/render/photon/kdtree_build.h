// kdtree_build.h - the KD-tree over a photon map, built on the host, top-down, the two halves of
// each large node on threads of their own (the same tree as one thread builds: node order and
// photon order included).
// Split axis: the longest extent of the node's box (the thesis's "old" rule) or of the photons
// inside it ("new"); split position: the box's centre, the photons' average or their median.
#pragma once
#include <cstdint>
#include <vector>

#include "common/prelude_cpp.h"
#include "cl/math.h"
#include "cl/photon/photon_types.h"
#include "cl/photon/photon.h"

namespace caustic {

struct KdBuildOptions {
    enum Axis { NodeBox, PhotonBox } axis = PhotonBox;
    enum Split { Centre, Average, Median } split = Median;
    uint32_t min_leaf = 8;   // a node with this many photons or fewer is a leaf
    uint32_t max_depth = 32; // and every node at this depth (at most 60: the traversal's stack)
    uint32_t max_nodes = 0;  // node budget (the device buffer); a node that would exceed it is a leaf
};

struct KdTreeStats { uint32_t nodes = 0, leaves = 0, max_depth = 0; double mean_leaf_depth = 0; };

// Reorders photons so that every leaf's photons are contiguous and returns the nodes (root 0).
// lo, hi: the box of the whole map.
std::vector<KdNode> build_kdtree(std::vector<Photon>& photons, float3 lo, float3 hi, const KdBuildOptions& options,
                                 KdTreeStats* stats = nullptr);

}  // namespace caustic
