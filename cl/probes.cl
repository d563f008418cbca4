/* probes.cl - the tests' program: device probes of helpers that the renders use (atomics, a
   work-group's slots, the host-shared structs' layout, the samplers for the chi-square tests). */
#include "bvh.h"
#include "lights.h"
#include "materials.h"
#include "rng.h"
#include "sampling.h"
#include "scene_refs.h"
#include "stage.h"
#include "types.h"
#include "photon/photon_types.h"
#include "photon/photon.h"
#include "util/atomics.h"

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
    out[13] = (uint32_t)sizeof(PrimUVs);
    out[14] = (uint32_t)sizeof(Texture);
    /* the first field after Material's leading float4s, where a layout could differ (no offsetof
       in OpenCL C: the distance between two addresses of one struct) */
    Material m;
    out[15] = (uint32_t)((char *)&m.reflectance_texture - (char *)&m);
}

/* Sampling probes for the chi-square tests, run on the device: n samples of one routine.
   which 0: cosine hemisphere about +z, out = (direction, pdf);
   which 1: area-light sampling from point p as the integrators do it (light chosen by power,
            point uniform by area), out = (direction, solid-angle pdf with the choice), w = 0
            when the sample is invalid;
   which 2: the path tracer's lobe choice for material `material` seen from direction p (unit,
            above the +z surface), out = (lobe index: -1 diffuse, 0 or 1 specular, its probability);
   which 3: an area-light sample from p as in 1, and the ray from p along it traced to the light:
            out = (the sample point's pdf per unit area with the light's choice, the one
            area_light_position_pdf finds at the hit (the path tracer's MIS weight's), the
            luminance of the radiance the sample carries (value x pdf), of the radiance the hit
            sees), all 0 when the sample is invalid or the ray hits another primitive. */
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
        LightSample ls = sample_light(sr, li, p, rng_uniform(rs, 1), rng_uniform(rs, 2));
        r = f4(ls.wi, ls.valid ? prob * ls.pdf : 0.0f);
#endif
    } else if (which == 3u) {
#if CS_FEATURE_AREA_LIGHT
        int li = sample_cdf(sr.light_cdf, sc.num_area_lights, rng_uniform(rs, 0));
        float prob = light_pick_prob(sr.light_cdf, li);
        LightSample ls = sample_light(sr, li, p, rng_uniform(rs, 1), rng_uniform(rs, 2));
        Hit h;
        if (ls.valid && scene_closest_hit(sr, make_ray(p, ls.wi, 0.0f, CS_INF), &h, 0u) && h.prim == sr.lights[li].prim) {
            Surface s = scene_hit_surface(sr, make_ray(p, ls.wi, 0.0f, CS_INF), h);
            float3 seen = surface_emission(sr, sr.shapes[s.shape], s);
            Light l = sr.lights[li];
            float hit_pdf_area = area_light_position_pdf(sr, l, sr.prims[h.prim], s.p, h.u, h.v);
            r = MAKE_FLOAT4(prob * ls.pdf_area, prob * hit_pdf_area, texture_luminance(ls.value * ls.pdf), texture_luminance(seen));
        }
#endif
    } else {
        Surface s;
        s.p = f3s(0.0f); s.err = f3s(0.0f);
        s.ng = MAKE_FLOAT3(0.0f, 0.0f, 1.0f); s.ns = s.ng;
        s.shape = 0; s.prim_id = 0; s.u = 0.0f; s.v = 0.0f;
        surface_unmapped(&s);
        Scattering scat = material_scatter(sr.materials[material], s, p, 1);
        float prob;
        int lobe = choose_lobe(scat, rng_uniform(rs, 0), &prob);
        r = MAKE_FLOAT4((float)lobe, prob, 0.0f, 0.0f);
    }
    out[id] = r;
}
