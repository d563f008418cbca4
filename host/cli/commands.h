// commands.h - the `caustic` subcommands (shared/CLI.md). Each returns the process exit code:
// 0 success, 1 runtime failure (device), 2 bad input or usage.
#pragma once
#include <map>
#include <string>
#include <vector>

namespace caustic {

struct RenderCommand {
    std::string scene;
    std::vector<std::string> outputs;
    std::string backend = "auto";
    int device = -1;
    std::string algo;
    int spp = -1;
    long long photons = -1;
    int passes = -1;
    double time_limit = 0;
    int width = -1, height = -1;
    std::string camera;
    double exposure = 0;
    std::vector<std::string> defines;
    uint32_t seed = 0;
    std::string reference, error_log, stats_json;
    std::string kernel_cache;
    bool quiet = false;
    bool all_features = false;
    std::string command_line;
};
int run_render(const RenderCommand& cmd);

int run_devices();
int run_info(const std::string& scene, const std::vector<std::string>& defines);

struct BenchCommand {
    std::string kind, scene;
    std::string backend = "all";
    int device = -1;
    int width = 480, height = 320, spp = 16;
    std::string camera;
    int repeats = 8;
    std::string csv;
    std::string kernel_cache;
    std::vector<std::string> defines;
};
int run_bench(const BenchCommand& cmd);

int run_compare(const std::string& image, const std::string& reference, const std::string& map);

// -D key=value list -> map; throws InputError on a malformed entry.
std::map<std::string, std::string> parse_defines(const std::vector<std::string>& defines);
std::string resolve_cache_dir(const std::string& flag);

}  // namespace caustic
