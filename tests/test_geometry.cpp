// Geometry on the device (PoCL): BVH traversal equals brute force, spawned rays never re-hit
// their own surface at any scale, and closed meshes never leak, even at vertices and edges.
#include <catch2/catch.hpp>

#include <glm/gtc/matrix_transform.hpp>
#include <array>
#include <cmath>
#include <cstring>
#include <random>

#include "common/prelude_cpp.h"
#include "cl/features.h"
#include "cl/math.h"
#include "cl/types.h"
#include "cl/ray.h"
#include "cl/intersect.h"
#include "cl/bvh.h"
#include "render/device_scene.h"
#include "scene/gpu_scene.h"
#include "test_support.h"

using namespace caustic;

namespace {

RayRecord record(glm::dvec3 o, glm::dvec3 d) {
    d = glm::normalize(d);
    return RayRecord{float4{(float)o.x, (float)o.y, (float)o.z, 0.0f}, float4{(float)d.x, (float)d.y, (float)d.z, INFINITY}};
}

std::vector<Hit> trace_on_device(DeviceScene& ds, const std::vector<RayRecord>& rays) {
    Device& dev = test_device();
    auto rb = dev.alloc(rays.size() * sizeof(RayRecord));
    auto hb = dev.alloc(rays.size() * sizeof(Hit));
    dev.upload(*rb, rays.data(), rays.size() * sizeof(RayRecord));
    auto k = test_program(FEATURE_ALL, kBenchRaysProgram).kernel("trace_rays");
    k->set_buffer(0, ds.nodes());
    k->set_buffer(1, ds.prims());
    k->set_buffer(2, ds.instances());
    k->set_buffer(3, *rb);
    k->set_buffer(4, *hb);
    k->set_u32(5, (uint32_t)rays.size());
    k->launch(rays.size());
    std::vector<Hit> hits(rays.size());
    dev.download(*hb, hits.data(), hits.size() * sizeof(Hit));
    return hits;
}

// Traces rays, then spawns a cosine-distributed ray from every hit (outwards, or into the
// surface when inward) with the kernels' own surface reconstruction and offsetting, and traces
// those. Returns the first hits and the second.
void bounce_on_device(DeviceScene& ds, std::vector<RayRecord> rays, bool inward, std::vector<Hit>& first,
                      std::vector<Hit>& second) {
    Device& dev = test_device();
    size_t n = rays.size();
    auto rb = dev.alloc(n * sizeof(RayRecord));
    auto hb = dev.alloc(n * sizeof(Hit));
    dev.upload(*rb, rays.data(), n * sizeof(RayRecord));
    Program& prog = test_program(FEATURE_ALL, kBenchRaysProgram);
    auto trace = prog.kernel("trace_rays");
    trace->set_buffer(0, ds.nodes());
    trace->set_buffer(1, ds.prims());
    trace->set_buffer(2, ds.instances());
    trace->set_buffer(3, *rb);
    trace->set_buffer(4, *hb);
    trace->set_u32(5, (uint32_t)n);
    trace->launch(n);
    first.resize(n);
    dev.download(*hb, first.data(), n * sizeof(Hit));
    auto bounce = prog.kernel("generate_diffuse_rays");
    int a = ds.bind(*bounce);
    bounce->set_buffer(a, *rb);
    bounce->set_buffer(a + 1, *hb);
    bounce->set_u32(a + 2, (uint32_t)n);
    bounce->set_u32(a + 3, 99u);
    bounce->set_u32(a + 4, inward ? 1u : 0u);
    bounce->launch(n);
    trace->launch(n);
    second.resize(n);
    dev.download(*hb, second.data(), n * sizeof(Hit));
}

Scene bunny_scene() {
    Scene s = test_scene(16, 16, {0, 0, 1}, {0, 0, 0}, 40);
    int m = add_diffuse(s, glm::vec3(0.5f));
    ObjMesh mesh = read_obj(test_source_dir() + "/scenes/meshes/bunny-closed.obj", false);
    SceneShape sh;
    sh.type = "obj";
    sh.origin = "bunny";
    sh.material = m;
    sh.positions = mesh.positions;
    sh.triangles = mesh.triangles;
    s.shapes.push_back(sh);
    return s;
}

}  // namespace

