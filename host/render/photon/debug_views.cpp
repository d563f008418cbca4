// debug_views.cpp - the photon mappers' debug views (Jensen's and the thesis's pictures of
// a photon map), drawn on the host from what the device holds after a frame: the stored photons,
// the first hit point of each pixel (the eye pass's slot 0), the grid's cell counts and the
// KD-tree's nodes. The views read the device; they never change the render's state.
#include <algorithm>
#include <cmath>

#include "photon_mapper.h"
#include "debug_drawing.h"
#include "photon_params.h"
#include "render/stage.h"
#include "common/input_error.h"
#include "cl/features.h"
#include "cl/types.h"
#include "cl/ray.h"
#include "cl/surface.h"
#include "cl/photon/hit_point.h"
#include "cl/photon/grid_cells.h"

namespace caustic {

using namespace debug_drawing;

std::vector<HitPointHost> PhotonMapper::first_hit_points() const {
    const auto& s = ctx_.settings;
    size_t pixels = (size_t)s.width * s.height;
    std::vector<HitPoint> hp(pixels);
    std::vector<uint32_t> count(pixels);
    ctx_.device.download(*hit_points_, hp.data(), pixels * sizeof(HitPoint));  // slot 0 of every pixel
    ctx_.device.download(*point_count_, count.data(), pixels * sizeof(uint32_t));
    std::vector<HitPointHost> out(pixels);
    for (size_t i = 0; i < pixels; ++i) {
        if (!count[i]) continue;
        out[i].p = float3{hp[i].p_rho_r.x, hp[i].p_rho_r.y, hp[i].p_rho_r.z};
        // unit: the stored normal's length carries a plastic's coat (cl/photon/hit_point.h)
        glm::vec3 n = glm::normalize(glm::vec3(hp[i].n_rho_g.x, hp[i].n_rho_g.y, hp[i].n_rho_g.z));
        out[i].n = float3{n.x, n.y, n.z};
        out[i].valid = true;
    }
    return out;
}

std::vector<std::string> PhotonMapper::debug_views() const {
    std::vector<std::string> v = {"image"};
    if (map_) v.insert(v.end(), {"photons", "density", "structure"});
    return v;
}

Image PhotonMapper::debug_view(int index) {
    std::vector<std::string> views = debug_views();
    if (index <= 0 || index >= (int)views.size()) return image();
    const std::string& view = views[index];
    const SceneInfo& si = ctx_.gpu.info;
    const size_t pixels = (size_t)si.width * si.height;
    Image base = image();

    if (view == "photons") {
        PhotonMap* m = debug_photon_map();
        Image out = dimmed(base, 0.25f);
        for (const Photon& ph : m->download_photons()) {
            int px, py;
            if (!project(si, float3{ph.x, ph.y, ph.z}, &px, &py)) continue;
            float3 f = unpack_rgb9e5(ph.flux);
            float mx = std::max({f.x, f.y, f.z, 1e-30f});
            put(out, (size_t)py * si.width + px, f.x / mx, f.y / mx, f.z / mx);  // its colour, full brightness
        }
        return out;
    }

    std::vector<HitPointHost> hits = first_hit_points();
    if (view == "density") {
        // the share of k that the search found within max_radius at each pixel's first hit point:
        // red under a third, blue under two thirds, green above (where the radius bounds the
        // estimate, it is a fixed-radius one)
        std::vector<float4> queries(pixels, float4{0, 0, 0, 0}), normals(pixels, float4{0, 0, 1, 0});
        for (size_t i = 0; i < pixels; ++i)
            if (hits[i].valid) {
                queries[i] = float4{hits[i].p.x, hits[i].p.y, hits[i].p.z, 0};
                normals[i] = float4{hits[i].n.x, hits[i].n.y, hits[i].n.z, 0};
            }
        Device& dev = ctx_.device;
        uint32_t kmax = (uint32_t)knn_max_k(ctx_);
        auto qb = dev.upload_new(queries.data(), pixels * sizeof(float4));
        auto nb = dev.upload_new(normals.data(), pixels * sizeof(float4));
        auto d2 = dev.alloc(pixels * kmax * sizeof(float));
        auto found = dev.alloc(pixels * sizeof(uint32_t));
        Stage probe(*program_, "knn_probe");
        map_->bind_lookup(probe);
        probe.buffers(*qb, *nb, *d2, *found);
        probe.launch(pixels);
        std::vector<uint32_t> n(pixels);
        dev.download(*found, n.data(), pixels * sizeof(uint32_t));
        Image out = dimmed(base, 0.25f);
        double k = map_->info().k;
        for (size_t i = 0; i < pixels; ++i) {
            if (!hits[i].valid) continue;
            double share = n[i] / k;
            if (share < 1.0 / 3.0) put(out, i, 1, 0, 0);
            else if (share < 2.0 / 3.0) put(out, i, 0, 0, 1);
            else put(out, i, 0, 1, 0);
        }
        return out;
    }

    // structure: which cell (grid, hash grid) or leaf (KD-tree) holds each pixel's first hit
    // point; edges between pixels of different ones drawn over the dimmed image, coloured by the
    // cell's photon count (log scale) or the leaf's depth
    const PhotonMapInfo& g = map_->info();
    std::vector<int64_t> id(pixels, -1);
    std::vector<double> value(pixels, 0.0);
    double vmax = 1.0;
    if (g.flags & MAP_KDTREE) {
        std::vector<KdNode> nodes = map_->download_kd_nodes();
        for (size_t i = 0; i < pixels && !nodes.empty(); ++i) {
            if (!hits[i].valid) continue;
            uint32_t node = 0, depth = 0;
            float q[3] = {hits[i].p.x, hits[i].p.y, hits[i].p.z};
            while (nodes[node].axis != KD_LEAF && depth < 64) {
                node = q[nodes[node].axis] < nodes[node].split ? nodes[node].a : nodes[node].b;
                ++depth;
            }
            id[i] = node;
            value[i] = depth;
            vmax = std::max(vmax, (double)depth);
        }
    } else if (!(g.flags & MAP_BRUTE)) {
        std::vector<uint32_t> start = map_->download_cell_start();
        for (size_t i = 0; i < pixels; ++i) {
            if (!hits[i].valid) continue;
            float3 p = hits[i].p;
            uint32_t cell;
            if (g.flags & MAP_HASHGRID) {
                cell = hash_bucket(g, hash_axis_cell(p.x, g.lo.x, g.inv_cell), hash_axis_cell(p.y, g.lo.y, g.inv_cell),
                                   hash_axis_cell(p.z, g.lo.z, g.inv_cell));
                // the cell itself, not its bucket, makes the edges: its coordinates, packed
                auto c21 = [](int c) { return (int64_t)(c & 0x1fffff); };
                id[i] = c21(hash_axis_cell(p.x, g.lo.x, g.inv_cell)) | c21(hash_axis_cell(p.y, g.lo.y, g.inv_cell)) << 21 |
                        c21(hash_axis_cell(p.z, g.lo.z, g.inv_cell)) << 42;
            } else {
                cell = grid_cell_of(g, p);
                id[i] = cell;
            }
            value[i] = std::log1p((double)(start[cell + 1] - start[cell]));
            vmax = std::max(vmax, value[i]);
        }
    }
    Image out = dimmed(base, 0.35f);
    for (int y = 0; y < si.height; ++y)
        for (int x = 0; x < si.width; ++x) {
            size_t i = (size_t)y * si.width + x;
            if (id[i] < 0) continue;
            bool edge = (x + 1 < si.width && id[i + 1] != id[i]) || (y + 1 < si.height && id[i + si.width] != id[i]);
            if (edge) heat(out, i, value[i] / vmax);
        }
    return out;
}

}  // namespace caustic
