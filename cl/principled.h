/* principled.h - Mitsuba 3's principled BSDF (Burley's Disney BSDF as Mitsuba writes it, what the
   Blender exporter emits): a diffuse lobe with retro-reflection, sheen and optional flatness; an
   anisotropic GGX reflection whose Fresnel blends the dielectric's, a tinted Schlick and the
   metal's (base colour Schlick); a GGX transmission tinted by sqrt(base colour); and a GTR1
   clearcoat. The lobe weights are (1 - metallic)(1 - spec_trans) for the diffuse lobe and
   (1 - metallic) spec_trans for the transmission; the back side keeps the dielectric reflection
   and the transmission only (the BSDF is one-sided otherwise).
   caustic splits it in two. The diffuse lobe's separable part, base / pi (1 - flatness)
   (1 - Fi / 2)(1 - Fo / 2) with F* Schlick weights, is a Scattering's diffuse part: its albedo
   seen from the viewer, and (1 - F / 2) towards the other direction as a coat (COAT_PRINCIPLED,
   coat_transmittance), so photon maps, final gathers and every light sampling treat it as they
   treat a plastic's base. Everything else (retro-reflection, sheen, flatness, the three glossy
   lobes) is "the rest": one lobe sampled from a mixture of a cosine, the GGX visible normals
   (reflection or refraction) and GTR1, weighted by eval / density of the mixture, so it is exact
   whatever the mixture's weights; and evaluated with its density for multiple importance
   sampling (materials.h, material_eval_pdf_rough_lobes).
   Parameters in a Material (types.h): diffuse = (base colour, alpha_u), alpha_v, specular =
   (metallic, spec_trans, spec_tint, sheen), transmit = (sheen_tint, flatness, clearcoat,
   clearcoat_gloss), eta = (roughness, anisotropic, its textures' first entry in material_textures
   as int bits or -1, -), k = the sampling rates (main specular, clearcoat, diffuse), int_ior the
   relative index of refraction. Local frames have the viewer i above (i.z > 0); front tells
   whether that side is the outside (always, under twosided). */
#ifndef CS_PRINCIPLED_H
#define CS_PRINCIPLED_H

#include "features.h"
#include "fresnel.h"
#include "microfacet.h"
#include "sampling.h"
#include "types.h"

#if CS_FEATURE_PRINCIPLED
#define PRINCIPLED_TEXTURE_COUNT 10 /* roughness, anisotropic, metallic, spec_trans, spec_tint, sheen,
                                       sheen_tint, flatness, clearcoat, clearcoat_gloss */
/* the coat code of its diffuse part (materials.h): between the smooth coats' etas (at most 3.5)
   and the rough coats' (from COAT_ROUGH), with a margin for a hit point's normal length */
#define COAT_PRINCIPLED 3.625f
CS_INLINE int coat_is_principled(float coat) { return coat > 3.5625f && coat < 3.6875f; }

/* Mitsuba's luminance weights (the tint's normalisation) */
CS_INLINE float principled_luminance(float3 c) { return 0.212671f * c.x + 0.715160f * c.y + 0.072169f * c.z; }
CS_INLINE float schlick_weight(float c) {
    float x = f_clamp(1.0f - c, 0.0f, 1.0f), x2 = x * x;
    return x2 * x2 * x;
}
/* The microfacet roughness from roughness and anisotropic (Mitsuba's: alpha = roughness^2,
   stretched by sqrt(1 - 0.9 anisotropic), at least 0.001). */
CS_INLINE void principled_alphas(float roughness, float anisotropic, float *au, float *av) {
    float a2 = roughness * roughness, aspect = sqrt(f_max(1.0f - 0.9f * anisotropic, 0.0f));
    *au = f_max(0.001f, aspect > 0.0f ? a2 / aspect : 1e4f);
    *av = f_max(0.001f, a2 * aspect);
}
/* Schlick's approximation with the reflectance r0 at normal incidence, at cos c (> 0) of a side
   whose relative index is eta: past the critical angle's side it uses the refracted cosine. */
CS_INLINE float3 principled_schlick(float3 r0, float c, float eta) {
    float w;
    if (eta > 1.0f) {
        w = schlick_weight(c);
    } else {
        float ct2 = 1.0f - (1.0f - c * c) / (eta * eta);
        w = schlick_weight(sqrt(f_max(ct2, 0.0f)));
    }
    return r0 + (f3s(1.0f) - r0) * w;
}
CS_INLINE float principled_r0(float eta) { return f_sqr((eta - 1.0f) / (eta + 1.0f)); }
CS_INLINE float3 principled_tint(float3 base) {
    float l = principled_luminance(base);
    return l > 0.0f ? base * (1.0f / l) : f3s(1.0f);
}
CS_INLINE float principled_brdf_weight(Material m) { return (1.0f - m.specular.x) * (1.0f - m.specular.y); }
CS_INLINE float principled_bsdf_weight(Material m) { return (1.0f - m.specular.x) * m.specular.y; }

/* The main reflection's Fresnel term on the front side at cos c of the facet (F the dielectric's
   there): the dielectric's, a Schlick term tinted by the base colour's hue (spec_tint) and the
   metal's Schlick term of the base colour, blended by metallic and spec_tint. */
