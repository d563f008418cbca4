/* features.h - the scene feature mask: which code a scene needs (shared by host and device).
   The host analyses a scene into a mask of these bits and compiles the kernels with
   -DCS_FEATURE_<NAME>=0|1 for each; a build without -D flags has every feature on, which must
   always work and give the same image (the mask is only an optimisation). */
#ifndef CS_FEATURES_H
#define CS_FEATURES_H

#define FEATURE_DIELECTRIC     (1u << 0) /* dielectric, thindielectric, mixture transmission */
#define FEATURE_CONDUCTOR      (1u << 1) /* mirrors and mixture specular reflection */
#define FEATURE_MIXTURE        (1u << 2) /* the mixture (Russian-roulette) material */
#define FEATURE_AREA_LIGHT     (1u << 3)
#define FEATURE_DELTA_LIGHT    (1u << 4) /* point, spot and directional lights */
#define FEATURE_ENV_LIGHT      (1u << 5) /* constant environment */
#define FEATURE_THINLENS       (1u << 6)
#define FEATURE_ANALYTIC       (1u << 7) /* sphere and disk primitives beside triangles */
#define FEATURE_VERTEX_NORMALS (1u << 8) /* interpolated shading normals */
#define FEATURE_ROUGH          (1u << 9) /* roughconductor, roughdielectric */
#define FEATURE_TEXTURES       (1u << 10) /* textured reflectance, texture coordinates */
#define FEATURE_NORMAL_MAPS    (1u << 11) /* normalmap and bumpmap bsdfs: shading normals from a texture */
#define FEATURE_MASKS          (1u << 12) /* mask bsdfs: surfaces rays pass through with probability 1 - opacity */
#define FEATURE_INSTANCES      (1u << 13) /* shapegroups and their instances: a two-level BVH */
#define FEATURE_BECKMANN       (1u << 14) /* rough types with the Beckmann distribution (else GGX only) */
#define FEATURE_ANISOTROPIC    (1u << 15) /* rough types with alpha_u != alpha_v: tangent frames from dp/du */
#define FEATURE_ENVMAP         (1u << 16) /* the environment is an image (envmap), with ENV_LIGHT */
#define FEATURE_PLASTIC        (1u << 17) /* plastic: a diffuse base under a smooth dielectric coat */
#define FEATURE_PRINCIPLED     (1u << 18) /* principled: Mitsuba 3's Disney BSDF (with FEATURE_ROUGH) */
#define FEATURE_COUNT 19
#define FEATURE_ALL ((1u << FEATURE_COUNT) - 1u)
/* specular surfaces of any kind: an eye path may branch into several hit points, and a caustic
   map has photons (the host's test; CS_FEATURE_SPECULAR below is the kernels') */
#define FEATURE_SPECULAR_ANY (FEATURE_DIELECTRIC | FEATURE_CONDUCTOR | FEATURE_MIXTURE | FEATURE_PLASTIC | FEATURE_PRINCIPLED)

#ifndef CS_FEATURE_DIELECTRIC
#define CS_FEATURE_DIELECTRIC 1
#endif
#ifndef CS_FEATURE_CONDUCTOR
#define CS_FEATURE_CONDUCTOR 1
#endif
#ifndef CS_FEATURE_MIXTURE
#define CS_FEATURE_MIXTURE 1
#endif
#ifndef CS_FEATURE_AREA_LIGHT
#define CS_FEATURE_AREA_LIGHT 1
#endif
#ifndef CS_FEATURE_DELTA_LIGHT
#define CS_FEATURE_DELTA_LIGHT 1
#endif
#ifndef CS_FEATURE_ENV_LIGHT
#define CS_FEATURE_ENV_LIGHT 1
#endif
#ifndef CS_FEATURE_THINLENS
#define CS_FEATURE_THINLENS 1
#endif
#ifndef CS_FEATURE_ANALYTIC
#define CS_FEATURE_ANALYTIC 1
#endif
#ifndef CS_FEATURE_ROUGH
#define CS_FEATURE_ROUGH 1
#endif
#ifndef CS_FEATURE_VERTEX_NORMALS
#define CS_FEATURE_VERTEX_NORMALS 1
#endif
#ifndef CS_FEATURE_TEXTURES
#define CS_FEATURE_TEXTURES 1
#endif
#ifndef CS_FEATURE_NORMAL_MAPS
#define CS_FEATURE_NORMAL_MAPS 1
#endif
#ifndef CS_FEATURE_INSTANCES
#define CS_FEATURE_INSTANCES 1
#endif
#ifndef CS_FEATURE_MASKS
#define CS_FEATURE_MASKS 1
#endif
#ifndef CS_FEATURE_BECKMANN
#define CS_FEATURE_BECKMANN 1
#endif
#ifndef CS_FEATURE_ANISOTROPIC
#define CS_FEATURE_ANISOTROPIC 1
#endif
#ifndef CS_FEATURE_PLASTIC
#define CS_FEATURE_PLASTIC 1
#endif
#ifndef CS_FEATURE_PRINCIPLED
#define CS_FEATURE_PRINCIPLED 1
#endif
#ifndef CS_FEATURE_ENVMAP
#define CS_FEATURE_ENVMAP CS_FEATURE_ENV_LIGHT /* on with environments, unless told */
#endif
#if CS_FEATURE_ENVMAP && !CS_FEATURE_ENV_LIGHT
#error "FEATURE_ENVMAP is an environment light (FEATURE_ENV_LIGHT)"
#endif
#if CS_FEATURE_NORMAL_MAPS && !CS_FEATURE_TEXTURES
#error "FEATURE_NORMAL_MAPS reads its normals through the texture code (FEATURE_TEXTURES)"
#endif
#if CS_FEATURE_ANISOTROPIC && !CS_FEATURE_TEXTURES
#error "FEATURE_ANISOTROPIC takes its tangents from the texture coordinates (FEATURE_TEXTURES)"
#endif
#if CS_FEATURE_PRINCIPLED && !CS_FEATURE_ROUGH
#error "FEATURE_PRINCIPLED samples its lobes as the rough types do (FEATURE_ROUGH)"
#endif
/* a Scattering's diffuse part may sit under a coat (materials.h, coat_transmittance): a plastic's,
   or the principled BSDF's Schlick factor */
#define CS_COATED (CS_FEATURE_PLASTIC || CS_FEATURE_PRINCIPLED)
/* a Surface carries dp/du and dp/dv: normal and bump maps, anisotropic roughness */
#define CS_SURFACE_TANGENTS (CS_FEATURE_NORMAL_MAPS || CS_FEATURE_ANISOTROPIC)

/* specular surfaces of any kind: eye rays may branch, and caustic photons exist */
#define CS_FEATURE_SPECULAR (CS_FEATURE_DIELECTRIC || CS_FEATURE_CONDUCTOR || CS_FEATURE_MIXTURE || CS_FEATURE_PLASTIC || CS_FEATURE_PRINCIPLED)

#endif
