// Photon mapping: the record's packing error, the device prefix sum, kNN on the grid (both
// expansions, heap and sorted list) against brute force, the emission plan's flux shares,
// Russian roulette's expected flux, the caustic tags, overflow, and pm / pm_direct against
// analytic answers (white furnace) and the path tracer.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstring>
#include <map>
#include <glm/gtc/matrix_transform.hpp>
#include <random>
#include <tuple>

#include "device/program_cache.h"
#include "render/photon/photon_mapper.h"
#include "render/prefix_sum.h"
#include "render/session.h"
#include "test_support.h"

using namespace caustic;

namespace {

RenderSettings pm_settings(const std::string& algo, int w, int h, uint32_t spp, uint64_t photons, uint32_t seed = 0) {
    return render_settings(algo).size(w, h).spp(spp).photons(photons).seed(seed);
}

// A session on the test device for scene s, and a PhotonMap built over given points with it.
struct MapFixture {
    Scene scene;
    std::unique_ptr<RenderSession> session;
    std::unique_ptr<RenderContext> ctx;
    std::unique_ptr<PhotonMap> map;
    MapFixture(const Scene& s, const PhotonMapSettings& ms) : scene(s) {
        session = std::make_unique<RenderSession>(test_device(), scene, pm_settings("pm", 8, 8, 1, ms.paths), "");
        ctx = std::make_unique<RenderContext>(RenderContext{session->device(), session->programs(), scene, session->gpu(),
                                                            session->device_scene(), session->settings(), *find_algorithm("pm")});
        map = std::make_unique<PhotonMap>(*ctx, test_program(FEATURE_ALL), ms);
    }
};

// A closed box [lo, hi] (so the grid covers the cloud), the camera at its centre, or at the
// world's origin where a test loads points in world coordinates (the device sees the scene
// relative to the camera: build_gpu_scene).
Scene box_scene(glm::dvec3 lo, glm::dvec3 hi, bool eye_at_origin = false) {
    glm::dvec3 c = 0.5 * (lo + hi), h = 0.5 * (hi - lo);
    glm::dvec3 eye = eye_at_origin ? glm::dvec3(0.0) : c;
    Scene s = test_scene(8, 8, eye, c + glm::dvec3(0, 0, -1), 60);
    int m = add_diffuse(s, glm::vec3(0.5f), true);
    add_cube(s, glm::translate(glm::dmat4(1.0), c) * glm::scale(glm::dmat4(1.0), h), m);
    return s;
}

// A closed box [-2,2]x[-2,2]x[-0.5,3] of albedo 0.5 with a 0.4 x 0.4 light of radiance 10 facing down.
Scene lit_box_scene() {
    Scene s = box_scene(glm::dvec3(-2, -2, -0.5), glm::dvec3(2, 2, 3));
    int lm = add_diffuse(s, glm::vec3(0.0f));
    add_rectangle(s, glm::translate(glm::dmat4(1.0), glm::dvec3(0, 0, 2.9)) * glm::rotate(glm::dmat4(1.0), M_PI, glm::dvec3(1, 0, 0)) *
                         glm::scale(glm::dmat4(1.0), glm::dvec3(0.2)), lm);
    last_shape(s).emitter = true;
    last_shape(s).radiance = glm::vec3(10.0f);
    return s;
}

// Traces and builds the fixture's photon map through its pass steps.
void build_map(MapFixture& f) {
    Pass pass;
    f.map->add_build_steps(pass);
    while (!pass.run_next()) {}
}

std::vector<float> brute_knn(const std::vector<float4>& pts, const std::vector<glm::vec3>& dirs, glm::vec3 x, glm::vec3 n,
                             uint32_t k, float max_r2, bool normal_filter, float flatten2 = 0.0f) {
    std::vector<float> d2;
    for (size_t i = 0; i < pts.size(); ++i) {
        float dx = pts[i].x - x.x, dy = pts[i].y - x.y, dz = pts[i].z - x.z;
        float d = dx * dx + dy * dy + dz * dz;
        if (flatten2 > 0.0f) {
            float h = dx * n.x + dy * n.y + dz * n.z;
            d += flatten2 * h * h;
        }
        if (d >= max_r2) continue;
        if (normal_filter && glm::dot(dirs[i], n) <= 0.0f) continue;
        d2.push_back(d);
    }
    size_t keep = std::min<size_t>(k, d2.size());
    std::partial_sort(d2.begin(), d2.begin() + keep, d2.end());
    d2.resize(keep);
    return d2;
}

}  // namespace

TEST_CASE("the photon record packs flux and direction within their documented error", "[photon][unit]") {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (int i = 0; i < 20000; ++i) {
        float scale = std::pow(2.0f, u(rng) * 30.0f - 15.0f);
        float3 c = MAKE_FLOAT3(u(rng) * scale, u(rng) * scale, u(rng) * scale);
        float3 d = unpack_rgb9e5(pack_rgb9e5(c));
        // half a mantissa step under the shared exponent; below 2^-15 the exponent bottoms out
        // and the step stays 2^-24
        float bound = std::max(std::max({c.x, c.y, c.z}) / 512.0f, std::ldexp(1.0f, -25)) * 1.0001f;
        CHECK(std::fabs(d.x - c.x) <= bound);
        CHECK(std::fabs(d.y - c.y) <= bound);
        CHECK(std::fabs(d.z - c.z) <= bound);
        float z = 2.0f * u(rng) - 1.0f, phi = 6.2831853f * u(rng), r = std::sqrt(std::max(0.0f, 1.0f - z * z));
        float3 w = MAKE_FLOAT3(r * std::cos(phi), r * std::sin(phi), z);
        float3 wd = unpack_direction(pack_direction(w));
        CHECK(std::acos(std::min(1.0f, dot(w, wd))) < 1.3f * 3.14159265f / 180.0f);
    }
    CHECK(pack_rgb9e5(MAKE_FLOAT3(0.0f, 0.0f, 0.0f)) == 0u);
    float3 big = unpack_rgb9e5(pack_rgb9e5(MAKE_FLOAT3(1e30f, 1.0f, 0.0f)));
    CHECK(big.x == Approx(65408.0f));  // clamped, never infinite
}

