/* kernels.cl - every device entry point. The host prepends the backend's prelude
   (prelude_opencl.h or cuda/prelude_cuda.h) and the feature -D flags; everything below is the
   one source both backends compile. */
#include "features.h"
#include "math.h"
#include "types.h"
#include "scene_refs.h"
#include "stage.h"
#include "util/atomics.h"
#include "util/scan.h"
#include "util/pixel_tiles.h"
#include "film.h"
#include "rng.h"
#include "sampling.h"
#include "ray.h"
#include "intersect.h"
#include "bvh.h"
#include "surface.h"
#include "microfacet.h"
#include "materials.h"
#include "lights.h"
#include "camera.h"
#include "photon/photon_types.h"
#include "photon/photon.h"
#include "photon/trace.h"
#include "photon/grid.h"
#include "photon/filter.h"
#include "photon/knn.h"
#include "photon/estimate.h"
#include "photon/hit_point.h"
#include "photon/irradiance.h"
#include "progressive/ppm_types.h"
#include "progressive/ppm_deposit.h"
#include "photon/trace_path.h"
#include "progressive/ppm.h"
#include "integrators/components.h"
#include "integrators/direct.h"
#include "integrators/whitted.h"
#include "integrators/gather_sampling.h"
#include "integrators/final_gather.h"
#include "integrators/path.h"
#include "integrators/ptracer.h"

/* The camera ray of one pixel sample: jittered film position, lens sample. */
CS_INLINE Ray pixel_sample_ray(SceneInfo sc, uint32_t pixel, RngStream rs) {
    uint32_t px = pixel % (uint32_t)sc.width, py = pixel / (uint32_t)sc.width;
    float fx = ((float)px + rng_uniform(rs, DIM_PIXEL_X)) / (float)sc.width;
    float fy = ((float)py + rng_uniform(rs, DIM_PIXEL_Y)) / (float)sc.height;
    return camera_ray(sc, fx, fy, rng_uniform(rs, DIM_LENS_U), rng_uniform(rs, DIM_LENS_V));
}

#define INTEGRATOR_WHITTED 0u
#define INTEGRATOR_PATH 1u

/* The loop of every per-pixel-sample integrator: sample_count samples of pixel id from
   sample_begin, each RADIANCE(r, rs) of camera ray r with stream rs; out[id] = (sum of the finite,
   non-negative radiance, number of discarded samples), folded into the film by film_accumulate. */
#define PIXEL_SAMPLES(RADIANCE)                                                                  \
    float3 sum = f3s(0.0f);                                                                      \
    float discarded = 0.0f;                                                                      \
    uint32_t rays = 0;                                                                           \
    for (uint32_t s = sample_begin; s < sample_begin + sample_count; ++s) {                      \
        RngStream rs = rng_stream(seed, id, s);                                                  \
        Ray r = pixel_sample_ray(sc, id, rs);                                                    \
        float3 L = RADIANCE;                                                                     \
        if (radiance_ok(L)) sum += L;                                                        \
        else discarded += 1.0f;                                                                  \
    }                                                                                            \
    out[id] = f4(sum, discarded);                                                                \
    cs_atomic_add_u64(ray_count, (uint64_t)rays)

/* whitted and path. ray_count gets the rays traced. Items: pixels. */
CS_KERNEL render_camera(SCENE_PARAMS, CS_GLOBAL float4 *out, CS_GLOBAL uint64_t *ray_count,
                        uint32_t sample_begin, uint32_t sample_count, uint32_t seed, uint32_t integrator,
                        int rr_depth, uint32_t nan_period, STAGE_RANGE) {
    STAGE_ITEM(id);
    SceneInfo sc = *info;
    SceneRefs sr = SCENE_REFS;
    PIXEL_SAMPLES(integrator == INTEGRATOR_PATH ? path_radiance(sr, sc, r, rs, &rays, sc.max_depth, rr_depth, nan_period)
                                                : whitted_radiance(sr, sc, r, rs, &rays));
}

/* pm and pm_direct, stage 1: one sample of pixel id through the eye's specular tree. out[id]
   gets what ray tracing sees (emission; with DIFFUSE_DIRECT in mode, direct light at the diffuse
   hits) and the number of discarded samples; the diffuse hits go to points, their count to
   point_count[id], the hits that did not fit to dropped. Items: pixels. */