TEST_CASE("BVH closest hits equal brute force, on the host and on the device", "[geometry]") {
    Scene s = bunny_scene();
    add_sphere(s, {0.02, 0.1, 0.0}, 0.03, 0);  // an analytic primitive among the triangles
    GpuScene g = build_gpu_scene(s, 16, 16, 8, glm::dvec3(0.0));
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1, 1);
    glm::dvec3 lo, hi;
    s.bounds(lo, hi);
    glm::dvec3 c = (lo + hi) * 0.5, e = (hi - lo) * 0.5;
    std::vector<RayRecord> rays;
    for (int i = 0; i < 20000; ++i) {
        glm::dvec3 o = c + glm::dvec3(u(rng), u(rng), u(rng)) * e * 2.0;
        glm::dvec3 t = c + glm::dvec3(u(rng), u(rng), u(rng)) * e;
        rays.push_back(record(o, t - o));
    }
    DeviceScene ds(test_device(), g);
    size_t reported = 0;  // what `caustic info` says a device holds is what DeviceScene uploaded
    for (const auto& a : scene_device_bytes(g)) reported += a.bytes;
    CHECK(reported == ds.bytes());
    std::vector<Hit> dev_hits = trace_on_device(ds, rays);
    int mismatches = 0, host_mismatches = 0, hits = 0;
    for (size_t i = 0; i < rays.size(); ++i) {
        Ray r = make_ray(f3(rays[i].o), f3(rays[i].d), 0.0f, CS_INF);
        RayPre pre = ray_precompute(r);
        Hit brute{CS_INF, 0, 0, -1, -1};
        Ray rb = r;
        for (int p = 0; p < (int)g.prims.size(); ++p) intersect_prim(g.prims.data(), p, &rb, &pre, &brute, mask_pass_none());
        Hit bvh{CS_INF, 0, 0, -1, -1};
        int found = bvh_closest_hit(g.nodes.data(), g.prims.data(), g.instances.data(), r, &bvh, nullptr);
        hits += brute.prim >= 0;
        if (found != (brute.prim >= 0) || bvh.t != brute.t) ++host_mismatches;
        const Hit& d = dev_hits[i];
        bool same = (d.prim < 0 && brute.prim < 0) ||
                    (d.prim >= 0 && brute.prim >= 0 && std::fabs(d.t - brute.t) <= 1e-5f * brute.t);
        if (!same) ++mismatches;
    }
    CHECK(hits > 5000);
    CHECK(host_mismatches == 0);
    CHECK(mismatches == 0);
}

