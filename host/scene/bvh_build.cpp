// bvh_build.cpp - binned SAH BVH (Wald 2007): 32 bins per axis over primitive centroids, all three
// axes tried, leaves of at most 8 primitives, and depth capped so traversal's fixed stack
// (cl/bvh.h, 64 entries) can never overflow. Flattened into nodes that hold both children's boxes.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "gpu_scene.h"

namespace caustic {
namespace {

constexpr int kBins = 32;
constexpr int kMaxLeaf = 1 << BVH_LEAF_COUNT_BITS;  // what a leaf reference can hold
constexpr int kMaxDepth = 60;

struct Box {
    glm::vec3 lo{INFINITY}, hi{-INFINITY};
    void grow(const Box& b) { lo = glm::min(lo, b.lo); hi = glm::max(hi, b.hi); }
    void grow(glm::vec3 p) { lo = glm::min(lo, p); hi = glm::max(hi, p); }
    float area() const {
        glm::vec3 d = hi - lo;
        if (d.x < 0) return 0.0f;
        return 2.0f * (d.x * d.y + d.y * d.z + d.z * d.x);
    }
};

struct Item {
    Box box;
    glm::vec3 centroid;
    uint32_t prim;
};

struct BuildNode {
    Box box;
    int left = -1, right = -1;  // -1: a leaf
    int start = 0, count = 0;
};

Box prim_box(const Prim& p) {
    Box b;
    int kind = cs_as_int(p.b.w);
    glm::vec3 a(p.a.x, p.a.y, p.a.z), bb(p.b.x, p.b.y, p.b.z), c(p.c.x, p.c.y, p.c.z);
    if (kind == PRIM_SPHERE) {
        b.lo = a - glm::vec3(p.b.x);
        b.hi = a + glm::vec3(p.b.x);
    } else if (kind == PRIM_DISK) {
        glm::vec3 e = glm::abs(bb) + glm::abs(c);
        b.lo = a - e;
        b.hi = a + e;
    } else {
        b.grow(a); b.grow(bb); b.grow(c);
    }
    // round outwards: the float box must contain the exact surface
    for (int i = 0; i < 3; ++i) {
        b.lo[i] = std::nextafter(b.lo[i], -INFINITY);
        b.hi[i] = std::nextafter(b.hi[i], INFINITY);
    }
    return b;
}

class Builder {
public:
    Builder(std::vector<Item>& items) : items_(items) {}
    std::vector<BuildNode> nodes;
    BvhStats stats;