TEST_CASE("the device prefix sum equals the host's for every length", "[photon][kernels]") {
    Device& dev = test_device();
    PrefixSum scan(dev, test_program(FEATURE_ALL));
    std::mt19937 rng(3);
    // around one thread's run of values (PoCL: 64, GPUs: 32) and one tile (4096), and three
    // levels of tile totals (more than 4096^2 values)
    for (uint32_t n : {1u, 5u, 31u, 32u, 33u, 64u, 65u, 1000u, 4095u, 4096u, 4097u, 70000u, 200001u, 16777217u}) {
        std::vector<uint32_t> v(n);
        for (auto& x : v) x = rng() % 17;
        auto buf = dev.alloc(n * sizeof(uint32_t));
        auto copy = dev.alloc(n * sizeof(uint32_t));
        auto total = dev.alloc(sizeof(uint32_t));
        dev.upload(*buf, v.data(), n * sizeof(uint32_t));
        scan.run(*buf, n, *total, n % 2 ? copy.get() : nullptr);
        std::vector<uint32_t> got(n), got_copy(n);
        uint32_t t = 0;
        dev.download(*buf, got.data(), n * sizeof(uint32_t));
        dev.download(*copy, got_copy.data(), n * sizeof(uint32_t));
        dev.download(*total, &t, sizeof t);
        uint32_t s = 0;
        bool same = true;
        for (uint32_t i = 0; i < n; ++i) { same = same && got[i] == s; s += v[i]; }
        INFO("n = " << n);
        CHECK(same);
        CHECK(t == s);
        if (n % 2) CHECK(got_copy == got);
    }
}

