// photons_command.cpp - `caustic bench photons SCENE`: the first half of every photon mapper
// timed alone: photon tracing (photon_trace) and the map's build (the grid's counting sort, the
// KD-tree), by structure and photon count, maps back to back with no read-back inside one; a
// second run of the same maps with a wait after every stage splits the time by stage. The map's
// content is printed beside it: photons stored per path, overflow, photon rays.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "commands.h"
#include "staged_timing.h"
#include "render/photon/photon_mapper.h"
#include "render/session.h"
#include "common/input_error.h"
#include "common/output_file.h"

namespace caustic {
namespace {

std::vector<std::string> split_list(const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    for (std::string item; std::getline(ss, item, ',');)
        if (!item.empty()) out.push_back(item);
    return out;
}

}  // namespace

bool bench_photons_takes(const AlgorithmInfo& algo) {
    return algo.param("structure") && algo.param("k") && !algo.param("photon_end");
}

int run_photons_bench(const PhotonsBenchCommand& cmd) {
    if (cmd.repeats <= 0 || cmd.photons <= 0 || cmd.max_photons < 0)
        throw InputError("bench photons", 0, "photons and repeats must be positive");
    if (cmd.max_photons && cmd.max_photons < cmd.photons) throw InputError("--max-photons", 0, "must be at least --photons");
    OutputStream csv(cmd.csv);  // --csv, claimed before any work
    const AlgorithmInfo& algo = cmd.algo.empty() ? first_algorithm(bench_photons_takes) : require_algorithm(cmd.algo);
    const ParamSpec* structure = algo.param("structure");
    if (!bench_photons_takes(algo))
        throw InputError("--algo", 0, "bench photons times photon maps: use " + algorithm_names(bench_photons_takes));
    std::vector<std::string> structures = split_list(cmd.structures);
    if (structures.empty()) throw InputError("--structures", 0, "no structure given");
    for (const auto& s : structures)
        if (std::find(structure->choices.begin(), structure->choices.end(), s) == structure->choices.end()) {
            std::string list;
            for (const auto& c : structure->choices) list += (list.empty() ? "" : ", ") + c;
            throw InputError("--structures", 0, "'" + s + "' is not a structure of " + algo.name + " (" + list + ")");
        }
    std::vector<uint64_t> counts;
    for (uint64_t n = (uint64_t)cmd.photons; n <= (uint64_t)std::max(cmd.max_photons, cmd.photons); n *= 2) counts.push_back(n);
    for (uint64_t n : counts) check_range(algo, "photon_count", (double)n, "--photons/--max-photons");
    Scene scene = load_scene_with_defines(cmd.scene, cmd.defines);
    SessionOptions so;
    so.backend = cmd.backend;
    so.device = cmd.device;
    so.cache_dir = resolve_cache_dir(cmd.kernel_cache);
    csv << "algorithm,structure,paths,map_ms,paths_per_s,trace_ms,build_ms,stored,stored_per_path,overflow,photon_rays,stages\n";
    bool header = false;
    for (const auto& st : structures)
        for (uint64_t n : counts) {
            RenderSettings s;
            s.algorithm = &algo;
            s.width = s.height = 16;  // the eye side is not timed: a small film
            s.spp = 1;
            s.photons = n;
            s.specialise = !cmd.all_features;
            s.params = scene.integrator_params;
            s.params["structure"] = st;
            s.max_depth = resolve_max_depth(algo, s.params);
            for (auto& w : check_params(algo, s.params)) fprintf(stderr, "%s\n", w.c_str());
            RenderSession session(scene, s, so);
            Device& dev = session.device();
            if (!header) {
                header = true;
                printf("bench photons: %s, %s, at least %d maps per row (0.3 s), %s kernels, on %s / %s\n", cmd.scene.c_str(),
                       algo.name.c_str(), cmd.repeats, cmd.all_features ? "all-features" : "specialised",
                       backend_name(dev.info().backend), dev.info().name.c_str());
                printf("%-9s %9s %10s %9s %9s %9s %10s %8s %9s %12s\n", "structure", "paths", "map ms", "Mpaths/s", "trace ms",
                       "build ms", "stored", "per path", "overflow", "photon rays");
            }
            session.prepare();
            auto& integ = dynamic_cast<PhotonMapper&>(session.integrator());
            StagedTiming t = time_staged_runs(dev, integ, cmd.repeats, [&] {
                integ.iterate();
                return !integ.maps_built();
            });
            double ms = t.run_ms, trace = t.stage_ms["photon_trace"], build_ms = 0;
            for (const auto& kv : t.stage_ms)
                if (kv.first != "photon_trace") build_ms += kv.second;
            // pm_accurate: the caustic map's paths, photons and rays count too
            PhotonMapStats total;
            uint64_t paths = 0;
            for (PhotonMap* m : integ.traced_maps()) {
                if (!m) continue;
                PhotonMapStats ms_ = m->stats();
                total.stored += ms_.stored;
                total.overflow += ms_.overflow;
                total.rays += ms_.rays;
                paths += m->paths_traced();
            }
            double per_path = paths ? (double)total.stored / paths : 0.0;
            printf("%-9s %9llu %10.3f %9.1f %9.3f %9.3f %10llu %8.3f %9llu %12llu\n", st.c_str(), (unsigned long long)paths, ms,
                   paths / (ms * 1e3), trace, build_ms, (unsigned long long)total.stored, per_path,
                   (unsigned long long)total.overflow, (unsigned long long)total.rays);
            fflush(stdout);
            csv << algo.name << "," << st << "," << paths << "," << ms << "," << paths / (ms * 1e-3) << "," << trace << ","
                    << build_ms << "," << total.stored << "," << per_path << "," << total.overflow << "," << total.rays << ",\""
                    << t.stages_cell() << "\"\n";
        }
    csv.close();
    return 0;
}

}  // namespace caustic
