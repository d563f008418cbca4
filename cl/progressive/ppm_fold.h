/* ppm_fold.h - the progressive radius reduction of one hit point (Hachisuka et al. 2008), the
   arithmetic alone (the host's tests run it too). */
#ifndef CS_PPM_FOLD_H
#define CS_PPM_FOLD_H

#include "ppm_types.h"

#if CS_HAS_FP64  /* a device without doubles runs no progressive photon mapping */

/* The recurrence of one hit point after a pass (tests/test_ppm.cpp checks it against the thesis's
   recurrence in long double over a million passes). */
CS_INLINE PpmStat ppm_fold(PpmStat st, double m, double phi_r, double phi_g, double phi_b, double alpha) {
    if (!(m > 0.0)) return st;
    double ratio = (st.n + alpha * m) / (st.n + m);
    st.n = st.n + alpha * m;
    st.tau_r = (st.tau_r + phi_r) * ratio;
    st.tau_g = (st.tau_g + phi_g) * ratio;
    st.tau_b = (st.tau_b + phi_b) * ratio;
    st.r2 = st.r2 * ratio;
    return st;
}

#endif

#endif