CS_INLINE float3 principled_reflection_fresnel(Material m, float F, float c) {
    float metallic = m.specular.x, spec_tint = m.specular.z, eta = m.int_ior;
    float3 base = f3(m.diffuse);
    return f3s((1.0f - metallic) * (1.0f - spec_tint) * F) + principled_schlick(base, c, eta) * metallic +
           principled_schlick(principled_tint(base) * principled_r0(eta), c, eta) * ((1.0f - metallic) * spec_tint);
}

/* The diffuse part's albedo seen from a viewer at cos ci on the front side (the Scattering's
   diffuse; its other factor is coat_transmittance's 1 - F / 2). */
CS_INLINE float3 principled_diffuse_part(Material m, float ci) {
    return f3(m.diffuse) * (principled_brdf_weight(m) * (1.0f - m.transmit.y) * (1.0f - 0.5f * schlick_weight(ci)));
}

/* GTR1 (Burley's clearcoat distribution) of roughness a, and Smith's G1 for it at alpha 0.25 */
CS_INLINE float gtr1_d(float3 h, float a) {
    if (h.z <= 0.0f) return 0.0f;
    float a2 = a * a;
    return (a2 - 1.0f) / (CS_PI * log(a2) * (1.0f + (a2 - 1.0f) * h.z * h.z));
}
CS_INLINE float clearcoat_g1(float3 v, float3 h) {
    if (dot(v, h) * v.z <= 0.0f) return 0.0f;
    float z2 = v.z * v.z;
    if (z2 >= 1.0f) return 1.0f;
    return 2.0f / (1.0f + sqrt(1.0f + 0.0625f * (1.0f - z2) / z2));
}
CS_INLINE float principled_clearcoat_alpha(Material m) { return 0.1f * (1.0f - m.transmit.w) + 0.001f * m.transmit.w; }

/* The unnormalised weights of the rest's mixture (retro and sheen by a cosine, reflection,
   transmission, clearcoat), from the viewer alone: Mitsuba's lobe probabilities with the Fresnel
   at the normal, the diffuse lobe's by its share outside the diffuse part. */
CS_INLINE float4 principled_mixture(Material m, float3 i, int front) {
    float cos_t, eta = front ? m.int_ior : 1.0f / m.int_ior;
    /* (the refraction's share kept from 0 where the macro normal reflects totally: facets
       tilted towards the viewer still let light through) */
    float F = fresnel_dielectric(f_min(i.z, 1.0f), eta, &cos_t), T = f_max(1.0f - F, 0.1f);
    float bsdf = principled_bsdf_weight(m);
    float4 w;
    if (!front) return MAKE_FLOAT4(0.0f, F, bsdf > 0.0f ? T : 0.0f, 0.0f);
    float brdf = principled_brdf_weight(m), flat = m.transmit.y;
    w.x = brdf > 0.0f ? m.k.z * (brdf * ((1.0f - flat) * m.eta.x + flat) + m.specular.w * (1.0f - m.specular.x) * 0.25f) : 0.0f;
    w.y = m.k.x * (1.0f - bsdf * (1.0f - F));
    w.z = m.k.x * bsdf * T;
    w.w = 0.25f * m.transmit.z * m.k.y;
    return w;
}

/* The rest (everything but the diffuse part) times |o.z| for light between i and o, and in *pdf
   the density with which principled_sample_rest draws o. radiance_mode: the transmission in
   radiance (eta_p^2 divided out) or importance. Out of line: the path tracer evaluates it at
   each light sample, and inlined at every call it outgrew the GPU's instruction cache
   (docs/benchmarks.md, "What materials cost"). */
