/* progressive.h - progressive photon mapping's entry points, ppm and sppm (Hachisuka, Ogaki and
   Jensen 2008; cl/progressive/ holds their deposit and fold). The eye pass (eye_hit_points)
   stores each pixel's hit points once (those of eye_samples samples, one after another); then,
   pass after pass:
     ppm_photons  photon paths, each photon deposited at the hit points around it (ppm_deposit.h)
     ppm_update   per hit point, with M the photons it received in the pass and Phi_M their
                  summed f_r * flux: N' = N + alpha M, R'^2 = R^2 (N + alpha M) / (N + M),
                  tau' = (tau + Phi_M) R'^2 / R^2, in double
     ppm_resolve  per pixel, what the eye pass saw (emission) plus, over its hit points,
                  W tau / (pi R^2 passes): each pass's photons carry the lights' power / its paths
   sppm (Hachisuka and Jensen 2009) runs the eye pass every pass (new pixel positions: anti-
   aliasing) with one statistic per pixel, its hit points' W applied at deposit time.
   The statistics need doubles (N passes 1e8; tau sums as many photons): the stages are compiled
   where the device has them (CS_HAS_FP64), and the host refuses ppm otherwise. */
#ifndef CS_PROGRESSIVE_H
#define CS_PROGRESSIVE_H

#include "../film.h"
#include "../math.h"
#include "../photon/hit_point.h"
#include "../photon/knn.h"
#include "../photon/photon.h"
#include "../photon/trace_path.h"
#include "../progressive/ppm_deposit.h"
#include "../progressive/ppm_fold.h"
#include "../progressive/ppm_types.h"
#include "../scene_refs.h"
#include "../types.h"

#if CS_HAS_FP64

/* The radius a hit point starts with: initial_radius, or by default `footprint` pixels' width at
   its distance from the camera (a specular chain's length is not known here: the straight
   distance stands in for it). */
CS_INLINE float ppm_initial_radius(SceneInfo sc, float3 p, float initial_radius, float footprint) {
    if (initial_radius > 0.0f) return initial_radius;
    float3 v = p - f3(sc.cam_origin);
    float pixel = 2.0f * sc.cam_params.y / (float)sc.height; /* the pinhole's pixel, per unit distance */
    return footprint * pixel * sqrt(dot(v, v));
}

/* Hit point idx into slot `slot` of the grid's unsorted arrays: its position; its index, and its
   packed normal with its squared radius r2 (the record of ppm_deposit.h). */
CS_INLINE void ppm_grid_add(CS_GLOBAL float4 *grid_points, CS_GLOBAL uint2 *grid_payload, uint32_t slot,
                            HitPoint h, uint32_t idx, float r2) {
    grid_points[slot] = f4(hit_point_position(h), 0.0f);
    uint2 pl;
    pl.x = idx;
    pl.y = pack_direction(hit_point_normal(h)) | (ppm_record_radius_bits(r2) << 16);
    grid_payload[slot] = pl;
}

/* A hit point's statistics at the start: radius r, nothing gathered. */
CS_INLINE PpmStat ppm_start(float r) {
    PpmStat st;
    st.r2 = (double)r * (double)r; st.n = 0.0; st.tau_r = 0.0; st.tau_g = 0.0; st.tau_b = 0.0; st.pad = 0.0;
    return st;
}

/* Per pixel: its hit points start their statistics, and go to the grid's unsorted arrays
   (position; index and packed normal). Items: pixels. */