TEST_CASE("spawned rays never re-hit their own surface, from 1e-4 to 1e4 and 1e5 away", "[geometry]") {
    struct Config { double size; glm::dvec3 centre; };
    std::vector<Config> configs;
    for (double size : {1e-4, 1e-2, 1.0, 1e2, 1e4}) configs.push_back({size, {0, 0, 0}});
    configs.push_back({1.0, {1e5, -1e5, 1e5}});
    configs.push_back({10.0, {1e5, -1e5, 1e5}});
    const int n = 100000;
    for (const auto& cfg : configs) {
        // a sphere, a box, and the box as an instance of a group holding a unit box (the ray then
        // meets it in the group's space, through the instance's transform and back)
        for (int shape = 0; shape < 3; ++shape) {
            Scene s = test_scene(16, 16, cfg.centre + glm::dvec3(0, 0, 4 * cfg.size), cfg.centre, 40);
            int m = add_diffuse(s, glm::vec3(0.5f));
            glm::dmat4 box = glm::translate(glm::dmat4(1.0), cfg.centre) * glm::rotate(glm::dmat4(1.0), 0.3, glm::dvec3(1, 2, 3)) *
                             glm::scale(glm::dmat4(1.0), glm::dvec3(cfg.size));
            if (shape == 0) add_sphere(s, cfg.centre, cfg.size, m);
            else if (shape == 1) add_cube(s, box, m);
            else {
                add_cube(s, glm::rotate(glm::dmat4(1.0), 0.7, glm::dvec3(0, 1, 0)), m);
                s.shapes.back().group = 0;
                s.groups.push_back(SceneGroup{"box", "box", {(int)s.shapes.size() - 1}});
                s.instances.push_back(SceneInstance{0, box * glm::rotate(glm::dmat4(1.0), -0.7, glm::dvec3(0, 1, 0)), "instance"});
            }
            GpuScene g = build_gpu_scene(s, 16, 16, 8, glm::dvec3(0.0));
            DeviceScene ds(test_device(), g);
            std::mt19937 rng(11);
            std::normal_distribution<double> nd;
            std::uniform_real_distribution<double> u(-0.8, 0.8);
            std::vector<RayRecord> rays;
            for (int i = 0; i < n; ++i) {
                glm::dvec3 dir = glm::normalize(glm::dvec3(nd(rng), nd(rng), nd(rng)));
                glm::dvec3 o = cfg.centre + dir * (4.0 * cfg.size);
                glm::dvec3 t = cfg.centre + glm::dvec3(u(rng), u(rng), u(rng)) * cfg.size;
                rays.push_back(record(o, t - o));
            }
            for (int inward = 0; inward < 2; ++inward) {
                std::vector<Hit> first, second;
                bounce_on_device(ds, rays, inward, first, second);
                int spawned = 0, bad = 0, leaked = 0, same_face = 0;
                for (int i = 0; i < n; ++i) {
                    if (first[i].prim < 0) continue;
                    ++spawned;
                    if (!inward) {
                        bad += second[i].prim >= 0;  // nothing else is there: any hit is a self-hit
                    } else if (second[i].prim < 0) {
                        ++bad;                       // leaked out through the surface
                        ++leaked;
                    } else if (shape == 0) {
                        bad += second[i].t < 1e-4f * (float)cfg.size;  // re-hit at the start
                    } else {
                        int a = cs_as_int(g.prims[first[i].prim].c.w) / 2, b = cs_as_int(g.prims[second[i].prim].c.w) / 2;
                        bad += a == b;               // a ray into a convex box cannot meet its own face
                        same_face += a == b;
                    }
                }
                INFO((shape == 2 ? "instanced cube" : shape ? "cube" : "sphere") << " of size " << cfg.size << " at (" << cfg.centre.x << ", " << cfg.centre.y
                                                 << ", " << cfg.centre.z << "), " << (inward ? "inward" : "outward")
                                                 << ": " << leaked << " leaked, " << same_face << " met their own face");
                CHECK(spawned > n / 4);
                CHECK(bad - leaked == 0);  // self-hits: none anywhere
                // Leaks of rays spawned into a box near its edges: none, except where the box is
                // only ~2^8 float steps wide (size 1 at 1e5), where a spawned origin can only sit on
                // a grid of 0.008 and a few in 10^4 land outside the neighbouring face (the instance,
                // whose rays go into its group's space and back, a few in 10^3).
                double far = glm::length(cfg.centre) / cfg.size;
                if (far < 1e4) CHECK(leaked == 0);
                else CHECK(leaked <= spawned / (shape == 2 ? 400 : 1000));
            }
        }
    }
}

