/* ppm_types.h - progressive photon mapping's host-shared records. */
#ifndef CS_PPM_TYPES_H
#define CS_PPM_TYPES_H

/* A hit point's statistics (48 bytes): squared radius R^2, photon count N, and tau, the flux
   it has gathered (times the BRDF, relative to an emitted photon's flux), rescaled with R^2. */
#if CS_HAS_FP64 /* doubles: the ppm stages are compiled only where the device has them */
typedef struct {
    double r2, n;
    double tau_r, tau_g, tau_b;
    double pad;
} PpmStat;
#endif

#endif