CS_KERNEL ppm_init(CS_GLOBAL const SceneInfo *info, CS_GLOBAL const HitPoint *points, CS_GLOBAL const uint32_t *point_count,
                   uint32_t slots, float initial_radius, float footprint, CS_GLOBAL PpmStat *stats, CS_GLOBAL float *radius2,
                   CS_GLOBAL uint64_t *acc, CS_GLOBAL uint32_t *bound, CS_GLOBAL float4 *grid_points,
                   CS_GLOBAL uint2 *grid_payload, CS_GLOBAL uint32_t *grid_counters, STAGE_RANGE) {
    CS_SHARED uint32_t reserve[2];
    STAGE_ITEM_ALL(id, active);
    uint32_t n = active ? point_count[id] : 0u;
    uint32_t slot = wg_reserve_u32(grid_counters, n, reserve);
    if (!active) return;
    SceneInfo sc = *info;
    uint32_t stride = (uint32_t)sc.width * (uint32_t)sc.height;
    for (uint32_t s = 0; s < slots; ++s) {
        uint32_t idx = s * stride + id;
        for (int c = 0; c < 4; ++c) acc[4u * idx + (uint32_t)c] = (uint64_t)0;
        if (s >= n) {
            stats[idx] = ppm_start(0.0f);
            radius2[idx] = 0.0f;
            continue;
        }
        HitPoint h = points[idx];
        float r = ppm_initial_radius(sc, hit_point_position(h), initial_radius, footprint);
        stats[idx] = ppm_start(r);
        radius2[idx] = r * r;
        atomic_max_positive_f32(bound, r * r);
        ppm_grid_add(grid_points, grid_payload, slot + s, h, idx, r * r);
    }
}

/* Photon paths [item_offset, item_offset + item_count) of one pass, deposited at the hit
   points, through the work-group's slots where `aggregate` (ppm_deposit.h). totals[0] gets the
   rays traced, totals[1] the paths emitted again (TRACE_RESHOOT): 64-bit, a render may pass 4e9.
   The pass index is an argument, not a field uploaded with the parameters: an upload waits for
   the queue, and a pass must not wait for the host. */
CS_KERNEL ppm_photons(SCENE_PARAMS, CS_GLOBAL const PhotonEmitter *emitters, CS_GLOBAL const PhotonTraceParams *params,
                      PHOTON_MAP_PARAMS(h), CS_GLOBAL const HitPoint *points, CS_GLOBAL const float *radius2, CS_GLOBAL uint64_t *acc,
                      CS_GLOBAL uint64_t *totals, CS_GLOBAL const uint32_t *bound, uint32_t lookup, uint32_t per_pixel,
                      uint32_t pixels, uint32_t aggregate, uint32_t pass, STAGE_RANGE) {
    CS_SHARED uint32_t wg_key[PPM_WG_SLOTS];
    CS_SHARED uint64_t wg_acc[4u * PPM_WG_SLOTS];
    STAGE_ITEM_ALL(path, active);
    uint32_t lid = cs_local_id(), lsize = cs_local_size();
    if (aggregate) {
        for (uint32_t s = lid; s < PPM_WG_SLOTS; s += lsize) {
            wg_key[s] = PPM_WG_FREE;
            wg_acc[4u * s] = (uint64_t)0; wg_acc[4u * s + 1u] = (uint64_t)0;
            wg_acc[4u * s + 2u] = (uint64_t)0; wg_acc[4u * s + 3u] = (uint64_t)0;
        }
        cs_barrier();
    }
    PhotonTraceParams tp = *params;
    tp.pass = pass;
    if (active && path < tp.num_paths) {
        PpmRefs refs;
        refs.hits = PHOTON_MAP_REFS(h); /* the grid over the hit points: photon_flux holds their indices */
        refs.points = points;
        refs.radius2 = radius2;
        refs.acc = acc;
        refs.max_r2 = cs_as_float(bound[0]);
        refs.wg_key = wg_key;
        refs.wg_acc = wg_acc;
        refs.lookup = lookup;
        refs.aggregate = aggregate;
        refs.per_pixel = per_pixel;
        refs.pixels = pixels;
        SceneRefs sr = SCENE_REFS;
        /* the path, and with TRACE_RESHOOT the path again while it stores nothing, up to
           PHOTON_MAX_RESHOOTS times (every emission counted: the estimate divides by them) */
        uint32_t rays = 0u, reshot = 0u;
        for (uint32_t attempt = 0u;; ++attempt) {
            PhotonWalk w;
            PhotonVertex v;
            if (photon_walk_start(sr, tp, emitters, path, photon_path_stream(tp, path, attempt), &w, &v) == PHOTON_WALK_LIGHT_VERTEX)
                ppm_deposit(refs, v.p, v.wo, v.flux, 1);
            while (w.alive)
                if (photon_walk_step(sr, tp, &w, &v)) ppm_deposit(refs, v.p, v.wo, v.flux * v.coat, 0);
            rays += w.rays;
            if (w.stored_any || !(tp.flags & TRACE_RESHOOT) || attempt >= (uint32_t)PHOTON_MAX_RESHOOTS) break;
            ++reshot;
        }
        cs_atomic_add_u64(totals, (uint64_t)rays);
        if (reshot) cs_atomic_add_u64(totals + 1, (uint64_t)reshot); /* rarely: no contention on the common path */
    }
    if (aggregate) {
        cs_barrier();
        for (uint32_t s = lid; s < PPM_WG_SLOTS; s += lsize) {
            uint32_t stat = wg_key[s];
            if (stat == PPM_WG_FREE) continue;
            CS_GLOBAL uint64_t *a = acc + 4u * stat;
            cs_atomic_add_u64(a, wg_acc[4u * s]);
            cs_atomic_add_u64(a + 1, wg_acc[4u * s + 1u]);
            cs_atomic_add_u64(a + 2, wg_acc[4u * s + 2u]);
            cs_atomic_add_u64(a + 3, wg_acc[4u * s + 3u]);
        }
    }
}

