#include "metrics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#include <stb_easy_font.h>
#pragma GCC diagnostic pop

namespace caustic {

ErrorMetrics compute_metrics(const Image& x, const Image& r, double peak) {
    if (x.width != r.width || x.height != r.height) throw std::invalid_argument("image sizes differ");
    ErrorMetrics m;
    double se = 0, rel = 0, ape = 0, sape = 0, maxr = 0;
    size_t n = x.rgb.size();
    for (size_t i = 0; i < n; ++i) {
        double a = x.rgb[i], b = r.rgb[i], d = a - b;
        se += d * d;
        rel += d * d / (b * b + 0.01);
        ape += std::fabs(d) / (b + 0.01);
        sape += std::fabs(d) / (std::fabs(a) + std::fabs(b) + 0.01);
        maxr = std::max(maxr, b);
    }
    double mse = n ? se / n : 0;
    m.rmse = std::sqrt(mse);
    m.relmse = n ? rel / n : 0;
    m.mape = n ? ape / n : 0;
    m.smape = n ? sape / n : 0;
    if (peak > 0) maxr = peak;
    m.psnr = mse > 0 ? 10.0 * std::log10(maxr * maxr / mse) : INFINITY;
    return m;
}

namespace {

// 0..1 (1e-6 .. 1 on a log scale) to blue -> green -> red.
void error_colour(double t, float* rgb) {
    rgb[0] = (float)std::clamp(2.0 * t - 1.0, 0.0, 1.0);
    rgb[1] = (float)(1.0 - std::fabs(2.0 * t - 1.0));
    rgb[2] = (float)std::clamp(1.0 - 2.0 * t, 0.0, 1.0);
}

// Text in stb_easy_font's quads, scaled and filled into the image at (x, y) (top left).
void draw_label(Image& im, const std::string& text, int x, int y, int scale) {
    static char buffer[64 * 1024];
    std::string t = text;
    int quads = stb_easy_font_print(0, 0, t.data(), nullptr, buffer, sizeof buffer);
    const float* v = reinterpret_cast<const float*>(buffer);  // 4 vertices of (x, y, z, rgba) per quad
    for (int q = 0; q < quads; ++q) {
        const float* a = v + q * 16;
        int x0 = (int)a[0], y0 = (int)a[1], x1 = (int)a[8], y1 = (int)a[9];
        for (int py = y0 * scale; py < y1 * scale; ++py)
            for (int px = x0 * scale; px < x1 * scale; ++px) {
                int ix = x + px, iy = y + py;
                if (ix < 0 || iy < 0 || ix >= im.width || iy >= im.height) continue;
                for (int c = 0; c < 3; ++c) im.rgb[3 * ((size_t)iy * im.width + ix) + c] = 1.0f;
            }
    }
}

}  // namespace

Image error_map(const Image& x, const Image& r, bool legend) {
    if (x.width != r.width || x.height != r.height) throw std::invalid_argument("image sizes differ");
    // the legend: a colour bar and its values, at a text scale that stays readable on small maps
    const int scale = x.width >= 400 ? 2 : 1;
    const bool caption = x.width >= 160;
    const int band = legend ? (caption ? 34 : 24) * scale : 0;
    Image out{x.width, x.height + band, std::vector<float>((size_t)x.width * (x.height + band) * 3, 0.0f)};
    for (size_t p = 0; p < (size_t)x.width * x.height; ++p) {
        double e = 0;
        for (int c = 0; c < 3; ++c) {
            double d = x.rgb[3 * p + c] - r.rgb[3 * p + c], b = r.rgb[3 * p + c];
            e += d * d / (b * b + 0.01) / 3.0;
        }
        error_colour(std::clamp((std::log10(std::max(e, 1e-12)) + 6.0) / 6.0, 0.0, 1.0), &out.rgb[3 * p]);
    }
    if (legend) {
        int bar = 8 * scale, top = x.height + 2 * scale;
        for (int py = top; py < top + bar; ++py)
            for (int px = 0; px < x.width; ++px)
                error_colour(x.width > 1 ? (double)px / (x.width - 1) : 0.0, &out.rgb[3 * ((size_t)py * x.width + px)]);
        int ty = top + bar + 2 * scale;
        std::string lo = "1e-6", mid = "1e-3", hi = "1";
        draw_label(out, lo, 0, ty, scale);
        if (x.width >= 72) draw_label(out, mid, x.width / 2 - stb_easy_font_width(mid.data()) * scale / 2, ty, scale);
        draw_label(out, hi, x.width - stb_easy_font_width(hi.data()) * scale, ty, scale);
        if (caption) draw_label(out, "relative squared error (log scale)", 0, ty + 10 * scale, scale);
    }
    return out;
}

}  // namespace caustic