TEST_CASE("kNN on the grid equals brute force for every option and cloud", "[photon][kernels]") {
    // the probe's program with the candidates in private memory, and again with them in the
    // work-group's shared memory (cl/photon/knn.h): all 64 entries, and the first 21 (a 4-ary
    // heap's top three levels) with the rest private. The probe reads distances alone; the CLI
    // test "a candidate heap in shared memory ..." checks the indices through images
    static ProgramCache shared_cache(test_device(), "");
    auto shared_heap = [&](std::vector<std::string> heap) -> Program& {
        std::vector<std::string> d = feature_defines(FEATURE_ALL);
        d.insert(d.end(), heap.begin(), heap.end());
        return shared_cache.get(d, "cl/programs/photon_map.cl");
    };
    // all 64 where a group's take at most 48 KiB (PoCL's 64 threads), else as many as fit
    size_t fit = 49152 / (8 * test_device().local_size());
    std::vector<std::pair<const char*, Program*>> programs = {
        {"private heap", &test_program(FEATURE_ALL)},
        {"shared heap", &shared_heap({"KNN_SHARED_HEAP=2", "KNN_SHARED_TOP=" + std::to_string(std::min<size_t>(fit, 64))})},
        {"shared top of the heap", &shared_heap({"KNN_SHARED_HEAP=2", "KNN_SHARED_TOP=21"})}};
    struct Cloud { const char* name; glm::dvec3 offset; int kind; };
    for (Cloud cloud : {Cloud{"uniform", {0, 0, 0}, 0}, Cloud{"clustered caustic", {-3, -2, -1}, 1},
                        Cloud{"boundary-heavy", {0, 0, 0}, 2}, Cloud{"uniform at 1e5", {1e5, -1e5, 1e5}, 0}}) {
        std::mt19937 rng(11);
        std::uniform_real_distribution<float> u(0.0f, 1.0f);
        glm::dvec3 lo = cloud.offset + glm::dvec3(-1), hi = cloud.offset + glm::dvec3(1);
        std::vector<float4> pts;
        std::vector<uint2> payload;
        std::vector<glm::vec3> dirs;
        const uint32_t n = 6000;
        for (uint32_t i = 0; i < n; ++i) {
            glm::dvec3 p;
            if (cloud.kind == 1 && i % 2 == 0) {  // half in a tight blob, like a caustic
                p = glm::dvec3(0.3 + 0.03 * (u(rng) - 0.5), -0.2 + 0.03 * (u(rng) - 0.5), 0.1 * u(rng));
            } else if (cloud.kind == 2) {  // on the box's faces
                p = glm::dvec3(u(rng), u(rng), u(rng)) * 2.0 - 1.0;
                int axis = i % 3;
                p[axis] = (i / 3) % 2 ? 0.999 : -0.999;
            } else {
                p = glm::dvec3(u(rng), u(rng), u(rng)) * 1.98 - 0.99;
            }
            p += cloud.offset;
            pts.push_back(float4{(float)p.x, (float)p.y, (float)p.z, cs_as_float(i)});
            glm::vec3 d = glm::normalize(glm::vec3(u(rng) - 0.5f, u(rng) - 0.5f, u(rng) - 0.5f));
            dirs.push_back(d);
            float3 df = MAKE_FLOAT3(d.x, d.y, d.z);
            float3 back = unpack_direction(pack_direction(df));
            dirs.back() = glm::vec3(back.x, back.y, back.z);  // as the device sees it
            payload.push_back(uint2{pack_rgb9e5(MAKE_FLOAT3(1.0f, 1.0f, 1.0f)), pack_direction(df)});
        }
        std::vector<float4> queries, normals;
        std::vector<glm::vec3> qn;
        for (int i = 0; i < 300; ++i) {
            glm::vec3 q = glm::vec3(u(rng), u(rng), u(rng)) * 2.2f - 1.1f;
            if (cloud.kind == 1 && i % 2) q = glm::vec3(0.3f, -0.2f, 0.05f) + (glm::vec3(u(rng), u(rng), u(rng)) - 0.5f) * 0.05f;
            queries.push_back(float4{(float)(q.x + cloud.offset.x), (float)(q.y + cloud.offset.y), (float)(q.z + cloud.offset.z), 0});
            glm::vec3 nn = glm::normalize(glm::vec3(u(rng) - 0.5f, u(rng) - 0.5f, u(rng) - 0.5f));
            normals.push_back(float4{nn.x, nn.y, nn.z, 0});
            qn.push_back(nn);
        }
        Device& dev = test_device();
        auto qb = dev.alloc(queries.size() * sizeof(float4)), nb = dev.alloc(normals.size() * sizeof(float4));
        dev.upload(*qb, queries.data(), queries.size() * sizeof(float4));
        dev.upload(*nb, normals.data(), normals.size() * sizeof(float4));
        auto d2b = dev.alloc(queries.size() * 64 * sizeof(float)), nbuf = dev.alloc(queries.size() * sizeof(uint32_t));
        std::map<std::tuple<uint32_t, bool, float>, std::vector<std::vector<float>>> brute_answers;
        // builds the map with these settings, runs every query, and counts the queries whose
        // k nearest distances differ from brute force's
        auto mismatches = [&](PhotonMapSettings ms) {
            ms.paths = n;
            ms.capacity = n;
            ms.max_radius = 0.35f;
            MapFixture f(box_scene(lo - 0.01, hi + 0.01, true), ms);
            f.map->load_points(pts, payload);
            // brute force depends on k, the normal filter and the flattening alone: once each
            bool normal_filter = (ms.map_flags & MAP_NORMAL_FILTER) != 0;
            auto& expected = brute_answers[std::make_tuple(ms.k, normal_filter, ms.ellipsoid)];
            if (expected.empty())
                for (size_t q = 0; q < queries.size(); ++q)
                    expected.push_back(brute_knn(pts, dirs, glm::vec3(queries[q].x, queries[q].y, queries[q].z), qn[q], ms.k,
                                                 0.35f * 0.35f, normal_filter, ms.ellipsoid * ms.ellipsoid - 1.0f));
            int bad = 0;
            for (auto& [name, program] : programs) {
                Stage probe(*program, "knn_probe");
                f.map->bind_lookup(probe);
                probe.buffer(*qb);
                probe.buffer(*nb);
                probe.buffer(*d2b);
                probe.buffer(*nbuf);
                probe.launch(queries.size());
                std::vector<float> d2(queries.size() * 64);
                std::vector<uint32_t> found(queries.size());
                dev.download(*d2b, d2.data(), d2.size() * sizeof(float));
                dev.download(*nbuf, found.data(), found.size() * sizeof(uint32_t));
                int differ = 0;
                for (size_t q = 0; q < queries.size(); ++q) {
                    const std::vector<float>& expect = expected[q];
                    std::vector<float> got(d2.begin() + q * 64, d2.begin() + q * 64 + found[q]);
                    std::sort(got.begin(), got.end());
                    if (got != expect) ++differ;
                }
                if (differ) UNSCOPED_INFO(name << ": " << differ << " queries differ");
                bad += differ;
            }
            return bad;
        };
        for (uint32_t k : {1u, 10u, 64u}) {
            for (uint32_t grid_cells : {1u, 7u, 32u})
                // MAP_HEAP | MAP_RESCAN: the heap without indices (the rescan's first search)
                for (uint32_t flags : {MAP_HEAP, 0u, MAP_HEAP | MAP_EXPAND_BLOCK, MAP_EXPAND_BLOCK, MAP_HEAP | MAP_NORMAL_FILTER,
                                       MAP_BRUTE | MAP_HEAP, MAP_HEAP | MAP_RESCAN, MAP_HEAP | MAP_RESCAN | MAP_EXPAND_BLOCK}) {
                    PhotonMapSettings ms;
                    ms.grid_cells = grid_cells;
                    ms.k = k;
                    ms.map_flags = flags;
                    INFO(cloud.name << ", grid " << grid_cells << ", flags " << flags << ", k " << k);
                    CHECK(mismatches(ms) == 0);
                }
            for (uint32_t flags : {MAP_HEAP, MAP_KDTREE | MAP_HEAP | MAP_KD_RANGE_CHECK, MAP_HASHGRID | MAP_HEAP,
                                   MAP_KDTREE | MAP_HEAP | MAP_KD_RANGE_CHECK | MAP_RESCAN, MAP_HASHGRID | MAP_HEAP | MAP_RESCAN}) {
                PhotonMapSettings ms;  // the flattened search on every structure
                ms.k = k;
                ms.map_flags = flags;
                ms.ellipsoid = 4.0f;
                INFO(cloud.name << ", ellipsoid search, flags " << flags << ", k " << k);
                CHECK(mismatches(ms) == 0);
            }
            for (auto axis : {KdBuildOptions::NodeBox, KdBuildOptions::PhotonBox})
                for (auto split : {KdBuildOptions::Centre, KdBuildOptions::Average, KdBuildOptions::Median})
                    for (uint32_t flags : {MAP_KDTREE | MAP_HEAP | MAP_KD_RANGE_CHECK, MAP_KDTREE | MAP_HEAP, MAP_KDTREE | MAP_KD_RANGE_CHECK}) {
                        PhotonMapSettings ms;
                        ms.k = k;
                        ms.map_flags = flags;
                        ms.kd.axis = axis;
                        ms.kd.split = split;
                        ms.kd.min_leaf = split == KdBuildOptions::Median ? 1 : 6;
                        INFO(cloud.name << ", kd-tree axis " << axis << " split " << split << " flags " << flags << ", k " << k);
                        CHECK(mismatches(ms) == 0);
                    }
            for (uint32_t flags : {MAP_HASHGRID | MAP_HEAP, MAP_HASHGRID | MAP_HEAP | MAP_HASH_27, MAP_HASHGRID | MAP_NORMAL_FILTER})
                for (uint32_t table : {0u, 17u}) {  // 17 buckets: many cells share one
                    PhotonMapSettings ms;
                    ms.k = k;
                    ms.map_flags = flags;
                    ms.hash_table_size = table;
                    INFO(cloud.name << ", hash grid flags " << flags << " table " << table << ", k " << k);
                    CHECK(mismatches(ms) == 0);
                }
        }
    }
}

