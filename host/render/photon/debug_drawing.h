// debug_drawing.h - what the debug views draw with, on the host: a device-space point's pixel
// (the pinhole of camera_ray), a dimmed copy of the image, a pixel set, a heat colour, a 3D
// segment.
#pragma once
#include <algorithm>
#include <cmath>

#include "render/image_io.h"
#include "common/prelude_cpp.h"
#include "cl/features.h"
#include "cl/types.h"
#include "cl/ray.h"
#include "cl/surface.h"

namespace caustic {
namespace debug_drawing {

// The film pixel that device-space point p projects to (the pinhole of camera_ray), or false.
inline bool project(const SceneInfo& si, float3 p, int* px, int* py) {
    float vx = p.x - si.cam_origin.x, vy = p.y - si.cam_origin.y, vz = p.z - si.cam_origin.z;
    float x = vx * si.cam_left.x + vy * si.cam_left.y + vz * si.cam_left.z;
    float y = vx * si.cam_up.x + vy * si.cam_up.y + vz * si.cam_up.z;
    float z = vx * si.cam_forward.x + vy * si.cam_forward.y + vz * si.cam_forward.z;
    if (!(z > 0.0f)) return false;
    float fx = 0.5f * (1.0f - x / z / si.cam_params.x), fy = 0.5f * (1.0f - y / z / si.cam_params.y);
    if (!(fx >= 0.0f && fx < 1.0f && fy >= 0.0f && fy < 1.0f)) return false;
    *px = (int)(fx * si.width);
    *py = (int)(fy * si.height);
    return true;
}

inline Image dimmed(const Image& img, float f) {
    Image out = img;
    for (float& v : out.rgb) v *= f;
    return out;
}

inline void put(Image& img, size_t pixel, float r, float g, float b) {
    img.rgb[3 * pixel] = r;
    img.rgb[3 * pixel + 1] = g;
    img.rgb[3 * pixel + 2] = b;
}

// blue -> green -> red for t in [0, 1]
inline void heat(Image& img, size_t pixel, double t) {
    t = std::clamp(t, 0.0, 1.0);
    put(img, pixel, (float)std::clamp(2.0 * t - 1.0, 0.0, 1.0), (float)(1.0 - std::fabs(2.0 * t - 1.0)),
        (float)std::clamp(1.0 - 2.0 * t, 0.0, 1.0));
}


// Draws the 3D segment a-b into img (sampled along its length, so whatever part projects into
// the film is drawn, clipped by project()).
inline void draw_segment(Image& img, const SceneInfo& si, float3 a, float3 b, float r, float g, float bl) {
    const int steps = 4 * std::max(si.width, si.height);
    for (int i = 0; i <= steps; ++i) {
        float t = (float)i / steps;
        float3 p{a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t, a.z + (b.z - a.z) * t};
        int px, py;
        if (project(si, p, &px, &py)) put(img, (size_t)py * si.width + px, r, g, bl);
    }
}

}  // namespace debug_drawing
}  // namespace caustic