CS_OUT_OF_LINE float3 principled_eval_rest(Material m, Microfacet mf, float3 i, float3 o, int front, int radiance_mode, float *pdf) {
    *pdf = 0.0f;
    if (i.z <= 0.0f || o.z == 0.0f) return f3s(0.0f);
    int reflect = o.z > 0.0f;
    float eta = m.int_ior, eta_p = front ? eta : 1.0f / eta;
    float3 h = normalize(reflect ? i + o : i + o * eta_p);
    if (h.z < 0.0f) h = -h;
    float ci = dot(i, h), co = dot(o, h), cos_t;
    float F = fresnel_dielectric(f_min(f_max(ci, 0.0f), 1.0f), eta_p, &cos_t);
    float4 w = principled_mixture(m, i, front);
    float total = w.x + w.y + w.z + w.w;
    if (!(total > 0.0f)) return f3s(0.0f);
    float inv_total = 1.0f / total;
    w.x *= inv_total;
    w.y *= inv_total;
    w.z *= inv_total;
    w.w *= inv_total;
    float3 base = f3(m.diffuse), value = f3s(0.0f);
    float metallic = m.specular.x, bsdf = principled_bsdf_weight(m), brdf = principled_brdf_weight(m);
    float density = 0.0f;
    float visible = ci > 0.0f ? microfacet_visible_pdf(i, h, mf) : 0.0f;
    if (reflect) {
        if (ci > 0.0f && co > 0.0f) {
            float D = microfacet_d(h, mf), G = microfacet_g1(i, h, mf) * microfacet_g1(o, h, mf);
            float3 Fp = front ? principled_reflection_fresnel(m, F, ci) : f3s(bsdf * F);
            if (F > 0.0f) value += Fp * (D * G / (4.0f * i.z));
            density += w.y * visible / (4.0f * co);
            if (front && m.transmit.z > 0.0f) {
                float a = principled_clearcoat_alpha(m), Dc = gtr1_d(h, a);
                value += principled_schlick(f3s(0.04f), ci, eta) * (0.25f * m.transmit.z * Dc * clearcoat_g1(i, h) * clearcoat_g1(o, h) * o.z);
                density += w.w * Dc * h.z / (4.0f * co);
            }
        }
        if (front && brdf > 0.0f) {
            float Fo = schlick_weight(o.z), Fi = schlick_weight(i.z), cd = dot(h, o), Rr = 2.0f * m.eta.x * cd * cd;
            float retro = Rr * (Fo + Fi + Fo * Fi * (Rr - 1.0f)), flat = m.transmit.y, rest = (1.0f - flat) * retro;
            if (flat > 0.0f) {
                float Fss90 = 0.5f * Rr, Fss = (1.0f + (Fss90 - 1.0f) * Fo) * (1.0f + (Fss90 - 1.0f) * Fi);
                rest += flat * 1.25f * (Fss * (1.0f / (o.z + i.z) - 0.5f) + 0.5f);
            }
            value += base * (brdf * o.z * CS_INV_PI * rest);
            float sheen = m.specular.w;
            if (sheen > 0.0f) {
                float3 tint = f3s(1.0f) + (principled_tint(base) - f3s(1.0f)) * m.transmit.x;
                value += tint * (sheen * (1.0f - metallic) * schlick_weight(fabs(cd)) * o.z);
            }
        }
        density += w.x * o.z * CS_INV_PI;
    } else {
        if (bsdf > 0.0f && ci > 0.0f && co < 0.0f) {
            float D = microfacet_d(h, mf), G = microfacet_g1(i, h, mf) * microfacet_g1(o, h, mf);
            float denom = ci + eta_p * co, s = radiance_mode ? 1.0f / (eta_p * eta_p) : 1.0f;
            if (F < 1.0f) {
                float3 tint = MAKE_FLOAT3(sqrt(f_max(base.x, 0.0f)), sqrt(f_max(base.y, 0.0f)), sqrt(f_max(base.z, 0.0f)));
                value += tint * (bsdf * fabs(s * (1.0f - F) * D * G * eta_p * eta_p * ci * co / (i.z * denom * denom)));
            }
            density += w.z * visible * eta_p * eta_p * fabs(co) / (denom * denom);
        }
    }
    *pdf = density;
    return value;
}

/* One direction o from the rest's mixture with (u1, u2): u1 picks the component and is stretched
   back onto [0, 1) for it. Returns 0 where the draw gives no direction. */
CS_OUT_OF_LINE int principled_sample_rest(Material m, Microfacet mf, float3 i, int front, float u1, float u2, float3 *o) {
    float4 w = principled_mixture(m, i, front);
    float total = w.x + w.y + w.z + w.w;
    if (!(total > 0.0f) || i.z <= 0.0f) return 0;
    float x = u1 * total;
    if (x < w.x) {
        *o = sample_cosine_hemisphere(f_min(x / w.x, 0.99999994f), u2);
        return o->z > 0.0f;
    }
    x -= w.x;
    if (x < w.y + w.z) {
        float3 h = microfacet_sample_visible(i, mf, f_min(x < w.y ? x / w.y : (x - w.y) / w.z, 0.99999994f), u2);
        float ci = dot(i, h);
        if (!(ci > 0.0f)) return 0;
        if (x < w.y) {
            *o = reflect_dir(i, h);
            return o->z > 0.0f;
        }
        float cos_t, eta_p = front ? m.int_ior : 1.0f / m.int_ior;
        if (fresnel_dielectric(f_min(ci, 1.0f), eta_p, &cos_t) >= 1.0f) return 0;
        *o = refract_dir(i, h, eta_p, cos_t);
        return o->z < 0.0f;
    }
    /* GTR1: cos^2 theta_h = (1 - a2^(1 - v)) / (1 - a2) */
    if (!(w.w > 0.0f)) return 0;  /* (rounding past the other weights) */
    float a = principled_clearcoat_alpha(m), a2 = a * a, v = f_min((x - w.y - w.z) / w.w, 0.99999994f);
    float z2 = (1.0f - pow(a2, 1.0f - v)) / (1.0f - a2), z = sqrt(f_clamp(z2, 0.0f, 1.0f)), r = sqrt(f_max(1.0f - z * z, 0.0f));
    float phi = 2.0f * CS_PI * u2;
    float3 h = MAKE_FLOAT3(r * cos(phi), r * sin(phi), z);
    *o = reflect_dir(i, h);
    return o->z > 0.0f;
}
#endif

#endif
