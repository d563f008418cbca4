// unit_render_end.cpp - the end of a render in units, on the devices of one host
// (devices_render.cpp) or over the ranks of an MPI render (host/mpi/mpi_render.cpp): the devices
// that failed named, the last outputs and checkpoint written, the summary and --stats-json.
#include <cstring>
#include <iostream>
#include <sstream>

#include "render_report.h"

namespace caustic {

int finish_unit_render(const RenderCommand& cmd, PreparedRender& pr, UnitRenderEnd& end, OutputFile& stats_file,
                       const std::function<void(std::vector<std::string>& failed, std::vector<std::string>& checkpoint_failed)>& write_last) {
    Scene& scene = pr.scene;
    RenderSettings& settings = pr.settings;
    const Progress& p = end.progress;
    const std::vector<WorkerReport>& reports = end.reports;
    const bool interrupted = end.interrupted, timed = end.timed;
    size_t failed_workers = 0;
    for (const auto& r : reports) failed_workers += !r.failure.empty();
    // units (or chains) left unrendered with no stop asked for: devices failed and none was left
    // to take them, or every device failed
    const bool chains = end.plan.mean == FixedFilm::Mean::PerWeight;
    const char* what = chains ? " chains" : " units";
    const bool lost = failed_workers > 0 && !interrupted &&
                      (failed_workers == reports.size() || (!timed && end.units_done < end.plan.units));
    for (const auto& r : reports) {
        if (r.failure.empty()) continue;
        std::cerr << (lost ? "error: " : "warning: ") << r.device << " failed: " << r.failure;
        if (r.given_back)
            std::cerr << " (" << r.given_back << (r.given_back == 1 ? std::string(what).substr(0, std::strlen(what) - 1) : std::string(what))
                      << " given back to the others)";
        std::cerr << "\n";
    }
    if (lost && end.units_done < end.plan.units)
        std::cerr << "error: " << end.plan.units - end.units_done << " of " << end.plan.units << what
                  << " were not rendered: no device was left to take them\n";
    const bool nothing = end.units_done == 0;
    if (nothing && interrupted) {
        if (!cmd.quiet) std::cerr << "interrupted before the first unit: no output written\n";
        return 130;
    }
    if (interrupted && !cmd.quiet) std::cerr << "interrupted: writing what has accumulated\n";
    if (nothing && lost) {
        std::cerr << "caustic: error: no device is left and no unit was complete: no output written\n";
        return 1;
    }
    if (nothing && !cmd.no_warnings) std::cerr << "warning: no unit was complete: the image is empty\n";
    std::vector<std::string> failed, checkpoint_failed;
    write_last(failed, checkpoint_failed);
    failed.insert(failed.end(), checkpoint_failed.begin(), checkpoint_failed.end());

    std::ostringstream sum;
    sum.setf(std::ios::fixed);
    sum.precision(3);
    sum << "caustic render: " << scene.name << " " << settings.width << "x" << settings.height << ", " << end.name << ", " << p.spp
        << (end.plan.mean == FixedFilm::Mean::PerPixel ? " spp" : " passes") << " in " << end.units_done << " of "
        << end.plan.units << (end.plan.mean == FixedFilm::Mean::PerWeight ? " chains of up to " : " units of ")
        << end.plan.per_unit << ", " << end.where << "\n"
        << "  render                     " << end.elapsed << " s, " << p.rays << " rays, " << human_rate(end.elapsed > 0 ? p.rays / end.elapsed : 0)
        << "rays/s\n"
        << "  discarded samples          " << end.discarded << "\n";
    for (size_t i = 0; i < reports.size(); ++i) {
        const WorkerReport& r = reports[i];
        sum << "  worker " << i << "                   " << r.device << ": " << r.units.size() << " units, kernel build "
            << r.compile_seconds << " s" << (r.failure.empty() ? "" : ", failed: " + r.failure) << "\n";
    }
    for (const std::string& n : end.notes) sum << "  " << n << "\n";
    if (end.saturated)
        sum << "  warning: " << end.saturated << " pixel sums reached the fixed-point film's limit (4.29e9) and were held there\n";
    if (!reports.empty())
        for (const auto& line : reports.front().summary) sum << "  worker 0: " << line << "\n";
    if (!end.written_at.empty()) {
        sum << "  --write-every " << cmd.write_every << ": outputs also written after";
        for (size_t i = 0; i < end.written_at.size() && i < 8; ++i) sum << " " << end.written_at[i];
        if (end.written_at.size() > 8) sum << " ... " << end.written_at.back() << " (" << end.written_at.size() << " times)";
        sum << (end.plan.mean == FixedFilm::Mean::PerPixel ? " samples\n" : " passes\n");
    }
    if (!cmd.resume.empty()) {
        sum << "  resumed                    " << end.resumed_units << " units";
        if (end.resumed_chains) sum << " and " << end.resumed_chains << (end.resumed_chains == 1 ? " chain" : " chains") << " under way";
        sum << " from " << cmd.resume << "\n";
    }
    if (!cmd.checkpoint.empty() && checkpoint_failed.empty()) sum << "  checkpoint                 " << cmd.checkpoint << "\n";
    wrote_lines(sum, pr.outputs, failed);
    std::cout << sum.str();

    if (stats_file.claimed()) {
        std::ostringstream j;
        j << "{\n  \"scene\": \"" << json_escape(cmd.scene) << "\",\n  \"algorithm\": \"" << end.name << "\",\n"
          << "  \"width\": " << settings.width << ",\n  \"height\": " << settings.height << ",\n"
          << "  \"spp\": " << p.spp << ",\n  \"passes\": " << p.passes << ",\n"
          << "  \"units\": " << end.plan.units << ",\n  \"units_done\": " << end.units_done << ",\n"
          << "  \"unit_samples\": " << end.plan.per_unit << ",\n"
          << "  \"seed\": " << settings.seed << ",\n  \"seconds\": " << end.elapsed << ",\n"
          << "  \"rays\": " << p.rays << ",\n  \"discarded_samples\": " << end.discarded << ",\n"
          << "  \"saturated_sums\": " << end.saturated << ",\n"
          << "  \"interrupted\": " << (interrupted ? "true" : "false") << ",\n  \"devices\": [";
        for (size_t i = 0; i < reports.size(); ++i) {
            const WorkerReport& r = reports[i];
            j << (i ? "," : "") << "\n    {\"device\": \"" << json_escape(r.device) << "\", \"compile_seconds\": " << r.compile_seconds
              << ", \"rays\": " << r.rays << ", \"failure\": \"" << json_escape(r.failure) << "\", \"units\": [";
            for (size_t k = 0; k < r.units.size(); ++k) j << (k ? ", " : "") << r.units[k];
            j << "]}";
        }
        j << "\n  ],\n";
        end_stats_json(j, pr.outputs, stats_file, failed);
    }
    for (const auto& f : failed) std::cerr << "caustic: error: " << f << "\n";
    if (!failed.empty() || lost) return 1;
    return interrupted ? 130 : 0;
}

}  // namespace caustic