/* One statistic after a pass: the pass's sums folded in (then cleared for the next pass); the
   new squared radius, or a negative value when nothing arrived. */
CS_INLINE float ppm_update_one(CS_GLOBAL PpmStat *stats, CS_GLOBAL uint64_t *acc, CS_GLOBAL float *radius2, uint32_t idx,
                               float alpha, float min_r2) {
    CS_GLOBAL uint64_t *a = acc + 4u * idx;
    uint64_t m = a[0];
    if (m == (uint64_t)0) return -1.0f;
    const double inv = 1.0 / 4294967296.0; /* FIXED_SCALE */
    PpmStat st = ppm_fold(stats[idx], (double)m, (double)a[1] * inv, (double)a[2] * inv, (double)a[3] * inv, (double)alpha);
    /* a radius floor relative to the scene: the float radius must stay a usable search bound */
    if (st.r2 < (double)min_r2) st.r2 = (double)min_r2;
    stats[idx] = st;
    radius2[idx] = (float)st.r2;
    a[0] = (uint64_t)0; a[1] = (uint64_t)0; a[2] = (uint64_t)0; a[3] = (uint64_t)0;
    return (float)st.r2;
}

/* sppm: items are the statistics (pixels); their hit points' records are new every pass. bound
   (cleared before) gets the largest squared radius after the update, for the next pass's
   lookups. The emission the pass's eye pass saw joins the pixel's sum here, at the pass's end,
   so that a pass cut short by a stop leaves the image as the whole passes made it. */
CS_KERNEL ppm_update(CS_GLOBAL PpmStat *stats, CS_GLOBAL uint64_t *acc, CS_GLOBAL float *radius2, CS_GLOBAL uint32_t *bound,
                     CS_GLOBAL const float4 *eye, CS_GLOBAL float4 *eye_sum, float alpha, float min_r2, STAGE_RANGE) {
    STAGE_ITEM(idx);
    ppm_update_one(stats, acc, radius2, idx, alpha, min_r2);
    atomic_max_positive_f32(bound, radius2[idx]);
    float4 e = eye[idx], es = eye_sum[idx];
    eye_sum[idx] = MAKE_FLOAT4(es.x + e.x, es.y + e.y, es.z + e.z, es.w + e.w);
}

/* ppm: items are the hit points' records (built once), each its own statistic; the record's
   radius follows the statistic's. */
CS_KERNEL ppm_update_records(CS_GLOBAL uint4 *h_pos, CS_GLOBAL const uint32_t *h_index, CS_GLOBAL const uint32_t *h_counters,
                             uint32_t capacity, CS_GLOBAL PpmStat *stats, CS_GLOBAL uint64_t *acc, CS_GLOBAL float *radius2,
                             CS_GLOBAL uint32_t *bound, float alpha, float min_r2, STAGE_RANGE) {
    STAGE_ITEM(j);
    if (j >= point_count(h_counters, capacity)) return;
    uint32_t idx = h_index[j];
    float r2 = ppm_update_one(stats, acc, radius2, idx, alpha, min_r2);
    atomic_max_positive_f32(bound, r2 < 0.0f ? radius2[idx] : r2);
    if (r2 < 0.0f) return;
    uint4 rec = h_pos[j];
    rec.w = (rec.w & 0xffffu) | (ppm_record_radius_bits(r2) << 16);
    h_pos[j] = rec;
}