TEST_CASE("the precomputed irradiance's nearest point equals brute force", "[photon][kernels]") {
    // irradiance_nearest (cl/photon/irradiance.h), the lookup of every pm_accurate gather ray:
    // its row-by-row ring search against the nearest point on the query's side by brute force,
    // on grids from one cell to many, over a uniform cloud, a tight blob and the box's faces
    Device& dev = test_device();
    for (int kind : {0, 1, 2}) {
        std::mt19937 rng(23 + kind);
        std::uniform_real_distribution<float> u(0.0f, 1.0f);
        std::vector<float4> pts;
        std::vector<uint2> payload;
        std::vector<glm::vec3> dirs;
        const uint32_t n = 3000;
        for (uint32_t i = 0; i < n; ++i) {
            glm::vec3 p = glm::vec3(u(rng), u(rng), u(rng)) * 1.98f - 0.99f;
            if (kind == 1 && i % 2 == 0) p = glm::vec3(0.3f, -0.2f, 0.0f) + (glm::vec3(u(rng), u(rng), u(rng)) - 0.5f) * 0.03f;
            if (kind == 2) p[i % 3] = (i / 3) % 2 ? 0.999f : -0.999f;
            pts.push_back(float4{p.x, p.y, p.z, cs_as_float(i)});
            float3 df = normalize(MAKE_FLOAT3(u(rng) - 0.5f, u(rng) - 0.5f, u(rng) - 0.5f));
            float3 back = unpack_direction(pack_direction(df));  // the stored normal, as the device sees it
            dirs.push_back(glm::vec3(back.x, back.y, back.z));
            payload.push_back(uint2{pack_rgb9e5(MAKE_FLOAT3(1.0f, 1.0f, 1.0f)), pack_direction(df)});
        }
        std::vector<float4> queries, normals;
        for (int i = 0; i < 400; ++i) {
            glm::vec3 q = glm::vec3(u(rng), u(rng), u(rng)) * 2.2f - 1.1f;
            if (kind == 1 && i % 2) q = glm::vec3(0.3f, -0.2f, 0.0f) + (glm::vec3(u(rng), u(rng), u(rng)) - 0.5f) * 0.05f;
            glm::vec3 nn = glm::normalize(glm::vec3(u(rng) - 0.5f, u(rng) - 0.5f, u(rng) - 0.5f));
            queries.push_back(float4{q.x, q.y, q.z, 0});
            normals.push_back(float4{nn.x, nn.y, nn.z, 0});
        }
        auto qb = dev.alloc(queries.size() * sizeof(float4)), nb = dev.alloc(normals.size() * sizeof(float4));
        auto out = dev.alloc(queries.size() * sizeof(float));
        dev.upload(*qb, queries.data(), queries.size() * sizeof(float4));
        dev.upload(*nb, normals.data(), normals.size() * sizeof(float4));
        for (float radius : {0.05f, 0.3f})
            for (uint32_t grid_cells : {1u, 7u, 40u}) {
                PhotonMapSettings ms;
                ms.paths = n;
                ms.capacity = n;
                ms.max_radius = radius;
                ms.grid_cells = grid_cells;
                ms.k = 1;
                MapFixture f(box_scene(glm::dvec3(-1.01), glm::dvec3(1.01), true), ms);
                f.map->load_points(pts, payload);
                Stage probe(test_program(FEATURE_ALL), "irradiance_nearest_probe");
                f.map->bind_lookup(probe);
                probe.buffer(*qb);
                probe.buffer(*nb);
                probe.buffer(*out);
                probe.launch(queries.size());
                std::vector<float> got(queries.size());
                dev.download(*out, got.data(), got.size() * sizeof(float));
                int differ = 0, found = 0;
                for (size_t q = 0; q < queries.size(); ++q) {
                    glm::vec3 x(queries[q].x, queries[q].y, queries[q].z), nq(normals[q].x, normals[q].y, normals[q].z);
                    std::vector<float> nearest = brute_knn(pts, dirs, x, nq, 1, radius * radius, true);
                    float expect = nearest.empty() ? -1.0f : nearest[0];
                    differ += got[q] != expect;
                    found += !nearest.empty();
                }
                INFO("cloud " << kind << ", radius " << radius << ", grid " << grid_cells << ": " << found << " of "
                              << queries.size() << " queries have a point");
                CHECK(found > 0);
                CHECK(differ == 0);
            }
    }
}

