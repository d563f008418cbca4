// tables_command.cpp - `caustic bench tables SCENE --algo pm`: the thesis's photon-map
// tables on today's hardware. Every row is a whole-frame rate: a new photon map (shoot + build)
// and one gather sample per pixel, frames back to back with no read-back inside a frame; a second
// run of the same frames with a wait after every stage splits the time by stage.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "commands.h"
#include "staged_timing.h"
#include "render/session.h"
#include "common/input_error.h"
#include "common/output_file.h"

namespace caustic {
namespace {

struct TableRow {
    std::string table, label;
    std::map<std::string, std::string> params;
    uint64_t photons = 0;
};

std::vector<TableRow> table_rows(const std::string& which, uint64_t photons) {
    std::vector<TableRow> rows;
    auto want = [&](const std::string& t) { return (which.empty() && t != "9" && t != "10") || ("," + which + ",").find("," + t + ",") != std::string::npos; };
    auto add = [&](const std::string& t, const std::string& label, std::map<std::string, std::string> p, uint64_t n = 0) {
        if (want(t)) rows.push_back({t, label, std::move(p), n ? n : photons});
    };
    for (int cells : {2, 4, 8, 16, 32, 64, 128})
        add("1", "grid_cells=" + std::to_string(cells), {{"structure", "grid"}, {"grid_cells", std::to_string(cells)}});
    // tables 2-5: split rule x leaf size x depth bound
    const char* rules[4][3] = {{"2", "center", "node"}, {"3", "center", "photons"}, {"4", "average", "photons"}, {"5", "median", "photons"}};
    for (auto& r : rules)
        for (int depth : {8, 16, 32, 60})
            for (int leaf : {4, 8, 16, 32, 64})
                add(r[0], std::string("kd ") + r[1] + "/" + r[2] + " max_depth=" + std::to_string(depth) + " min_leaf=" + std::to_string(leaf),
                    {{"structure", "kdtree"}, {"kd_split", r[1]}, {"kd_split_axis", r[2]}, {"kd_max_depth", std::to_string(depth)},
                     {"kd_min_leaf", std::to_string(leaf)}});
    for (const char* heap : {"on", "off"})
        for (const char* expand : {"neighbour", "block"})
            add("6", std::string("grid heap=") + heap + " expand=" + expand, {{"structure", "grid"}, {"knn_heap", heap}, {"grid_expand", expand}});
    for (const char* heap : {"on", "off"})
        for (const char* check : {"on", "off"})
            add("7", std::string("kd heap=") + heap + " range_check=" + check,
                {{"structure", "kdtree"}, {"knn_heap", heap}, {"kd_range_check", check}});
    for (uint64_t n : {32768ull, 65536ull, 131072ull, 262144ull, 524288ull, 1048576ull, 2097152ull})
        for (const char* st : {"grid", "kdtree", "hashgrid"})
            add("8", std::string(st) + " photons=" + std::to_string(n), {{"structure", st}}, n);
    // table 9 (caustic's, not the thesis's): the grid's resolution (0: fitted to the stored
    // photons) against how the estimate is summed, at the photon count given
    for (int cells : {0, 64, 96, 128, 192, 256, 384})
        for (const char* sum : {"indices", "rescan"})
            add("9", "grid_cells=" + std::to_string(cells) + " knn_sum=" + sum,
                {{"structure", "grid"}, {"grid_cells", std::to_string(cells)}, {"knn_sum", sum}});
    for (const char* sum : {"indices", "rescan"})
        add("9", std::string("kdtree knn_sum=") + sum, {{"structure", "kdtree"}, {"knn_sum", sum}});
    // table 10 (pm_accurate): what a gather ray reads, by gather rays per hit point; the caustic
    // map gets a quarter of the global map's paths
    for (const char* lookup : {"precomputed", "estimate"})
        for (int rays : {16, 64})
            add("10", std::string("gather_lookup=") + lookup + " final_gather_rays=" + std::to_string(rays),
                {{"gather_lookup", lookup}, {"final_gather_rays", std::to_string(rays)}, {"caustic_photons", std::to_string(photons / 4)}});
    return rows;
}

// The scene with the -D values: scene defaults, the rest integrator parameters.
Scene load_bench_scene(const TablesCommand& cmd) {
    return load_scene_with_defines(cmd.scene, cmd.defines);
}

SessionOptions session_options(const TablesCommand& cmd) {
    SessionOptions so;
    so.backend = cmd.backend;
    so.device = cmd.device;
    so.cache_dir = resolve_cache_dir(cmd.kernel_cache);
    return so;
}


}  // namespace

bool bench_tables_takes(const AlgorithmInfo& algo) { return algo.param("structure") != nullptr; }

// Table 10 sweeps what a gather ray reads: the algorithms with a precomputed irradiance.
static bool has_table_10(const AlgorithmInfo& algo) { return algo.param("gather_lookup") != nullptr; }

int run_tables(const TablesCommand& cmd) {
    if (cmd.width <= 0 || cmd.height <= 0 || cmd.repeats <= 0 || cmd.photons <= 0 || cmd.k <= 0)
        throw InputError("bench tables", 0, "width, height, photons, k and repeats must be positive");
    OutputStream csv(cmd.csv);  // --csv, claimed before any work
    Scene scene = load_bench_scene(cmd);
    const AlgorithmInfo& algo = cmd.algo.empty() ? first_algorithm(bench_tables_takes) : require_algorithm(cmd.algo);
    if (algo.param("photon_end")) return run_progressive_tables(cmd, csv);
    if (!bench_tables_takes(algo))
        throw InputError("--algo", 0, "bench tables sweeps photon maps: use " + algorithm_names(bench_tables_takes));
    check_range(algo, "photon_count", (double)cmd.photons, "--photons");
    auto rows = table_rows(cmd.tables, (uint64_t)cmd.photons);
    if (rows.empty()) throw InputError("--tables", 0, "no table among '" + cmd.tables + "' (1 .. 10)");
    for (const auto& r : rows)
        if (r.table == "10" && !has_table_10(algo))
            throw InputError("--tables", 0, "table 10 is " + algorithm_names(has_table_10) + "'s (--algo " + first_algorithm(has_table_10).name + ")");
    SessionOptions so = session_options(cmd);
    csv << "table,configuration,photons,k,width,height,frame_ms,fps,trace_ms,build_ms,gather_ms,stored,eye_ms,stages\n";
    std::string device_name;
    for (size_t i = 0; i < rows.size(); ++i) {
        const TableRow& row = rows[i];
        RenderSettings s;
        s.algorithm = &algo;
        s.width = cmd.width;
        s.height = cmd.height;
        s.spp = 1;
        s.photons = row.photons;
        s.specialise = !cmd.all_features;
        s.params = scene.integrator_params;
        s.params["k"] = std::to_string(cmd.k);
        for (const auto& kv : row.params) s.params[kv.first] = kv.second;
        s.max_depth = resolve_max_depth(algo, s.params);
        RenderSession session(scene, s, so);
        Device& dev = session.device();
        if (device_name.empty()) {
            device_name = std::string(backend_name(dev.info().backend)) + " / " + dev.info().name;
            printf("bench tables: %s, %s, %dx%d, k %d, at least %d frames per row (0.3 s), %s kernels, on %s\n", cmd.scene.c_str(),
                   algo.name.c_str(), cmd.width, cmd.height, cmd.k, cmd.repeats, cmd.all_features ? "all-features" : "specialised",
                   device_name.c_str());
            printf("%-5s %-48s %9s %10s %8s %9s %9s %9s %10s\n", "table", "configuration", "photons", "frame ms", "fps", "trace ms",
                   "build ms", "gather ms", "stored");
        }
        session.prepare();
        Integrator& integ = session.integrator();
        StagedTiming t = time_staged_runs(dev, integ, cmd.repeats, [&] { return integ.iterate(); });
        double ms = t.run_ms;
        std::map<std::string, double>& stage_ms = t.stage_ms;
        // (pm_accurate's two maps both add to photon_trace and grid_build)
        double trace = stage_ms["photon_trace"], eye = stage_ms["eye_hit_points"];
        double gather = eye + stage_ms["hit_point_estimate"] + stage_ms["caustic_estimate"] + stage_ms["final_gather"];
        double build = stage_ms["grid_build"] + stage_ms["kdtree_build"] + stage_ms["photon_irradiance"];
        std::string stored = "?";
        for (const auto& line : integ.summary()) {
            auto p = line.find(" photons stored");
            if (p != std::string::npos) { auto b = line.rfind(' ', p - 1); stored = line.substr(b + 1, p - b - 1); }
        }
        printf("%-5s %-48.48s %9llu %10.3f %8.1f %9.3f %9.3f %9.3f %10s\n", row.table.c_str(), row.label.c_str(),
               (unsigned long long)row.photons, ms, 1000.0 / ms, trace, build, gather, stored.c_str());
        fflush(stdout);
        csv << row.table << ",\"" << row.label << "\"," << row.photons << "," << cmd.k << "," << cmd.width << "," << cmd.height << ","
                << ms << "," << 1000.0 / ms << "," << trace << "," << build << "," << gather << "," << stored << "," << eye << ",\""
                << t.stages_cell() << "\"\n";
    }
    csv.close();
    return 0;
}

// The thesis's progressive tables (its tables 9-11): per row a structure and photon policy, the
// seconds (kernel compilation excluded, the eye pass included) until a tenth, two tenths, ... of
// max_photons have been traced, passes of --photons photon paths, a wait after every pass.
int run_progressive_tables(const TablesCommand& cmd, OutputStream& csv) {
    if (cmd.width <= 0 || cmd.height <= 0 || cmd.photons <= 0 || cmd.max_photons < cmd.photons)
        throw InputError("bench tables", 0, "width, height and photons must be positive, --max-photons at least --photons");
    Scene scene = load_bench_scene(cmd);
    const AlgorithmInfo& algo = cmd.algo.empty() ? first_algorithm(bench_tables_takes) : require_algorithm(cmd.algo);
    check_range(algo, "photon_count", (double)cmd.photons, "--photons");
    struct Row { std::string table, label; std::map<std::string, std::string> params; };
    std::vector<Row> rows;
    auto want = [&](const std::string& t) { return cmd.tables.empty() || ("," + cmd.tables + ",").find("," + t + ",") != std::string::npos; };
    // 9: the structures with the thesis's first policies (reshoot, one photon a path where it is
    // absorbed); 10: terminate instead; 11: terminate, a photon at every diffuse hit and at the
    // light
    // brute force pairs every photon of a pass with every hit point: past 1e12 pairs a pass
    // (1024^2 hit points, a million photons) a row would take hours, and is left out (said so)
    double pairs = (double)cmd.width * cmd.height * (double)cmd.photons;
    bool brute = pairs <= 1e12;
    if (!brute && want("9"))
        printf("bench tables: brute_hitpoints and brute_photons left out (%.3g photon x hit point pairs a pass)\n", pairs);
    for (const char* st : {"grid", "kdtree", "hashgrid", "brute_hitpoints", "brute_photons"})
        if (want("9") && (brute || std::string(st).rfind("brute", 0) != 0)) rows.push_back({"9", std::string(st) + " reshoot absorbed", {{"structure", st}, {"photon_end", "reshoot"}, {"store", "absorbed"}}});
    for (const char* st : {"grid", "kdtree", "hashgrid"})
        if (want("10")) rows.push_back({"10", std::string(st) + " terminate absorbed", {{"structure", st}, {"photon_end", "terminate"}, {"store", "absorbed"}}});
    for (const char* st : {"grid", "kdtree", "hashgrid"})
        if (want("11"))
            rows.push_back({"11", std::string(st) + " terminate every_hit light", {{"structure", st}, {"photon_end", "terminate"}, {"store", "every_hit"}, {"light_vertex", "on"}}});
    if (rows.empty()) throw InputError("--tables", 0, "no table among '" + cmd.tables + "' (9, 10, 11 for " + algo.name + ")");
    SessionOptions so = session_options(cmd);
    csv << "table,configuration,photons_per_pass,width,height,photons,seconds\n";
    uint64_t per_pass = (uint64_t)cmd.photons, passes = ((uint64_t)cmd.max_photons + per_pass - 1) / per_pass;
    bool header = false;
    for (const Row& row : rows) {
        RenderSettings s;
        s.algorithm = &algo;
        s.width = cmd.width;
        s.height = cmd.height;
        s.photons = per_pass;
        s.passes = (uint32_t)passes;
        s.spp = (uint32_t)passes;
        s.specialise = !cmd.all_features;
        s.params = scene.integrator_params;
        for (const auto& kv : row.params) s.params[kv.first] = kv.second;
        s.max_depth = resolve_max_depth(algo, s.params);
        RenderSession session(scene, s, so);
        Device& dev = session.device();
        if (!header) {
            header = true;
            printf("bench tables: %s, %s, %dx%d, %llu photons a pass to %lld, on %s / %s\n", cmd.scene.c_str(), algo.name.c_str(),
                   cmd.width, cmd.height, (unsigned long long)per_pass, cmd.max_photons, backend_name(dev.info().backend),
                   dev.info().name.c_str());
            printf("%-5s %-36s  seconds at each tenth of the photons\n", "table", "configuration");
        }
        session.prepare();
        Integrator& integ = session.integrator();
        auto t0 = std::chrono::steady_clock::now();
        std::string line;
        uint64_t next = 1, last_passes = 0;
        for (;;) {
            integ.iterate();
            uint64_t p = integ.progress().passes;
            if (p == last_passes) {
                if (integ.done()) break;
                continue;
            }
            last_passes = p;
            dev.finish();
            double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            while (next <= 10 && p * per_pass >= (uint64_t)((double)cmd.max_photons * next / 10.0)) {
                uint64_t at = (uint64_t)((double)cmd.max_photons * next / 10.0);
                char b[32];
                snprintf(b, sizeof b, " %8.3f", sec);
                line += b;
                csv << row.table << ",\"" << row.label << "\"," << per_pass << "," << cmd.width << "," << cmd.height << "," << at << "," << sec << "\n";
                ++next;
            }
            if (integ.done()) break;
        }
        printf("%-5s %-36s %s\n", row.table.c_str(), row.label.c_str(), line.c_str());
        fflush(stdout);
    }
    csv.close();
    return 0;
}

}  // namespace caustic