TEST_CASE("closed meshes do not leak: rays from inside aimed at vertices, edges and faces", "[geometry]") {
    Scene s = bunny_scene();
    add_cube(s, glm::translate(glm::dmat4(1.0), glm::dvec3(1, 0, 0)) * glm::rotate(glm::dmat4(1.0), 0.5, glm::dvec3(0, 1, 1)) *
                    glm::scale(glm::dmat4(1.0), glm::dvec3(0.1)), 0);
    GpuScene g = build_gpu_scene(s, 16, 16, 8, glm::dvec3(0.0));
    DeviceScene ds(test_device(), g);
    std::vector<RayRecord> rays;
    // an interior point of each mesh: the midpoint of the first two crossings of a ray through it
    for (int shape = 0; shape < 2; ++shape) {
        const SceneShape& sh = s.shapes[shape];
        glm::dvec3 lo(1e9), hi(-1e9);
        for (auto& p : sh.positions) { lo = glm::min(lo, p); hi = glm::max(hi, p); }
        glm::dvec3 c = (lo + hi) * 0.5;
        glm::dvec3 o = c - glm::dvec3(0, 0, 10 * glm::length(hi - lo));
        std::vector<double> ts;
        for (const auto& t : sh.triangles) {
            Ray r = make_ray(MAKE_FLOAT3(o.x, o.y, o.z), MAKE_FLOAT3(0, 0, 1), 0.0f, CS_INF);
            float tt, b1, b2;
            glm::dvec3 a = sh.positions[t.x], b = sh.positions[t.y], cc = sh.positions[t.z];
            if (intersect_triangle(r, ray_precompute(r), MAKE_FLOAT3(a.x, a.y, a.z), MAKE_FLOAT3(b.x, b.y, b.z),
                                   MAKE_FLOAT3(cc.x, cc.y, cc.z), &tt, &b1, &b2))
                ts.push_back(tt);
        }
        std::sort(ts.begin(), ts.end());
        REQUIRE(ts.size() >= 2);
        glm::dvec3 inside = o + glm::dvec3(0, 0, 0.5 * (ts[0] + ts[1]));
        for (size_t ti = 0; ti < sh.triangles.size(); ++ti) {
            const auto& t = sh.triangles[ti];
            glm::dvec3 v[3] = {sh.positions[t.x], sh.positions[t.y], sh.positions[t.z]};
            for (int k = 0; k < 3; ++k) {
                rays.push_back(record(inside, v[k] - inside));                           // a vertex
                rays.push_back(record(inside, (v[k] + v[(k + 1) % 3]) * 0.5 - inside));  // an edge midpoint
                rays.push_back(record(inside, (v[k] * 0.9 + v[(k + 1) % 3] * 0.1) - inside));
            }
            rays.push_back(record(inside, (v[0] + v[1] + v[2]) / 3.0 - inside));        // the face
        }
    }
    std::vector<Hit> hits = trace_on_device(ds, rays);
    int leaks = 0;
    for (const auto& h : hits) leaks += h.prim < 0;
    CHECK(rays.size() > 20000);
    CHECK(leaks == 0);
}

TEST_CASE("the BVH stays within the traversal stack on degenerate input", "[geometry]") {
    // many identical triangles: no SAH split exists, the builder splits by count
    std::vector<Prim> prims;
    for (int i = 0; i < 5000; ++i)
        prims.push_back(Prim{float4{0, 0, 0, cs_as_float((int32_t)0)}, float4{1, 0, 0, cs_as_float((int32_t)PRIM_TRIANGLE)},
                             float4{0, 1, 0, cs_as_float((int32_t)i)}});
    std::vector<BvhNode> nodes;
    BvhStats st = build_bvh(prims, nodes);
    CHECK(st.max_depth < BVH_STACK_SIZE);
    CHECK(st.max_leaf <= 8);
    Ray r = make_ray(MAKE_FLOAT3(0.2f, 0.2f, 1.0f), MAKE_FLOAT3(0, 0, -1), 0.0f, CS_INF);
    Hit h{CS_INF, 0, 0, -1, -1};
    CHECK(bvh_closest_hit(nodes.data(), prims.data(), nullptr, r, &h, nullptr) == 1);
    CHECK(h.t == Approx(1.0f));
}

