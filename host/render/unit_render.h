// unit_render.h - one render spread over several devices of this host (--devices). A worker a
// device: a thread with its own RenderSession (context, kernels, uploaded scene) and integrator.
// The integrator's units (Integrator::unit_plan: a pure function of the settings, each unit of
// (seed, index)) are handed out one at a time, so a slower device takes fewer; a finished unit is
// merged into its worker's fixed-point film (fixed_film.h), and the image is the films' sum: the
// same bit for bit whichever device rendered which unit, where the devices compute alike.
//
// A stop (the time, Ctrl-C) drops the units under way: the image holds the finished ones. A
// worker whose device fails (an error, out of memory) gives its unit back and ends; the render
// goes on while a worker is left, and a worker with nothing to take waits while units are under
// way elsewhere (one may come back). Every device call of a worker is made on its own thread.
//
// ppm and sppm (AlgorithmInfo::spreads_as_chains) carry each hit point's statistics from pass to
// pass, so they do not split into units: worker c runs a chain of its own, seed chain_seed(seed,
// c) (chain 0 the render's seed) and its share of the passes (or passes until the time is up),
// and the image is the chains' images averaged by their passes. Each chain is PPM over its own
// passes, so the average has the bias of a chain of P/C passes, not of one chain of P (the
// radius shrinks with a chain's own passes), with the variance of all P passes. A chain whose
// device fails is given back, from its last state where one was taken (else from its start): a
// worker that has finished its own chain runs it, in a session of its own. The chains go into checkpoints: a checkpoint asks each chain for its state at its next
// pass's start (Integrator::save_state) and holds the chains that ran all their passes in its
// film; a resumed chain goes on from its state, so the image is the uninterrupted render's.
#pragma once
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "checkpoint.h"
#include "integrator.h"

