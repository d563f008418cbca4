// surface_pick.h - what a pixel of the film shows first: the camera ray through its centre traced
// on the host through the kernels' own code (cl/, compiled as C++), so that the answer is the
// surface the render sees there. The preview names the material under the cursor with it.
#pragma once
#include "scene/gpu_scene.h"

namespace caustic {

struct SurfacePick {
    bool hit = false;
    int shape = -1;       // Scene::shapes index (GpuScene::shapes is the same list)
    int material = -1;    // Scene::materials index
    double distance = 0;  // along the camera ray
};

// Pixel (px, py) of the film the GpuScene was flattened for (0, 0: top left).
SurfacePick pick_surface(const GpuScene& g, int px, int py);

}  // namespace caustic
