// mpi_render.cpp - `mpirun -n N caustic render SCENE --mpi`: one render over the ranks of an MPI
// job (mpi_render.h). Every rank is a process with its own devices and a UnitRender over them
// (render/unit_render.h). Rank r takes the units u with u % N == r: the schedule is a pure
// function of (seed, unit), and the image is the same bit for bit as one process's of the same
// units on the same kind of device (fixed-point sums do not depend on their order).
//
// The stages, each ending with every rank's outcome agreed (a failure anywhere ends them all; the
// rank that failed prints why):
//   1. rank 0 loads the scene, keeping the bytes of every file it read, and sends them; the other
//      ranks load the scene from those bytes (other hosts need not have the files);
//   2. every rank opens its devices (--devices; default local-rank, the GPU of the rank's index
//      on its host) and builds its kernels;
//   3. the render: ten times a second the ranks add up their progress (an MPI_Allreduce of a few
//      counts, which also carries anyone's stop and rank 0's requests); when rank 0 wants an
//      image (--write-every, a checkpoint) every rank's fixed-point film is summed into rank 0's
//      (MPI_Reduce, a sum held at the limit like FixedFilm's); it ends when no rank renders;
//   4. the films summed a last time, rank 0 writes the outputs, the checkpoint, the summary and
//      --stats-json; every rank returns rank 0's exit code.
// SIGINT and SIGTERM both stop the render: mpirun sends SIGTERM to every rank on Ctrl-C and when a
// rank dies. Outputs and checkpoints are written whole beside their place and renamed, so a job
// killed at any moment leaves the last ones intact. A rank whose devices all fail loses its units
// (the others do not take them over): the render ends with exit 1, naming the devices.
#include "mpi_render.h"

#include <mpi.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstring>
#include <iostream>
#include <optional>
#include <sstream>

#include "common/input_error.h"
#include "common/output_file.h"
#include "cli/render_report.h"
#include "render/checkpoint.h"
#include "render/unit_render.h"
#include "scene/scene_files.h"

