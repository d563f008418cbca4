// rough_coat_tables.cpp - roughplastic's coat tables, by quadrature over the visible normals
// (cl/microfacet.h's sampler and Smith terms, the same the kernels use).
#include "rough_coat_tables.h"

#include <algorithm>
#include <cmath>
#include <thread>

#include "common/prelude_cpp.h"
#include "common/run_parts.h"
#include "cl/features.h"
#include "cl/math.h"
#include "cl/types.h"
#include "cl/microfacet.h"
#include "cl/materials.h"

namespace caustic {

void gauss_legendre(int n, std::vector<double>& nodes, std::vector<double>& weights) {
    nodes.assign(n, 0.0);
    weights.assign(n, 0.0);
    for (int i = 0; i < n; ++i) {
        // Newton's method on P_n from the Chebyshev-like first guess; the recurrence gives P_n and P_n'
        double x = std::cos(M_PI * (i + 0.75) / (n + 0.5)), dp = 1.0;
        for (int it = 0; it < 100; ++it) {
            double p0 = 1.0, p1 = x;
            for (int k = 2; k <= n; ++k) {
                double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            dp = n * (x * p1 - p0) / (x * x - 1.0);
            double dx = p1 / dp;
            x -= dx;
            if (std::fabs(dx) < 1e-15) break;
        }
        nodes[n - 1 - i] = x;  // ascending
        weights[n - 1 - i] = 2.0 / ((1.0 - x * x) * dp * dp);
    }
}

namespace {

// The integral over the visible normals m of direction wi of G1(wo, m) times the Fresnel term,
// wo the reflection (reflect) or the refraction of wi about m: the Fresnel reflectance F of
// relative index eta, or 1 - F; contributions on the wrong side of the surface left out.
struct Quadrature {
    std::vector<double> x, w;
};

double coat_integral(const Microfacet& mf, float3 wi, float eta, bool reflect, const Quadrature& q32, const Quadrature& q128) {
    const Quadrature& q = eta > 1.0f ? q32 : q128;
    const std::vector<double>&x = q.x, &w = q.w;
    const int res = (int)x.size();
    double sum = 0.0;
    for (int a = 0; a < res; ++a) {
        for (int b = 0; b < res; ++b) {
            float3 m = microfacet_sample_visible(wi, mf, (float)(x[b] * 0.5 + 0.5), (float)(x[a] * 0.5 + 0.5));
            float cos_i = dot(wi, m), cos_t = 0.0f;
            float F = fresnel_dielectric(f_min(f_max(cos_i, 0.0f), 1.0f), eta, &cos_t);
            double v;
            if (reflect) {
                float3 wo = reflect_dir(wi, m);
                v = wo.z > 0.0f && wi.z > 0.0f ? (double)microfacet_g1(wo, m, mf) * F : 0.0;
            } else {
                if (!(F < 1.0f)) continue;
                float3 wo = refract_dir(wi, m, eta, cos_t);
                v = wo.z * wi.z < 0.0f ? (double)microfacet_g1(wo, m, mf) * (1.0 - F) : 0.0;
            }
            sum += v * w[a] * w[b] * 0.25;
        }
    }
    return sum;
}

}  // namespace

RoughCoat build_rough_coat(int distribution, float alpha, float eta) {
    RoughCoat c;
    Microfacet mf = make_microfacet(distribution, alpha, alpha);
    Quadrature q32, q128;
    gauss_legendre(32, q32.x, q32.w);
    gauss_legendre(128, q128.x, q128.w);
    // the table's directions on threads (a few hundred thousand visible-normal samples each:
    // 0.35 s a coat on one core)
    c.transmittance.assign(COAT_TABLE_SIZE, 0.0f);
    std::vector<double> inner(COAT_TABLE_SIZE, 0.0);
    const int parts = (int)std::max(1u, std::min(8u, std::thread::hardware_concurrency()));
    run_parts(parts, [&](int part) {
        for (int i = part; i < COAT_TABLE_SIZE; i += parts) {
            float mu = std::max(1e-6f, (float)i / (float)(COAT_TABLE_SIZE - 1));
            float3 wi = MAKE_FLOAT3(std::sqrt(1.0f - mu * mu), 0.0f, mu);
            c.transmittance[i] = (float)coat_integral(mf, wi, eta, false, q32, q128);
            inner[i] = coat_integral(mf, wi, 1.0f / eta, true, q32, q128) * mu;
        }
    });
    double sum = 0.0;
    for (double v : inner) sum += v;
    c.internal_reflectance = (float)(2.0 * sum / COAT_TABLE_SIZE);
    return c;
}

}  // namespace caustic
