// photon_debug_views.cpp - the photon mappers' debug views (Jensen's and the source's pictures of
// a photon map), drawn on the host from what the device holds after a frame: the stored photons,
// the first hit point of each pixel (the eye pass's slot 0), the grid's cell counts and the
// KD-tree's nodes. The views read the device; they never change the render's state.
#include <algorithm>
#include <cmath>

#include "photon_map_integrator.h"
#include "stage.h"
#include "common/input_error.h"
#include "cl/features.h"
#include "cl/types.h"
#include "cl/ray.h"
#include "cl/surface.h"
#include "cl/photon/hit_point.h"
#include "cl/photon/grid_cells.h"

namespace caustic {
namespace {

// The film pixel that device-space point p projects to (the pinhole of camera_ray), or false.
bool project(const SceneInfo& si, float3 p, int* px, int* py) {
    float vx = p.x - si.cam_origin.x, vy = p.y - si.cam_origin.y, vz = p.z - si.cam_origin.z;
    float x = vx * si.cam_left.x + vy * si.cam_left.y + vz * si.cam_left.z;
    float y = vx * si.cam_up.x + vy * si.cam_up.y + vz * si.cam_up.z;
    float z = vx * si.cam_forward.x + vy * si.cam_forward.y + vz * si.cam_forward.z;
    if (!(z > 0.0f)) return false;
    float fx = 0.5f * (1.0f - x / z / si.cam_params.x), fy = 0.5f * (1.0f - y / z / si.cam_params.y);
    if (!(fx >= 0.0f && fx < 1.0f && fy >= 0.0f && fy < 1.0f)) return false;
    *px = (int)(fx * si.width);
    *py = (int)(fy * si.height);
    return true;
}

Image dimmed(const Image& img, float f) {
    Image out = img;
    for (float& v : out.rgb) v *= f;
    return out;
}

void put(Image& img, size_t pixel, float r, float g, float b) {
    img.rgb[3 * pixel] = r;
    img.rgb[3 * pixel + 1] = g;
    img.rgb[3 * pixel + 2] = b;
}

// blue -> green -> red for t in [0, 1]
void heat(Image& img, size_t pixel, double t) {
    t = std::clamp(t, 0.0, 1.0);
    put(img, pixel, (float)std::clamp(2.0 * t - 1.0, 0.0, 1.0), (float)(1.0 - std::fabs(2.0 * t - 1.0)),
        (float)std::clamp(1.0 - 2.0 * t, 0.0, 1.0));
}

}  // namespace

std::vector<HitPointHost> PhotonMapIntegrator::first_hit_points() const {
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
        out[i].n = float3{hp[i].n_rho_g.x, hp[i].n_rho_g.y, hp[i].n_rho_g.z};
        out[i].valid = true;
    }
    return out;
}

std::vector<std::string> PhotonMapIntegrator::debug_views() const {
    std::vector<std::string> v = {"image"};
    if (map_) v.insert(v.end(), {"photons", "density", "structure"});
    if (gathers()) v.push_back("gather");
    return v;
}

namespace {

// Draws the 3D segment a-b into img (sampled along its length, so whatever part projects into
// the film is drawn, clipped by project()).
void draw_segment(Image& img, const SceneInfo& si, float3 a, float3 b, float r, float g, float bl) {
    const int steps = 4 * std::max(si.width, si.height);
    for (int i = 0; i <= steps; ++i) {
        float t = (float)i / steps;
        float3 p{a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t, a.z + (b.z - a.z) * t};
        int px, py;
        if (project(si, p, &px, &py)) put(img, (size_t)py * si.width + px, r, g, bl);
    }
}

}  // namespace

Image PhotonMapIntegrator::gather_view(const Image& base) {
    const SceneInfo& si = ctx_.gpu.info;
    int x = debug_x_ >= 0 && debug_x_ < si.width ? debug_x_ : si.width / 2;
    int y = debug_y_ >= 0 && debug_y_ < si.height ? debug_y_ : si.height / 2;
    uint32_t pixel = (uint32_t)y * si.width + x;
    uint32_t rays = (uint32_t)ctx_.param_int("final_gather_rays");
    uint32_t spp = (uint32_t)sampler_->film().samples_per_pixel();
    Device& dev = ctx_.device;
    auto seg = dev.alloc((size_t)rays * 2 * sizeof(float4));
    Stage st(*program_, "gather_debug_rays");
    st.scene(ctx_.dscene);
    if (map_) map_->bind_lookup(st);
    else PhotonMap::bind_none(st, *no_map_);
    st.buffers(*hit_points_, *point_count_, *seg);
    st.u32(pixel);
    st.u32(spp > 0 ? spp - 1 : 0);  // the hit points and gathers of the last sample
    st.u32(ctx_.settings.seed);
    st.u32(rays);
    st.u32((uint32_t)ctx_.param_choice("gather_sampling"));
    st.launch(1);
    std::vector<float4> s((size_t)rays * 2);
    dev.download(*seg, s.data(), s.size() * sizeof(float4));
    Image out = dimmed(base, 0.3f);
    for (uint32_t j = 0; j < rays; ++j) {
        if (s[2 * j].w == 0.0f) continue;
        float3 a{s[2 * j].x, s[2 * j].y, s[2 * j].z}, b{s[2 * j + 1].x, s[2 * j + 1].y, s[2 * j + 1].z};
        int seen = (int)s[2 * j + 1].w;  // GATHER_SEEN_* of cl/kernels.cl
        float c[4][3] = {{0.5f, 0.5f, 0.5f}, {1, 0.1f, 0.1f}, {0.1f, 1, 0.1f}, {1, 1, 0.1f}};
        seen = std::clamp(seen, 0, 3);
        draw_segment(out, si, a, b, c[seen][0], c[seen][1], c[seen][2]);
    }
    // the pixel itself, a white cross
    for (int d = -2; d <= 2; ++d) {
        if (x + d >= 0 && x + d < si.width) put(out, (size_t)y * si.width + x + d, 1, 1, 1);
        if (y + d >= 0 && y + d < si.height) put(out, (size_t)(y + d) * si.width + x, 1, 1, 1);
    }
    return out;
}

Image PhotonMapIntegrator::debug_view(int index) {
    std::vector<std::string> views = debug_views();
    if (index <= 0 || index >= (int)views.size()) return image();
    const std::string& view = views[index];
    const SceneInfo& si = ctx_.gpu.info;
    const size_t pixels = (size_t)si.width * si.height;
    Image base = image();
    if (view == "gather") return gather_view(base);

    if (view == "photons") {
        // debug_map: the global map (pm, pm_direct: the only one) or pm_accurate's caustic map
        PhotonMap* m = map_.get();
        if (mode_ == PhotonMapMode::Accurate && ctx_.param_choice("debug_map") == 1) {
            if (!caustic_) throw InputError("--debug-view", 0, "photons of the caustic map: this scene has none (nothing is specular)");
            m = caustic_.get();
        }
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
