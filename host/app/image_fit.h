// image_fit.h - where the preview draws an image of w x h pixels in a window of ww x wh (fitted,
// aspect kept, centred), and which image pixel a window point falls on (the gather view's
// cursor). Header-only: the window and the unit tests share it.
#pragma once
#include <algorithm>
#include <cmath>

namespace caustic {

struct ImageFit {
    double scale = 1, x0 = 0, y0 = 0;  // window units per image pixel; the image's top left
};

inline ImageFit fit_image(int w, int h, double ww, double wh) {
    ImageFit f;
    if (w <= 0 || h <= 0) return f;
    f.scale = std::min(ww / w, wh / h);
    f.x0 = 0.5 * (ww - w * f.scale);
    f.y0 = 0.5 * (wh - h * f.scale);
    return f;
}

// The pixel under window point (x, y), or false when the point is outside the image.
inline bool window_to_pixel(const ImageFit& f, int w, int h, double x, double y, int* px, int* py) {
    if (!(f.scale > 0)) return false;
    double u = std::floor((x - f.x0) / f.scale), v = std::floor((y - f.y0) / f.scale);
    if (u < 0 || v < 0 || u >= w || v >= h) return false;
    *px = (int)u;
    *py = (int)v;
    return true;
}

}  // namespace caustic
