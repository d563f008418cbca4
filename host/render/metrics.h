// metrics.h - image error metrics exactly as shared/CLI.md defines them (over all pixels and
// the three channels; x the image, r the reference).
#pragma once
#include "image_io.h"

namespace caustic {

struct ErrorMetrics {
    double rmse = 0, relmse = 0, mape = 0, smape = 0, psnr = 0;
};
ErrorMetrics compute_metrics(const Image& x, const Image& ref);  // sizes must match
// False-colour map of the per-pixel relative squared error (mean over channels), log-scaled.
Image error_map(const Image& x, const Image& ref);

}  // namespace caustic