CS_KERNEL eye_hit_points(SCENE_PARAMS, CS_GLOBAL HitPoint *points, CS_GLOBAL uint32_t *point_count,
                         CS_GLOBAL uint32_t *dropped, CS_GLOBAL float4 *out, CS_GLOBAL uint64_t *ray_count,
                         uint32_t sample, uint32_t seed, uint32_t mode, uint32_t slots, STAGE_RANGE) {
    STAGE_ITEM(id);
    SceneInfo sc = *info;
    SceneRefs sr = SCENE_REFS;
    HitPointSink sink;
    sink.points = points;
    sink.stride = (uint32_t)sc.width * (uint32_t)sc.height;
    sink.pixel = id;
    sink.slots = slots;
    sink.n = 0u;
    sink.dropped = 0u;
    uint32_t rays = 0;
    RngStream rs = rng_stream(seed, id, sample);
    Ray r = pixel_sample_ray(sc, id, rs);
    /* the mode's constant bits select a compiled variant; DIFFUSE_SAMPLE_ROUGH stays a runtime bit */
    int rough = (int)(mode & DIFFUSE_SAMPLE_ROUGH);
    uint32_t fixed = mode & ~DIFFUSE_SAMPLE_ROUGH;
    float3 L = fixed == (DIFFUSE_DIRECT | DIFFUSE_HIT_POINTS)
                   ? specular_tree_radiance(sr, sc, r, rs, &rays, DIFFUSE_DIRECT | DIFFUSE_HIT_POINTS, &sink)
               : fixed == (DIFFUSE_HIT_POINTS | DIFFUSE_EMISSION_BY_PHOTONS)
                   ? specular_tree_radiance(sr, sc, r, rs, &rays, DIFFUSE_HIT_POINTS | DIFFUSE_EMISSION_BY_PHOTONS | rough, &sink)
                   : specular_tree_radiance(sr, sc, r, rs, &rays, DIFFUSE_HIT_POINTS | rough, &sink);
    int ok = radiance_ok(L);
    out[id] = pixel_value(L, 0.0f);
    point_count[id] = ok ? sink.n : 0u;
    if (sink.dropped) cs_atomic_add_u32(dropped, sink.dropped);
    cs_atomic_add_u64(ray_count, (uint64_t)rays);
}

/* pm and pm_direct, stage 2 (and pm_accurate's caustic map): the photon map's radiance estimate
   at each hit point of pixel id, weighted by the path's throughput and added to out[id]. Items:
   pixels; a launch takes the hit points slot_begin .. slot_end - 1 of each pixel, so that the
   few pixels behind glass, with several hit points, do not hold the rest of their warps (the
   host launches the first slots one by one). A warp's pixels are a tile of the image
   (util/pixel_tiles.h). */
CS_KERNEL hit_point_estimate(
                             CS_GLOBAL const SceneInfo *info, PHOTON_MAP_PARAMS(m), CS_GLOBAL const HitPoint *points, CS_GLOBAL const uint32_t *point_count,
                             CS_GLOBAL float4 *out, uint32_t slot_begin, uint32_t slot_end, STAGE_RANGE) {
    STAGE_ITEM(item);
    SceneInfo sc = *info;
    uint32_t id = tiled_pixel(item, (uint32_t)sc.width, (uint32_t)sc.height);
    uint32_t n = point_count[id] < slot_end ? point_count[id] : slot_end;
    if (n <= slot_begin) return;
    /* the pixel's one sample (the eye pass wrote it), discarded by an earlier slot's launch,
       stays discarded */
    if (slot_begin > 0u && out[id].w != 0.0f) return;
    uint32_t stride = (uint32_t)sc.width * (uint32_t)sc.height;
    PhotonMapRefs pm = PHOTON_MAP_REFS(m);
    float3 L = f3s(0.0f);
    for (uint32_t s = slot_begin; s < n; ++s) {
        HitPoint h = points[s * stride + id];
#if COMPONENTS != COMPONENTS_ALL
        /* pm_accurate's caustic map: a hit point of the camera ray's own hit is its caustic part */
        if (!COMPONENT_ON(COMPONENT_CAUSTIC) && !hit_point_through_specular(h)) continue;
#endif
        uint32_t found;
        L += hit_point_weight(h) * photon_radiance(pm, hit_point_position(h), hit_point_normal(h), hit_point_albedo(h), &found);
    }
    pixel_add(out, id, L);
}

