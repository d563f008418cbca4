// rough_coat_tables.h - what Mitsuba 3's roughplastic precomputes about its rough dielectric coat:
// the share of light that enters through it from each direction (its transmittance against
// cos theta, COAT_TABLE_SIZE entries, read by cl/materials.h) and the share of the base's diffuse
// light the coat's inside reflects back down (its internal reflectance).
#pragma once
#include <vector>

namespace caustic {

struct RoughCoat {
    std::vector<float> transmittance;  // at mu = i / (COAT_TABLE_SIZE - 1), i = 0 .. COAT_TABLE_SIZE - 1
    float internal_reflectance = 0.0f;
};

// The coat of relative index eta (int_ior / ext_ior) and isotropic roughness alpha, distribution
// MICROFACET_GGX or MICROFACET_BECKMANN (cl/types.h). As Mitsuba computes it: Gauss-Legendre
// quadrature (32 x 32 nodes, 128 x 128 where the light leaves a denser medium) over the
// visible-normal samples of each direction, the transmittance being the integral of
// G1(out) (1 - F) over the refracted samples, the internal reflectance twice the mean over the
// table's directions of G1(out) F cos theta over the reflected ones seen from inside.
RoughCoat build_rough_coat(int distribution, float alpha, float eta);

// The n Gauss-Legendre nodes and weights on [-1, 1] (double precision).
void gauss_legendre(int n, std::vector<double>& nodes, std::vector<double>& weights);

}  // namespace caustic
