#include "metrics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace caustic {

ErrorMetrics compute_metrics(const Image& x, const Image& r) {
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
    m.psnr = mse > 0 ? 10.0 * std::log10(maxr * maxr / mse) : INFINITY;
    return m;
}

Image error_map(const Image& x, const Image& r) {
    if (x.width != r.width || x.height != r.height) throw std::invalid_argument("image sizes differ");
    Image out{x.width, x.height, std::vector<float>(x.rgb.size())};
    for (size_t p = 0; p < (size_t)x.width * x.height; ++p) {
        double e = 0;
        for (int c = 0; c < 3; ++c) {
            double d = x.rgb[3 * p + c] - r.rgb[3 * p + c], b = r.rgb[3 * p + c];
            e += d * d / (b * b + 0.01) / 3.0;
        }
        // 1e-6 .. 1 on a log scale, blue -> green -> red
        double t = std::clamp((std::log10(std::max(e, 1e-12)) + 6.0) / 6.0, 0.0, 1.0);
        out.rgb[3 * p] = (float)std::clamp(2.0 * t - 1.0, 0.0, 1.0);
        out.rgb[3 * p + 1] = (float)(1.0 - std::fabs(2.0 * t - 1.0));
        out.rgb[3 * p + 2] = (float)std::clamp(1.0 - 2.0 * t, 0.0, 1.0);
    }
    return out;
}

}  // namespace caustic
