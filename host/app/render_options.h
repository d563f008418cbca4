// render_options.h - the render options of the CLI and the preview window (docs/cli.md), and
// their validation into a scene and render settings: bad values are InputErrors (exit 2), found
// before any device work.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "render/integrator.h"
#include "scene/scene.h"

namespace caustic {

struct RenderCommand {
    std::string scene;
    std::vector<std::string> outputs;
    std::string backend = "auto";
    std::string device;  // --device: an index within the backend, or a name of `caustic devices` (cuda:0)
    std::string devices;  // caustic render --devices: all, or names (cuda:0,opencl:1): the render spread over them
    int unit_samples = 0;  // --unit-samples: samples (passes) a unit over devices; 0: from the film's size
    std::string checkpoint, resume;  // --checkpoint FILE (written every checkpoint_every s and at the end), --resume FILE
    double checkpoint_every = 60;
    bool mpi = false;  // --mpi: one rank of `mpirun -n N caustic render ... --mpi` (host/mpi/)
    std::string algo;
    int spp = -1;
    long long photons = -1;
    int passes = -1;
    int write_every = 0;  // caustic render: the outputs every K passes (0: at the end only)
    bool stage_times = false;  // caustic render: a wait after every stage, its device time by name
    double time_limit = 0;
    int width = -1, height = -1;
    std::string camera;
    double exposure = 0;
    std::vector<std::string> defines;
    uint32_t seed = 0;
    std::string reference, error_log, stats_json;
    std::string kernel_cache;
    std::string debug_view;  // --debug-view NAME: the outputs get that view instead of the image
    bool quiet = false;
    bool no_warnings = false;
    bool all_features = false;
    std::string command_line;
};

struct PreparedRender {
    Scene scene;
    RenderSettings settings;
    std::vector<std::string> outputs;  // validated (extension); the CLI claims them (common/output_file.h)
};
// Loads the scene and applies -D, --camera, --algo, --spp, ... Throws InputError.
PreparedRender prepare_render(const RenderCommand& cmd);

// -D key=value list -> map; throws InputError on a malformed entry.
std::map<std::string, std::string> parse_defines(const std::vector<std::string>& defines);
// The scene with its -D values: a key the file declares as a <default> is substituted there, any
// other sets an integrator parameter (over the file's, whose line is then forgotten).
Scene load_scene_with_defines(const std::string& path, const std::vector<std::string>& defines);
// --kernel-cache: a folder, "off", or empty for the user cache folder.
std::string resolve_cache_dir(const std::string& flag);

}  // namespace caustic