/* pm_accurate and fg1, the gather stage: at each hit point of pixel id, final gathering's
   indirect light (GATHER_MAP: from the precomputed irradiance or the global map; GATHER_DIRECT:
   one path-traced bounce), weighted by the path's throughput and added to out[id] (pm_accurate's
   caustic map is read before, by hit_point_estimate). `search` is a constant of each entry point:
   final_gather runs no k-nearest search (precomputed lookups, fg1), final_gather_search does
   (gather_lookup=estimate, importance sampling), so the common kernel carries no candidate heap.
   Items: pixels. */
CS_INLINE void final_gather_pixel(SceneRefs sr, SceneInfo sc, PhotonMapRefs gm, PhotonMapRefs im, CS_GLOBAL const HitPoint *points,
                                  CS_GLOBAL const uint32_t *point_count, CS_GLOBAL float4 *out, CS_GLOBAL uint64_t *ray_count,
                                  uint32_t id, uint32_t sample, uint32_t seed, uint32_t gather_rays, uint32_t sampling,
                                  uint32_t mode, float min_dist, int search) {
    uint32_t n = point_count[id];
    if (n == 0u) return;
    uint32_t stride = (uint32_t)sc.width * (uint32_t)sc.height;
    /* the gather's own stream: independent of the eye pass's dimensions */
    RngStream rs = rng_branch(rng_stream(seed, id, sample), 0x6a7u);
    uint32_t rays = 0;
    float3 L = f3s(0.0f);
    for (uint32_t s = 0; s < n; ++s) {
        HitPoint h = points[s * stride + id];
#if COMPONENTS != COMPONENTS_ALL
        /* a hit point seen through a specular lobe belongs to the specular component whole */
        if (!COMPONENT_ON(COMPONENT_INDIRECT) && !hit_point_through_specular(h)) continue;
#endif
        L += hit_point_weight(h) *
             final_gather_radiance(sr, sc, gm, im, h, gather_rays, sampling, mode, min_dist, rng_branch(rs, s + 1u), &rays, search);
    }
    pixel_add(out, id, L);
    cs_atomic_add_u64(ray_count, (uint64_t)rays);
}

#define FINAL_GATHER_PARAMS SCENE_PARAMS, PHOTON_MAP_PARAMS(g), PHOTON_MAP_PARAMS(i), \
    CS_GLOBAL const HitPoint *points, CS_GLOBAL const uint32_t *point_count, \
    CS_GLOBAL float4 *out, CS_GLOBAL uint64_t *ray_count, uint32_t sample, uint32_t seed, uint32_t gather_rays, \
    uint32_t sampling, uint32_t mode, float min_dist, STAGE_RANGE
/* The maps as the gather reads them: the global map (its search, importance histograms) and the
   precomputed irradiance (info.k = 0 when there is none). */
#define FINAL_GATHER_MAPS \
    PhotonMapRefs gm = PHOTON_MAP_REFS(g), im = PHOTON_MAP_REFS(i)

CS_KERNEL final_gather(FINAL_GATHER_PARAMS) {
    STAGE_ITEM(id);
    FINAL_GATHER_MAPS;
    final_gather_pixel(SCENE_REFS, *info, gm, im, points, point_count, out, ray_count, id, sample, seed, gather_rays, sampling,
                       mode, min_dist, 0);
}

CS_KERNEL final_gather_search(FINAL_GATHER_PARAMS) {
    STAGE_ITEM(id);
    FINAL_GATHER_MAPS;
    final_gather_pixel(SCENE_REFS, *info, gm, im, points, point_count, out, ray_count, id, sample, seed, gather_rays, sampling,
                       mode, min_dist, 1);
}

/* What a gather ray of the debug view met first. */
#define GATHER_SEEN_NOTHING 0.0f
#define GATHER_SEEN_EMITTER 1.0f
#define GATHER_SEEN_DIFFUSE 2.0f
#define GATHER_SEEN_SPECULAR 3.0f