TEST_CASE("a median-split KD-tree is balanced", "[photon][unit]") {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<Photon> ph(10000);
    for (auto& p : ph) { p.x = u(rng) * u(rng); p.y = u(rng); p.z = 0.01f * u(rng); }  // skewed
    KdBuildOptions o;
    o.min_leaf = 1;
    o.max_depth = 60;
    KdTreeStats st;
    build_kdtree(ph, float3{0, 0, 0}, float3{1, 1, 1}, o, &st);
    // 10,000 photons halved at every level: leaves of one photon at depth 13 or 14
    CHECK(st.max_depth <= 14);
    CHECK(st.leaves == 10000);
}

// Walks the tree: every leaf's photons lie on the right side of every split above it, and the
// leaves in order cover the photons once. Returns the leaves seen.
static uint32_t check_kd_subtree(const std::vector<KdNode>& nodes, const std::vector<Photon>& ph, uint32_t id, float3 lo,
                                 float3 hi, uint32_t* next_photon, int* bad) {
    const KdNode& nd = nodes[id];
    if (nd.axis == KD_LEAF) {
        if (nd.a != *next_photon || nd.b < nd.a) ++*bad;
        for (uint32_t i = nd.a; i < nd.b && i < ph.size(); ++i) {
            float3 p = photon_position(ph[i]);
            for (int ax = 0; ax < 3; ++ax)
                if (f3_get(p, ax) < f3_get(lo, ax) || f3_get(p, ax) > f3_get(hi, ax)) ++*bad;
        }
        *next_photon = nd.b;
        return 1;
    }
    if (nd.a <= id || nd.b <= id || nd.a >= nodes.size() || nd.b >= nodes.size()) { ++*bad; return 0; }
    float3 left_hi = hi, right_lo = lo;
    if (nd.axis == 0) { left_hi.x = nd.split; right_lo.x = nd.split; }
    else if (nd.axis == 1) { left_hi.y = nd.split; right_lo.y = nd.split; }
    else { left_hi.z = nd.split; right_lo.z = nd.split; }
    return check_kd_subtree(nodes, ph, nd.a, lo, left_hi, next_photon, bad) +
           check_kd_subtree(nodes, ph, nd.b, right_lo, hi, next_photon, bad);
}

TEST_CASE("a KD-tree built on several threads is valid and the same every time", "[photon][unit]") {
    // 400,000 photons on three walls: the top levels are built apart (over 65,536 a node)
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<Photon> ph(400000);
    for (size_t i = 0; i < ph.size(); ++i) {
        Photon& p = ph[i];
        p.x = i % 3 == 0 ? 0.0f : u(rng); p.y = i % 3 == 1 ? 0.0f : u(rng); p.z = i % 3 == 2 ? 0.0f : u(rng);
        p.flux = (uint32_t)i;
    }
    for (auto split : {KdBuildOptions::Median, KdBuildOptions::Average, KdBuildOptions::Centre}) {
        KdBuildOptions o;
        o.split = split;
        o.max_nodes = (uint32_t)(2 * ph.size() + 3);
        std::vector<Photon> a = ph, b = ph;
        KdTreeStats sa, sb;
        std::vector<KdNode> na = build_kdtree(a, float3{0, 0, 0}, float3{1, 1, 1}, o, &sa);
        std::vector<KdNode> nb = build_kdtree(b, float3{0, 0, 0}, float3{1, 1, 1}, o, &sb);
        INFO("split " << (int)split);
        REQUIRE(na.size() == nb.size());
        CHECK(std::memcmp(na.data(), nb.data(), na.size() * sizeof(KdNode)) == 0);
        CHECK(std::memcmp(a.data(), b.data(), a.size() * sizeof(Photon)) == 0);
        CHECK(sa.nodes == na.size());
        uint32_t next = 0;
        int bad = 0;
        uint32_t leaves = check_kd_subtree(na, a, 0, float3{0, 0, 0}, float3{1, 1, 1}, &next, &bad);
        CHECK(bad == 0);
        CHECK(next == a.size());
        CHECK(leaves == sa.leaves);
        std::vector<bool> seen(ph.size(), false);
        for (const Photon& p : a) seen[p.flux] = true;
        CHECK(std::count(seen.begin(), seen.end(), true) == (long)ph.size());
    }
    // a node budget far below what the photons need: the tree stops within it, still valid
    KdBuildOptions o;
    o.max_nodes = 1001;
    std::vector<Photon> c = ph;
    std::vector<KdNode> nc = build_kdtree(c, float3{0, 0, 0}, float3{1, 1, 1}, o);
    CHECK(nc.size() <= 1001);
    uint32_t next = 0;
    int bad = 0;
    check_kd_subtree(nc, c, 0, float3{0, 0, 0}, float3{1, 1, 1}, &next, &bad);
    CHECK(bad == 0);
    CHECK(next == c.size());
}

TEST_CASE("an empty and a one-photon map work", "[photon][kernels]") {
    for (uint32_t count : {0u, 1u}) {
        PhotonMapSettings ms;
        ms.paths = 16;
        ms.capacity = 16;
        ms.k = 8;
        ms.max_radius = 10.0f;
        MapFixture f(box_scene(glm::dvec3(-1), glm::dvec3(1)), ms);
        std::vector<float4> pts;
        std::vector<uint2> pl;
        if (count) { pts.push_back(float4{0.1f, 0.2f, 0.3f, cs_as_float(0u)}); pl.push_back(uint2{pack_rgb9e5(MAKE_FLOAT3(1, 1, 1)), 0u}); }
        f.map->load_points(pts, pl);
        CHECK(f.map->stats().stored == count);
        auto starts = f.map->download_cell_start();
        CHECK(starts.back() == count);
    }
}

