/* bench_rays.cl - the program of `caustic bench rays` (and the geometry tests): trace-only stages
   with no shading, camera rays in tinybvh's order and a diffuse bounce from their hits. */
#include "bvh.h"
#include "textures.h"
#include "camera.h"
#include "ray.h"
#include "rng.h"
#include "sampling.h"
#include "scene_refs.h"
#include "surface.h"
#include "types.h"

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

CS_KERNEL trace_rays(CS_GLOBAL const BvhNode *nodes, CS_GLOBAL const Prim *prims, CS_GLOBAL const Instance *instances,
                     CS_GLOBAL const RayRecord *rays, CS_GLOBAL Hit *hits, uint32_t count) {
    uint32_t id = cs_global_id();
    if (id >= count) return;
    RayRecord rr = rays[id];
    Ray r = make_ray(f3(rr.o), f3(rr.d), rr.o.w, rr.d.w);
    Hit h;
    h.t = CS_INF; h.u = 0.0f; h.v = 0.0f; h.prim = -1; h.inst = -1;
    bvh_closest_hit(nodes, prims, instances, r, &h, 0);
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
    Surface s = scene_hit_surface(SCENE_REFS, r, h);
    float3 n = dot(s.ng, r.d) < 0.0f ? s.ng : -s.ng;
    if (flags & 1u) n = -n;
    RngStream rs = rng_stream(seed, id, 0x5eedu);
    float3 lv = sample_cosine_hemisphere(rng_bounce(rs, 0, DIM_BSDF_U), rng_bounce(rs, 0, DIM_BSDF_V));
    Ray b = spawn_ray(s, to_world_frame(lv, n));
    rays[id].o = f4(b.o, b.tmin);
    rays[id].d = f4(b.d, b.tmax);
}
