/* types.h - the structs shared by host and device. Only float4 and 32-bit scalars, so the layout
   is the same in OpenCL, CUDA and C++ (host/device/layout_check.cpp asserts sizes and offsets).
   Integers stored in a float4's w travel as bit patterns (cs_as_float / cs_as_int). */
#ifndef CS_TYPES_H
#define CS_TYPES_H

/* BVH node: both children's boxes, so one fetch decides which children a ray enters.
   lmin.w / rmin.w: the child reference, as int bits: >= 0 an interior node's index; < 0 a leaf,
   ~(first primitive << BVH_LEAF_COUNT_BITS | (count - 1)), so reaching a leaf costs no fetch.
   lmax.w / rmax.w: unused (0). The root is node 0 and always interior. */
#define BVH_LEAF_COUNT_BITS 3
typedef struct {
    float4 lmin, lmax, rmin, rmax;
} BvhNode;

#define PRIM_TRIANGLE 0
#define PRIM_SPHERE 1
#define PRIM_DISK 2
#define PRIM_INSTANCE 3
/* One primitive in BVH leaf order, 48 bytes.
   triangle: a, b, c = the vertices;  sphere: a = centre, b.x = radius;
   disk: a = centre, b = U axis, c = V axis (the disk is centre + s U + t V, s^2 + t^2 <= 1).
   a.w = shape index, b.w = PRIM_* kind, c.w = the primitive's id in load order (all int bits).
   instance (FEATURE_INSTANCES, in the top-level BVH only): a, b = its box's corners, a.w = -1,
   c.w = its index in instances[]. A shapegroup's primitives follow the top level's, in their own
   space, under their own BVH (Instance.root). */
typedef struct {
    float4 a, b, c;
} Prim;

/* Per-triangle vertex normals, indexed by primitive id (only with FEATURE_VERTEX_NORMALS). */
typedef struct {
    float4 n0, n1, n2;
} PrimNormals;

/* Per-triangle texture coordinates, indexed by primitive id (only with FEATURE_TEXTURES):
   uv01 = (u0, v0, u1, v1), uv2 = (u2, v2, 0, 0). */
typedef struct {
    float4 uv01, uv2;
} PrimUVs;

#define SHAPE_FLIP_NORMALS 1
#define SHAPE_VERTEX_NORMALS 2
#define SHAPE_UVS 4 /* uvs[] holds the shape's entries: a mesh's texture coordinates (without them
                       a triangle's uv is (b1, b2)), a sphere's object frame; only with textures */
#define SHAPE_IN_GROUP 8 /* a shapegroup's member: its primitives lie in the group's space */
#define SHAPE_MASKED 16  /* its material has a mask (cl/masks.h): a traversal reads its opacity */
typedef struct {
    int material;
    int flags;
    int light_first; /* index of the shape's first area light, or -1 when it emits nothing */
    int radiance_texture; /* textures[] entry of its emitted radiance, or -1 for radiance below */
    float4 radiance; /* area emission (front side only) */
} Shape;

#define MAT_DIFFUSE 0
#define MAT_CONDUCTOR 1
#define MAT_DIELECTRIC 2
#define MAT_THINDIELECTRIC 3
#define MAT_MIXTURE 4
#define MAT_ROUGHCONDUCTOR 5
#define MAT_ROUGHDIELECTRIC 6
#define MAT_PLASTIC 7
#define MAT_ROUGHPLASTIC 8
#define MAT_PRINCIPLED 9 /* its parameters' places in a Material: principled.h */
/* A roughplastic coat's transmittance 1 - R(mu) against mu = cos theta, tabulated at mu = i / (SIZE
   - 1), Mitsuba's resolution; and the coat codes a Scattering and a hit point carry (materials.h):
   0 no coat, a smooth coat's relative eta (at most 3.5: the loader's limit), COAT_PRINCIPLED
   (3.625: principled.h) the principled BSDF's Schlick factor, COAT_ROUGH + i rough
   table i; read back through coat_is_rough and coat_table (materials.h), which allow for the
   rounding of a hit point's normal length */
#define COAT_TABLE_SIZE 64
#define COAT_ROUGH 4.0f
#define MICROFACET_GGX 0
#define MICROFACET_BECKMANN 1
typedef struct {
    int type;
    int twosided;
    float int_ior;
    float ext_ior;
    float4 diffuse;  /* diffuse reflectance; mixture: rho_d; rough types: w = alpha_u; principled:
                        base_color (its other parameters' places: principled.h) */
    float4 specular; /* conductor / dielectric specular reflectance; mixture: rho_s */
    float4 transmit; /* dielectric specular transmittance; mixture: rho_t; roughplastic: w = the
                        index of its coat's transmittance table (int bits; coat_transmittance),
                        x = the coat's transmittance towards the viewer, which surface_shade
                        looks up (material_for_view): 0 in a Material not fetched so */
    /* textured parameters: textures[] entries, or -1 for the constant above */
    int reflectance_texture; /* diffuse: the reflectance (diffuse.xyz) */
    int specular_texture;    /* conductor, dielectric: specular_reflectance (specular) */
    int transmit_texture;    /* dielectric: specular_transmittance (transmit) */
    int alpha_texture;       /* rough types: alpha_u (diffuse.w), from the texture's luminance */
    /* normalmap or bumpmap (Mitsuba 3's, wrapping this material): the textures[] entry of its
       tangent-space normals or of its heights, or -1; NORMAL_MAP_* flags; a bump map's scale */
    int normal_texture;
    int normal_flags;
    float bump_scale;
    /* mask (Mitsuba 3's, wrapping this material): the surface is there with probability opacity,
       from opacity_texture's luminance when that is >= 0; 1 and -1 without a mask (cl/masks.h) */
    float opacity;
    int opacity_texture;
    /* rough types: the microfacet distribution (MICROFACET_GGX or MICROFACET_BECKMANN), the
       roughness alpha_v along the shading frame's second tangent and its texture (-1: the
       constant; alpha_texture's own where alpha_u and alpha_v are one texture) */
    int distribution;
    float alpha_v;
    int alpha_v_texture;
    /* conductor, roughconductor: the complex index of refraction eta + i k (Mitsuba's eta and k,
       or its named material's); eta.w 1 where there is one, 0 for the perfect mirror (material
       "none": Fresnel reflectance 1 at every angle) */
    float4 eta, k;
    int eta_texture, k_texture; /* conductors: eta and k as textures (textures[] entries), or -1 */
    /* plastic (Mitsuba 3's: a smooth dielectric coat of int_ior / ext_ior over a diffuse base)
       and roughplastic (the coat rough): whether the base's internal reflections are nonlinear in
       its reflectance, and the coat's diffuse reflectance seen from inside (plastic:
       fresnel_diffuse_reflectance(1 / eta); roughplastic: integrated over its microfacets) */
    int coat_nonlinear;
    float coat_fdr_int;
} Material;