    int build(int begin, int end, int depth) {
        BuildNode n;
        Box centroids;
        for (int i = begin; i < end; ++i) { n.box.grow(items_[i].box); centroids.grow(items_[i].centroid); }
        int count = end - begin;
        int id = (int)nodes.size();
        nodes.push_back(n);
        stats.max_depth = std::max(stats.max_depth, depth);
        auto make_leaf = [&]() {
            nodes[id].start = begin;
            nodes[id].count = count;
            stats.leaves++;
            stats.max_leaf = std::max(stats.max_leaf, count);
            return id;
        };
        if (count <= 1 || depth >= kMaxDepth) return make_leaf();

        float best_cost = INFINITY;
        int best_axis = -1, best_split = 0;
        glm::vec3 extent = centroids.hi - centroids.lo;
        for (int axis = 0; axis < 3; ++axis) {
            if (!(extent[axis] > 0.0f)) continue;
            Box bins[kBins];
            int counts[kBins] = {0};
            float scale = kBins / extent[axis];
            for (int i = begin; i < end; ++i) {
                int b = std::min(kBins - 1, (int)((items_[i].centroid[axis] - centroids.lo[axis]) * scale));
                counts[b]++;
                bins[b].grow(items_[i].box);
            }
            float right_area[kBins];
            int right_count[kBins];
            Box acc;
            int cnt = 0;
            for (int b = kBins - 1; b > 0; --b) {
                acc.grow(bins[b]);
                cnt += counts[b];
                right_area[b] = acc.area();
                right_count[b] = cnt;
            }
            acc = Box();
            cnt = 0;
            for (int b = 0; b < kBins - 1; ++b) {
                acc.grow(bins[b]);
                cnt += counts[b];
                if (cnt == 0 || right_count[b + 1] == 0) continue;
                float cost = acc.area() * cnt + right_area[b + 1] * right_count[b + 1];
                if (cost < best_cost) { best_cost = cost; best_axis = axis; best_split = b + 1; }
            }
        }
        float parent_area = n.box.area();
        float leaf_cost = (float)count;
        float split_cost = parent_area > 0 ? 1.0f + best_cost / parent_area : INFINITY;
        int mid;
        if (best_axis >= 0 && (count > kMaxLeaf || split_cost < leaf_cost)) {
            float scale = kBins / extent[best_axis];
            float lo = centroids.lo[best_axis];
            auto it = std::partition(items_.begin() + begin, items_.begin() + end, [&](const Item& it) {
                int b = std::min(kBins - 1, (int)((it.centroid[best_axis] - lo) * scale));
                return b < best_split;
            });
            mid = (int)(it - items_.begin());
        } else if (count > kMaxLeaf) {
            // all centroids coincide (or SAH found nothing): split by count
            mid = begin + count / 2;
        } else {
            return make_leaf();
        }
        if (mid == begin || mid == end) mid = begin + count / 2;
        int l = build(begin, mid, depth + 1);
        int r = build(mid, end, depth + 1);
        nodes[id].left = l;
        nodes[id].right = r;
        return id;
    }

private:
    std::vector<Item>& items_;
};

// A child reference (cl/bvh.h): an interior node's index, or a leaf's first primitive and count
// packed as ~(first << BVH_LEAF_COUNT_BITS | (count - 1)).
int32_t child_ref(const BuildNode& c, int gpu_index) {
    if (c.left >= 0) return gpu_index;
    return ~((c.start << BVH_LEAF_COUNT_BITS) | (c.count - 1));
}

void set_child(const std::vector<BuildNode>& bn, int child, int gpu_index, float4& mn, float4& mx) {
    const BuildNode& c = bn[child];
    mn = float4{c.box.lo.x, c.box.lo.y, c.box.lo.z, cs_as_float(child_ref(c, gpu_index))};
    mx = float4{c.box.hi.x, c.box.hi.y, c.box.hi.z, 0};
}

// A child no ray reaches: the box is the point (+inf, +inf, +inf), whose slab test fails for every
// finite direction (some slab is entered at +inf, or left at -inf).
void set_unreachable_child(float4& mn, float4& mx) {
    mn = float4{INFINITY, INFINITY, INFINITY, cs_as_float((int32_t)~0)};
    mx = float4{INFINITY, INFINITY, INFINITY, 0};
}

int flatten(const std::vector<BuildNode>& bn, int b, std::vector<BvhNode>& out) {
    int idx = (int)out.size();
    out.push_back(BvhNode{});
    const BuildNode& n = bn[b];
    int li = bn[n.left].left >= 0 ? flatten(bn, n.left, out) : -1;
    int ri = bn[n.right].left >= 0 ? flatten(bn, n.right, out) : -1;
    BvhNode g{};
    set_child(bn, n.left, li, g.lmin, g.lmax);
    set_child(bn, n.right, ri, g.rmin, g.rmax);
    out[idx] = g;
    return idx;
}

}  // namespace

BvhStats build_bvh(std::vector<Prim>& prims, std::vector<BvhNode>& nodes) {
    if (prims.size() >= (size_t(1) << (31 - BVH_LEAF_COUNT_BITS)))
        throw std::length_error("more primitives than a BVH leaf reference can address (2^28)");
    std::vector<Item> items(prims.size());
    for (size_t i = 0; i < prims.size(); ++i) {
        items[i].box = prim_box(prims[i]);
        items[i].centroid = (items[i].box.lo + items[i].box.hi) * 0.5f;
        items[i].prim = (uint32_t)i;
    }
    Builder b(items);
    nodes.clear();
    if (!items.empty()) b.build(0, (int)items.size(), 0);
    std::vector<Prim> ordered(prims.size());
    for (size_t i = 0; i < items.size(); ++i) ordered[i] = prims[items[i].prim];
    prims.swap(ordered);
    if (b.nodes.empty() || b.nodes[0].left < 0) {
        // no interior node: the root holds the single leaf (if any) beside an unreachable child
        BvhNode g{};
        if (!b.nodes.empty()) set_child(b.nodes, 0, -1, g.lmin, g.lmax);
        else set_unreachable_child(g.lmin, g.lmax);
        set_unreachable_child(g.rmin, g.rmax);
        nodes.push_back(g);
    } else {
        flatten(b.nodes, 0, nodes);
    }
    b.stats.nodes = (int)nodes.size();
    return b.stats;
}

}  // namespace caustic