/* pm_accurate's and fg1's gather view: the gather rays of pixel `pixel`'s first hit point in
   sample `sample`, drawn as final_gather drew them (the same stream and directions). seg[2j]:
   ray j's origin (w 1: the ray exists), seg[2j + 1]: where it first hit (or a scene's length
   away), w: GATHER_SEEN_*. Items: 1. */
CS_KERNEL gather_debug_rays(SCENE_PARAMS, PHOTON_MAP_PARAMS(g), CS_GLOBAL const HitPoint *points,
                            CS_GLOBAL const uint32_t *point_count, CS_GLOBAL float4 *seg, uint32_t pixel, uint32_t sample,
                            uint32_t seed, uint32_t gather_rays, uint32_t sampling, STAGE_RANGE) {
    STAGE_ITEM(id);
    if (id != 0u) return;
    SceneInfo sc = *info;
    SceneRefs sr = SCENE_REFS;
    for (uint32_t j = 0; j < gather_rays; ++j) seg[2u * j] = f4(f3s(0.0f), 0.0f);
    if (point_count[pixel] == 0u) return;
    PhotonMapRefs gm = PHOTON_MAP_REFS(g);
    HitPoint h = points[pixel];
    RngStream rs = rng_branch(rng_branch(rng_stream(seed, pixel, sample), 0x6a7u), 1u);
    float3 n = hit_point_normal(h);
    int importance = sampling == GATHER_IMPORTANCE || sampling == GATHER_IMPORTANCE_WEIGHTED;
    float cell_w[GI_CELLS];
    float total = importance ? gather_histogram(gm, h, sampling == GATHER_IMPORTANCE_WEIGHTED, cell_w) : 0.0f;
    float3 lo = f3(sc.bounds_min), hi = f3(sc.bounds_max);
    float far = length(hi - lo);
    for (uint32_t j = 0; j < gather_rays; ++j) {
        float3 wi;
        float ratio;
        if (!gather_direction(h, n, j, gather_rays, sampling, cell_w, total, rs, &wi, &ratio)) continue;
        Ray r = hit_point_ray(h, wi);
        Hit hit;
        float3 end = r.o + wi * far;
        float seen = GATHER_SEEN_NOTHING;
        if (bvh_closest_hit(sr.nodes, sr.prims, r, &hit, 0)) {
            Surface s = surface_from_hit(sr.prims, sr.shapes, sr.normals, r, hit);
            Shape shp = sr.shapes[s.shape];
            Scattering scat = material_scatter(sr.materials[shp.material], s, -wi, 1);
            end = s.p;
            seen = shp.light_first >= 0 ? GATHER_SEEN_EMITTER
                 : !f3_is_black(scat.diffuse) ? GATHER_SEEN_DIFFUSE : GATHER_SEEN_SPECULAR;
        }
        seg[2u * j] = f4(r.o, 1.0f);
        seg[2u * j + 1u] = f4(end, seen);
    }
}

/* ---- ray-throughput benchmark stages (no shading) ---- */

/* Camera rays in tinybvh's order: the samples of a 4x4-pixel tile adjacent in memory. */
CS_KERNEL generate_camera_rays(CS_GLOBAL const SceneInfo *info, CS_GLOBAL RayRecord *rays,
                               uint32_t spp, uint32_t seed) {
    uint32_t id = cs_global_id();
    SceneInfo sc = *info;
    uint32_t w = (uint32_t)sc.width, h = (uint32_t)sc.height;
    if (id >= w * h * spp) return;
    uint32_t sample = id % spp;
    uint32_t in_tile = (id / spp) % 16u;
    uint32_t tile = id / (spp * 16u);
    uint32_t tiles_x = (w + 3u) / 4u;
    uint32_t px = (tile % tiles_x) * 4u + in_tile % 4u;
    uint32_t py = (tile / tiles_x) * 4u + in_tile / 4u;
    if (px >= w) px = w - 1u;
    if (py >= h) py = h - 1u;
    RngStream rs = rng_stream(seed, py * w + px, sample);
    Ray r = pixel_sample_ray(sc, py * w + px, rs);
    rays[id].o = f4(r.o, r.tmin);
    rays[id].d = f4(r.d, r.tmax);
}