namespace caustic {

namespace {

std::atomic<bool> g_signalled{false};
void on_signal(int) { g_signalled = true; }

class MpiJob {
public:
    MpiJob() {
        int provided = 0;
        MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);  // MPI from this thread only
        if (provided < MPI_THREAD_FUNNELED) throw std::runtime_error("this MPI cannot be used beside threads (MPI_THREAD_FUNNELED)");
        MPI_Comm_rank(MPI_COMM_WORLD, &rank);
        MPI_Comm_size(MPI_COMM_WORLD, &ranks);
        MPI_Comm host;
        MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank, MPI_INFO_NULL, &host);
        MPI_Comm_rank(host, &local_rank);
        MPI_Comm_free(&host);
        MPI_Op_create(&saturating_sum, 1, &sum_op);
    }
    ~MpiJob() {
        MPI_Op_free(&sum_op);
        MPI_Finalize();
    }
    // The highest of every rank's codes (0: every rank may go on).
    int agree(int code) const {
        int all = 0;
        MPI_Allreduce(&code, &all, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
        return all;
    }
    // Runs a stage and agrees on its outcome: exit 2 for bad input, 1 for anything else, the
    // message printed by the rank that met it.
    template <class F>
    int stage(F&& f) const {
        int code = 0;
        try {
            f();
        } catch (const InputError& e) {
            std::cerr << who() << "error: " << e.what() << "\n";
            code = 2;
        } catch (const DeviceError& e) {
            std::cerr << who() << "device error: " << e.what() << "\n";
            code = 1;
        } catch (const std::exception& e) {
            std::cerr << who() << "error: " << e.what() << "\n";
            code = 1;
        }
        return agree(code);
    }
    std::string who() const { return rank == 0 ? "caustic: " : "caustic: rank " + std::to_string(rank) + ": "; }
    void bcast(std::string& s) const {
        uint64_t n = s.size();
        MPI_Bcast(&n, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
        s.resize(n);
        for (uint64_t at = 0; at < n; at += kChunk) MPI_Bcast(s.data() + at, (int)std::min<uint64_t>(kChunk, n - at), MPI_CHAR, 0, MPI_COMM_WORLD);
    }
    void bcast(uint64_t& v) const { MPI_Bcast(&v, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD); }
    // Every rank's string, at rank 0 (in rank order): sizes of 64 bits, the bytes in chunks.
    std::vector<std::string> gather(const std::string& mine) const {
        uint64_t n = mine.size();
        std::vector<uint64_t> sizes(ranks);
        MPI_Gather(&n, 1, MPI_UINT64_T, sizes.data(), 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
        std::vector<std::string> out;
        if (rank == 0) {
            out.resize(ranks);
            out[0] = mine;
            for (int r = 1; r < ranks; ++r) {
                out[r].resize(sizes[r]);
                for (uint64_t at = 0; at < sizes[r]; at += kChunk)
                    MPI_Recv(out[r].data() + at, (int)std::min<uint64_t>(kChunk, sizes[r] - at), MPI_CHAR, r, kGatherTag, MPI_COMM_WORLD,
                             MPI_STATUS_IGNORE);
            }
        } else {
            for (uint64_t at = 0; at < n; at += kChunk)
                MPI_Send(mine.data() + at, (int)std::min<uint64_t>(kChunk, n - at), MPI_CHAR, 0, kGatherTag, MPI_COMM_WORLD);
        }
        return out;
    }
    // Fixed-point sums added into rank 0's, held at the limit where they would pass it.
    void reduce_sums(std::vector<uint64_t>& v) const {
        std::vector<uint64_t> out(rank == 0 ? v.size() : 0);
        for (size_t at = 0; at < v.size(); at += kChunk / 8)
            MPI_Reduce(v.data() + at, rank == 0 ? out.data() + at : nullptr, (int)std::min<size_t>(kChunk / 8, v.size() - at), MPI_UINT64_T,
                       sum_op, 0, MPI_COMM_WORLD);
        if (rank == 0) v = std::move(out);
    }
    int rank = 0, ranks = 1, local_rank = 0;

private:
    static constexpr uint64_t kChunk = 1u << 30;  // bytes a call (MPI counts are ints)
    static constexpr int kGatherTag = 7;
    static void saturating_sum(void* in, void* inout, int* len, MPI_Datatype*) {
        const auto* a = static_cast<const uint64_t*>(in);
        auto* b = static_cast<uint64_t*>(inout);
        for (int i = 0; i < *len; ++i)
            if (__builtin_add_overflow(a[i], b[i], &b[i])) b[i] = UINT64_MAX;
    }
    MPI_Op sum_op{};
};

// What every rank has finished, summed at rank 0: the image's film (held sums counted by the sum)
// and, for a checkpoint, its film (ppm's and sppm's: without the chains stopped short, whose states
// it holds instead), the units and the chains' states. A collective: every rank calls it at the same step.
struct Summed {
    FixedFilm film, checkpoint_film;
    std::vector<uint64_t> units;
    std::vector<std::pair<uint64_t, std::string>> chains;  // ppm's and sppm's under way: their states
};

void put(std::string& out, const std::string& s);
std::string take(const std::string& in, size_t& at);
// One film of every rank, added into rank 0's (the collective reduces).
FixedFilm reduce_film(const MpiJob& job, const FixedFilm& mine, int width, int height, FixedFilm::Mean mean) {
    std::vector<uint64_t> sums = mine.width() ? mine.sums() : std::vector<uint64_t>((size_t)width * height * 3, 0);
    std::vector<uint32_t> kept = mine.width() ? mine.kept() : std::vector<uint32_t>(mean == FixedFilm::Mean::PerPixel ? (size_t)width * height : 0, 0);
    std::vector<uint32_t> kept_all(job.rank == 0 ? kept.size() : 0);
    uint64_t counts[2] = {mine.samples(), mine.full_pass()}, all[2] = {0, 0};
    job.reduce_sums(sums);
    if (!kept.empty())
        MPI_Reduce(kept.data(), job.rank == 0 ? kept_all.data() : nullptr, (int)kept.size(), MPI_UINT32_T, MPI_SUM, 0, MPI_COMM_WORLD);
    MPI_Reduce(&counts[0], &all[0], 1, MPI_UINT64_T, MPI_SUM, 0, MPI_COMM_WORLD);
    MPI_Reduce(&counts[1], &all[1], 1, MPI_UINT64_T, MPI_MAX, 0, MPI_COMM_WORLD);
    FixedFilm out;
    if (job.rank == 0) {
        out = FixedFilm(width, height, mean);
        out.add_fixed_sums(sums, kept_all, all[0], std::max<uint64_t>(all[1], 1), 0);  // the held sums counted once here
    }
    return out;
}

Summed sum_ranks(const MpiJob& job, UnitRender& render, int width, int height, FixedFilm::Mean mean, bool for_checkpoint) {
    Checkpoint c = render.checkpoint();
    const bool chains = mean == FixedFilm::Mean::PerWeight;
    Summed out;
    FixedFilm image = c.film;
    if (chains) image.add(render.stopped_chains());
    out.film = reduce_film(job, image, width, height, mean);
    if (!for_checkpoint) return out;
    out.checkpoint_film = chains ? reduce_film(job, c.film, width, height, mean) : out.film;
    std::string mine((const char*)c.units.data(), c.units.size() * sizeof(uint64_t));
    for (const std::string& s : job.gather(mine)) {
        size_t n = s.size() / sizeof(uint64_t), at = out.units.size();
        out.units.resize(at + n);
        std::memcpy(out.units.data() + at, s.data(), n * sizeof(uint64_t));
    }
    std::sort(out.units.begin(), out.units.end());
    std::string states;
    for (const auto& [chain, state] : c.chains) {
        put(states, std::to_string(chain));
        put(states, state);
    }
    for (const std::string& r : job.gather(states))
        for (size_t at = 0; at < r.size();) {
            uint64_t chain = std::stoull(take(r, at));
            out.chains.emplace_back(chain, take(r, at));
        }
    std::sort(out.chains.begin(), out.chains.end(), [](const auto& a, const auto& b) { return a.first < b.first; });  // (the file's order)
    return out;
}

// A worker's report as bytes, to send it to rank 0.
void put(std::string& out, const std::string& s) { out += std::to_string(s.size()) + ":" + s; }
std::string take(const std::string& in, size_t& at) {
    size_t colon = in.find(':', at);
    size_t n = std::stoull(in.substr(at, colon - at));
    std::string s = in.substr(colon + 1, n);
    at = colon + 1 + n;
    return s;
}
std::string encode(const std::vector<WorkerReport>& reports) {
    std::string out;
    put(out, std::to_string(reports.size()));
    for (const WorkerReport& r : reports) {
        put(out, r.device);
        put(out, r.failure);
        put(out, std::to_string(r.given_back));
        put(out, std::to_string(r.compile_seconds));
        put(out, std::to_string(r.rays));
        std::string units;
        for (uint64_t u : r.units) units += std::to_string(u) + " ";
        put(out, units);
        put(out, std::to_string(r.summary.size()));
        for (const std::string& l : r.summary) put(out, l);
    }
    return out;
}
std::vector<WorkerReport> decode(const std::string& in, int rank) {
    std::vector<WorkerReport> out;
    size_t at = 0;
    size_t n = std::stoull(take(in, at));
    for (size_t i = 0; i < n; ++i) {
        WorkerReport r;
        r.device = "rank " + std::to_string(rank) + ": " + take(in, at);
        r.failure = take(in, at);
        r.given_back = std::stoull(take(in, at));
        r.compile_seconds = std::stod(take(in, at));
        r.rays = std::stoull(take(in, at));
        std::istringstream units(take(in, at));
        for (uint64_t u; units >> u;) r.units.push_back(u);
        size_t lines = std::stoull(take(in, at));
        for (size_t k = 0; k < lines; ++k) r.summary.push_back(take(in, at));
        out.push_back(std::move(r));
    }
    return out;
}

// The devices of this rank: --devices, else --device, else local-rank.
std::vector<DeviceChoice> rank_devices(const RenderCommand& cmd, int local_rank) {
    if (!cmd.devices.empty() && cmd.devices != "local-rank") return parse_device_list(cmd.backend, cmd.devices);
    if (!cmd.device.empty()) return {resolve_device_choice(cmd.backend, cmd.device)};
    std::vector<DeviceChoice> gpus = every_gpu_once(list_devices(), cmd.backend);
    if (gpus.empty()) return {resolve_device_choice(cmd.backend, "")};  // no GPU here: the device a plain render takes
    return {gpus[(size_t)local_rank % gpus.size()]};
}

// The tick's counts, added up over the ranks.
enum Tick { kRendering, kUnits, kWork, kRays, kStop, kWriteOutputs, kWriteCheckpoint, kTicks };

// The render on this rank (stages 1 to 4).
int render_rank(const MpiJob& job, const RenderCommand& cmd) {
    const bool root = job.rank == 0;
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    RenderCommand rc = cmd;
    if (!root) rc.quiet = true;
    PreparedRender pr;
    std::vector<OutputFile> claimed;
    OutputFile stats_file;

    // 1. the scene: read by rank 0, its files' bytes sent to the others
    std::map<std::string, std::string> files;
    auto prepare = [&] {
        pr = prepare_render(rc);
        check_render_counts(rc, pr.settings);
        check_unit_render(rc, pr.settings, "--mpi");
        if (root) {
            claimed = claim_outputs(pr.outputs);
            if (!rc.stats_json.empty()) stats_file = OutputFile(rc.stats_json);
            if (!rc.checkpoint.empty()) OutputFile probe(rc.checkpoint);
        }
    };
    if (int code = job.stage([&] {
            if (!root) return;
            SceneFileScope read(SceneFileScope::Keep::Bytes);
            prepare();
            files = read.take_bytes();
        }))
        return code;
    uint64_t count = files.size();
    job.bcast(count);
    auto it = files.begin();
    for (uint64_t i = 0; i < count; ++i) {
        std::string path = root ? it->first : std::string(), bytes = root ? it->second : std::string();
        job.bcast(path);
        job.bcast(bytes);
        if (root) ++it;
        else files[path] = std::move(bytes);
    }
    if (int code = job.stage([&] {
            if (root) return;
            SceneFileScope sent(std::move(files));
            prepare();
        }))
        return code;
    files.clear();
    Scene& scene = pr.scene;
    RenderSettings& settings = pr.settings;
    if (root && !rc.no_warnings)
        for (const auto& w : scene.warnings) std::cerr << w << "\n";

    // 2. the devices: every rank's workers numbered in rank order; the plan from all of them
    std::vector<DeviceChoice> devices;
    if (int code = job.stage([&] { devices = rank_devices(rc, job.local_rank); })) return code;
    int workers = (int)devices.size(), first = 0, total = 0, gpu = devices_all_gpu(devices) ? 1 : 0, all_gpu = 0;
    MPI_Exscan(&workers, &first, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
    if (root) first = 0;  // (Exscan leaves rank 0's undefined)
    MPI_Allreduce(&workers, &total, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
    MPI_Allreduce(&gpu, &all_gpu, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    std::string my_kinds;
    for (const std::string& k : device_kinds(devices)) my_kinds += k + "\n";
    std::vector<std::string> rank_kinds = job.gather(my_kinds);

    // --resume: rank 0 reads the checkpoint and checks its key; every rank skips its units
    CheckpointKey key;
    Checkpoint resumed;
    if (int code = job.stage([&] {
            if (!root || (rc.checkpoint.empty() && rc.resume.empty())) return;
            std::vector<std::string> kinds;
            for (const std::string& ks : rank_kinds) {
                std::istringstream in(ks);
                for (std::string k; std::getline(in, k);) kinds.push_back(k);
            }
            key = render_checkpoint_key(rc, scene, settings, kinds);
            if (!rc.resume.empty()) resumed = read_resumed_checkpoint(rc.resume, key);
        }))
        return code;
    if (!rc.resume.empty()) {
        std::string units((const char*)resumed.units.data(), resumed.units.size() * sizeof(uint64_t));
        uint64_t plan[4] = {resumed.plan.units, resumed.plan.work, resumed.plan.per_unit, (uint64_t)resumed.plan.mean};
        job.bcast(units);
        MPI_Bcast(plan, 4, MPI_UINT64_T, 0, MPI_COMM_WORLD);
        // the chains under way: every rank gets every state and restores its own chains'
        uint64_t chains = resumed.chains.size();
        job.bcast(chains);
        resumed.chains.resize(chains);
        for (auto& [chain, state] : resumed.chains) {
            job.bcast(chain);
            job.bcast(state);
        }
        if (!root) {
            resumed.units.resize(units.size() / sizeof(uint64_t));
            std::memcpy(resumed.units.data(), units.data(), units.size());
            resumed.plan.units = plan[0];
            resumed.plan.work = plan[1];
            resumed.plan.per_unit = (uint32_t)plan[2];
            resumed.plan.mean = (FixedFilm::Mean)plan[3];
            resumed.film = FixedFilm(settings.width, settings.height, resumed.plan.mean);
        }
    }

    // the kernels, on every rank's devices
    const bool timed = rc.time_limit > 0;
    std::atomic<bool> stop_all{false};
    std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
    UnitRenderOptions options;
    options.devices = devices;
    options.cache_dir = resolve_cache_dir(rc.kernel_cache);
    options.rank = (uint32_t)job.rank;
    options.ranks = (uint32_t)job.ranks;
    options.first_worker = (uint32_t)first;
    options.total_workers = (uint32_t)total;
    options.all_gpu = all_gpu == 1;
    options.stop = [&] { return stop_all.load() || g_signalled.load() || (timed && std::chrono::steady_clock::now() >= deadline); };
    if (!rc.resume.empty()) options.resume = &resumed;
    options.resumed_elsewhere = !root;  // rank 0 holds the finished units' film and counts
    ProgressLine progress(rc.quiet);
    progress.message("compiling kernels on " + std::to_string(total) + " devices of " + std::to_string(job.ranks) + " ranks ...");
    std::optional<UnitRender> render;
    if (int code = job.stage([&] {
            render.emplace(scene, settings, options);
            render->prepare();
        }))
        return code;
    uint64_t plan_units[2] = {render->plan().units, ~render->plan().units}, agreed[2] = {0, 0};
    MPI_Allreduce(plan_units, agreed, 2, MPI_UINT64_T, MPI_MIN, MPI_COMM_WORLD);
    if (job.agree(agreed[0] != ~agreed[1] ? 1 : 0)) {
        if (root) std::cerr << "caustic: error: the ranks planned different units (different caustic versions?)\n";
        return 1;
    }
    const UnitPlan plan = render->plan();
    const std::string name = render->name();

    // 3. the render, every rank's clock started together
    MPI_Barrier(MPI_COMM_WORLD);
    auto t0 = std::chrono::steady_clock::now();
    if (timed)
        deadline = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(rc.time_limit));
    render->start(timed, deadline);
    // tests: CAUSTIC_TEST_KILL_RANK=R:N, rank R dies (SIGKILL) at its N-th tick
    int kill_rank = -1;
    unsigned long long kill_at = 0, ticks = 0;
    if (const char* e = std::getenv("CAUSTIC_TEST_KILL_RANK"); e && *e) std::sscanf(e, "%d:%llu", &kill_rank, &kill_at);

    Progress p;
    p.target_spp = plan.work;
    p.stage = "units";
    uint64_t units_done = 0, next_write = rc.write_every > 0 ? (uint64_t)rc.write_every : ~0ull;
    uint64_t requests[2] = {0, 0};  // rank 0's, sent with the next tick: outputs, checkpoint
    double elapsed = 0, checkpointed = 0;
    uint64_t ticks_run = 0, sums = 0;  // for the summary: the ticks, and the films summed
    std::vector<uint64_t> written_at;
    std::vector<std::string> checkpoint_failed;
    auto meta = [&](double seconds) { return unit_render_meta(rc, name, p, units_done, seconds, settings.seed, "mpi: " + std::to_string(job.ranks) + " ranks"); };
    auto write_checkpoint_now = [&](Summed& s) {
        Checkpoint c;
        c.key = key;
        c.plan = plan;
        c.film = std::move(s.checkpoint_film);
        c.units = std::move(s.units);
        c.chains = std::move(s.chains);
        try {
            write_checkpoint(rc.checkpoint, c);
        } catch (const std::exception& e) {
            checkpoint_failed.push_back(e.what());
        }
    };
    for (;;) {
        auto tick_end = std::chrono::steady_clock::now() + std::chrono::milliseconds(100);
        bool rendering = true;
        while (rendering && std::chrono::steady_clock::now() < tick_end)
            rendering = render->wait(std::chrono::duration<double>(tick_end - std::chrono::steady_clock::now()).count());
        if (job.rank == kill_rank && ++ticks >= kill_at) std::raise(SIGKILL);
        Progress mine = render->progress();
        uint64_t tick[kTicks] = {rendering ? 1u : 0u, render->units_done(), mine.spp, mine.rays, g_signalled ? 1u : 0u,
                                 root ? requests[0] : 0, root ? requests[1] : 0};
        uint64_t all[kTicks];
        MPI_Allreduce(tick, all, kTicks, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
        elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (all[kStop]) stop_all = true;
        units_done = all[kUnits];
        p.spp = all[kWork];
        p.passes = plan.mean != FixedFilm::Mean::PerPixel ? all[kWork] : 0;
        p.rays = all[kRays];
        p.fraction = plan.mean == FixedFilm::Mean::PerWeight ? (plan.work ? (double)p.spp / (double)plan.work : 1.0)  // chains: by their passes
                                                             : plan.units ? (double)units_done / (double)plan.units : 1.0;
        ++ticks_run;
        if (all[kWriteOutputs] || all[kWriteCheckpoint]) {
            Summed s = sum_ranks(job, *render, settings.width, settings.height, plan.mean, all[kWriteCheckpoint] > 0);
            ++sums;
            if (root && all[kWriteOutputs]) {
                std::vector<std::string> failed;
                write_claimed_outputs(claimed, s.film.image(), meta(elapsed), rc.exposure, true, failed);
                written_at.push_back(requests[0]);
                if (!failed.empty() && !rc.quiet) progress.message("--write-every: " + failed.front());
            }
            if (root && all[kWriteCheckpoint]) write_checkpoint_now(s);
        }
        requests[0] = requests[1] = 0;
        if (root) {
            progress.update(p, elapsed, rc.time_limit);
            if (rc.write_every > 0 && p.spp >= next_write) {
                requests[0] = p.spp;
                while (next_write <= p.spp) next_write += (uint64_t)rc.write_every;
            }
            if (!rc.checkpoint.empty() && elapsed - checkpointed >= rc.checkpoint_every) {
                requests[1] = 1;
                checkpointed = elapsed;
            }
        }
        if (all[kRendering] == 0) break;
    }
    if (root) {
        progress.update(p, elapsed, rc.time_limit, true);
        progress.done();
    }

    // 4. the last films summed; rank 0 writes and reports
    auto s0 = std::chrono::steady_clock::now();
    Summed last = sum_ranks(job, *render, settings.width, settings.height, plan.mean, !rc.checkpoint.empty());
    const double last_sum_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - s0).count();
    ++sums;
    std::vector<std::string> encoded = job.gather(encode(render->reports()));
    int code = 0;
    if (root) {
        UnitRenderEnd end;
        end.name = name;
        end.progress = p;
        end.plan = plan;
        end.units_done = units_done;
        end.elapsed = elapsed;
        end.timed = timed;
        end.interrupted = stop_all.load();
        for (int r = 0; r < job.ranks; ++r)
            for (WorkerReport& w : decode(encoded[r], r)) end.reports.push_back(std::move(w));
        end.written_at = written_at;
        end.resumed_units = rc.resume.empty() ? 0 : resumed.units.size();
        end.resumed_chains = rc.resume.empty() ? 0 : resumed.chains.size();
        end.where = "on " + std::to_string(end.reports.size()) + " devices of " + std::to_string(job.ranks) + " ranks";
        std::ostringstream note;
        note.setf(std::ios::fixed);
        note.precision(3);
        // the last sum, with every device idle: the merge's own cost (read back, reduce, add)
        note << "ranks                      " << job.ranks << ", " << ticks_run << " ticks; films summed " << sums << (sums == 1 ? " time" : " times")
             << ", the last in " << last_sum_seconds << " s";
        end.notes.push_back(note.str());
        end.discarded = last.film.discarded();
        end.saturated = last.film.saturated();
        auto write_last = [&](std::vector<std::string>& failed, std::vector<std::string>& last_checkpoint_failed) {
            write_claimed_outputs(claimed, last.film.image(), meta(elapsed), rc.exposure, false, failed);
            if (!rc.checkpoint.empty()) write_checkpoint_now(last);
            last_checkpoint_failed = checkpoint_failed;
        };
        code = finish_unit_render(rc, pr, end, stats_file, write_last);
    }
    MPI_Bcast(&code, 1, MPI_INT, 0, MPI_COMM_WORLD);
    return code;
}

}  // namespace

int run_mpi_render(const RenderCommand& cmd) {
    MpiJob job;
    // a failure outside the stages leaves the other ranks inside a collective: end the job
    int code = 1;
    try {
        return render_rank(job, cmd);
    } catch (const InputError& e) {
        std::cerr << job.who() << "error: " << e.what() << "\n";
        code = 2;
    } catch (const std::exception& e) {
        std::cerr << job.who() << "error: " << e.what() << "\n";
    }
    MPI_Abort(MPI_COMM_WORLD, code);
    return code;
}

}  // namespace caustic
