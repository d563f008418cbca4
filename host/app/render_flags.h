// render_flags.h - the render options of docs/cli.md as CLI11 flags, shared by `caustic
// render` and `caustic-view`, so both spell every option the same way.
#pragma once
#include <CLI/CLI.hpp>

#include "app/render_options.h"
#include "render/algorithms.h"

namespace caustic {

inline void add_render_options(CLI::App& app, RenderCommand& rc) {
    app.add_option("SCENE", rc.scene, "scene .xml or .obj")->required();
    app.add_option("-o,--output", rc.outputs, ".exr/.pfm (linear HDR) or .png (tone-mapped); repeatable");
    app.add_option("--backend", rc.backend, "auto | cuda | opencl")->check(CLI::IsMember({"auto", "cuda", "opencl"}));
    app.add_option("--device", rc.device, "an index within the backend, or a name from `caustic devices` (cuda:0, opencl:1)");
    app.add_option("--algo", rc.algo, "one of: " + algorithm_list());
    app.add_option("--spp", rc.spp, "samples per pixel");
    app.add_option("--photons", rc.photons, "photons per pass / in the map");
    app.add_option("--passes", rc.passes, "iterations of the progressive photon mappers");
    app.add_option("--time", rc.time_limit, "stop after SECONDS (kernel compilation not counted)");
    app.add_option("--width", rc.width, "film width");
    app.add_option("--height", rc.height, "film height");
    app.add_option("--camera", rc.camera, "\"ox,oy,oz;tx,ty,tz;ux,uy,uz;fov\" (fov in degrees on x)");
    app.add_option("--exposure", rc.exposure, "EV for .png output: scale by 2^EV");
    app.add_option("-D", rc.defines, "key=value: override a scene <default> or an integrator parameter");
    app.add_option("--seed", rc.seed, "random seed (default 0): same seed, same image");
    app.add_option("--reference", rc.reference, "reference .exr/.pfm for --error-log");
    app.add_option("--error-log", rc.error_log, "CSV of the error over time");
    app.add_option("--stats-json", rc.stats_json, "the end-of-run summary as JSON");
    app.add_option("--debug-view", rc.debug_view,
                   "write a debug view instead of the image: photons, density, structure (photon maps), voronoi (k = 2, cone filter)");
    app.add_option("--kernel-cache", rc.kernel_cache, "folder for compiled kernels, or off");
    app.add_flag("--quiet", rc.quiet, "no progress line (warnings still print)");
    app.add_flag("--no-warnings", rc.no_warnings, "do not print warnings");
    app.add_flag("--all-features", rc.all_features, "compile every feature, not only what the scene needs");

}

}  // namespace caustic
