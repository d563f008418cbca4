/* filter.h - the density estimate's kernels over the disk of radius r (r2 = r^2): none (w = 1),
   cone (w = 1 - d / (k_cone r), normalised by 1 - 2 / (3 k_cone)) and Gaussian (Jensen's
   w = alpha (1 - (1 - e^(-beta d^2 / 2r^2)) / (1 - e^-beta)), alpha 0.918, beta 1.953). The
   Gaussian's weights average 0.531 over the disk, not 1, so it is normalised by that mean like
   the cone is (as printed, it would make the estimate 47% dark). */
#ifndef CS_FILTER_H
#define CS_FILTER_H

#include "photon_types.h"
#include "../math.h"

#define GAUSS_ALPHA 0.918f
#define GAUSS_BETA 1.953f

CS_INLINE float gaussian_filter_mean(void) {
    float eb = exp(-GAUSS_BETA), eb2 = exp(-0.5f * GAUSS_BETA);
    return GAUSS_ALPHA * (1.0f - (1.0f - (2.0f / GAUSS_BETA) * (1.0f - eb2)) / (1.0f - eb));
}

CS_INLINE float photon_filter_weight(PhotonMapInfo g, float d2, float r2) {
    if (g.filter == FILTER_CONE) return f_max(0.0f, 1.0f - sqrt(d2 / r2) / g.cone_k);
    if (g.filter == FILTER_GAUSSIAN)
        return GAUSS_ALPHA * (1.0f - (1.0f - exp(-GAUSS_BETA * d2 / (2.0f * r2))) / (1.0f - exp(-GAUSS_BETA)));
    return 1.0f;
}
CS_INLINE float photon_filter_norm(PhotonMapInfo g) {
    if (g.filter == FILTER_CONE) return 1.0f - 2.0f / (3.0f * g.cone_k);
    if (g.filter == FILTER_GAUSSIAN) return gaussian_filter_mean();
    return 1.0f;
}

#endif