TEST_CASE("the BVH is the same tree whatever number of threads builds it", "[geometry]") {
    // a rippled grid of 2 x 600 x 600 triangles: big enough that nodes are binned in parts and
    // subtrees are built on threads of their own
    std::vector<Prim> prims;
    const int n = 600;
    auto at = [&](int i, int j) {
        float x = i / float(n), y = j / float(n);
        return float4{x, y, 0.05f * std::sin(40.0f * x) * std::cos(33.0f * y), 0.0f};
    };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            float4 a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
            for (auto [p, q, r] : {std::array<float4, 3>{a, b, c}, std::array<float4, 3>{a, c, d}}) {
                int32_t id = (int32_t)prims.size();
                p.w = cs_as_float(0); q.w = cs_as_float((int32_t)PRIM_TRIANGLE); r.w = cs_as_float(id);
                prims.push_back(Prim{p, q, r});
            }
        }
    std::vector<Prim> one = prims;
    std::vector<BvhNode> one_nodes;
    BvhStats one_stats = build_bvh(one, one_nodes, 1);
    for (int threads : {2, 3, 7, 8}) {  // 7 does not divide the count: parts of unequal size
        std::vector<Prim> many = prims;
        std::vector<BvhNode> many_nodes;
        BvhStats st = build_bvh(many, many_nodes, threads);
        INFO(threads << " threads");
        CHECK(st.nodes == one_stats.nodes);
        CHECK(st.leaves == one_stats.leaves);
        CHECK(st.max_depth == one_stats.max_depth);
        REQUIRE(many_nodes.size() == one_nodes.size());
        CHECK(std::memcmp(many_nodes.data(), one_nodes.data(), one_nodes.size() * sizeof(BvhNode)) == 0);
        CHECK(std::memcmp(many.data(), one.data(), one.size() * sizeof(Prim)) == 0);
    }
}

TEST_CASE("a BVH of one leaf, or of nothing: the unreachable sibling box is never entered", "[geometry]") {
    std::vector<Prim> one = {Prim{float4{-1, -1, 0, cs_as_float((int32_t)0)}, float4{1, -1, 0, cs_as_float((int32_t)PRIM_TRIANGLE)},
                                  float4{0, 1, 0, cs_as_float((int32_t)0)}}};
    std::vector<BvhNode> nodes;
    build_bvh(one, nodes);
    REQUIRE(nodes.size() == 1);
    std::vector<Prim> none;
    std::vector<BvhNode> empty_nodes;
    build_bvh(none, empty_nodes);
    REQUIRE(empty_nodes.size() == 1);
    // every octant of directions, axis-aligned ones and signed zeros included, with finite and infinite tmax
    int hits = 0, misses = 0, empty_hits = 0;
    const float comps[] = {-1.0f, -0.0f, 0.0f, 0.3f, 1.0f};
    for (float dx : comps)
        for (float dy : comps)
            for (float dz : comps) {
                if (dx == 0 && dy == 0 && dz == 0) continue;
                float3 d = normalize(MAKE_FLOAT3(dx, dy, dz));
                for (float tmax : {CS_INF, 100.0f}) {
                    Ray r = make_ray(MAKE_FLOAT3(0.0f, 0.0f, 0.0f) - d * 2.0f, d, 0.0f, tmax);
                    Hit h{CS_INF, 0, 0, -1, -1};
                    bool hit = bvh_closest_hit(nodes.data(), one.data(), nullptr, r, &h, nullptr) == 1;
                    bool any = bvh_transmittance(nodes.data(), one.data(), nullptr, r, mask_pass_none()) == 0.0f;
                    CHECK(hit == any);
                    // the ray passes through the origin, inside the triangle, unless it runs in its plane
                    bool expect = d.z != 0.0f;
                    CHECK(hit == expect);
                    if (hit) CHECK(h.t == Approx(2.0f));
                    (hit ? hits : misses)++;
                    Hit e{CS_INF, 0, 0, -1, -1};
                    empty_hits += bvh_closest_hit(empty_nodes.data(), none.data(), nullptr, r, &e, nullptr);
                    empty_hits += bvh_transmittance(empty_nodes.data(), none.data(), nullptr, r, mask_pass_none()) == 0.0f;
                }
            }
    CHECK(hits > 100);
    CHECK(misses > 10);
    CHECK(empty_hits == 0);
}