TEST_CASE("each light emits exactly its power share", "[photon][unit]") {
    Scene s = box_scene(glm::dvec3(-2), glm::dvec3(2));
    int lm = add_diffuse(s, glm::vec3(0.0f));
    add_rectangle(s, glm::translate(glm::dmat4(1.0), glm::dvec3(0, 0, 1.5)) * glm::scale(glm::dmat4(1.0), glm::dvec3(0.3)), lm);
    last_shape(s).emitter = true;
    last_shape(s).radiance = glm::vec3(4.0f, 2.0f, 1.0f);
    add_point_light(s, {0.5, 0.5, 0.5}, glm::vec3(1.0f, 3.0f, 2.0f));
    GpuScene g = build_gpu_scene(s, 8, 8, 8, glm::dvec3(0.0));
    for (uint32_t paths : {1000u, 262144u, 999983u}) {
        PhotonEmission em = plan_photon_emission(g, paths);
        REQUIRE(em.emitters.size() == 3);  // two triangles of the rectangle and the point light
        for (size_t i = 0; i < em.emitters.size(); ++i) {
            uint32_t next = i + 1 < em.emitters.size() ? em.emitters[i + 1].first : paths;
            double count = next - em.emitters[i].first;
            glm::dvec3 emitted = glm::dvec3(em.emitters[i].flux.x, em.emitters[i].flux.y, em.emitters[i].flux.z) * count;
            for (int c = 0; c < 3; ++c) CHECK(emitted[c] == Approx(em.power[i][c]).epsilon(1e-6));
        }
        CHECK(em.notes.empty());
    }
}

namespace {
}  // namespace

TEST_CASE("pm, pm_direct and pm_accurate give L = 1 in the white furnace", "[photon][render]") {
    Scene s = photon_furnace_scene();
    for (const char* algo : {"pm", "pm_direct", "pm_accurate"}) {
        RenderSettings rs = pm_settings(algo, 16, 16, 4, 200000);
        rs.max_depth = -1;  // every bounce (photon paths end by Russian roulette)
        if (std::string(algo) == "pm_accurate") rs.params["final_gather_rays"] = "32";
        Image img = render_image(test_device(), s, rs);
        INFO(algo << ": mean " << mean_value(img));
        CHECK(mean_value(img) == Approx(1.0).epsilon(0.02));
    }
}

TEST_CASE("photon tracing: overflow is counted, the caustic tag marks only L S+ D paths, roulette keeps the flux", "[photon][kernels]") {
    // a diffuse floor, a glass sphere above it, a small area light above that
    Scene s = lit_box_scene();
    SceneMaterial glass;
    glass.type = SceneMaterial::Dielectric;
    add_sphere(s, {0, 0, 1}, 0.6, add_material(s, glass));
    PhotonMapSettings ms;
    ms.paths = 20000;
    ms.capacity = 500;  // far too small
    ms.trace_flags = TRACE_STORE_DIRECT;
    MapFixture f(s, ms);
    build_map(f);
    PhotonMapStats st = f.map->stats();
    CHECK(st.stored == 500);
    CHECK(st.overflow > 1000);
    // what did fit is intact: inside the box, with a finite positive flux
    int bad = 0;
    const glm::dvec3 off = f.session->gpu().world_offset;  // the device's positions are the camera's
    for (const auto& p : f.map->download_photons()) {
        float3 fl = unpack_rgb9e5(p.flux);
        glm::dvec3 w = glm::dvec3(p.x, p.y, p.z) + off;
        bool inside = w.x >= -2.01 && w.x <= 2.01 && w.y >= -2.01 && w.y <= 2.01 && w.z >= -0.51 && w.z <= 3.01;
        if (!inside || !(fl.x > 0.0f) || !std::isfinite(fl.x)) ++bad;
    }
    CHECK(bad == 0);
    // the caustic map: only photons whose bounces were all specular
    ms.capacity = 0;
    ms.trace_flags = TRACE_CAUSTIC_ONLY;
    MapFixture c(s, ms);
    build_map(c);
    auto photons = c.map->download_photons();
    REQUIRE(photons.size() > 100);
    size_t under = 0;
    for (const auto& p : photons) {
        CHECK((p.dir_flags & PHOTON_CAUSTIC) != 0u);
        under += std::hypot(p.x + off.x, p.y + off.y) < 0.6;
    }
    CHECK(under > photons.size() / 2);  // focused under the sphere
}

TEST_CASE("direct photons carry exactly the light's power and Russian roulette keeps the expected flux", "[photon][kernels]") {
    // a closed box of albedo 0.5 with a small light facing down: every photon path stores its
    // direct hit (flux P / N each), and the stored flux of all depths sums to P / (1 - 0.5)
    Scene s = lit_box_scene();
    PhotonMapSettings ms;
    ms.paths = 50000;
    ms.trace_flags = TRACE_STORE_DIRECT;
    MapFixture d(s, ms);
    build_map(d);
    double direct = 0, all = 0, power = 0.4 * 0.4 * 10.0 * M_PI;
    size_t direct_count = 0;
    for (const auto& p : d.map->download_photons()) {
        double f = unpack_rgb9e5(p.flux).x * d.map->info().flux_scale;
        all += f;
        if (!(p.dir_flags & PHOTON_BOUNCED)) { direct += f; ++direct_count; }
    }
    CHECK(d.map->stats().overflow == 0);
    CHECK(direct_count == ms.paths);
    CHECK(direct == Approx(power).epsilon(2e-3));  // rgb9e5 rounding only
    // 50,000 paths: the roulette's sum is known to about 0.6%; the light's black back (0.2% of
    // the walls) absorbs a little
    CHECK(all / (2.0 * power) == Approx(0.998).epsilon(0.025));
}


