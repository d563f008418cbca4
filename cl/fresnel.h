/* fresnel.h - the Fresnel reflectances of a smooth dielectric and of a conductor, and the
   mirror and refracted directions about a normal: what every BSDF of materials.h and
   principled.h builds on. Directions point away from the surface. */
#ifndef CS_FRESNEL_H
#define CS_FRESNEL_H

#include "math.h"

/* Unpolarised Fresnel reflectance at a smooth interface. cos_i > 0 on the incident side; eta is
   n_transmitted / n_incident. Returns 1 on total internal reflection; *cos_t gets cos theta_t. */
CS_INLINE float fresnel_dielectric(float cos_i, float eta, float *cos_t) {
    float sin2_t = (1.0f - cos_i * cos_i) / (eta * eta);
    if (sin2_t >= 1.0f) { *cos_t = 0.0f; return 1.0f; }
    float ct = sqrt(1.0f - sin2_t);
    *cos_t = ct;
    float rs = (cos_i - eta * ct) / (cos_i + eta * ct);
    float rp = (eta * cos_i - ct) / (eta * cos_i + ct);
    return 0.5f * (rs * rs + rp * rp);
}
/* Unpolarised Fresnel reflectance of a conductor of complex index of refraction eta + i k, light
   arriving at cos_i (> 0) from a medium of index 1: per channel, the textbook closed form (the
   squared moduli of the s and p amplitude ratios, with a + i b the square root of
   (eta + i k)^2 - sin^2). */
CS_INLINE float fresnel_conductor_1(float cos_i, float eta, float k) {
    float c2 = cos_i * cos_i, s2 = 1.0f - c2;
    float t = eta * eta - k * k - s2;
    float ab2 = sqrt(t * t + 4.0f * eta * eta * k * k); /* a^2 + b^2 */
    float a = sqrt(f_max(0.5f * (ab2 + t), 0.0f));
    float num_s = ab2 + c2 - 2.0f * a * cos_i, den_s = ab2 + c2 + 2.0f * a * cos_i;
    float rs = den_s > 0.0f ? num_s / den_s : 1.0f;
    float num_p = ab2 * c2 + s2 * s2 - 2.0f * a * cos_i * s2, den_p = ab2 * c2 + s2 * s2 + 2.0f * a * cos_i * s2;
    float rp = den_p > 0.0f ? rs * num_p / den_p : rs;
    return 0.5f * (rs + rp);
}
CS_INLINE float3 reflect_dir(float3 wo, float3 n) { return n * (2.0f * dot(wo, n)) - wo; }
/* n on the side of wo; eta = n_t / n_i; cos_t from fresnel_dielectric. */
CS_INLINE float3 refract_dir(float3 wo, float3 n, float eta, float cos_t) {
    float cos_i = dot(wo, n);
    return normalize(-wo * (1.0f / eta) + n * (cos_i / eta - cos_t));
}

#endif
