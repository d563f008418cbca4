// compare_command.cpp - `caustic compare IMAGE REF [--map ERR.png] [--peak P]`.
#include <cmath>
#include <cstdio>

#include "commands.h"
#include "render/metrics.h"
#include "common/input_error.h"
#include "common/output_file.h"
#include "render/image_io.h"

namespace caustic {

int run_compare(const std::string& image, const std::string& reference, const std::string& map, double peak) {
    if (!(peak >= 0) || !std::isfinite(peak)) throw InputError("--peak", 0, "the PSNR peak must be a positive finite number");
    OutputFile map_file;
    if (!map.empty()) map_file = OutputFile(map);  // claimed before any work
    Image x = read_image(image), r = read_image(reference);
    if (x.width != r.width || x.height != r.height)
        throw InputError(image, 0, "size " + std::to_string(x.width) + "x" + std::to_string(x.height) + " differs from the reference's " +
                                       std::to_string(r.width) + "x" + std::to_string(r.height) + " (" + reference + ")");
    ErrorMetrics m = compute_metrics(x, r, peak);
    printf("rmse %.9g\nrelmse %.9g\nmape %.9g\nsmape %.9g\npsnr %.9g\n", m.rmse, m.relmse, m.mape, m.smape, m.psnr);
    if (!map.empty()) write_image(map_file, error_map(x, r, true), {}, 0.0);
    return 0;
}

}  // namespace caustic
