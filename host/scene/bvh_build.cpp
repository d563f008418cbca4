// bvh_build.cpp - binned SAH BVH (Wald 2007): 32 bins per axis over primitive centroids, all three
// axes tried, leaves of at most 8 primitives, and depth capped so traversal's fixed stack
// (cl/bvh.h: 64 entries a level) can never overflow. Flattened into nodes that hold both children's boxes.
#include <algorithm>
#include <cmath>
#include <atomic>
#include <exception>
#include <system_error>
#include <cstdlib>
#include <new>
#include <stdexcept>
#include <type_traits>
#include <thread>

#include "gpu_scene.h"
#include "common/run_parts.h"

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
static_assert(std::is_trivially_destructible<BuildNode>::value, "build nodes live in malloc'd storage");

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
    } else if (kind == PRIM_INSTANCE) {
        b.lo = a;  // its box's corners
        b.hi = bb;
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


// The bins of one node: a box and a count per bin on each axis, filled from a range of items.
// Boxes grow by min/max, so bins filled in parts and merged equal bins filled in one pass, and
// the tree does not depend on how many threads built it.
struct Bins {
    Box box[3][kBins];
    int count[3][kBins] = {};
    void add(const std::vector<Item>& items, int begin, int end, const Box& centroids, const glm::vec3& scale) {
        for (int i = begin; i < end; ++i) {
            const Item& it = items[i];
            for (int axis = 0; axis < 3; ++axis) {
                int b = std::min(kBins - 1, (int)((it.centroid[axis] - centroids.lo[axis]) * scale[axis]));
                count[axis][b]++;
                box[axis][b].grow(it.box);
            }
        }
    }
    void merge(const Bins& o) {
        for (int axis = 0; axis < 3; ++axis)
            for (int b = 0; b < kBins; ++b) { count[axis][b] += o.count[axis][b]; box[axis][b].grow(o.box[axis][b]); }
    }
};

// The build nodes, allocated from a shared counter by every thread. A tree of n primitives has
// at most 2n - 1 nodes; the storage is reserved, not written, so only the pages used are committed.
struct NodePool {
    explicit NodePool(size_t prims) : capacity(std::max<size_t>(1, 2 * prims)),
        storage(static_cast<BuildNode*>(std::malloc(capacity * sizeof(BuildNode)))) {
        if (!storage) throw std::bad_alloc();
    }
    ~NodePool() { std::free(storage); }
    int allocate() { return (int)used.fetch_add(1, std::memory_order_relaxed); }
    BuildNode& operator[](int i) { return storage[i]; }
    const BuildNode& operator[](int i) const { return storage[i]; }
    size_t capacity;
    BuildNode* storage;
    std::atomic<size_t> used{0};
};

// Builds depth first; a big node's bins are filled, and a big node's left subtree is built, on
// idle cores: `idle` counts the cores no builder runs on (a thread that waits gives its core
// back), so a thread that finishes early lends its core to the next big node anywhere in the
// tree. Nodes are numbered in the order threads allocate them, which varies; the tree does not,
// and flatten() lays it out depth first.
class Builder {
public:
    Builder(std::vector<Item>& items, NodePool& nodes, int threads) : items_(items), nodes_(nodes), idle_(threads - 1) {}
    BvhStats stats() const {
        BvhStats s;
        s.leaves = leaves_; s.max_depth = max_depth_; s.max_leaf = max_leaf_;
        return s;
    }

    // Builds the subtree of items [begin, end), whose centroids' bounds are `centroids` (the
    // parent's partition found them); returns its node.
    int build(int begin, int end, int depth, Box centroids) {
        int id = nodes_.allocate();
        BuildNode& n = *new (&nodes_[id]) BuildNode{};
        int count = end - begin;
        atomic_max(max_depth_, depth);
        auto make_leaf = [&]() {
            n.start = begin;
            n.count = count;
            leaves_.fetch_add(1, std::memory_order_relaxed);
            atomic_max(max_leaf_, count);
            return id;
        };
        if (count <= 1 || depth >= kMaxDepth) {
            for (int i = begin; i < end; ++i) n.box.grow(items_[i].box);
            return make_leaf();
        }

        glm::vec3 extent = centroids.hi - centroids.lo, scale;
        for (int axis = 0; axis < 3; ++axis) scale[axis] = extent[axis] > 0.0f ? kBins / extent[axis] : 0.0f;
        Bins bins;
        fill_bins(begin, end, centroids, scale, bins);
        for (int b = 0; b < kBins; ++b) n.box.grow(bins.box[0][b]);  // every item is in some bin of each axis
        float best_cost = INFINITY;
        int best_axis = -1, best_split = 0;
        for (int axis = 0; axis < 3; ++axis) {
            if (!(extent[axis] > 0.0f)) continue;
            float right_area[kBins];
            int right_count[kBins];
            Box acc;
            int cnt = 0;
            for (int b = kBins - 1; b > 0; --b) {
                acc.grow(bins.box[axis][b]);
                cnt += bins.count[axis][b];
                right_area[b] = acc.area();
                right_count[b] = cnt;
            }
            acc = Box();
            cnt = 0;
            for (int b = 0; b < kBins - 1; ++b) {
                acc.grow(bins.box[axis][b]);
                cnt += bins.count[axis][b];
                if (cnt == 0 || right_count[b + 1] == 0) continue;
                float cost = acc.area() * cnt + right_area[b + 1] * right_count[b + 1];
                if (cost < best_cost) { best_cost = cost; best_axis = axis; best_split = b + 1; }
            }
        }
        float parent_area = n.box.area();
        float leaf_cost = (float)count;
        float split_cost = parent_area > 0 ? 1.0f + best_cost / parent_area : INFINITY;
        int mid = -1;
        Box left_centroids, right_centroids;
        if (best_axis >= 0 && (count > kMaxLeaf || split_cost < leaf_cost)) {
            float axis_scale = scale[best_axis];
            float lo = centroids.lo[best_axis];
            mid = partition(begin, end, [&](const Item& it) {
                int b = std::min(kBins - 1, (int)((it.centroid[best_axis] - lo) * axis_scale));
                return b < best_split;
            }, left_centroids, right_centroids);
        } else if (count <= kMaxLeaf) {
            return make_leaf();
        }
        if (mid <= begin || mid >= end) {
            // all centroids coincide, SAH found nothing, or the split left a side empty: by count
            mid = begin + count / 2;
            left_centroids = right_centroids = Box();
            for (int i = begin; i < mid; ++i) left_centroids.grow(items_[i].centroid);
            for (int i = mid; i < end; ++i) right_centroids.grow(items_[i].centroid);
        }
        int l = -1, r = -1;
        if (mid - begin >= kParallelSubtree && take_idle(1)) {
            // the left subtree on the idle core, the right one here; each side gives its core
            // back when it is done (this one only until the other side is done too)
            run_parts(2, [&](int part) {
                if (part == 1) l = build(begin, mid, depth + 1, left_centroids);
                else r = build(mid, end, depth + 1, right_centroids);
                idle_.fetch_add(1);
            });
            idle_.fetch_sub(1);
        } else {
            l = build(begin, mid, depth + 1, left_centroids);
            r = build(mid, end, depth + 1, right_centroids);
        }
        nodes_[id].left = l;
        nodes_[id].right = r;
        return id;
    }

private:
    static constexpr int kParallelSubtree = 1 << 14;  // a left subtree of fewer items stays on this thread
    static constexpr int kParallelBins = 1 << 18;     // a node of fewer items is binned on this thread alone
    static constexpr int kMaxParts = 16;              // threads that bin one node at most

    static void atomic_max(std::atomic<int>& a, int v) {
        int cur = a.load(std::memory_order_relaxed);
        while (cur < v && !a.compare_exchange_weak(cur, v, std::memory_order_relaxed)) {}
    }

    // Takes up to `want` idle cores; returns how many it got.
    int take_idle(int want) {
        int cur = idle_.load();
        while (cur > 0) {
            int got = std::min(cur, want);
            if (idle_.compare_exchange_weak(cur, cur - got)) return got;
        }
        return 0;
    }

    // Runs body(begin, end, part) over parts of [begin, end): this thread and the idle cores it
    // could take; returns the number of parts.
    template <class Body>
    int parallel_parts(int begin, int end, Body body) {
        int extra = end - begin >= kParallelBins ? take_idle(kMaxParts - 1) : 0;
        int parts = 1 + extra;
        auto bound = [&](int p) { return begin + (int)((int64_t)(end - begin) * p / parts); };
        try {
            run_parts(parts, [&](int p) { body(bound(p), bound(p + 1), p); });
        } catch (...) {
            idle_.fetch_add(extra);
            throw;
        }
        idle_.fetch_add(extra);
        return parts;
    }

    // Hoare's partition of [begin, end) into the items on the left side and the rest (the order it
    // leaves is that of libstdc++'s std::partition), growing each side's centroid bounds as it
    // goes: every item is looked at once. Returns the first item of the right side.
    template <class LeftSide>
    int partition(int begin, int end, LeftSide left_side, Box& left, Box& right) {
        Item* first = items_.data() + begin;
        Item* last = items_.data() + end;
        while (true) {
            while (true) {
                if (first == last) return (int)(first - items_.data());
                if (!left_side(*first)) break;
                left.grow(first->centroid);
                ++first;
            }
            --last;
            while (true) {
                if (first == last) {  // *first is the right-side item the loop above stopped at
                    right.grow(first->centroid);
                    return (int)(first - items_.data());
                }
                if (left_side(*last)) break;
                right.grow(last->centroid);
                --last;
            }
            std::swap(*first, *last);
            left.grow(first->centroid);
            right.grow(last->centroid);
            ++first;
        }
    }

    void fill_bins(int begin, int end, const Box& centroids, const glm::vec3& scale, Bins& bins) {
        if (end - begin < kParallelBins) { bins.add(items_, begin, end, centroids, scale); return; }
        std::vector<Bins> part(kMaxParts);
        int parts = parallel_parts(begin, end, [&](int lo, int hi, int p) { part[p].add(items_, lo, hi, centroids, scale); });
        for (int p = 0; p < parts; ++p) bins.merge(part[p]);
    }

    std::vector<Item>& items_;
    NodePool& nodes_;
    std::atomic<int> idle_;
    std::atomic<int> leaves_{0}, max_depth_{0}, max_leaf_{0};
};

// A child reference (cl/bvh.h): an interior node's index, or a leaf's first primitive and count
// packed as ~(first << BVH_LEAF_COUNT_BITS | (count - 1)).
int32_t child_ref(const BuildNode& c, int gpu_index) {
    if (c.left >= 0) return gpu_index;
    return ~((c.start << BVH_LEAF_COUNT_BITS) | (c.count - 1));
}

void set_child(const NodePool& bn, int child, int gpu_index, float4& mn, float4& mx) {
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

int flatten(const NodePool& bn, int b, std::vector<BvhNode>& out) {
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

BvhStats build_bvh(std::vector<Prim>& prims, std::vector<BvhNode>& nodes, int threads) {
    if (prims.size() >= (size_t(1) << (31 - BVH_LEAF_COUNT_BITS)))
        throw std::length_error("more primitives than a BVH leaf reference can address (2^28)");
    if (threads <= 0) threads = (int)std::max(1u, std::thread::hardware_concurrency());
    std::vector<Item> items(prims.size());
    // body(begin, end, part) over the primitives, a part a thread where there are many
    int parts = prims.size() >= (1u << 19) ? threads : 1;
    auto for_parts = [&](auto body) {
        run_parts(parts, [&](int p) { body(prims.size() * p / parts, prims.size() * (p + 1) / parts, p); });
    };
    for_parts([&](size_t lo, size_t hi, int) {
        for (size_t i = lo; i < hi; ++i) {
            items[i].box = prim_box(prims[i]);
            items[i].centroid = (items[i].box.lo + items[i].box.hi) * 0.5f;
            items[i].prim = (uint32_t)i;
        }
    });
    NodePool pool(prims.size());
    Builder b(items, pool, threads);
    nodes.clear();
    if (!items.empty()) {
        std::vector<Box> part(parts);
        for_parts([&](size_t lo, size_t hi, int p) {
            for (size_t i = lo; i < hi; ++i) part[p].grow(items[i].centroid);
        });
        Box centroids;
        for (const Box& c : part) centroids.grow(c);
        b.build(0, (int)items.size(), 0, centroids);
    }
    std::vector<Prim> ordered(prims.size());
    for_parts([&](size_t lo, size_t hi, int) { for (size_t i = lo; i < hi; ++i) ordered[i] = prims[items[i].prim]; });
    prims.swap(ordered);
    BvhStats stats = b.stats();
    if (pool.used == 0 || pool[0].left < 0) {
        // no interior node: the root holds the single leaf (if any) beside an unreachable child
        BvhNode g{};
        if (pool.used) set_child(pool, 0, -1, g.lmin, g.lmax);
        else set_unreachable_child(g.lmin, g.lmax);
        set_unreachable_child(g.rmin, g.rmax);
        nodes.push_back(g);
    } else {
        nodes.reserve(pool.used / 2 + 1);
        flatten(pool, 0, nodes);
    }
    stats.nodes = (int)nodes.size();
    return stats;
}

}  // namespace caustic
