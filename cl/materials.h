/* materials.h - the BSDFs of the scene format: Lambertian diffuse, perfect mirror, smooth and
   thin dielectric with Fresnel, and the mixture material of the classic photon-mapping papers.
   A material splits into a diffuse part (shaded by direct light) and at most two specular lobes
   (followed as rays). Directions point away from the surface. */
#ifndef CS_MATERIALS_H
#define CS_MATERIALS_H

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
CS_INLINE float3 reflect_dir(float3 wo, float3 n) { return n * (2.0f * dot(wo, n)) - wo; }
/* n on the side of wo; eta = n_t / n_i; cos_t from fresnel_dielectric. */
CS_INLINE float3 refract_dir(float3 wo, float3 n, float eta, float cos_t) {
    float cos_i = dot(wo, n);
    return normalize(-wo * (1.0f / eta) + n * (cos_i / eta - cos_t));
}

typedef struct {
    float3 dir;
    float3 weight;   /* throughput factor of the lobe */
    int transmit;    /* crosses the surface */
    float eta2;      /* (eta_t / eta_i)^2 of a refraction in radiance mode, which weight divides
                        out (1 otherwise): Russian roulette multiplies it back, as Mitsuba does */
} SpecularLobe;

typedef struct {
    int count;
    SpecularLobe lobe[2];
    float3 diffuse;  /* Lambertian albedo seen from wo (0 when one-sided and seen from behind) */
    float3 n;        /* shading normal on the side of wo */
} Scattering;

/* radiance_mode: camera paths scale refracted radiance by (eta_i/eta_t)^2; photons do not. */
CS_INLINE Scattering material_scatter(Material m, Surface s, float3 wo, int radiance_mode) {
    Scattering sc;
    sc.count = 0;
    sc.diffuse = f3s(0.0f);
    float cos_g = dot(wo, s.ng);
    int front = cos_g > 0.0f;
    float3 n = front ? s.ns : -s.ns;
    /* a shading normal may disagree with the side the ray came from: fall back to ng */
    if (dot(wo, n) <= 0.0f) n = front ? s.ng : -s.ng;
    sc.n = n;
    int twosided = m.twosided;
    if (m.type == MAT_DIFFUSE) {
        if (front || twosided) sc.diffuse = f3(m.diffuse);
        return sc;
    }
#if CS_FEATURE_CONDUCTOR
    if (m.type == MAT_CONDUCTOR) {
        if (front || twosided) {
            sc.lobe[0].dir = reflect_dir(wo, n);
            sc.lobe[0].weight = f3(m.specular);
            sc.lobe[0].transmit = 0;
            sc.lobe[0].eta2 = 1.0f;
            sc.count = 1;
        }
        return sc;
    }
#endif
#if CS_FEATURE_DIELECTRIC
    if (m.type == MAT_DIELECTRIC || m.type == MAT_THINDIELECTRIC) {
        float cos_i = f_min(dot(wo, n), 1.0f);
        float eta = front ? m.int_ior / m.ext_ior : m.ext_ior / m.int_ior;
        float cos_t;
        float F = fresnel_dielectric(cos_i, eta, &cos_t);
        float3 spec = f3(m.specular), trans = f3(m.transmit);
        if (m.type == MAT_THINDIELECTRIC) {
            /* both interfaces of a thin slab, summed over internal bounces; no offset. Both sides
               of the slab are the exterior medium, so there is no total internal reflection */
            F = fresnel_dielectric(cos_i, m.int_ior / m.ext_ior, &cos_t);
            if (F < 1.0f) F += (1.0f - F) * (1.0f - F) * F / (1.0f - F * F);
            sc.lobe[0].dir = reflect_dir(wo, n);
            sc.lobe[0].weight = spec * F;
            sc.lobe[0].transmit = 0;
            sc.lobe[0].eta2 = 1.0f;
            sc.lobe[1].dir = -wo;
            sc.lobe[1].weight = trans * (1.0f - F);
            sc.lobe[1].transmit = 1;
            sc.lobe[1].eta2 = 1.0f;  /* straight through the slab: no change of medium */
            sc.count = F < 1.0f ? 2 : 1;
            return sc;
        }
        sc.lobe[0].dir = reflect_dir(wo, n);
        sc.lobe[0].weight = spec * F;
        sc.lobe[0].transmit = 0;
        sc.lobe[0].eta2 = 1.0f;
        sc.count = 1;
        if (F < 1.0f) {
            float scale = radiance_mode ? 1.0f / (eta * eta) : 1.0f;
            sc.lobe[1].dir = refract_dir(wo, n, eta, cos_t);
            sc.lobe[1].weight = trans * ((1.0f - F) * scale);
            sc.lobe[1].transmit = 1;
            sc.lobe[1].eta2 = 1.0f / scale;
            sc.count = 2;
        }
        return sc;
    }
#endif
#if CS_FEATURE_MIXTURE
    if (m.type == MAT_MIXTURE) {
        /* both sides reflect; transmission refracts by int_ior (ext_ior outside) */
        sc.diffuse = f3(m.diffuse);
        float3 rs = f3(m.specular), rt = f3(m.transmit);
        if (!f3_is_black(rs)) {
            sc.lobe[sc.count].dir = reflect_dir(wo, n);
            sc.lobe[sc.count].weight = rs;
            sc.lobe[sc.count].transmit = 0;
            sc.lobe[sc.count].eta2 = 1.0f;
            sc.count++;
        }
        if (!f3_is_black(rt)) {
            float cos_i = f_min(dot(wo, n), 1.0f);
            float eta = front ? m.int_ior / m.ext_ior : m.ext_ior / m.int_ior;
            float cos_t;
            float F = fresnel_dielectric(cos_i, eta, &cos_t);
            float scale = radiance_mode ? 1.0f / (eta * eta) : 1.0f;
            if (F >= 1.0f) { /* total internal reflection sends the transmitted share back */
                sc.lobe[sc.count].dir = reflect_dir(wo, n);
                sc.lobe[sc.count].weight = rt;
                sc.lobe[sc.count].transmit = 0;
                sc.lobe[sc.count].eta2 = 1.0f;
            } else {
                sc.lobe[sc.count].dir = refract_dir(wo, n, eta, cos_t);
                sc.lobe[sc.count].weight = rt * scale;
                sc.lobe[sc.count].transmit = 1;
                sc.lobe[sc.count].eta2 = 1.0f / scale;
            }
            sc.count++;
        }
        return sc;
    }
#endif
    return sc;
}

/* The lobe choice of the path tracer and the photon tracer's Russian roulette: in proportion to
   each part's albedo (luminance). Returns -1 for the diffuse part or the specular lobe's index; *prob gets the choice's probability. */
CS_INLINE int choose_lobe(Scattering sc, float u, float *prob) {
    float pd = f3_luminance(sc.diffuse);
    float total = pd;
    for (int i = 0; i < sc.count; ++i) total += f3_luminance(sc.lobe[i].weight);
    if (!(total > 0.0f)) { *prob = 0.0f; return -2; }
    u *= total;
    if (u < pd) { *prob = pd / total; return -1; }
    u -= pd;
    int i = 0;
    float pi = f3_luminance(sc.lobe[0].weight);
    if (sc.count > 1 && u >= pi) { i = 1; pi = f3_luminance(sc.lobe[1].weight); }
    *prob = pi / total;
    return i;
}

#endif
