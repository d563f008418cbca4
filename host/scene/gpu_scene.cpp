// gpu_scene.cpp - flattening the scene model into the kernels' arrays.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "gpu_scene.h"
#include "envmap_tables.h"
#include "textured_lights.h"
#include "common/run_parts.h"

#include <glm/gtc/matrix_transform.hpp>

#include "common/input_error.h"
#include "cl/principled.h"
#include "cl/scene_refs.h"
#include "rough_coat_tables.h"

namespace caustic {
namespace {

float4 v4(glm::dvec3 v, float w = 0.0f) { return float4{(float)v.x, (float)v.y, (float)v.z, w}; }
float4 v4(glm::vec3 v, float w = 0.0f) { return float4{v.x, v.y, v.z, w}; }
float lum(glm::vec3 c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; }

}  // namespace

void fill_camera(const SceneCamera& cam, int width, int height, glm::dvec3 world_offset, SceneInfo& info) {
    info.cam_origin = v4(cam.origin - world_offset);
    info.cam_left = v4(cam.left);
    info.cam_up = v4(cam.up);
    info.cam_forward = v4(cam.forward);
    double aspect = (double)width / height;
    double t = std::tan(glm::radians(cam.fov_deg) * 0.5);
    std::string axis = cam.fov_axis;
    if (axis == "smaller") axis = aspect > 1 ? "y" : "x";
    if (axis == "larger") axis = aspect > 1 ? "x" : "y";
    double tx, ty;
    if (axis == "x") { tx = t; ty = t / aspect; }
    else if (axis == "y") { ty = t; tx = t * aspect; }
    else { double diag = std::sqrt((double)width * width + (double)height * height); tx = t * width / diag; ty = t * height / diag; }
    info.cam_params = float4{(float)tx, (float)ty, (float)cam.near_clip, (float)(cam.thin_lens ? cam.aperture_radius : 0.0)};
    info.cam_params2 = float4{(float)cam.focus_distance, (cam.thin_lens && cam.aperture_radius > 0) ? 1.0f : 0.0f,
                              std::isfinite(cam.far_clip) ? (float)cam.far_clip : INFINITY, 0};
}

GpuScene build_gpu_scene(const Scene& scene, int width, int height, int max_depth) {
    return build_gpu_scene(scene, width, height, max_depth, scene.camera.origin);
}

double fresnel_diffuse_reflectance(double eta) {
    // Mitsuba 3's fits: Egan and Hilgeman's below 1, d'Eon and Irving's above
    if (eta < 1.0) return 0.0636 / eta + eta * (eta * -1.4399 + 0.7099) + 0.6681;
    double x = 1.0 / eta;
    return 0.919317 + x * (-3.4793 + x * (6.75335 + x * (-7.80989 + x * (4.98554 + x * -1.36881))));
}

bool material_is_specular(const Material& m) {
    // a plastic's coat reflects specularly too: its caustics are aimed at
    if (m.type == MAT_CONDUCTOR || m.type == MAT_DIELECTRIC || m.type == MAT_THINDIELECTRIC || m.type == MAT_PLASTIC ||
        m.type == MAT_ROUGHCONDUCTOR || m.type == MAT_ROUGHDIELECTRIC || m.type == MAT_ROUGHPLASTIC || m.type == MAT_PRINCIPLED)
        return true;
    return m.type == MAT_MIXTURE && (m.specular.x + m.specular.y + m.specular.z + m.transmit.x + m.transmit.y + m.transmit.z) > 0;
}

double prim_area(const Prim& p) {
    int kind = cs_as_int(p.b.w);
    glm::dvec3 a(p.a.x, p.a.y, p.a.z), b(p.b.x, p.b.y, p.b.z), c(p.c.x, p.c.y, p.c.z);
    if (kind == PRIM_INSTANCE) return 0.0;  // GpuScene::instance_area
    if (kind == PRIM_SPHERE) return 4.0 * M_PI * (double)p.b.x * p.b.x;
    if (kind == PRIM_DISK) return M_PI * glm::length(glm::cross(b, c));
    return 0.5 * glm::length(glm::cross(b - a, c - a));
}

GpuScene build_gpu_scene(const Scene& scene, int width, int height, int max_depth, glm::dvec3 world_offset) {
    GpuScene g;
    const glm::dvec3 off = world_offset;
    g.world_offset = off;
    g.features = analyse_features(scene);
    // roughplastic coats (rough_coat_tables.h), by distribution, alpha and eta
    struct CoatKey {
        int dist;
        float alpha, eta;
        RoughCoat coat;
    };
    std::vector<CoatKey> coat_keys;
    for (const auto& m : scene.materials) {
        Material mm{};
        mm.type = m.type == SceneMaterial::Diffuse ? MAT_DIFFUSE
                : m.type == SceneMaterial::Conductor ? MAT_CONDUCTOR
                : m.type == SceneMaterial::Dielectric ? MAT_DIELECTRIC
                : m.type == SceneMaterial::ThinDielectric ? MAT_THINDIELECTRIC
                : m.type == SceneMaterial::RoughConductor ? MAT_ROUGHCONDUCTOR
                : m.type == SceneMaterial::RoughDielectric ? MAT_ROUGHDIELECTRIC
                : m.type == SceneMaterial::Plastic ? MAT_PLASTIC
                : m.type == SceneMaterial::RoughPlastic ? MAT_ROUGHPLASTIC
                : m.type == SceneMaterial::Principled ? MAT_PRINCIPLED : MAT_MIXTURE;
        mm.twosided = m.twosided ? 1 : 0;
        mm.int_ior = m.int_ior;
        mm.ext_ior = m.ext_ior;
        mm.diffuse = v4(m.diffuse);
        if (m.rough()) mm.diffuse = {0, 0, 0, m.alpha};
        mm.distribution = m.distribution == SceneMaterial::GGX ? MICROFACET_GGX : MICROFACET_BECKMANN;
        mm.alpha_v = m.rough() ? m.alpha_v : 0.0f;
        mm.specular = v4(m.specular);
        mm.transmit = v4(m.transmit);
        mm.eta = {m.eta.x, m.eta.y, m.eta.z, m.complex_ior ? 1.0f : 0.0f};
        mm.k = {m.k.x, m.k.y, m.k.z, 0.0f};
        mm.reflectance_texture = m.reflectance_texture;
        mm.specular_texture = m.specular_texture;
        mm.transmit_texture = m.transmit_texture;
        mm.alpha_texture = m.alpha_texture;
        mm.alpha_v_texture = m.alpha_v_texture;
        mm.eta_texture = m.eta_texture;
        mm.k_texture = m.k_texture;
        mm.normal_texture = m.normal_texture;
        mm.normal_flags = (m.normal_flip_invalid ? NORMAL_MAP_FLIP_INVALID : 0) | (m.normal_shadowing ? NORMAL_MAP_SHADOWING : 0) |
                          (m.bump ? NORMAL_MAP_BUMP : 0);
        mm.bump_scale = m.bump_scale;
        mm.opacity = m.opacity;
        mm.opacity_texture = m.opacity_texture;
        if (m.type == SceneMaterial::Plastic) {
            mm.coat_nonlinear = m.nonlinear ? 1 : 0;
            mm.coat_fdr_int = (float)fresnel_diffuse_reflectance(m.ext_ior / m.int_ior);
        }
        if (m.type == SceneMaterial::RoughPlastic) {
            // one table for every roughplastic of the same coat, after the light tables
            int dist = mm.distribution;
            float eta = m.int_ior / m.ext_ior;
            size_t t = 0;
            while (t < coat_keys.size() && !(coat_keys[t].dist == dist && coat_keys[t].alpha == m.alpha && coat_keys[t].eta == eta)) ++t;
            if (t == coat_keys.size()) {
                coat_keys.push_back({dist, m.alpha, eta, build_rough_coat(dist, m.alpha, eta)});
            }
            mm.diffuse = {m.diffuse.x, m.diffuse.y, m.diffuse.z, m.alpha};  // the base, and alpha as the rough types keep it
            mm.coat_nonlinear = m.nonlinear ? 1 : 0;
            mm.coat_fdr_int = coat_keys[t].coat.internal_reflectance;
            mm.transmit = {0, 0, 0, cs_as_float((int)t)};
        }
        if (m.type == SceneMaterial::Principled) {
            // its parameters' places (cl/principled.h); its textured scalars' entries in material_textures
            const auto& q = m.principled;
            float au, av;
            principled_alphas(q[0], q[1], &au, &av);
            mm.diffuse = {m.diffuse.x, m.diffuse.y, m.diffuse.z, au};
            mm.alpha_v = av;
            mm.specular = {q[2], q[3], q[4], q[5]};
            mm.transmit = {q[6], q[7], q[8], q[9]};
            int first = -1;
            if (m.principled_textured()) {
                first = (int)g.material_textures.size();
                g.material_textures.insert(g.material_textures.end(), m.principled_texture.begin(), m.principled_texture.end());
            }
            mm.eta = {q[0], q[1], cs_as_float(first), 0.0f};
            mm.k = {m.sampling_rates.x, m.sampling_rates.y, m.sampling_rates.z, 0.0f};
        }
        g.materials.push_back(mm);
    }
    bool any_normals = (g.features & FEATURE_VERTEX_NORMALS) != 0;
    bool any_textures = (g.features & FEATURE_TEXTURES) != 0;
    if (!scene.textures.empty()) {
        // the sRGB decode table the kernels look 8-bit texels up in (cl/types.h): the exact curve
        for (int code = 0; code < TEXEL_SRGB_TABLE_SIZE; ++code) {
            g.texels.push_back((uint32_t)cs_as_int((float)srgb_to_linear(code / 255.0)));
        }
    }
    for (const SceneTexture& t : scene.textures) {
        Texture d{};
        d.type = t.type == SceneTexture::Bitmap ? TEX_BITMAP : TEX_CHECKERBOARD;
        d.width = t.width;
        d.height = t.height;
        d.offset = (int)g.texels.size();
        d.rgba8 = t.rgba8.empty() ? 0 : 1;
        d.srgb = t.srgb ? 1 : 0;
        d.bilinear = t.bilinear ? 1 : 0;
        d.wrap = t.wrap == SceneTexture::Repeat ? TEX_WRAP_REPEAT : t.wrap == SceneTexture::Mirror ? TEX_WRAP_MIRROR : TEX_WRAP_CLAMP;
        d.to_u = float4{(float)t.to_uv[0][0], (float)t.to_uv[1][0], (float)t.to_uv[2][0], 0.0f};
        d.to_v = float4{(float)t.to_uv[0][1], (float)t.to_uv[1][1], (float)t.to_uv[2][1], 0.0f};
        d.color0 = v4(t.color0);
        d.color1 = v4(t.color1);
        // the kernels index texels in 32 bits
        size_t words = t.rgba8.empty() ? t.rgba32f.size() : t.rgba8.size() / 4;
        if (g.texels.size() + words > (size_t(1) << 31))
            throw InputError(t.origin, 0, "the scene's textures hold more than 2^31 words of texels (8 GiB): too many or too large");
        if (!t.rgba8.empty()) {
            for (size_t i = 0; i < t.rgba8.size(); i += 4)
                g.texels.push_back((uint32_t)t.rgba8[i] | (uint32_t)t.rgba8[i + 1] << 8 | (uint32_t)t.rgba8[i + 2] << 16 |
                                   (uint32_t)t.rgba8[i + 3] << 24);
        } else {
            for (float v : t.rgba32f) g.texels.push_back((uint32_t)cs_as_int(v));
        }
        g.textures.push_back(d);
    }
    if (g.textures.empty()) {
        Texture none{};  // never read (no material names it), but a 1 x 1 bitmap if it were
        none.width = none.height = 1;
        g.textures.push_back(none);
    }
    if (g.texels.empty()) g.texels.push_back(0u);
    size_t prim_count = 0;
    for (const auto& s : scene.shapes) prim_count += s.kind == SceneShape::Mesh ? s.triangles.size() : 1;
    g.prims.reserve(prim_count + scene.instances.size());
    if (any_normals) g.normals.reserve(prim_count);
    if (any_textures) g.uvs.reserve(prim_count);
    for (const auto& s : scene.shapes) {
        Shape sh{};
        sh.material = s.material;
        // SHAPE_UVS: uvs[] holds the shape's entries (a mesh's coordinates, a sphere's frame), which
        // it does only in a scene with textures, and they are read only where the material reads a
        // texture or an anisotropic roughness its tangent (a hit elsewhere fetches none)
        // (a mesh without texture coordinates has its triangles' barycentrics as Mitsuba has them:
        // stored where caustic reversed the winding, by flip_normals or a mirroring to_world)
        bool uv_entries = any_textures && s.reads_uvs(scene.materials) &&
                          ((s.kind == SceneShape::Mesh && (!s.uvs.empty() || s.mirrored != s.flip_normals)) || s.kind == SceneShape::Sphere);
        sh.flags = (s.flip_normals ? SHAPE_FLIP_NORMALS : 0) | (!s.normals.empty() ? SHAPE_VERTEX_NORMALS : 0) |
                   (uv_entries ? SHAPE_UVS : 0) | (s.group >= 0 ? SHAPE_IN_GROUP : 0) |
                   (scene.materials[s.material].masked() ? SHAPE_MASKED : 0);
        sh.light_first = -1;
        sh.radiance = v4(s.emitter ? s.radiance : glm::vec3(0.0f));
        sh.radiance_texture = s.emitter ? s.radiance_texture : -1;
        g.shapes.push_back(sh);
    }
    // The primitives of shape si into out, relative to `origin` (the camera for the world's shapes,
    // none for a group's), their ids (load order: normals[] and uvs[] are indexed by them) counted on.
    int32_t next_id = 0;
    auto add_primitives = [&](int si, glm::dvec3 origin, std::vector<Prim>& out) {
        const SceneShape& s = scene.shapes[si];
        float shape_bits = cs_as_float((int32_t)si);
        if (s.kind == SceneShape::Mesh) {
            for (const auto& t : s.triangles) {
                int32_t id = next_id++;
                glm::uvec3 tt = t;
                if (s.flip_normals) std::swap(tt.y, tt.z);
                Prim p;
                p.a = v4(s.positions[tt.x] - origin, shape_bits);
                p.b = v4(s.positions[tt.y] - origin, cs_as_float((int32_t)PRIM_TRIANGLE));
                p.c = v4(s.positions[tt.z] - origin, cs_as_float(id));
                out.push_back(p);
                if (any_normals) {
                    PrimNormals pn{};
                    if (!s.normals.empty()) {
                        float sign = s.flip_normals ? -1.0f : 1.0f;
                        pn.n0 = v4(s.normals[tt.x] * sign);
                        pn.n1 = v4(s.normals[tt.y] * sign);
                        pn.n2 = v4(s.normals[tt.z] * sign);
                    }
                    g.normals.push_back(pn);
                }
                if (any_textures) {
                    PrimUVs pu{};
                    if (!s.uvs.empty()) {
                        // in the primitive's vertex order (tt)
                        glm::vec2 a = s.uvs[tt.x], b = s.uvs[tt.y], c = s.uvs[tt.z];
                        pu.uv01 = float4{a.x, a.y, b.x, b.y};
                        pu.uv2 = float4{c.x, c.y, 0.0f, 0.0f};
                    } else if (s.mirrored != s.flip_normals) {
                        // the file's vertex order reversed (second and third swapped): its
                        // barycentrics (b1, b2) are this primitive's (b2, b1)
                        pu.uv01 = float4{0.0f, 0.0f, 0.0f, 1.0f};
                        pu.uv2 = float4{1.0f, 0.0f, 0.0f, 0.0f};
                    }
                    g.uvs.push_back(pu);
                }
            }
        } else {
            int32_t id = next_id++;
            Prim p;
            p.a = v4(s.centre - origin, shape_bits);
            if (s.kind == SceneShape::Sphere) {
                p.b = float4{(float)s.radius, 0, 0, cs_as_float((int32_t)PRIM_SPHERE)};
                p.c = float4{0, 0, 0, cs_as_float(id)};
            } else {
                p.b = v4(s.axis_u, cs_as_float((int32_t)PRIM_DISK));
                p.c = v4(s.axis_v, cs_as_float(id));
            }
            out.push_back(p);
            if (any_normals) g.normals.push_back(PrimNormals{});
            if (any_textures) {
                // a sphere's object frame (its texture coordinates are angles in it)
                PrimUVs pu{};
                if (s.kind == SceneShape::Sphere) {
                    pu.uv01 = v4(s.axis_u, s.mirrored ? -1.0f : 1.0f);
                    pu.uv2 = v4(s.axis_v, 0.0f);
                }
                g.uvs.push_back(pu);
            }
        }
    };
    for (size_t si = 0; si < scene.shapes.size(); ++si)
        if (scene.shapes[si].group < 0) add_primitives((int)si, off, g.prims);
    // an instance is one primitive of the top level: its box
    for (size_t i = 0; i < scene.instances.size(); ++i) {
        glm::dvec3 lo, hi;
        instance_bounds(scene, scene.instances[i], lo, hi);
        Prim p{};
        p.a = v4(lo - off, cs_as_float((int32_t)-1));
        p.b = v4(hi - off, cs_as_float((int32_t)PRIM_INSTANCE));
        p.c = float4{0, 0, 0, cs_as_float((int32_t)i)};
        g.prims.push_back(p);
    }

    auto t0 = std::chrono::steady_clock::now();
    build_bvh(g.prims, g.nodes);
    // each shapegroup's primitives after the top level's, under a BVH of their own after its nodes
    std::vector<int> group_root(scene.groups.size(), 0);
    std::vector<double> group_area(scene.groups.size(), 0.0);
    for (size_t gi = 0; gi < scene.groups.size(); ++gi) {
        std::vector<Prim> prims;
        std::vector<BvhNode> nodes;
        for (int si : scene.groups[gi].shapes) add_primitives(si, glm::dvec3(0.0), prims);
        for (const Prim& p : prims) group_area[gi] += prim_area(p);
        build_bvh(prims, nodes);
        int node_base = (int)g.nodes.size(), prim_base = (int)g.prims.size();
        auto move_ref = [&](float& w) {
            int ref = cs_as_int(w);
            ref = ref >= 0 ? ref + node_base : ~((((~ref) >> BVH_LEAF_COUNT_BITS) + prim_base) << BVH_LEAF_COUNT_BITS |
                                                 ((~ref) & ((1 << BVH_LEAF_COUNT_BITS) - 1)));
            w = cs_as_float(ref);
        };
        for (BvhNode& n : nodes) {
            move_ref(n.lmin.w);
            move_ref(n.rmin.w);
        }
        group_root[gi] = node_base;
        g.nodes.insert(g.nodes.end(), nodes.begin(), nodes.end());
        g.prims.insert(g.prims.end(), prims.begin(), prims.end());
    }
    if (g.prims.size() >= (size_t(1) << (31 - BVH_LEAF_COUNT_BITS)))
        throw InputError(scene.path, 0, "the scene has more primitives than a BVH can address (2^28), shapegroups included");
    g.bvh_build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (g.normals.empty()) g.normals.push_back(PrimNormals{});
    if (g.uvs.empty()) g.uvs.push_back(PrimUVs{});
    for (const auto& in : scene.instances) {
        // relative to the camera as every position the kernels see: to_world then - off
        glm::dmat4 to_world = glm::translate(glm::dmat4(1.0), -off) * in.to_world, to_group = glm::inverse(to_world);
        Instance d{};
        for (int r = 0; r < 3; ++r) {
            d.to_world[r] = float4{(float)to_world[0][r], (float)to_world[1][r], (float)to_world[2][r], (float)to_world[3][r]};
            d.to_group[r] = float4{(float)to_group[0][r], (float)to_group[1][r], (float)to_group[2][r], (float)to_group[3][r]};
        }
        d.root = group_root[in.group];
        g.instances.push_back(d);
        // the group's area through the transform: exact for a rotation, mirror and uniform scale
        g.instance_area.push_back(group_area[in.group] * std::pow(std::fabs(glm::determinant(glm::dmat3(in.to_world))), 2.0 / 3.0));
        g.instance_specular.push_back(0);
        for (int si : scene.groups[in.group].shapes)
            g.instance_specular.back() |= material_is_specular(g.materials[scene.shapes[si].material]);
    }

    // area lights: one per emitting primitive, in leaf order
    double area_power = 0;
    g.light_of_prim.assign(g.prims.size(), -1);
    for (size_t i = 0; i < g.prims.size(); ++i) {
        const Prim& p = g.prims[i];
        int si = cs_as_int(p.a.w);
        if (si < 0 || !scene.shapes[si].emitter) continue;  // an instance's box, or no light
        const SceneShape& s = scene.shapes[si];
        double area = prim_area(p);
        Light l{};
        l.type = LIGHT_AREA;
        l.prim = (int)i;
        l.grid_offset = -1;
        l.area = (float)area;
        l.power = (float)(lum(s.radiance) * area * M_PI);
        l.intensity = v4(s.radiance);
        if (g.shapes[si].light_first < 0) g.shapes[si].light_first = (int)g.lights.size();
        g.light_of_prim[i] = (int32_t)g.lights.size();
        area_power += l.power;
        g.lights.push_back(l);
    }
    int num_area = (int)g.lights.size();
    // textured lights: their mean radiance and power integrated over the texture, and their
    // sampling grids after the cdf (light_cdf[num_area...]), all within 2^22 cells
    std::vector<int> textured, side;
    double cells = 0;
    for (int i = 0; i < num_area; ++i)
        if (g.shapes[cs_as_int(g.prims[g.lights[i].prim].a.w)].radiance_texture >= 0) {
            textured.push_back(i);
            side.push_back(textured_light_grid_side(g, i));
            cells += (double)side.back() * side.back();
        }
    const double max_cells = double(1 << 22);
    double shrink = cells > max_cells ? std::sqrt(max_cells / cells) : 1.0;
    std::vector<TexturedLightTables> tables(textured.size());
    int parts = (int)std::clamp<size_t>(std::thread::hardware_concurrency(), 1, std::max<size_t>(textured.size(), 1));
    run_parts(parts, [&](int part) {
        for (size_t t = part; t < textured.size(); t += parts)
            tables[t] = integrate_textured_light(g, textured[t], std::max(1, (int)std::floor(side[t] * shrink)));
    });
    std::vector<float> grids;
    std::vector<glm::dvec3> shape_radiance(g.shapes.size(), glm::dvec3(0.0));
    std::vector<double> shape_area(g.shapes.size(), 0.0);
    for (size_t t = 0; t < textured.size(); ++t) {
        Light& l = g.lights[textured[t]];
        const TexturedLightTables& tl = tables[t];
        area_power -= l.power;
        l.intensity = v4(tl.mean_radiance);
        l.power = (float)(lum(glm::vec3(tl.mean_radiance)) * l.area * M_PI);
        area_power += l.power;
        l.grid_offset = -1;
        if (!tl.tables.empty()) {
            l.grid_offset = num_area + (int)grids.size();
            l.grid_n = tl.side;
            grids.insert(grids.end(), tl.tables.begin(), tl.tables.end());
        }
        int si = cs_as_int(g.prims[l.prim].a.w);
        shape_radiance[si] += tl.mean_radiance * (double)l.area;
        shape_area[si] += l.area;
    }
    // a textured shape's constant: its mean radiance (what a build without textures would emit)
    for (size_t si = 0; si < g.shapes.size(); ++si)
        if (shape_area[si] > 0) g.shapes[si].radiance = v4(shape_radiance[si] / shape_area[si]);
    for (int i = 0; i < num_area; ++i) {
        double prev = i ? g.light_cdf.back() : 0.0;
        double p = area_power > 0 ? g.lights[i].power / area_power : 1.0 / num_area;
        g.light_cdf.push_back((float)(prev + p));
    }
    if (!g.light_cdf.empty()) g.light_cdf.back() = 1.0f;
    if (g.light_cdf.empty()) g.light_cdf.push_back(1.0f);
    g.light_cdf.insert(g.light_cdf.end(), grids.begin(), grids.end());
    // the environment map's tables after the grids (cl/envmap.h), its mean radiance the
    // environment's constant (what a build without FEATURE_ENVMAP shows, and the test of whether
    // there is an environment at all)
    glm::vec3 env_radiance = scene.env_radiance;
    int env_table = -1;
    if (scene.envmap.texture >= 0) {
        EnvmapTables et = build_envmap_tables(scene.textures[scene.envmap.texture], scene.envmap.scale);
        env_table = (int)g.light_cdf.size();
        g.light_cdf.insert(g.light_cdf.end(), et.tables.begin(), et.tables.end());
        env_radiance = glm::vec3(et.mean_radiance);
    }

    // the roughplastic coats' transmittance tables after them (cl/materials.h)
    int coat_tables = -1;
    if (!coat_keys.empty()) {
        coat_tables = (int)g.light_cdf.size();
        for (const CoatKey& k : coat_keys) g.light_cdf.insert(g.light_cdf.end(), k.coat.transmittance.begin(), k.coat.transmittance.end());
    }

    glm::dvec3 lo, hi;
    scene.bounds(lo, hi);
    double scene_radius = glm::length(hi - lo) * 0.5;
    double delta_power = 0;
    for (const auto& sl : scene.lights) {
        Light l{};
        l.prim = -1;
        l.grid_offset = -1;
        l.intensity = v4(sl.intensity);
        l.position = v4(sl.position - off);
        l.axis = v4(sl.axis);
        if (sl.type == SceneLight::Point) {
            l.type = LIGHT_POINT;
            l.power = (float)(4.0 * M_PI * lum(sl.intensity));
        } else if (sl.type == SceneLight::Spot) {
            l.type = LIGHT_SPOT;
            double cutoff = glm::radians((double)sl.cutoff_deg), beam = glm::radians((double)sl.beam_width_deg);
            l.params = float4{(float)std::cos(cutoff), (float)cutoff, (float)beam, 0};
            l.power = (float)(2.0 * M_PI * (1.0 - std::cos(0.5 * (cutoff + beam))) * lum(sl.intensity));
        } else {
            l.type = LIGHT_DIRECTIONAL;
            l.power = (float)(M_PI * scene_radius * scene_radius * lum(sl.intensity));
        }
        delta_power += l.power;
        g.lights.push_back(l);
    }

    SceneInfo& info = g.info;
    fill_camera(scene.camera, width, height, off, info);
    info.env_radiance = v4(env_radiance);
    info.env_texture = scene.envmap.texture;
    info.env_table = env_table;
    info.env_scale = scene.envmap.scale;
    info.coat_tables = coat_tables;
    // the rows of the world-to-map rotation: the transpose of to_world (a rotation)
    glm::dmat3 to_map = glm::transpose(scene.envmap.to_world);
    for (int r = 0; r < 3; ++r) info.env_frame[r] = v4(glm::dvec3(to_map[0][r], to_map[1][r], to_map[2][r]));
    info.bounds_min = v4(lo - off);
    info.bounds_max = v4(hi - off);
    info.width = width;
    info.height = height;
    info.num_prims = (int)g.prims.size();
    info.num_nodes = (int)g.nodes.size();
    info.num_lights = (int)g.lights.size();
    info.num_area_lights = num_area;
    info.num_delta_lights = (int)g.lights.size() - num_area;
    info.max_depth = max_depth;
    info.total_light_power = (float)(area_power + delta_power);
    return g;
}

std::vector<SceneArrayBytes> scene_device_bytes(const GpuScene& g) {
    std::vector<SceneArrayBytes> out{{"info", sizeof(SceneInfo)}};
#define CS_ARRAY_BYTES_(T, name)                                                            \
    static_assert(sizeof(T) == sizeof(g.name[0]), "GpuScene::" #name " holds the kernel's type"); \
    out.push_back({#name, std::max<size_t>(g.name.size(), 1) * sizeof(T)});
    CS_SCENE_ARRAYS(CS_ARRAY_BYTES_)
#undef CS_ARRAY_BYTES_
    return out;
}

}  // namespace caustic
