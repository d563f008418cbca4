#include "surface_pick.h"

#include "common/prelude_cpp.h"
#include "cl/bvh.h"
#include "cl/camera.h"
#include "cl/scene_refs.h"
#include "cl/textures.h"

namespace caustic {

SurfacePick pick_surface(const GpuScene& g, int px, int py) {
    SurfacePick out;
    if (px < 0 || py < 0 || px >= g.info.width || py >= g.info.height) return out;
    SceneRefs sr;
    sr.info = &g.info;
#define CS_PICK_ARRAY_(T, name) sr.name = g.name.data();
    CS_SCENE_ARRAYS(CS_PICK_ARRAY_)
#undef CS_PICK_ARRAY_
    // the pixel's centre through the lens's centre
    Ray r = camera_ray(g.info, ((float)px + 0.5f) / (float)g.info.width, ((float)py + 0.5f) / (float)g.info.height, 0.5f, 0.5f);
    Hit h;
    // a masked surface is met as the render's first sample of the pixel meets it
    if (!scene_closest_hit(sr, r, &h, rng_bounce_key(rng_stream(0u, (uint32_t)(py * g.info.width + px), 0u), 1, DIM_MASK)))
        return out;
    Surface s = scene_hit_surface(sr, r, h);
    out.hit = true;
    out.shape = s.shape;
    out.material = g.shapes[s.shape].material;
    out.distance = h.t;
    return out;
}

}  // namespace caustic
