// metrics.h - image error metrics exactly as docs/cli.md defines them (over all pixels and
// the three channels; x the image, r the reference).
#pragma once
#include "image_io.h"

namespace caustic {

struct ErrorMetrics {
    double rmse = 0, relmse = 0, mape = 0, smape = 0, psnr = 0;
};
// Sizes must match. PSNR's peak is max(ref) unless peak > 0 is given.
ErrorMetrics compute_metrics(const Image& x, const Image& ref, double peak = 0);
// False-colour map of the per-pixel relative squared error (mean over channels), log-scaled from
// 1e-6 (blue) through 1e-3 (green) to 1 (red); with legend, a colour bar with those values is
// added below the image.
Image error_map(const Image& x, const Image& ref, bool legend = false);

}  // namespace caustic