CS_KERNEL trace_rays(CS_GLOBAL const BvhNode *nodes, CS_GLOBAL const Prim *prims,
                     CS_GLOBAL const RayRecord *rays, CS_GLOBAL Hit *hits, uint32_t count) {
    uint32_t id = cs_global_id();
    if (id >= count) return;
    RayRecord rr = rays[id];
    Ray r = make_ray(f3(rr.o), f3(rr.d), rr.o.w, rr.d.w);
    Hit h;
    h.t = CS_INF; h.u = 0.0f; h.v = 0.0f; h.prim = -1;
    bvh_closest_hit(nodes, prims, r, &h, 0);
    hits[id] = h;
}

/* Incoherent rays: a cosine-distributed bounce from each hit of the previous trace (a miss keeps
   its ray, so the count of rays stays the same). flags & 1: into the surface instead (as a
   refracted ray would go), which the self-intersection tests use. */
CS_KERNEL generate_diffuse_rays(SCENE_PARAMS, CS_GLOBAL RayRecord *rays, CS_GLOBAL const Hit *hits,
                                uint32_t count, uint32_t seed, uint32_t flags) {
    uint32_t id = cs_global_id();
    if (id >= count) return;
    (void)materials; (void)lights; (void)light_cdf; (void)light_of_prim; (void)info;
    Hit h = hits[id];
    if (h.prim < 0) return;
    RayRecord rr = rays[id];
    Ray r = make_ray(f3(rr.o), f3(rr.d), rr.o.w, rr.d.w);
    Surface s = surface_from_hit(prims, shapes, normals, r, h);
    float3 n = dot(s.ng, r.d) < 0.0f ? s.ng : -s.ng;
    if (flags & 1u) n = -n;
    RngStream rs = rng_stream(seed, id, 0x5eedu);
    float3 lv = sample_cosine_hemisphere(rng_bounce(rs, 0, DIM_BSDF_U), rng_bounce(rs, 0, DIM_BSDF_V));
    Ray b = spawn_ray(s, to_world_frame(lv, n));
    rays[id].o = f4(b.o, b.tmin);
    rays[id].d = f4(b.d, b.tmax);
}

/* BVH heat map: node visits of the camera ray through each pixel centre. */
CS_KERNEL bvh_heatmap(SCENE_PARAMS, CS_GLOBAL float4 *out, STAGE_RANGE) {
    STAGE_ITEM(id);
    SceneInfo sc = *info;
    (void)normals; (void)shapes; (void)materials; (void)lights; (void)light_cdf; (void)light_of_prim;
    uint32_t px = id % (uint32_t)sc.width, py = id / (uint32_t)sc.width;
    Ray r = camera_ray(sc, ((float)px + 0.5f) / (float)sc.width, ((float)py + 0.5f) / (float)sc.height, 0.5f, 0.5f);
    Hit h;
    int steps = 0;
    bvh_closest_hit(nodes, prims, r, &h, &steps);
    out[id] = MAKE_FLOAT4((float)steps, 0.0f, 0.0f, 0.0f);
}

/* kNN probe for the tests: the k nearest photons of each query (normal in normals[i]); out_d2
   gets their squared distances (in heap or list order, KNN_MAX_K per query), out_n how many. */
CS_KERNEL knn_probe(PHOTON_MAP_PARAMS(m), CS_GLOBAL const float4 *queries, CS_GLOBAL const float4 *normals,
                    CS_GLOBAL float *out_d2, CS_GLOBAL uint32_t *out_n, STAGE_RANGE) {
    STAGE_ITEM(i);
    PhotonMapRefs pm = PHOTON_MAP_REFS(m);
    Knn q;
    knn_search(pm, &q, f3(queries[i]), f3(normals[i]));
    for (uint32_t j = 0; j < q.n; ++j) out_d2[i * (uint32_t)KNN_MAX_K + j] = q.d2[j];
    out_n[i] = q.n;
}

/* Atomics probe for the tests: every item adds 2^33 + item to one 64-bit sum and increments a
   32-bit counter. */
