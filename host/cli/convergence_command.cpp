// convergence_command.cpp - `caustic bench convergence SCENE --algos a,b --time SEC --reference
// REF`: each algorithm gets the same time budget on the same device; the error against the
// reference is logged over time (error computation excluded) into one CSV, and gnuplot draws
// relMSE against time on log-log axes, one line per algorithm, with reference slopes of N^-1
// (an unbiased estimator's variance) and N^-2/3 (the progressive photon mappers' best rate).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "commands.h"
#include "render/error_log.h"
#include "render/image_io.h"
#include "render/session.h"
#include "common/input_error.h"
#include "common/output_file.h"

namespace caustic {

namespace {

// A gnuplot title: quotes escaped, broken at spaces into lines of at most `width` characters (a
// title with a long device name ran past the plot's edges).
std::string plot_title(const std::string& title, size_t width = 72) {
    std::string out, line, word;
    auto flush_word = [&] {
        if (word.empty()) return;
        if (!line.empty() && line.size() + 1 + word.size() > width) {
            out += (out.empty() ? "" : "\\n") + line;
            line.clear();
        }
        line += (line.empty() ? "" : " ") + word;
        word.clear();
    };
    for (char c : title) {
        if (c == ' ') flush_word();
        else if (c == '"' || c == '\\') word += std::string("\\") + c;
        else word += c;
    }
    flush_word();
    if (!line.empty()) out += (out.empty() ? "" : "\\n") + line;
    return out;
}

// The plot's two files, PREFIX.svg and PREFIX.png, claimed before any work.
struct PlotFiles {
    explicit PlotFiles(const std::string& prefix) : svg(prefix + ".svg"), png(prefix + ".png"), script(prefix + ".gp") {}
    OutputFile svg, png, script;  // the gnuplot script is never committed: removed at the end
};

// Draws the plot files from the CSV (algorithm, seconds, ..., relmse in column 8).
bool plot_convergence(const std::string& csv_path, PlotFiles& files, const std::string& title, const std::vector<std::string>& algos,
                      double t0_ref, double e0_ref) {
    // the plot: one data block per algorithm, selected by a column filter
    const std::string& gp = files.script.temp_path();
    {
        std::ofstream g(gp);
        g << "set datafile separator ','\nset logscale xy\nset key top right\nset grid\nset format x '%g'\nset format y '%g'\n"
          << "set xlabel 'seconds (kernel compilation excluded)'\nset ylabel 'relMSE'\n"
          << "set title \"" << plot_title(title) << "\" noenhanced\n";
        // reference slopes through the first algorithm's first point
        g << "t0 = " << (t0_ref > 0 ? t0_ref : 1.0) << "; e0 = " << (e0_ref > 0 ? e0_ref : 1.0) << "\n";
        g << "f1(x) = e0 * (x / t0)**(-1.0)\nf23(x) = e0 * (x / t0)**(-2.0/3.0)\n";
        for (const char* term : {"svg size 800,560 dynamic background rgb 'white'", "pngcairo size 800,560"}) {
            const OutputFile& f = std::string(term).rfind("svg", 0) == 0 ? files.svg : files.png;
            g << "set terminal " << term << "\nset output '" << f.temp_path() << "'\nplot ";
            for (size_t i = 0; i < algos.size(); ++i)
                g << "'" << csv_path << "' using 2:(strcol(1) eq '" << algos[i] << "' ? $8 : 1/0) with linespoints title '" << algos[i] << "' noenhanced, ";
            g << "f1(x) with lines dashtype 2 lc rgb 'gray40' title 'N^{-1}', f23(x) with lines dashtype 3 lc rgb 'gray60' title 'N^{-2/3}'\n";
        }
    }
    std::string run = "gnuplot '" + gp + "' 2>&1";
    if (std::system(run.c_str()) != 0) {
        std::cerr << "caustic: error: gnuplot failed (installed by scripts/install-deps.sh as gnuplot-nox)\n";
        return false;
    }
    files.svg.commit();
    files.png.commit();
    return true;
}

// --replot: the plot of an existing CSV (e.g. one made on a machine without gnuplot).
int replot(const ConvergenceCommand& cmd) {
    std::string csv_path = cmd.output + ".csv";
    PlotFiles files(cmd.output);
    std::ifstream in(csv_path);
    if (!in) throw InputError(csv_path, 0, "cannot read (--replot draws PREFIX.csv given by --out PREFIX)");
    std::string line;
    std::getline(in, line);
    std::vector<std::string> algos;
    double t0 = 0, e0 = 0;
    int row = 0;
    while (std::getline(in, line)) {
        std::vector<std::string> f;
        std::stringstream ls(line);
        std::string cell;
        while (std::getline(ls, cell, ',')) f.push_back(cell);
        if (f.size() < 8) throw InputError(csv_path, row + 2, "expected 10 columns");
        if (std::find(algos.begin(), algos.end(), f[0]) == algos.end()) algos.push_back(f[0]);
        if (row++ == 1) { t0 = std::atof(f[1].c_str()); e0 = std::atof(f[7].c_str()); }
    }
    std::string title = cmd.title.empty() ? cmd.output : cmd.title;
    if (!plot_convergence(csv_path, files, title, algos, t0, e0)) return 1;
    printf("wrote %s.svg, %s.png\n", cmd.output.c_str(), cmd.output.c_str());
    return 0;
}

}  // namespace

int run_convergence(const ConvergenceCommand& cmd) {
    if (cmd.replot) return replot(cmd);
    if (cmd.reference.empty()) throw InputError("bench convergence", 0, "needs --reference REF.exr (e.g. a long path-traced render)");
    if (!(cmd.seconds > 0)) throw InputError("bench convergence", 0, "--time must be positive");
    Image ref = read_image(cmd.reference);
    auto meta = read_exr_metadata(cmd.reference);
    if (meta.count("caustic.seed") && meta["caustic.seed"] == std::to_string(cmd.seed))
        std::cerr << "caustic: warning: the reference was rendered with the same seed (" << cmd.seed
                  << "): its samples are the ones being measured; render it with another --seed\n";
    Scene scene = load_scene_with_defines(cmd.scene, cmd.defines);
    std::vector<std::string> algos;
    std::stringstream ss(cmd.algos.empty() ? reference_algorithm().name + "," + default_algorithm().name : cmd.algos);
    std::string a;
    while (std::getline(ss, a, ','))
        if (!a.empty()) {
            const AlgorithmInfo& info = require_algorithm(a);
            for (const auto& w : check_params(info, scene.integrator_params, scene.integrator_param_lines)) std::cerr << w << "\n";
            algos.push_back(info.name);
        }
    if (algos.empty()) throw InputError("--algos", 0, "name at least one algorithm");
    std::string prefix = cmd.output.empty() ? scene.name + "-convergence" : cmd.output;
    // every file written, claimed before any work
    std::string csv_path = prefix + ".csv";
    OutputFile csv_file(csv_path);
    PlotFiles plot_files(prefix);
    OutputFile reference_png;
    std::map<std::string, std::vector<OutputFile>> images;  // --save-images: each algorithm's .exr and .png
    if (cmd.save_images) {
        reference_png = OutputFile(prefix + "-reference.png");  // beside the equal-time images
        for (const auto& algo : algos)
            for (const char* ext : {".exr", ".png"}) images[algo].emplace_back(prefix + "-" + algo + ext);
    }
    if (cmd.save_images) write_image(reference_png, ref, {}, 0);
    std::ofstream all(csv_file.temp_path());
    if (!all) throw InputError(csv_path, 0, "cannot write");
    all << "algorithm,seconds,passes,photons,spp,radius,rmse,relmse,mape,smape\n";
    SessionOptions so;
    so.backend = cmd.backend;
    so.device = cmd.device;
    so.cache_dir = resolve_cache_dir(cmd.kernel_cache);
    std::string device_name;
    double t0_ref = 0, e0_ref = 0;
    for (const auto& algo : algos) {
        RenderSettings s;
        s.set_algorithm(algo);
        s.width = ref.width;
        s.height = ref.height;
        s.spp = 1u << 30;
        s.seed = cmd.seed;
        s.params = scene.integrator_params;
        s.max_depth = resolve_max_depth(s.algo(), scene.integrator_params);
        RenderSession session(scene, s, so);
        device_name = std::string(backend_name(session.device().info().backend)) + " / " + session.device().info().name;
        std::cerr << "bench convergence: " << algo << " on " << device_name << " for " << cmd.seconds << " s\n";
        session.prepare();
        ErrorLog log(ref, "");
        Integrator& integ = session.integrator();
        auto t0 = std::chrono::steady_clock::now();
        for (;;) {
            integ.iterate();
            session.device().finish();
            double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() - log.excluded_seconds();
            bool last = t >= cmd.seconds || integ.done();
            log.maybe_log(t, integ, last);
            if (last) break;
        }
        for (const auto& r : log.rows())
            all << algo << "," << r.seconds << "," << r.p.passes << "," << r.p.photons << "," << r.p.spp << "," << r.p.radius << ","
                << r.m.rmse << "," << r.m.relmse << "," << r.m.mape << "," << r.m.smape << "\n";
        if (t0_ref == 0 && log.rows().size() > 1) { t0_ref = log.rows()[1].seconds; e0_ref = log.rows()[1].m.relmse; }
        if (cmd.save_images) {
            Progress p = integ.progress();
            std::map<std::string, std::string> meta = {{"caustic.algorithm", algo}, {"caustic.spp", std::to_string(p.spp)},
                                                       {"caustic.seconds", std::to_string(log.rows().back().seconds)}};
            for (OutputFile& f : images[algo]) write_image(f, integ.image(), meta, 0);
        }
        const auto& last = log.rows().back();
        printf("%-10s %8.3f s  %8llu spp  relMSE %.6g  rmse %.6g\n", algo.c_str(), last.seconds, (unsigned long long)last.p.spp,
               last.m.relmse, last.m.rmse);
    }
    all.close();
    if (!all) throw std::runtime_error("cannot write " + csv_path);
    csv_file.commit();
    if (!plot_convergence(csv_path, plot_files, scene.name + ": relMSE against time on " + device_name, algos, t0_ref, e0_ref)) return 1;
    printf("wrote %s, %s.svg, %s.png\n", csv_path.c_str(), prefix.c_str(), prefix.c_str());
    return 0;
}

}  // namespace caustic
