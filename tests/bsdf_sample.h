// bsdf_sample.h - one sample of what the path tracer draws at a surface, for the BSDF chi-square
// tests (binned_sampler_test, test_support.h): the lobes of material_scatter_sampled, one of them
// or the diffuse part chosen as choose_lobe chooses, the diffuse part by a cosine sample weighed
// by its coat; the red channel's weight.
#pragma once
#include "common/prelude_cpp.h"
#include "cl/features.h"
#include "cl/math.h"
#include "cl/types.h"
#include "cl/rng.h"
#include "cl/sampling.h"
#include "cl/ray.h"
#include "cl/intersect.h"
#include "cl/surface.h"
#include "cl/microfacet.h"
#include "cl/materials.h"
#include "test_support.h"

inline SampledDirection path_bsdf_sample(const Material& m, const Surface& s, float3 view, SceneRefs sr, uint32_t seed, int i) {
    RngStream r = rng_stream(seed, (uint32_t)i, 0);
    Scattering sc = material_scatter_sampled(m, s, view, 1, rng_uniform(r, 0), rng_uniform(r, 1));
    float prob;
    int lobe = choose_lobe(sc, rng_uniform(r, 2), &prob);
    SampledDirection out;
    if (lobe == -2) return out;
    out.valid = true;
    if (lobe == -1) {
        out.dir = to_world_frame(sample_cosine_hemisphere(rng_uniform(r, 3), rng_uniform(r, 4)), sc.n);
        out.weight = sc.diffuse.x * coat_transmittance(sr, sc.coat, sc.n, out.dir) / prob;
    } else {
        out.dir = sc.lobe[lobe].dir;
        out.weight = sc.lobe[lobe].weight.x / prob;
        out.lobe = true;
    }
    return out;
}