TEST_CASE("pm and pm_direct approach the path tracer's cornell-box as photons grow", "[photon][render]") {
    // scenes/refs/cornell-box-64.exr: 4096-spp path tracing. Measured (docs/accuracy.md):
    // pm 0.026 -> 0.0097 -> 0.0037 relMSE for 1e4 -> 1e5 -> 1e6 photons at k = 50
    Scene s = load_scene(test_source_dir() + "/scenes/cornell-box.xml");
    Image ref = read_image(test_source_dir() + "/scenes/refs/cornell-box-64.exr");
    for (const char* algo : {"pm", "pm_direct"}) {
        double prev = 1e9;
        for (uint64_t photons : {10000u, 100000u, 1000000u}) {
            RenderSettings rs = pm_settings(algo, 64, 64, 8, photons, 1);
            RefError e = reference_error(render_image(test_device(), s, rs), ref);
            INFO(algo << " with " << photons << " photons: mean ratio " << e.mean_ratio << ", relMSE " << e.relmse);
            CHECK(e.relmse < prev);
            CHECK(e.mean_ratio == Approx(1.0).epsilon(0.03));
            prev = e.relmse;
        }
        CHECK(prev < 0.006);
    }
}

TEST_CASE("ptracer equals path on cornell-box within noise", "[photon][render]") {
    Scene s = load_scene(test_source_dir() + "/scenes/cornell-box.xml");
    Image ref = read_image(test_source_dir() + "/scenes/refs/cornell-box-64.exr");
    RenderSettings rs = pm_settings("ptracer", 64, 64, 64, 0, 1);
    rs.max_depth = std::atoi(s.integrator_params["max_depth"].c_str());
    RefError e = reference_error(render_image(test_device(), s, rs), ref);
    INFO("mean ratio " << e.mean_ratio << ", relMSE " << e.relmse);
    // 64 passes of 4096 light paths: the mean is known to about 0.5%; relMSE measured 0.0065
    CHECK(e.mean_ratio == Approx(1.0).epsilon(0.015));
    CHECK(e.relmse < 0.02);
}

TEST_CASE("ptracer --photons: N light paths in all, in whole stratified passes", "[photon][render]") {
    Scene s = load_scene(test_source_dir() + "/scenes/cornell-box.xml");
    int max_depth = std::atoi(s.integrator_params["max_depth"].c_str());
    auto render = [&](uint32_t spp, uint64_t photons, int size, uint64_t* traced, uint64_t* passes) {
        RenderSettings rs = pm_settings("ptracer", size, size, spp, photons, 1);
        rs.max_depth = max_depth;
        RenderSession session(test_device(), s, rs, "");
        session.prepare();
        while (session.integrator().iterate()) {}
        if (traced) *traced = session.integrator().progress().photons;
        if (passes) *passes = session.integrator().progress().passes;
        return session.integrator().image();
    };
    uint64_t traced = 0, passes = 0;
    // whole passes of the film: the same paths and the same image as --spp
    Image by_photons = render(0, 8 * 32 * 32, 32, &traced, &passes);
    CHECK(by_photons.rgb == render(8, 0, 32, nullptr, nullptr).rgb);
    CHECK(traced == 8192u);
    CHECK(passes == 8u);
    // 150,001 paths at 64^2 (4,096 a full pass): 37 passes, three of 4,055 paths and 34 of 4,054,
    // exactly the paths asked for, and the image unbiased
    Image uneven = render(0, 150001, 64, &traced, &passes);
    CHECK(traced == 150001u);
    CHECK(passes == 37u);
    RefError e = reference_error(uneven, read_image(test_source_dir() + "/scenes/refs/cornell-box-64.exr"));
    INFO("150,001 paths: mean ratio " << e.mean_ratio << ", relMSE " << e.relmse);
    // the mean is known to about 0.7% at 150,001 paths (0.5% at 262,144); relMSE measured 0.014
    // to 0.0154 over seeds 1-4, as 36 whole passes (147,456 paths) give, and 0.0082-0.0088 at 64
    CHECK(e.mean_ratio == Approx(1.0).epsilon(0.02));
    CHECK(e.relmse < 0.025);
    // fewer paths than a pass: one short pass
    render(0, 1000, 64, &traced, &passes);
    CHECK(traced == 1000u);
    CHECK(passes == 1u);
}

TEST_CASE("ptracer renders the spot-lit glass bunny's floor caustic that path cannot", "[photon][render]") {
    Scene s = load_scene(test_source_dir() + "/scenes/glass-bunny.xml");
    auto render = [&](const char* algo) {
        RenderSettings rs = pm_settings(algo, 64, 64, 64, 0, 2);
        rs.max_depth = std::atoi(s.integrator_params["max_depth"].c_str());
        return render_image(test_device(), s, rs);
    };
    Image lt = render("ptracer"), pt = render("path");
    // the 4x4 block where the light tracer is brightest against the path tracer: the caustic
    double best = 0;
    for (int by = 0; by + 4 <= 64; ++by)
        for (int bx = 0; bx + 4 <= 64; ++bx) {
            double a = 0, b = 0;
            for (int y = by; y < by + 4; ++y)
                for (int x = bx; x < bx + 4; ++x)
                    for (int c = 0; c < 3; ++c) { a += lt.rgb[(y * 64 + x) * 3 + c]; b += pt.rgb[(y * 64 + x) * 3 + c]; }
            if (b > 0) best = std::max(best, a / b);
        }
    INFO("brightest block ratio ptracer / path: " << best);
    CHECK(best > 2.0);  // measured 3.3 at 128 passes
}