namespace caustic {

struct UnitRenderOptions {
    std::vector<DeviceChoice> devices;  // parse_device_list; a device twice: two workers
    std::string cache_dir;              // the kernel cache ("": none)
    std::function<bool()> stop;         // polled by every worker's launch window (thread-safe)
    const Checkpoint* resume = nullptr;  // --resume: its units are done (its key checked by the caller)
    bool resumed_elsewhere = false;      // MPI ranks but 0: resume's units are skipped, their film and counts are rank 0's
    // One process of an MPI render (host/mpi/): rank `rank` of `ranks` takes the units u with
    // u % ranks == rank, and its workers are chains first_worker, first_worker + 1, ... of
    // total_workers; every rank plans the units alike, from total_workers and all_gpu (every
    // rank's devices GPUs). total_workers 0: this process alone.
    uint32_t rank = 0, ranks = 1, first_worker = 0, total_workers = 0;
    bool all_gpu = false;
    // tests: worker fail_worker's device fails inside its fail_at_unit-th unit (0: the first; a chain: at its first pass)
    int fail_worker = -1;
    uint64_t fail_at_unit = 0;
};

// What a worker did, for the summary and --stats-json.
struct WorkerReport {
    std::string device;  // "cuda:0 (NVIDIA H100 ...)"
    std::vector<uint64_t> units;  // finished, in the order it finished them
    std::string failure;          // why it ended early ("": it did not)
    uint64_t given_back = 0;      // units it gave back to the others when it failed
    double compile_seconds = 0;
    uint64_t rays = 0;
    std::vector<std::string> summary;  // its integrator's summary lines, at its end
};

// Every device of the list is a GPU (the render then takes larger units: pixel_unit_plan).
bool devices_all_gpu(const std::vector<DeviceChoice>& devices);

// Chain c's seed (chain 0: the render's own).
uint32_t chain_seed(uint32_t seed, uint32_t chain);

class UnitRender {
public:
    UnitRender(const Scene& scene, const RenderSettings& settings, UnitRenderOptions options);
    ~UnitRender();  // stops and joins the workers
    // Opens every device and builds its kernels, in parallel; returns once every worker is ready
    // or has failed. Rethrows the first InputError (bad input: every worker meets it), and throws
    // DeviceError when no worker is left.
    void prepare();
    // The render's clock starts: no launch is planned past deadline (has_deadline), units go out.
    // image() and checkpoint() are for after start() (until then the workers wait for it).
    void start(bool has_deadline, std::chrono::steady_clock::time_point deadline);
    // Waits up to `seconds`, or until a unit is finished; true while any worker still renders.
    bool wait(double seconds);
    const UnitPlan& plan() const { return plan_; }
    Image image();                  // the finished units' merged image (waits for the running workers to read theirs back)
    // The finished units and their merged film, as image() gathers them (a checkpoint's; key unset).
    Checkpoint checkpoint();
    // The images of the chains stopped short (--time, Ctrl-C), weighted: in image(), not in a
    // checkpoint's film (which holds their states instead)
    FixedFilm stopped_chains() const;
    Progress progress() const;      // of the finished units (and the chains' passes so far)
    uint64_t units_done() const { return units_done_; }  // finished, the resumed checkpoint's among them
    uint64_t discarded() const;     // of the last image()
    uint64_t saturated() const;     // fixed-point sums held at their limit, of the last image()
    std::vector<WorkerReport> reports() const;  // complete once wait() has returned false
    std::string name() const { return name_; }  // the algorithm's

private:
    struct Worker;
    void run(Worker& w);
    void run_units(Worker& w, Integrator& integ);
    // chain c on w's device; false where the device failed (the chain given back) or the render stopped
    bool run_chain(Worker& w, Integrator& integ, Device& device, uint64_t chain);
    void give_back_chain(Worker& w, uint64_t chain);  // with its last state, for another device
    bool take_chain(Worker& w, uint64_t& chain);       // a chain given back, for w; false: none will come
    const std::string* resumed_state(uint64_t chain) const;  // the checkpoint's state of a chain under way
    // The next unit (one given back first), or kNoUnit when a snapshot newer than `served` is
    // wanted while none is free; false: none will come.
    bool take(uint64_t& unit, uint64_t served);
    void serve_snapshot(Worker& w, bool always);  // w's film read back, if asked for (or always)
    // every worker's snapshot, and the resumed; chain_states: for a checkpoint (the film then
    // without the chains stopped short, whose states go there)
    void gather(FixedFilm& film, std::vector<uint64_t>* units, std::vector<std::pair<uint64_t, std::string>>* chain_states);
    void serve_chain_state(Worker& w, Integrator& integ, uint64_t chain);  // its chain's state, taken between two passes, if asked for
    uint64_t chain_passes(uint64_t chain) const;  // a chain's share of the passes
    static constexpr uint64_t kNoUnit = ~(uint64_t)0;
    void give_back(uint64_t unit);  // a failed worker's unit
    void finished();                // the unit under way merged, or dropped at the stop
    void lose_film(Worker& w);      // w's device failed before its finished units were read back: give them back
    const Scene& scene_;
    RenderSettings settings_;
    UnitRenderOptions options_;
    UnitPlan plan_;
    bool chains_ = false;
    std::string name_;
    std::vector<std::unique_ptr<Worker>> workers_;
    mutable std::mutex mutex_;
    std::condition_variable cv_;
    int ready_ = 0;                 // workers prepared or failed
    bool started_ = false;
    std::atomic<bool> quit_{false};  // the destructor's stop
    bool has_deadline_ = false;
    std::chrono::steady_clock::time_point deadline_{};
    uint64_t next_unit_ = 0, in_flight_ = 0;
    std::deque<uint64_t> given_back_;  // units, or chains (whose states, where taken, are beside)
    std::map<uint64_t, std::string> given_back_states_;
    std::vector<bool> resumed_;     // units the checkpoint resumed from holds
    FixedFilm resumed_film_;
    std::atomic<uint64_t> snapshot_wanted_{0};  // image()'s requests
    std::atomic<uint64_t> units_done_{0}, work_done_{0};
    std::exception_ptr input_error_;
};

}  // namespace caustic
