// commands.h - the `caustic` subcommands (docs/cli.md). Each returns the process exit code:
// 0 success, 1 runtime failure (device), 2 bad input or usage.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "app/render_options.h"
#include "common/output_file.h"

namespace caustic {

int run_render(const RenderCommand& cmd);

int run_devices();
// What a scene holds and skips, the algorithms, and one algorithm's parameters (algo; "": the
// scene's integrator) with the values the scene and -D give.
int run_info(const std::string& scene, const std::vector<std::string>& defines, const std::string& algo);

struct BenchCommand {
    std::string kind, scene;
    std::string backend = "all";
    std::string device;  // --device: an index within the backend or a name (cuda:0); "": the default
    int width = 480, height = 320, spp = 16;
    std::string camera;
    int repeats = 8;
    std::string csv;
    std::string kernel_cache;
    std::vector<std::string> defines;
};
int run_bench(const BenchCommand& cmd);

// `caustic bench tables`: the thesis's photon-map tables (host/cli/tables_command.cpp).
struct TablesCommand {
    std::string scene, algo, backend = "auto", tables, csv, kernel_cache;  // algo "": the first bench_tables_takes
    std::string device;  // --device: an index within the backend or a name (cuda:0); "": the default
    int width = 512, height = 512, k = 20, repeats = 5;
    long long photons = 262144;
    long long max_photons = 100000000;  // ppm, sppm: the photons each row runs to
    bool all_features = false;
    std::vector<std::string> defines;
};
int run_tables(const TablesCommand& cmd);
// The algorithms bench tables sweeps: those with a photon-map or hit-point structure.
bool bench_tables_takes(const AlgorithmInfo& algo);
// The progressive photon mappers' tables (tables_command.cpp): seconds to reach a tenth, two
// tenths ... of max_photons, by structure and photon policy; csv: --csv, claimed by run_tables.
int run_progressive_tables(const TablesCommand& cmd, OutputStream& csv);

// `caustic bench photons`: photon tracing and map building alone, by structure and photon
// count (host/cli/photons_command.cpp).
struct PhotonsBenchCommand {
    std::string scene, algo, backend = "auto", structures = "grid,kdtree,hashgrid", csv, kernel_cache;  // algo "": the first bench_photons_takes
    std::string device;  // as BenchCommand's
    int repeats = 5;
    long long photons = 262144;
    long long max_photons = 0;  // 0: --photons alone; else counts doubling from --photons to it
    bool all_features = false;
    std::vector<std::string> defines;
};
int run_photons_bench(const PhotonsBenchCommand& cmd);
// The algorithms bench photons times: those that build photon maps for a k-nearest search.
bool bench_photons_takes(const AlgorithmInfo& algo);

struct ConvergenceCommand {
    std::string scene, algos, reference, output, title;  // algos "": the reference and the default algorithm
    bool replot = false, save_images = false;
    double seconds = 10;
    std::string backend = "auto";
    std::string device;  // --device: an index within the backend or a name (cuda:0); "": the default
    uint32_t seed = 0;
    std::string kernel_cache;
    std::vector<std::string> defines;
};
int run_convergence(const ConvergenceCommand& cmd);

// peak: PSNR's peak value (0: max of the reference)
int run_compare(const std::string& image, const std::string& reference, const std::string& map, double peak);


}  // namespace caustic