TEST_CASE("same seed, same image: pm on every structure, and ptracer", "[photon][render]") {
    Scene s = load_scene(test_source_dir() + "/scenes/cornell-spheres.xml");
    for (const char* structure : {"grid", "kdtree", "hashgrid"}) {
        RenderSettings rs = pm_settings("pm", 32, 32, 2, 30000, 9);
        rs.params["structure"] = structure;
        Image a = render_image(test_device(), s, rs), b = render_image(test_device(), s, rs);
        INFO(structure);
        CHECK(a.rgb == b.rgb);  // bit for bit, though atomics order the photons within a cell
        rs.seed = 10;
        CHECK(render_image(test_device(), s, rs).rgb != a.rgb);
    }
    RenderSettings lt = pm_settings("ptracer", 32, 32, 4, 0, 9);
    CHECK(render_image(test_device(), s, lt).rgb == render_image(test_device(), s, lt).rgb);
}

TEST_CASE("the estimate's two sums agree: the candidates' indices and a rescan within the k-th distance", "[photon][render]") {
    // knn_sum=rescan's first search keeps only distances; its k-th distance, and so the photons
    // it sums, must be those of knn_sum=indices. Only a photon at exactly the k-th distance may
    // tell them apart (the rim is left out).
    Scene s = load_scene(test_source_dir() + "/scenes/cornell-spheres.xml");
    for (const char* structure : {"grid", "kdtree", "hashgrid"}) {
        RenderSettings rs = pm_settings("pm", 32, 32, 2, 30000, 9);
        rs.params["structure"] = structure;
        rs.params["knn_sum"] = "indices";
        Image a = render_image(test_device(), s, rs);
        rs.params["knn_sum"] = "rescan";
        Image b = render_image(test_device(), s, rs);
        size_t differ = 0;
        for (size_t i = 0; i < a.rgb.size(); ++i)
            if (std::fabs(a.rgb[i] - b.rgb[i]) > 1e-5f * std::max(1.0f, std::fabs(a.rgb[i]))) ++differ;
        INFO(structure << ": " << differ << " of " << a.rgb.size() << " values differ");
        CHECK(differ <= 3);
        CHECK(mean_value(a) > 0.0);
    }
}

TEST_CASE("device buffer copy and 64-bit atomics", "[photon][kernels]") {
    Device& dev = test_device();
    std::vector<uint32_t> v(1000);
    for (uint32_t i = 0; i < v.size(); ++i) v[i] = i * 7u + 3u;
    auto a = dev.alloc(v.size() * 4), b = dev.alloc(v.size() * 4);
    dev.upload(*a, v.data(), v.size() * 4);
    dev.fill_zero(*b);
    dev.copy(*a, *b, 400 * 4, 100 * 4, 50 * 4);  // a[100..500) -> b[50..450)
    std::vector<uint32_t> got(v.size());
    dev.download(*b, got.data(), got.size() * 4);
    bool ok = true;
    for (uint32_t i = 0; i < got.size(); ++i) ok = ok && got[i] == (i >= 50 && i < 450 ? v[i + 50] : 0u);
    CHECK(ok);
    auto sum = dev.alloc(8), count = dev.alloc(4);
    dev.fill_zero(*sum);
    dev.fill_zero(*count);
    Stage probe(test_program(FEATURE_ALL, kProbeProgram), "atomics_probe");
    probe.buffer(*sum);
    probe.buffer(*count);
    const uint64_t n = 1 << 20;
    probe.launch(n / 2);
    probe.launch(n / 2, n / 2);  // the second half through the launch offset
    uint64_t s64 = 0;
    uint32_t c32 = 0;
    dev.download(*sum, &s64, 8);
    dev.download(*count, &c32, 4);
    CHECK(c32 == n);
    CHECK(s64 == n * (1ull << 33) + n * (n - 1) / 2);
}

TEST_CASE("work-group slot reservation hands every thread its own range", "[photon][kernels]") {
    // item i asks for i % 5 slots; a range that is not a multiple of the work-group's size and
    // starts at an offset leaves threads without items, which must take none
    Device& dev = test_device();
    const uint32_t offset = 37, items = 100003;
    uint64_t want = 0;
    for (uint32_t i = offset; i < offset + items; ++i) want += i % 5u;
    auto counter = dev.alloc(4), slots = dev.alloc(want * 4);
    dev.fill_zero(*counter);
    Stage probe(test_program(FEATURE_ALL, kProbeProgram), "reserve_probe");
    probe.buffer(*counter);
    probe.buffer(*slots);
    probe.launch(items, offset);
    uint32_t got = 0;
    dev.download(*counter, &got, 4);
    REQUIRE(got == want);
    std::vector<uint32_t> v(want);
    dev.download(*slots, v.data(), want * 4);
    std::vector<uint32_t> seen(offset + items, 0);
    bool in_range = true;
    for (uint32_t x : v) {
        in_range = in_range && x >= offset && x < offset + items;
        if (x < seen.size()) ++seen[x];
    }
    CHECK(in_range);
    bool each = true;
    for (uint32_t i = offset; i < offset + items; ++i) each = each && seen[i] == i % 5u;
    CHECK(each);
}