/* ppm resumed from a checkpoint (Integrator::restore_state): the records, rebuilt with their first
   radii, take their statistics' radii again (a record's radius bits always follow radius2). */
CS_KERNEL ppm_sync_records(CS_GLOBAL uint4 *h_pos, CS_GLOBAL const uint32_t *h_index, CS_GLOBAL const uint32_t *h_counters,
                           uint32_t capacity, CS_GLOBAL const float *radius2, STAGE_RANGE) {
    STAGE_ITEM(j);
    if (j >= point_count(h_counters, capacity)) return;
    uint4 rec = h_pos[j];
    rec.w = (rec.w & 0xffffu) | (ppm_record_radius_bits(radius2[h_index[j]]) << 16);
    h_pos[j] = rec;
}

/* Items: pixels. out[id] = (eye[id] + sum over the pixel's hit points of W tau / (pi R^2 passes))
   / the eye samples kept, passes the paths emitted over those of a pass (reshot ones included),
   flux_scale: an emitted photon's flux (the sums are relative to it); eye[id] and the hit points
   are those of all the pixel's eye_samples samples, eye[id].w the number discarded (a NaN: no
   radiance, no hit points), which the mean leaves out as the film's does. */
CS_KERNEL ppm_resolve(CS_GLOBAL const SceneInfo *info, CS_GLOBAL const HitPoint *points, CS_GLOBAL const uint32_t *point_count,
                      CS_GLOBAL const PpmStat *stats, CS_GLOBAL const float4 *eye, CS_GLOBAL float4 *out, float passes,
                      float flux_scale, float eye_samples, STAGE_RANGE) {
    STAGE_ITEM(id);
    SceneInfo sc = *info;
    uint32_t stride = (uint32_t)sc.width * (uint32_t)sc.height;
    uint32_t n = point_count[id];
    float4 e = eye[id];
    double r = 0.0, g = 0.0, b = 0.0;
    for (uint32_t s = 0; s < n && passes > 0.0f; ++s) {
        uint32_t idx = s * stride + id;
        PpmStat st = stats[idx];
        if (!(st.r2 > 0.0)) continue;
        float3 w = hit_point_weight(points[idx]);
        double k = (double)flux_scale / (3.14159265358979323846 * st.r2 * (double)passes);
        r += (double)w.x * st.tau_r * k;
        g += (double)w.y * st.tau_g * k;
        b += (double)w.z * st.tau_b * k;
    }
    float kept = eye_samples - e.w;
    float3 L = kept > 0.0f ? (f3(e) + MAKE_FLOAT3((float)r, (float)g, (float)b)) / kept : f3s(0.0f);
    out[id] = pixel_value(L, e.w);
}

/* structure=brute_hitpoints (the thesis's second brute force): the pass's photons were stored
   (a photon map's unsorted arrays: position, flux in rgb9e5, direction); each pixel's hit points
   then run over all of them. One item a pixel writes its statistics' sums: no atomics. */
