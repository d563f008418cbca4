#include "error_log.h"

#include "common/input_error.h"

namespace caustic {

ErrorLog::ErrorLog(const Image& reference, const std::string& csv_path, const std::string& header_prefix,
                   const std::string& row_prefix)
    : reference_(reference), row_prefix_(row_prefix) {
    if (!csv_path.empty()) {
        csv_ = OutputStream(csv_path);  // claimed now, before the render
        csv_ << header_prefix << "seconds,passes,photons,spp,radius,rmse,relmse,mape,smape\n";
    }
}

void ErrorLog::finish() { csv_.close(); }

void ErrorLog::maybe_log(double seconds, Integrator& integ, bool force) {
    if (!force && seconds < next_) return;
    auto t0 = std::chrono::steady_clock::now();
    Progress p = integ.progress();
    ErrorMetrics m = compute_metrics(integ.image(), reference_);
    rows_.push_back({seconds, p, m});
    if (csv_) {
        csv_ << row_prefix_ << seconds << "," << p.passes << "," << p.photons << "," << p.spp << "," << p.radius << ","
             << m.rmse << "," << m.relmse << "," << m.mape << "," << m.smape << "\n";
    }
    next_ = std::max(seconds * 1.2, seconds + 0.05);
    excluded_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void check_reference_size(const Image& reference, const std::string& path, int width, int height) {
    if (reference.width != width || reference.height != height)
        throw InputError(path, 0, "the reference is " + std::to_string(reference.width) + "x" + std::to_string(reference.height) +
                                      ", the render " + std::to_string(width) + "x" + std::to_string(height));
}

}  // namespace caustic
