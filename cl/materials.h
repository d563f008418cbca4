/* materials.h - the BSDFs of the scene format: Lambertian diffuse, smooth conductor (a perfect
   mirror, or a metal's complex Fresnel reflectance), smooth and thin dielectric with Fresnel, the
   mixture material of the classic photon-mapping papers, the rough conductor and dielectric
   (GGX or Beckmann, isotropic or not: microfacet.h), plastic and roughplastic (a diffuse
   base under a smooth or rough dielectric coat), and the principled BSDF (principled.h).
   A material splits into a diffuse part (shaded by direct light) and at most two specular lobes
   (followed as rays). A rough material's lobes are those of one microfacet normal drawn from
   the visible normals (material_scatter_sampled: the reflection and the refraction about it,
   each weighted by what it carries, so that following the lobes in proportion to their weights
   samples the BSDF exactly); material_scatter gives the smooth counterpart's lobes instead
   (whitted, a deterministic tracer). Directions point away from the surface. */
#ifndef CS_MATERIALS_H
#define CS_MATERIALS_H

#include "fresnel.h"
#include "microfacet.h"
#include "principled.h"
#include "ray.h"
#include "scene_refs.h"
#include "surface.h"
#include "types.h"

/* A conductor's reflectance at cos_i: its specular_reflectance times its Fresnel reflectance (1
   for the perfect mirror). */
CS_INLINE float3 conductor_reflectance(Material m, float cos_i) {
    float3 r = f3(m.specular);
    if (m.eta.w == 0.0f) return r;
    cos_i = f_min(f_max(cos_i, 0.0f), 1.0f);
    return r * MAKE_FLOAT3(fresnel_conductor_1(cos_i, m.eta.x, m.k.x), fresnel_conductor_1(cos_i, m.eta.y, m.k.y),
                           fresnel_conductor_1(cos_i, m.eta.z, m.k.z));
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
    float3 diffuse;  /* the diffuse part's albedo seen from wo (0 when one-sided and seen from behind):
                        Lambertian, but for a plastic, whose base holds wo's share of the coat
                        (and may exceed 1: its internal reflections summed) and is weighed by
                        coat_transmittance towards the other direction */
    float3 n;        /* shading normal on the side of wo */
    /* the coat over the diffuse part, which is then also weighed by the coat's transmittance
       towards the other direction (coat_transmittance): 0 for a bare surface, a plastic's
       relative eta, COAT_ROUGH + its table's index for a roughplastic (types.h), COAT_PRINCIPLED
       for the principled BSDF's Schlick factor (principled.h) */
    float coat;
} Scattering;

/* The normal material_scatter_u shades with: the shading normal on the side of wo, or the
   geometric one where the shading normal disagrees with the side the ray came from. */
CS_INLINE float3 scatter_normal(Surface s, float3 wo) {
    int front = dot(wo, s.ng) > 0.0f;
    float3 n = front ? s.ns : -s.ns;
    if (dot(wo, n) <= 0.0f) n = front ? s.ng : -s.ng;
    return n;
}

/* Whether a coat code is a rough coat's, and its table (types.h: the code may come back from a
   hit point's normal length a few ulps off, so the test keeps a margin from the smooth codes). */
CS_INLINE int coat_is_rough(float coat) { return coat > COAT_ROUGH - 0.25f; }
CS_INLINE int coat_table(float coat) { return (int)f_max(coat - COAT_ROUGH + 0.5f, 0.0f); }

#if CS_FEATURE_PLASTIC
/* A roughplastic coat's transmittance at mu = cos theta (clamped to [0, 1]) from its table,
   linear between the entries, as Mitsuba reads it. */
CS_INLINE float rough_coat_lookup(SceneRefs sr, int table, float mu) {
    CS_GLOBAL const float *t = sr.light_cdf + sr.info->coat_tables + COAT_TABLE_SIZE * table;
    float x = f_min(f_max(mu, 0.0f), 1.0f) * (float)(COAT_TABLE_SIZE - 1);
    int i = (int)f_min(x, (float)(COAT_TABLE_SIZE - 2));
    return t[i] + (t[i + 1] - t[i]) * (x - (float)i);
}
#endif

/* The share of light a coat lets through towards (or from) direction d about n: 1 for a bare
   diffuse surface (coat 0); a smooth coat's Fresnel transmittance 1 - F(cos); a rough coat's
   tabulated one; 0 below the surface. Every estimate of a diffuse part between wo and another
   direction d takes it: the diffuse part of a plastic is sc.diffuse (which holds wo's share)
   times this of d. The principled BSDF's diffuse part takes its Schlick factor 1 - F(cos) / 2
   so (principled.h). */