CS_KERNEL ppm_gather_photons(CS_GLOBAL const SceneInfo *info, CS_GLOBAL const float4 *photon_points,
                             CS_GLOBAL const uint2 *photon_payload, CS_GLOBAL const uint32_t *photon_counters, uint32_t capacity,
                             CS_GLOBAL const HitPoint *points, CS_GLOBAL const uint32_t *hit_count,
                             CS_GLOBAL const float *radius2, CS_GLOBAL uint64_t *acc, uint32_t per_pixel, STAGE_RANGE) {
    STAGE_ITEM(id);
    SceneInfo sc = *info;
    uint32_t stride = (uint32_t)sc.width * (uint32_t)sc.height;
    uint32_t n = hit_count[id], photons = point_count(photon_counters, capacity);
    uint64_t m = 0, fr = 0, fg = 0, fb = 0;
    for (uint32_t s = 0; s < n; ++s) {
        uint32_t idx = s * stride + id;
        uint32_t stat = per_pixel ? id : idx;
        HitPoint h = points[idx];
        float3 x = hit_point_position(h), nrm = hit_point_normal(h);
        float r2 = radius2[stat];
        float3 w = per_pixel ? hit_point_weight(h) * hit_point_albedo(h) * CS_INV_PI : hit_point_albedo(h) * CS_INV_PI;
        for (uint32_t j = 0; j < photons; ++j) {
            float3 d = f3(photon_points[j]) - x;
            if (dot(d, d) >= r2) continue;
            uint2 pl = photon_payload[j];
            if (dot(unpack_direction_unnormalised(pl.y & 0xffffu), nrm) <= 0.0f) continue;
            float3 f = unpack_rgb9e5(pl.x) * w;
            ++m;
            fr += to_fixed(f.x, FIXED_SCALE);
            fg += to_fixed(f.y, FIXED_SCALE);
            fb += to_fixed(f.z, FIXED_SCALE);
        }
        if (!per_pixel) {
            CS_GLOBAL uint64_t *a = acc + 4u * idx;
            a[0] = m; a[1] = fr; a[2] = fg; a[3] = fb;
            m = 0; fr = 0; fg = 0; fb = 0;
        }
    }
    if (per_pixel) {
        CS_GLOBAL uint64_t *a = acc + 4u * id;
        a[0] = m; a[1] = fr; a[2] = fg; a[3] = fb;
    }
}

/* sppm, every pass after its eye pass (Hachisuka and Jensen 2009): a statistic per pixel. A
   pixel seen for the first time gets its radius from its first hit point (at most max_r: the
   grid's cells); the pass's hit points go to the grid's unsorted arrays. (The pixel's emission is
   summed over the passes by ppm_update.) Items: pixels. */
CS_KERNEL sppm_pass_init(CS_GLOBAL const SceneInfo *info, CS_GLOBAL const HitPoint *points, CS_GLOBAL const uint32_t *point_count,
                         float initial_radius, float footprint, float max_r, CS_GLOBAL PpmStat *stats, CS_GLOBAL float *radius2,
                         CS_GLOBAL uint32_t *bound, CS_GLOBAL float4 *grid_points, CS_GLOBAL uint2 *grid_payload,
                         CS_GLOBAL uint32_t *grid_counters, STAGE_RANGE) {
    CS_SHARED uint32_t reserve[2];
    STAGE_ITEM_ALL(id, active);
    uint32_t n = active ? point_count[id] : 0u;
    uint32_t slot = wg_reserve_u32(grid_counters, n, reserve);
    if (!active) return;
    SceneInfo sc = *info;
    uint32_t stride = (uint32_t)sc.width * (uint32_t)sc.height;
    for (uint32_t s = 0; s < n; ++s) {
        uint32_t idx = s * stride + id;
        HitPoint h = points[idx];
        if (s == 0u && !(stats[id].r2 > 0.0)) {
            float r = ppm_initial_radius(sc, hit_point_position(h), initial_radius, footprint);
            if (max_r > 0.0f) r = f_min(r, max_r);
            stats[id] = ppm_start(r);
            radius2[id] = r * r;
            atomic_max_positive_f32(bound, r * r);
        }
        ppm_grid_add(grid_points, grid_payload, slot + s, h, idx, radius2[id]);
    }
}

/* sppm's image. Items: pixels. out[id] = the mean emission seen over the eye passes + tau / (pi R^2
   photon_passes), photon_passes the paths emitted over those of a pass (reshot ones included). */
CS_KERNEL sppm_resolve(CS_GLOBAL const PpmStat *stats, CS_GLOBAL const float4 *eye_sum, CS_GLOBAL float4 *out, float photon_passes,
                       float flux_scale, float passes, STAGE_RANGE) {
    STAGE_ITEM(id);
    PpmStat st = stats[id];
    float4 e = eye_sum[id];
    float inv = passes > 0.0f ? 1.0f / passes : 0.0f;
    double k = st.r2 > 0.0 && photon_passes > 0.0f ? (double)flux_scale / (3.14159265358979323846 * st.r2 * (double)photon_passes) : 0.0;
    float3 L = f3(e) * inv + MAKE_FLOAT3((float)(st.tau_r * k), (float)(st.tau_g * k), (float)(st.tau_b * k));
    out[id] = pixel_value(L, e.w);
}

#endif

#endif
