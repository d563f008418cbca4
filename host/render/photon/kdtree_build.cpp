#include "render/photon/kdtree_build.h"

#include <algorithm>
#include <future>

namespace caustic {
namespace {

float coord(const Photon& p, int axis) { return axis == 0 ? p.x : (axis == 1 ? p.y : p.z); }

// Subtrees of more than this many photons, down to this depth, are built on threads of their
// own (up to 2^depth of them); the rule does not depend on the machine, nor does the tree.
constexpr uint32_t kParallelPhotons = 1u << 16;
constexpr uint32_t kParallelDepth = 6;

// The nodes each child of a split may use: enough for a full tree over its photons (2n - 1, no
// leaf is ever empty then), the spare shared; only splits that leave a side empty (a node-box
// centre beside every photon) can run a subtree out of budget, and it ends in leaves there. A
// budget per subtree, not a count shared by all, keeps the tree independent of the threads.
void split_budget(uint64_t budget, uint32_t a, uint32_t b, uint64_t* left, uint64_t* right) {
    uint64_t avail = budget - 1, need_l = a ? 2ull * a - 1 : 1, need_r = b ? 2ull * b - 1 : 1;
    if (need_l + need_r <= avail) *left = need_l + (avail - need_l - need_r) / 2;
    else *left = std::min(avail - 1, std::max<uint64_t>(1, avail * need_l / (need_l + need_r)));
    *right = avail - *left;
}

struct Builder {
    std::vector<Photon>& ph;
    const KdBuildOptions& opt;
    std::vector<KdNode> nodes;
    KdTreeStats stats;
    double depth_sum = 0;

    uint32_t leaf(uint32_t begin, uint32_t end, uint32_t depth) {
        uint32_t id = (uint32_t)nodes.size();
        nodes.push_back(KdNode{0.0f, KD_LEAF, begin, end});
        ++stats.leaves;
        depth_sum += depth;
        stats.max_depth = std::max(stats.max_depth, depth);
        return id;
    }

    // Appends a subtree built apart (root at its index 0) as the next nodes, its child indices
    // moved by where it lands (a leaf's a, b are photon indices: unchanged).
    uint32_t append(const Builder& sub) {
        uint32_t base = (uint32_t)nodes.size();
        for (KdNode nd : sub.nodes) {
            if (nd.axis != KD_LEAF) { nd.a += base; nd.b += base; }
            nodes.push_back(nd);
        }
        stats.leaves += sub.stats.leaves;
        stats.max_depth = std::max(stats.max_depth, sub.stats.max_depth);
        depth_sum += sub.depth_sum;
        return base;
    }

    uint32_t build(uint32_t begin, uint32_t end, float3 lo, float3 hi, uint32_t depth, uint64_t budget) {
        uint32_t n = end - begin;
        if (n <= opt.min_leaf || depth >= opt.max_depth || budget < 3) return leaf(begin, end, depth);
        float3 blo = lo, bhi = hi;  // the box that chooses the axis (and the centre)
        if (opt.axis == KdBuildOptions::PhotonBox) {
            blo = MAKE_FLOAT3(CS_FLOAT_MAX, CS_FLOAT_MAX, CS_FLOAT_MAX);
            bhi = MAKE_FLOAT3(-CS_FLOAT_MAX, -CS_FLOAT_MAX, -CS_FLOAT_MAX);
            for (uint32_t i = begin; i < end; ++i) {
                float3 p = photon_position(ph[i]);
                blo = fmin(blo, p);
                bhi = fmax(bhi, p);
            }
        }
        float3 ext = bhi - blo;
        int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
        if (!(f3_get(ext, axis) > 0.0f)) return leaf(begin, end, depth);  // all photons at one point
        float split;
        uint32_t mid;
        auto less = [axis](const Photon& a, const Photon& b) { return coord(a, axis) < coord(b, axis); };
        if (opt.split == KdBuildOptions::Median) {
            mid = begin + n / 2;
            std::nth_element(ph.begin() + begin, ph.begin() + mid, ph.begin() + end, less);
            split = coord(ph[mid], axis);
        } else {
            if (opt.split == KdBuildOptions::Average) {
                double sum = 0;
                for (uint32_t i = begin; i < end; ++i) sum += coord(ph[i], axis);
                split = (float)(sum / n);
            } else {
                split = 0.5f * (f3_get(blo, axis) + f3_get(bhi, axis));
            }
            mid = (uint32_t)(std::partition(ph.begin() + begin, ph.begin() + end,
                                            [&](const Photon& p) { return coord(p, axis) < split; }) - ph.begin());
            // the node's own box always shrinks, but the photons may all fall on one side of a
            // photon-box centre only when they sit on the split: stop there
            if ((mid == begin || mid == end) && opt.axis == KdBuildOptions::PhotonBox) return leaf(begin, end, depth);
        }
        uint32_t id = (uint32_t)nodes.size();
        nodes.push_back(KdNode{split, (uint32_t)axis, 0u, 0u});
        float3 left_hi = hi, right_lo = lo;
        if (axis == 0) { left_hi.x = split; right_lo.x = split; }
        else if (axis == 1) { left_hi.y = split; right_lo.y = split; }
        else { left_hi.z = split; right_lo.z = split; }
        uint64_t budget_l, budget_r;
        split_budget(budget, mid - begin, end - mid, &budget_l, &budget_r);
        uint32_t a, b;
        if (depth < kParallelDepth && n > kParallelPhotons) {
            // both halves apart (the left on another thread), laid out after this node as the
            // sequential build would: the left subtree, then the right
            Builder left{ph, opt, {}, {}, 0}, right{ph, opt, {}, {}, 0};
            auto done = std::async(std::launch::async, [&] { left.build(begin, mid, lo, left_hi, depth + 1, budget_l); });
            right.build(mid, end, right_lo, hi, depth + 1, budget_r);
            done.get();
            a = append(left);
            b = append(right);
        } else {
            a = build(begin, mid, lo, left_hi, depth + 1, budget_l);
            b = build(mid, end, right_lo, hi, depth + 1, budget_r);
        }
        nodes[id].a = a;
        nodes[id].b = b;
        return id;
    }
};

}  // namespace

std::vector<KdNode> build_kdtree(std::vector<Photon>& photons, float3 lo, float3 hi, const KdBuildOptions& options,
                                 KdTreeStats* stats) {
    Builder b{photons, options, {}, {}, 0};
    b.nodes.reserve(2 * photons.size() / std::max(1u, options.min_leaf) + 2);
    uint64_t budget = options.max_nodes ? options.max_nodes : ~0ull;
    b.build(0, (uint32_t)photons.size(), lo, hi, 0, budget);
    b.stats.nodes = (uint32_t)b.nodes.size();
    b.stats.mean_leaf_depth = b.stats.leaves ? b.depth_sum / b.stats.leaves : 0;
    if (stats) *stats = b.stats;
    return b.nodes;
}

}  // namespace caustic