CS_INLINE float coat_transmittance(SceneRefs sr, float coat, float3 n, float3 d) {
#if CS_COATED
    if (coat > 0.0f) {
        float c = dot(n, d);
        if (!(c > 0.0f)) return 0.0f;
#if CS_FEATURE_PRINCIPLED
        if (coat_is_principled(coat)) return 1.0f - 0.5f * schlick_weight(c);
#endif
#if CS_FEATURE_PLASTIC
        float cos_t;
        if (coat_is_rough(coat)) return rough_coat_lookup(sr, coat_table(coat), c);
        return 1.0f - fresnel_dielectric(f_min(c, 1.0f), coat, &cos_t);
#endif
    }
    (void)sr;
#else
    (void)sr; (void)n; (void)d;
#endif
    (void)coat;
    return 1.0f;
}

#if CS_FEATURE_PLASTIC
/* A roughplastic's view-dependent parameter, looked up once where its material is fetched for
   the viewer wo (surface_shade): the coat's transmittance towards wo, into transmit.x. */
CS_INLINE Material material_for_view(SceneRefs sr, Material m, Surface s, float3 wo) {
    if (m.type == MAT_ROUGHPLASTIC) m.transmit.x = rough_coat_lookup(sr, cs_as_int(m.transmit.w), dot(scatter_normal(s, wo), wo));
    return m;
}

/* A plastic's diffuse part seen from a direction whose coat transmittance is t (1 - F for the
   smooth coat): the base under the coat, its light reflected inside (inner: the coat's diffuse
   reflectance from within, the base's albedo times it where nonlinear) summed in closed form,
   scaled by 1 / eta^2 for the change of medium. */
CS_INLINE float3 coated_base(Material m, float t) {
    float eta = m.int_ior / m.ext_ior;
    float3 base = f3(m.diffuse);
    float3 inner = m.coat_nonlinear ? base * m.coat_fdr_int : f3s(m.coat_fdr_int);
    return base / (f3s(1.0f) - inner) * (t / (eta * eta));
}
#endif

/* Whether m's lobes are a microfacet's, drawn about a visible normal (material_scatter_sampled)
   and evaluated by material_eval_pdf_rough: the light sampling of the path tracer and the light
   tracer's camera connections then take them too. */
CS_INLINE int material_is_rough(Material m) {
#if CS_FEATURE_ROUGH
    return m.type == MAT_ROUGHCONDUCTOR || m.type == MAT_ROUGHDIELECTRIC || m.type == MAT_ROUGHPLASTIC || m.type == MAT_PRINCIPLED;
#else
    (void)m;
    return 0;
#endif
}

#if CS_FEATURE_ROUGH
CS_INLINE Microfacet material_microfacet(Material m) { return make_microfacet(m.distribution, m.diffuse.w, m.alpha_v); }

/* A rough material's microfacet frame at s about n (the shading normal on either side): alpha_u
   along dp/du where the roughness is anisotropic, as in Mitsuba's shading frame; any frame of n
   otherwise (an isotropic distribution does not tell them apart). */
CS_INLINE Frame microfacet_frame(Material m, Surface s, float3 n) {
#if CS_FEATURE_ANISOTROPIC
    if (m.alpha_v != m.diffuse.w) return tangent_frame(n, s.dpdu);
#else
    (void)s;
#endif
    (void)m;
    Frame fr;
    fr.n = n;
    make_basis(n, &fr.t, &fr.b);
    return fr;
}
#endif

#if CS_FEATURE_ROUGH
/* A rough reflection's lobe: wl reflected about the visible normal ml (frame fr), carrying the
   facet's reflectance times G1 of the reflected direction (none where that falls below). */
CS_INLINE void rough_reflection_lobe(Scattering *sc, Frame fr, float3 wl, float3 ml, Microfacet mf, float3 reflectance) {
    float3 rl = reflect_dir(wl, ml);
    float g = rl.z > 0.0f ? microfacet_g1(rl, ml, mf) : 0.0f;
    sc->lobe[0].dir = from_frame(fr, rl);
    sc->lobe[0].weight = reflectance * g;
    sc->lobe[0].transmit = 0;
    sc->lobe[0].eta2 = 1.0f;
    sc->count = g > 0.0f ? 1 : 0;
}
#endif