CS_KERNEL atomics_probe(CS_GLOBAL uint64_t *sum, CS_GLOBAL uint32_t *count, STAGE_RANGE) {
    STAGE_ITEM(i);
    atomic_add_u64(sum, ((uint64_t)1 << 33) + (uint64_t)i);
    atomic_inc_u32(count);
}

/* Work-group reservation probe for the tests: item i takes i % 5 slots of one counter through
   wg_reserve_u32 and writes i into each; threads past the range take none. */
CS_KERNEL reserve_probe(CS_GLOBAL uint32_t *counter, CS_GLOBAL uint32_t *slots, STAGE_RANGE) {
    CS_SHARED uint32_t reserve[2];
    STAGE_ITEM_ALL(i, active);
    uint32_t n = active ? i % 5u : 0u;
    uint32_t first = wg_reserve_u32(counter, n, reserve);
    for (uint32_t s = 0; s < n; ++s) slots[first + s] = i;
}

/* Sizes of the host-shared structs as this compiler lays them out (checked against the host). */
CS_KERNEL layout_probe(CS_GLOBAL uint32_t *out) {
    if (cs_global_id() != 0u) return;
    out[0] = (uint32_t)sizeof(BvhNode);
    out[1] = (uint32_t)sizeof(Prim);
    out[2] = (uint32_t)sizeof(PrimNormals);
    out[3] = (uint32_t)sizeof(Shape);
    out[4] = (uint32_t)sizeof(Material);
    out[5] = (uint32_t)sizeof(Light);
    out[6] = (uint32_t)sizeof(SceneInfo);
    out[7] = (uint32_t)sizeof(Hit);
    out[8] = (uint32_t)sizeof(RayRecord);
    out[9] = (uint32_t)sizeof(Photon);
    out[10] = (uint32_t)sizeof(PhotonEmitter);
    out[11] = (uint32_t)sizeof(PhotonTraceParams);
    out[12] = (uint32_t)sizeof(PhotonMapInfo);
}

/* Sampling probes for the chi-square tests, run on the device: n samples of one routine.
   which 0: cosine hemisphere about +z, out = (direction, pdf);
   which 1: area-light sampling from point p as the integrators do it (light chosen by power,
            point uniform by area), out = (direction, solid-angle pdf with the choice), w = 0
            when the sample is invalid;
   which 2: the path tracer's lobe choice for material `material` seen from direction p (unit,
            above the +z surface), out = (lobe index: -1 diffuse, 0 or 1 specular, its probability). */
CS_KERNEL sampling_probe(SCENE_PARAMS, CS_GLOBAL float4 *out, uint32_t n, uint32_t which, float px, float py, float pz,
                         uint32_t material) {
    uint32_t id = cs_global_id();
    if (id >= n) return;
    SceneRefs sr = SCENE_REFS;
    SceneInfo sc = *info;
    RngStream rs = rng_stream(77u, id, which);
    float3 p = MAKE_FLOAT3(px, py, pz);
    float4 r = MAKE_FLOAT4(0.0f, 0.0f, 0.0f, 0.0f);
    if (which == 0u) {
        float3 d = sample_cosine_hemisphere(rng_uniform(rs, 0), rng_uniform(rs, 1));
        r = f4(d, cosine_hemisphere_pdf(d.z));
    } else if (which == 1u) {
#if CS_FEATURE_AREA_LIGHT
        int li = sample_cdf(sr.light_cdf, sc.num_area_lights, rng_uniform(rs, 0));
        float prob = light_pick_prob(sr.light_cdf, li);
        LightSample ls = sample_light(sr.lights, sr.prims, sr.shapes, li, p, rng_uniform(rs, 1), rng_uniform(rs, 2));
        r = f4(ls.wi, ls.valid ? prob * ls.pdf : 0.0f);
#endif
    } else {
        Surface s;
        s.p = f3s(0.0f); s.err = f3s(0.0f);
        s.ng = MAKE_FLOAT3(0.0f, 0.0f, 1.0f); s.ns = s.ng;
        s.shape = 0; s.prim_id = 0;
        Scattering scat = material_scatter(sr.materials[material], s, p, 1);
        float prob;
        int lobe = choose_lobe(scat, rng_uniform(rs, 0), &prob);
        r = MAKE_FLOAT4((float)lobe, prob, 0.0f, 0.0f);
    }
    out[id] = r;
}