#define NORMAL_MAP_FLIP_INVALID 1 /* flip_invalid_normals: mirror a normal the viewer is behind */
#define NORMAL_MAP_SHADOWING 2    /* use_shadowing_function: Estevez et al.'s shadowing term */
#define NORMAL_MAP_BUMP 4         /* the texture holds heights (bumpmap), not normals */

#define TEX_BITMAP 0
#define TEX_CHECKERBOARD 1
#define TEX_WRAP_REPEAT 0
#define TEX_WRAP_MIRROR 1
#define TEX_WRAP_CLAMP 2
/* A texture (Mitsuba 3's bitmap and checkerboard), looked up at uv' = (to_u . (u, v, 1),
   to_v . (u, v, 1)). A bitmap's texels start at texels[offset], top row first: one word a texel
   (RGBA8) when rgba8, else four (RGBA float32 bits). In a scene with textures the texels array
   opens with TEXEL_SRGB_TABLE_SIZE words: the linear value of each 8-bit sRGB code (float bits),
   so that a kernel decodes a texel by a lookup, not three pow()s. */
#define TEXEL_SRGB_TABLE_SIZE 256
typedef struct {
    int type, width, height, offset;
    int rgba8, srgb, bilinear, wrap;
    float4 to_u, to_v;
    float4 color0, color1; /* checkerboard */
} Texture;

#define LIGHT_AREA 0
#define LIGHT_POINT 1
#define LIGHT_SPOT 2
#define LIGHT_DIRECTIONAL 3
/* A light. Area lights: one entry per emitting primitive (prim = its index in leaf order); one
   whose radiance is a texture may have a sampling grid (cl/lights.h): grid_n^2 cells of its
   sample space whose tables start at light_cdf[grid_offset], or grid_offset = -1 (sampled
   uniformly by area).
   point/spot: position; spot: axis = beam direction, params = (cos cutoff, cutoff, beam width);
   directional: axis = direction of travel. power: for the light-selection cdf. */
typedef struct {
    int type;
    int prim;
    float area;
    float power;
    int grid_offset;
    int grid_n;
    int pad0, pad1;
    float4 position;
    float4 axis;
    float4 intensity; /* W/sr (point, spot), W/m^2 (directional), radiance (area; a textured
                         light's mean over its primitive) */
    float4 params;
} Light;

/* Everything a kernel needs that is not an array. */
typedef struct {
    float4 cam_origin;
    float4 cam_left;   /* camera frame (Mitsuba: +x left, +y up, +z forward) */
    float4 cam_up;
    float4 cam_forward;
    float4 cam_params; /* tan(half fov x), tan(half fov y), near clip, aperture radius */
    float4 cam_params2; /* focus distance, thin lens (1) or pinhole (0), far clip, - */
    float4 env_radiance;
    float4 bounds_min;
    float4 bounds_max;
    int width, height, num_prims, num_nodes;
    int num_lights, num_area_lights, num_delta_lights, max_depth;
    float total_light_power, pad0, pad1, pad2;
    /* the environment map (cl/envmap.h), with env_radiance its mean radiance: its texture
       (textures[] entry, or -1: the environment is env_radiance everywhere), the offset of its
       sampling tables in light_cdf, its scale, and the rows of its world-to-map rotation */
    int env_texture, env_table;
    float env_scale;
    /* the roughplastic coats' transmittance tables in light_cdf: COAT_TABLE_SIZE floats each,
       table i at coat_tables + COAT_TABLE_SIZE i (-1: none) */
    int coat_tables;
    float4 env_frame[3];
} SceneInfo;

/* A closest hit: t, the primitive (leaf order) and its parametric coordinates, and the instance
   whose group holds the primitive (-1: none). */
typedef struct {
    float t, u, v;
    int prim;
    int inst;
} Hit;

/* An instance of a shapegroup (FEATURE_INSTANCES): the rows of its world-to-group transform
   (x_group = (row . (x, 1)) per row) and of its group-to-world one, and the group's BVH root. */
typedef struct {
    float4 to_group[3];
    float4 to_world[3];
    int root;
    int pad0, pad1, pad2;
} Instance;

/* A ray in a buffer (the ray benchmark): o.w = tmin, d.w = tmax. */
typedef struct {
    float4 o, d;
} RayRecord;

#endif