/* radiance_mode: camera paths scale refracted radiance by (eta_i/eta_t)^2; photons do not.
   rough: a rough material's lobes about the visible microfacet normal drawn with (u1, u2);
   otherwise its smooth counterpart's. */
CS_ALWAYS_INLINE Scattering material_scatter_u(Material m, Surface s, float3 wo, int radiance_mode, int rough, float u1, float u2) {
    Scattering sc;
    sc.count = 0;
    sc.diffuse = f3s(0.0f);
    sc.coat = 0.0f;
    int front = dot(wo, s.ng) > 0.0f;
    float3 n = scatter_normal(s, wo);
    sc.n = n;
    int twosided = m.twosided;
    if (m.type == MAT_DIFFUSE) {
        if (front || twosided) sc.diffuse = f3(m.diffuse);
        return sc;
    }
#if CS_FEATURE_PLASTIC
    if (m.type == MAT_PLASTIC || (m.type == MAT_ROUGHPLASTIC && !rough)) {
        /* Mitsuba 3's plastic, one-sided: the coat reflects F(wo) of the light specularly; the
           rest enters, scatters in the base (coated_base) and leaves through the coat, 1 - F on
           each side. A roughplastic's smooth counterpart: its coat taken smooth, its base's
           internal reflectance its own */
        if (!(front || twosided)) return sc;
        float eta = m.int_ior / m.ext_ior, cos_t;
        float F = fresnel_dielectric(f_min(dot(wo, n), 1.0f), eta, &cos_t);
        sc.diffuse = coated_base(m, 1.0f - F);
        sc.coat = eta;
        sc.lobe[0].dir = reflect_dir(wo, n);
        sc.lobe[0].weight = f3(m.specular) * F;
        sc.lobe[0].transmit = 0;
        sc.lobe[0].eta2 = 1.0f;
        sc.count = 1;
        return sc;
    }
#endif
#if CS_FEATURE_ROUGH
    /* the visible microfacet normal, where it is asked for: the lobes are worked out in the
       frame (t, b, n), wo as wl and the facet as ml, and turned back to world once each */
    Microfacet mf = material_microfacet(m);
    int sampled = rough && material_is_rough(m);
    Frame fr;
    fr.t = fr.b = fr.n = n;
    float3 wl = n, ml = n;
    if (sampled) {
        fr = microfacet_frame(m, s, n);
        float3 w = to_frame(fr, wo);
        wl = normalize(MAKE_FLOAT3(w.x, w.y, f_max(w.z, 1e-6f)));
        if (m.type != MAT_PRINCIPLED) ml = microfacet_sample_visible(wl, mf, u1, u2);  /* (it draws its own) */
    }
#else
    (void)rough; (void)u1; (void)u2;
#endif
#if CS_FEATURE_ROUGH && CS_FEATURE_PLASTIC
    if (m.type == MAT_ROUGHPLASTIC && sampled) {
        /* Mitsuba 3's roughplastic, one-sided: the coat's microfacets reflect specularly (the
           visible normal's reflection, weighted F G1 as a rough conductor's), the base under it
           is seen through the coat's tabulated transmittance on each side */
        if (!(front || twosided)) return sc;
        float cos_t;
        float F = fresnel_dielectric(f_min(f_max(dot(wl, ml), 0.0f), 1.0f), m.int_ior / m.ext_ior, &cos_t);
        sc.diffuse = coated_base(m, m.transmit.x);
        sc.coat = COAT_ROUGH + (float)cs_as_int(m.transmit.w);
        rough_reflection_lobe(&sc, fr, wl, ml, mf, f3(m.specular) * F);
        return sc;
    }
#endif
#if CS_FEATURE_PRINCIPLED
    if (m.type == MAT_PRINCIPLED) {
        /* principled.h: the diffuse part (front side only) and one lobe of the rest, drawn from
           its mixture and weighted by eval / density; the smooth counterpart (whitted): the
           diffuse part, a mirror carrying the reflection's Fresnel and the clearcoat's, and the
           refraction carrying the transmission */
        float3 i = sampled ? wl : MAKE_FLOAT3(0.0f, 0.0f, f_min(f_max(dot(wo, n), 1e-6f), 1.0f));
        front = front || twosided;  /* twosided: each side seen as the front */
        float eta_p = front ? m.int_ior : 1.0f / m.int_ior;
        if (front) {
            sc.diffuse = principled_diffuse_part(m, i.z);
            sc.coat = COAT_PRINCIPLED;
        }
        sc.lobe[0].transmit = 0;
        sc.lobe[0].eta2 = 1.0f;
        if (sampled) {
            float3 o;
            if (!principled_sample_rest(m, mf, i, front, u1, u2, &o)) return sc;
            float density;
            float3 value = principled_eval_rest(m, mf, i, o, front, radiance_mode, &density);
            if (!(density > 0.0f) || f3_is_black(value)) return sc;
            sc.lobe[0].dir = from_frame(fr, o);
            sc.lobe[0].weight = value * (1.0f / density);
            if (o.z < 0.0f) {
                sc.lobe[0].transmit = 1;
                sc.lobe[0].eta2 = radiance_mode ? eta_p * eta_p : 1.0f;
            }
            sc.count = 1;
            return sc;
        }
        /* (the clearcoat's mirror carries 0.25 clearcoat times its Schlick term: its lobe is not
           a microfacet one, so this is the smooth counterpart's convention, not its albedo) */
        float cos_t, F = fresnel_dielectric(i.z, eta_p, &cos_t), bsdf = principled_bsdf_weight(m);
        float3 base = f3(m.diffuse);
        sc.lobe[0].dir = reflect_dir(wo, n);
        sc.lobe[0].weight = front ? principled_reflection_fresnel(m, F, i.z) + principled_schlick(f3s(0.04f), i.z, m.int_ior) * (0.25f * m.transmit.z)
                                  : f3s(bsdf * F);
        sc.count = 1;
        if (bsdf > 0.0f && F < 1.0f) {
            sc.lobe[1].dir = refract_dir(wo, n, eta_p, cos_t);
            sc.lobe[1].weight = MAKE_FLOAT3(sqrt(base.x), sqrt(base.y), sqrt(base.z)) * (bsdf * (1.0f - F) * (radiance_mode ? 1.0f / (eta_p * eta_p) : 1.0f));
            sc.lobe[1].transmit = 1;
            sc.lobe[1].eta2 = radiance_mode ? eta_p * eta_p : 1.0f;
            sc.count = 2;
        }
        return sc;
    }
#endif
#if CS_FEATURE_CONDUCTOR
#if CS_FEATURE_ROUGH
    if (m.type == MAT_ROUGHCONDUCTOR && sampled) {
        /* Fresnel on the microfacet, the sample's weight G1(wi) (separable Smith, visible normals) */
        if (front || twosided) rough_reflection_lobe(&sc, fr, wl, ml, mf, conductor_reflectance(m, dot(wl, ml)));
        return sc;
    }
#endif
    if (m.type == MAT_CONDUCTOR || m.type == MAT_ROUGHCONDUCTOR) {
        if (front || twosided) {
            sc.lobe[0].dir = reflect_dir(wo, n);
            sc.lobe[0].weight = conductor_reflectance(m, dot(wo, n));
            sc.lobe[0].transmit = 0;
            sc.lobe[0].eta2 = 1.0f;
            sc.count = 1;
        }
        return sc;
    }
#endif
#if CS_FEATURE_DIELECTRIC && CS_FEATURE_ROUGH
    if (m.type == MAT_ROUGHDIELECTRIC && sampled) {
        /* Fresnel on the microfacet; each lobe valid on its own side of the surface, weighted by
           G1 of its direction (Walter et al. 2007 with visible-normal sampling) */
        float cos_i = f_min(dot(wl, ml), 1.0f);
        float eta = front ? m.int_ior / m.ext_ior : m.ext_ior / m.int_ior;
        float cos_t = 0.0f;  /* set whenever F < 1 */
        float F = cos_i > 0.0f ? fresnel_dielectric(cos_i, eta, &cos_t) : 1.0f;
        float3 rl = reflect_dir(wl, ml);
        float gr = rl.z > 0.0f ? microfacet_g1(rl, ml, mf) : 0.0f;
        sc.lobe[0].dir = from_frame(fr, rl);
        sc.lobe[0].weight = f3(m.specular) * (F * gr);
        sc.lobe[0].transmit = 0;
        sc.lobe[0].eta2 = 1.0f;
        sc.count = 1;
        if (F < 1.0f) {
            float3 tl = refract_dir(wl, ml, eta, cos_t);
            float gt = tl.z < 0.0f ? microfacet_g1(tl, ml, mf) : 0.0f;
            float scale = radiance_mode ? 1.0f / (eta * eta) : 1.0f;
            sc.lobe[1].dir = from_frame(fr, tl);
            sc.lobe[1].weight = f3(m.transmit) * ((1.0f - F) * gt * scale);
            sc.lobe[1].transmit = 1;
            sc.lobe[1].eta2 = 1.0f / scale;
            sc.count = 2;
        }
        return sc;
    }
#endif
#if CS_FEATURE_DIELECTRIC
    if (m.type == MAT_DIELECTRIC || m.type == MAT_THINDIELECTRIC || m.type == MAT_ROUGHDIELECTRIC) {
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

/* The smooth lobes (a rough material's smooth counterpart). */
CS_INLINE Scattering material_scatter(Material m, Surface s, float3 wo, int radiance_mode) {
    return material_scatter_u(m, s, wo, radiance_mode, 0, 0.0f, 0.0f);
}
/* A rough material's lobes about a visible microfacet normal drawn with (u1, u2). */
CS_INLINE Scattering material_scatter_sampled(Material m, Surface s, float3 wo, int radiance_mode, float u1, float u2) {
    return material_scatter_u(m, s, wo, radiance_mode, 1, u1, u2);
}

#if CS_FEATURE_ROUGH
/* What a rough material's density counts in (material_eval_pdf_rough_lobes): the choice of one
   lobe among its lobes (the specular tree, which handles a diffuse part apart), or among its
   lobes and its diffuse part (the path tracer) */
#define LOBES_CHOSEN 1
#define LOBES_AND_DIFFUSE_CHOSEN 2

/* A rough material's BSDF times |cos| of wo, for light arriving from wi and leaving towards wo
   (both away from the surface; s the surface, n its shading normal on the side of wi, front
   whether that side is the outside): Mitsuba 3's roughconductor and roughdielectric evaluation,
   and roughplastic's glossy coat (its diffuse part is the Scattering's, as a plastic's is; m
   fetched for the viewer wi: material_for_view). radiance_mode scales
   refraction by (eta_i / eta_t)^2 as material_scatter does. And in *pdf the density (solid
   angle) with which material_scatter_sampled and choose_lobe, given the viewer wo := wi, draw the
   direction wo: the visible normal h that maps one to the other, the Jacobian of that map, and
   the choice of the lobe in proportion to the weights at h: lobe_choice LOBES_CHOSEN among the
   lobes (the specular tree), LOBES_AND_DIFFUSE_CHOSEN among them and the diffuse part (the path
   tracer). The light
   tracer's camera connections read the value (importance: radiance_mode 0), the path tracer's
   light sampling both (multiple importance sampling). */
CS_INLINE float3 material_eval_pdf_rough_lobes(Material m, Surface s, float3 n, int front, float3 wi, float3 wo, int radiance_mode,
                                           int lobe_choice, float *pdf) {
    *pdf = 0.0f;
    Microfacet mf = material_microfacet(m);
    Frame fr = microfacet_frame(m, s, n);
    float3 i = to_frame(fr, wi), o = to_frame(fr, wo);
    if (i.z <= 0.0f || o.z == 0.0f) return f3s(0.0f);
    if (m.type == MAT_ROUGHCONDUCTOR) {
        if (o.z <= 0.0f || !(front || m.twosided)) return f3s(0.0f);
        float3 h = normalize(i + o);
        float D = microfacet_d(h, mf), gi = microfacet_g1(i, h, mf);
        float ci = dot(i, h);
        if (ci > 0.0f) *pdf = gi * ci * D / i.z / (4.0f * ci);
        return conductor_reflectance(m, ci) * (D * gi * microfacet_g1(o, h, mf) / (4.0f * i.z));
    }
#if CS_FEATURE_PLASTIC
    if (m.type == MAT_ROUGHPLASTIC) {
        /* the coat's glossy reflection alone (the base is the Scattering's diffuse part); its
           sample chosen against the diffuse part in proportion to their weights at h */
        if (o.z <= 0.0f || !(front || m.twosided)) return f3s(0.0f);
        float3 h = normalize(i + o);
        float ci = dot(i, h), cos_t;
        if (!(ci > 0.0f)) return f3s(0.0f);
        float F = fresnel_dielectric(f_min(ci, 1.0f), m.int_ior / m.ext_ior, &cos_t);
        float D = microfacet_d(h, mf), gi = microfacet_g1(i, h, mf), go = microfacet_g1(o, h, mf);
        /* the choice against the diffuse part: its weight is the Scattering's, luminance of the base */
        float ps = f3_luminance(f3(m.specular)) * F * go, choice = 1.0f;
        if (lobe_choice == LOBES_AND_DIFFUSE_CHOSEN && ps > 0.0f) choice = ps / (ps + f3_luminance(coated_base(m, m.transmit.x)));
        if (ps > 0.0f) *pdf = gi * D / i.z * choice * 0.25f;
        return f3(m.specular) * (F * D * gi * go / (4.0f * i.z));
    }
#endif
#if CS_FEATURE_PRINCIPLED
    if (m.type == MAT_PRINCIPLED) {
        /* the rest (the diffuse part is the Scattering's), its sample chosen against the diffuse
           part in proportion to their weights there, as choose_lobe does */
        float density;
        front = front || m.twosided;
        float3 value = principled_eval_rest(m, mf, i, o, front, radiance_mode, &density);
        if (density > 0.0f) {
            float choice = 1.0f;
            if (lobe_choice == LOBES_AND_DIFFUSE_CHOSEN && front) {
                float pl = f3_luminance(value) / density, pd = f3_luminance(principled_diffuse_part(m, i.z));
                choice = pl > 0.0f ? pl / (pl + pd) : 0.0f;
            }
            *pdf = density * choice;
        }
        return value;
    }
#endif
    if (m.type != MAT_ROUGHDIELECTRIC) return f3s(0.0f);
    int reflect = o.z > 0.0f;
    float eta = front ? m.int_ior / m.ext_ior : m.ext_ior / m.int_ior;
    float3 h = normalize(reflect ? i + o : i + o * eta);
    if (h.z < 0.0f) h = -h;
    float ci = dot(i, h), co = dot(o, h);
    if (ci * i.z <= 0.0f || co * o.z <= 0.0f) return f3s(0.0f);
    float cos_t;
    float F = fresnel_dielectric(ci, eta, &cos_t);
    float D = microfacet_d(h, mf), gi = microfacet_g1(i, h, mf), G = gi * microfacet_g1(o, h, mf);
    float scale = radiance_mode ? 1.0f / (eta * eta) : 1.0f;
    /* both lobes' choice weights about h, as material_scatter_u gives them */
    float3 rl = reflect_dir(i, h);
    float pr = rl.z > 0.0f ? f3_luminance(f3(m.specular)) * F * microfacet_g1(rl, h, mf) : 0.0f, pt = 0.0f;
    if (F < 1.0f) {
        float3 tl = refract_dir(i, h, eta, cos_t);
        pt = tl.z < 0.0f ? f3_luminance(f3(m.transmit)) * (1.0f - F) * microfacet_g1(tl, h, mf) * scale : 0.0f;
    }
    float visible = gi * ci * D / i.z, total = pr + pt;
    if (reflect) {
        if (total > 0.0f) *pdf = visible * (pr / total) / (4.0f * ci);
        return f3(m.specular) * (F * D * G / (4.0f * i.z));
    }
    float denom = ci + eta * co;
    if (total > 0.0f) *pdf = visible * (pt / total) * eta * eta * fabs(co) / (denom * denom);
    return f3(m.transmit) * fabs(scale * (1.0f - F) * D * G * eta * eta * ci * co / (i.z * denom * denom));
}
/* The path tracer's: one lobe chosen in proportion to the lobes' weights at the visible normal. */
CS_INLINE float3 material_eval_pdf_rough(Material m, Surface s, float3 n, int front, float3 wi, float3 wo, int radiance_mode,
                                         float *pdf) {
    return material_eval_pdf_rough_lobes(m, s, n, front, wi, wo, radiance_mode, LOBES_AND_DIFFUSE_CHOSEN, pdf);
}
CS_INLINE float3 material_eval_rough(Material m, Surface s, float3 n, int front, float3 wi, float3 wo, int radiance_mode) {
    float pdf;
    return material_eval_pdf_rough(m, s, n, front, wi, wo, radiance_mode, &pdf);
}
CS_INLINE float material_pdf_rough(Material m, Surface s, float3 n, int front, float3 wi, float3 wo, int radiance_mode) {
    float pdf;
    material_eval_pdf_rough(m, s, n, front, wi, wo, radiance_mode, &pdf);
    return pdf;
}
/* The density of wo among the lobes' samples where one lobe is chosen but the diffuse part is
   handled apart (the specular tree of whitted.h). */
CS_INLINE float material_lobe_pdf_rough(Material m, Surface s, float3 n, int front, float3 wi, float3 wo) {
    float pdf;
    material_eval_pdf_rough_lobes(m, s, n, front, wi, wo, 1, LOBES_CHOSEN, &pdf);
    return pdf;
}
#endif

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
