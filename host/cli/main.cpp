// main.cpp - the `caustic` command line (docs/cli.md).
#include <CLI/CLI.hpp>

#include <iostream>

#include "backend.h"
#include "caustic_version.h"
#include "commands.h"
#include "app/render_flags.h"
#include "common/input_error.h"
#include "common/output_file.h"

using namespace caustic;

// The bench options every kind reads, from where the flags put them (rays' "all" devices is
// "auto" for the kinds that run on one device).
template <class Command>
void copy_shared_bench_options(const BenchCommand& bc, Command& c) {
    c.scene = bc.scene;
    c.backend = bc.backend == "all" ? "auto" : bc.backend;
    c.device = bc.device;
    c.kernel_cache = bc.kernel_cache;
    c.defines = bc.defines;
}

int main(int argc, char** argv) {
    remove_claimed_files_on_signals();  // a signal leaves no temporary output file behind
    CLI::App app{"caustic - a photon-mapping renderer for CUDA and OpenCL devices"};
    app.require_subcommand(0, 1);
    app.set_version_flag("--version", std::string("caustic ") + CAUSTIC_VERSION + " (commit " + CAUSTIC_COMMIT + ")");

    auto* devices = app.add_subcommand("devices", "List every backend and device");

    std::string info_scene;
    std::vector<std::string> info_defines;
    auto* info = app.add_subcommand("info", "What a scene holds, its feature mask and the passes it skips");
    info->add_option("SCENE", info_scene, "scene .xml or .obj")->required();
    std::string info_algo;
    info->add_option("-D", info_defines, "key=value: override a <default> or set an integrator parameter");
    info->add_option("--algo", info_algo, "list this algorithm's parameters (default: the scene's integrator)");

    RenderCommand rc;
    auto* render = app.add_subcommand("render", "Render a scene to images");
    add_render_options(*render, rc);
    render->add_option("--write-every", rc.write_every, "write the outputs every K passes as well (progressive algorithms)");
    render->add_flag("--stage-times", rc.stage_times, "wait after every stage and report each stage's time (slower: a profile)");
    render->add_option("--devices", rc.devices,
                       "spread the render over devices: all (every GPU once), or names from `caustic devices`, e.g. cuda:0,cuda:1 (a name twice: two workers)");
    render->add_option("--checkpoint", rc.checkpoint, "write the finished units and their image to FILE every --checkpoint-every seconds and at the end (a render over units: --devices, or the one device)");
    render->add_option("--checkpoint-every", rc.checkpoint_every, "seconds between checkpoints (default 60)");
    render->add_option("--resume", rc.resume, "continue the render of a checkpoint: the same scene, files, parameters and devices' kinds");
    render->add_flag("--mpi", rc.mpi, "one rank of `mpirun -n N caustic render SCENE --mpi`: rank 0 reads the scene and sends its files, every rank renders units on its --devices (default local-rank: the GPU of its index on its host), rank 0 writes");
    render->add_option("--unit-samples", rc.unit_samples, "a render in units (--devices, --checkpoint): samples per pixel (or passes) a unit, 1 to 256 (default: about 2^18 samples a unit, 2^22 on GPUs only)");

    std::string cmp_image, cmp_ref, cmp_map;
    double cmp_peak = 0;
    auto* compare = app.add_subcommand("compare", "Error metrics of IMAGE against REF");
    compare->add_option("IMAGE", cmp_image)->required();
    compare->add_option("REF", cmp_ref)->required();
    compare->add_option("--map", cmp_map, "false-colour map of the per-pixel relative squared error, with a colour legend (.png)");
    compare->add_option("--peak", cmp_peak, "PSNR's peak value (default: the reference's largest value)");

    BenchCommand bc;
    auto* bench = app.add_subcommand("bench", "Benchmarks (never a pass/fail test)");
    bench->add_option("KIND", bc.kind, "rays | photons | convergence | tables")
        ->required()
        ->check(CLI::IsMember({"rays", "photons", "convergence", "tables"}));
    TablesCommand tc;
    bench->add_option("--algo", tc.algo, "tables: " + algorithm_names(bench_tables_takes) + " (default " +
                                             first_algorithm(bench_tables_takes).name + "); photons: " + algorithm_names(bench_photons_takes));
    bench->add_option("--max-photons", tc.max_photons,
                      "tables, " + algorithm_names([](const AlgorithmInfo& a) { return a.param("photon_end") != nullptr; }) +
                          ": photons each row runs to (default 100000000); photons: counts double from --photons to it");
    bench->add_option("--photons", tc.photons, "tables, photons: photon paths per map (default 262144; table 8 sweeps its own)");
    PhotonsBenchCommand pc;
    bench->add_option("--structures", pc.structures, "photons: comma-separated structures (default grid,kdtree,hashgrid)");
    bench->add_option("--k", tc.k, "tables: photons per estimate (default 20)");
    bench->add_option("--tables", tc.tables, "tables: which, e.g. 1,6,8 (default 1..8; 9: grid resolution x knn_sum)");
    bench->add_flag("--all-features", tc.all_features, "tables: compile every feature, not only what the scene needs");
    ConvergenceCommand cc;
    bench->add_option("--algos", cc.algos, "convergence: comma-separated algorithms (default: the reference, " +
                                               reference_algorithm().name + ", and the default, " + default_algorithm().name + ")");
    bench->add_option("--time", cc.seconds, "convergence: seconds per algorithm (default 10)");
    bench->add_option("--reference", cc.reference, "convergence: reference .exr/.pfm (its size is the film's)");
    bench->add_option("--out", cc.output, "convergence: output prefix (default <scene>-convergence): .csv, .svg, .png");
    bench->add_option("--seed", cc.seed, "convergence: random seed");
    bench->add_flag("--replot", cc.replot, "convergence: only draw the plot of an existing --out PREFIX.csv");
    bench->add_flag("--save-images", cc.save_images, "convergence: write each algorithm's last image as PREFIX-ALGO.exr and .png (equal time)");
    bench->add_option("--title", cc.title, "convergence: the plot's title (with --replot)");
    bench->add_option("SCENE", bc.scene, "scene .xml or .obj")->required();
    bench->add_option("--backend", bc.backend, "rays: all (default) | cuda | opencl; convergence: auto (default) | cuda | opencl")
        ->check(CLI::IsMember({"all", "auto", "cuda", "opencl"}));
    bench->add_option("--device", bc.device, "an index within the backend, or a name from `caustic devices` (bench rays: every device by default; the others: the first suitable)");
    bench->add_option("--width", bc.width, "image width (default 480, as tinybvh's speedtest; tables: 512)");
    bench->add_option("--height", bc.height, "image height (default 320; tables: 512)");
    bench->add_option("--spp", bc.spp, "samples per pixel (default 16)");
    bench->add_option("--camera", bc.camera, "\"ox,oy,oz;tx,ty,tz;ux,uy,uz;fov\"");
    bench->add_option("--repeats", bc.repeats, "launches timed per figure (default 8; tables: frames per row, 5)");
    bench->add_option("--csv", bc.csv, "also write the table as CSV");
    bench->add_option("--kernel-cache", bc.kernel_cache, "folder for compiled kernels, or off");
    bench->add_option("-D", bc.defines, "key=value: override a scene <default>");

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::cerr << "caustic: error: " << e.what() << "\n";  // one prefix for every bad option
        return 2;
    }
    for (int i = 0; i < argc; ++i) rc.command_line += (i ? " " : "") + std::string(argv[i]);

    try {
        if (*devices) return run_devices();
        if (*info) return run_info(info_scene, info_defines, info_algo);
        if (*render) return run_render(rc);
        if (*compare) return run_compare(cmp_image, cmp_ref, cmp_map, cmp_peak);
        if (*bench && bc.kind == "convergence") {
            copy_shared_bench_options(bc, cc);
            return run_convergence(cc);
        }
        if (*bench && bc.kind == "tables") {
            copy_shared_bench_options(bc, tc);
            tc.csv = bc.csv;
            if (bench->get_option("--width")->count()) tc.width = bc.width;
            if (bench->get_option("--height")->count()) tc.height = bc.height;
            if (bench->get_option("--repeats")->count()) tc.repeats = bc.repeats;
            return run_tables(tc);
        }
        if (*bench && bc.kind == "photons") {
            copy_shared_bench_options(bc, pc);
            pc.algo = tc.algo;
            pc.csv = bc.csv;
            pc.photons = tc.photons;
            pc.all_features = tc.all_features;
            if (bench->get_option("--max-photons")->count()) pc.max_photons = tc.max_photons;
            if (bench->get_option("--repeats")->count()) pc.repeats = bc.repeats;
            return run_photons_bench(pc);
        }
        if (*bench) return run_bench(bc);
        std::cout << app.help();
        return 2;
    } catch (const InputError& e) {
        std::cerr << "caustic: error: " << e.what() << "\n";
        return 2;
    } catch (const DeviceError& e) {
        std::cerr << "caustic: device error: " << e.what() << "\n";
        return 1;
    } catch (const std::bad_alloc&) {
        std::cerr << "caustic: error: out of host memory\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << "caustic: error: " << e.what() << "\n";
        return 1;
    }
}
