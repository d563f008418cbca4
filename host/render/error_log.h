// error_log.h - the error against a reference, sampled while rendering (render --error-log, and
// bench convergence): CSV columns seconds, passes, photons, spp, radius, rmse, relmse, mape,
// smape. Samples are spaced geometrically in time; the time spent computing errors is excluded
// from the seconds logged.
#pragma once
#include <chrono>
#include <fstream>
#include <string>

#include "common/output_file.h"
#include "integrator.h"
#include "metrics.h"

namespace caustic {

class ErrorLog {
public:
    // csv_path may be empty (keep the rows in memory only), else it is claimed at once and written
    // by finish(); prefix: extra leading columns.
    ErrorLog(const Image& reference, const std::string& csv_path, const std::string& header_prefix = "",
             const std::string& row_prefix = "");
    // Call after every iteration with the render clock (errors excluded); logs when due.
    void maybe_log(double seconds, Integrator& integ, bool force = false);
    bool due(double seconds) const { return seconds >= next_; }  // a row is due at this time
    double excluded_seconds() const { return excluded_; }
    void finish();  // the CSV complete: renamed into place
    struct Row { double seconds; Progress p; ErrorMetrics m; };
    const std::vector<Row>& rows() const { return rows_; }
private:
    Image reference_;
    OutputStream csv_;
    std::string row_prefix_;
    double next_ = 0, excluded_ = 0;
    std::vector<Row> rows_;
};

// Checks that an image matches the reference's size (InputError otherwise).
void check_reference_size(const Image& reference, const std::string& path, int width, int height);

}  // namespace caustic
