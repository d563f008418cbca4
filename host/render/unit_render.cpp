#include "unit_render.h"

#include <algorithm>
#include <map>

#include "common/input_error.h"
#include "device_film.h"
#include "session.h"

namespace caustic {

namespace {

// A worker's finished units, folded into fixed-point sums on its device (cl/film.h: no transfer
// a unit) and read back only for an image; a device without doubles, and a chain's image, add on
// the host.
class WorkerFilm : public UnitSink {
public:
    WorkerFilm(Device& device, ProgramCache& programs, int width, int height, FixedFilm::Mean mean)
        : device_(device), pixels_((size_t)width * height), host_(width, height, mean), mean_(mean) {
        Program& prog = programs.get({}, "cl/programs/film.cl");
        size_t values = pixels_ * 3;
        fixed_ = device.alloc(values * sizeof(uint64_t));
        kept_ = device.alloc(pixels_ * sizeof(uint32_t));
        saturated_ = device.alloc(sizeof(uint32_t));
        device.fill_zero(*fixed_);
        device.fill_zero(*kept_);
        device.fill_zero(*saturated_);
        add_ = Stage(prog, "film_add_fixed");
        add_.buffers(*fixed_, *saturated_);
        add_unit_slot_ = add_.buffer(*fixed_);  // rebound to the unit's film at each add
        try {
            fold_ = Stage(prog, "film_fold_fixed");  // not compiled without cl_khr_fp64
            fold_.buffers(*fixed_, *kept_, *saturated_);
            fold_film_slot_ = fold_.buffer(*fixed_);
            fold_kept_slot_ = fold_.buffer(*kept_);
        } catch (const DeviceError&) {
            fold_ = Stage();
        }
    }
    void add_pixel_unit(DeviceFilm& film) override {
        if (!film.on_device() || !fold_.valid()) {
            std::vector<double> rgb;
            std::vector<uint32_t> kept;
            film.read_sums(rgb, kept);
            host_.add_pixel_sums(rgb, kept, (uint32_t)film.samples_per_pixel());
            return;
        }
        fold_.set_buffer(fold_film_slot_, film.film_buffer());
        fold_.set_buffer(fold_kept_slot_, film.kept_buffer());
        fold_.launch(pixels_);
        samples_ += film.samples_per_pixel();
    }
    void add_pass_unit(Buffer& fixed, uint64_t paths, uint64_t full_pass) override {
        add_.set_buffer(add_unit_slot_, fixed);
        add_.launch(pixels_ * 3);
        samples_ += paths;
        full_pass_ = full_pass;
    }
    FixedFilm& host() { return host_; }
    // Everything added so far, read back (on the worker's thread).
    FixedFilm read() const {
        FixedFilm out = host_;
        if (samples_ == 0) return out;
        std::vector<uint64_t> sums(pixels_ * 3);
        std::vector<uint32_t> kept(mean_ == FixedFilm::Mean::PerPixel ? pixels_ : 0);
        uint32_t saturated = 0;
        device_.download(*fixed_, sums.data(), sums.size() * sizeof(uint64_t));
        if (!kept.empty()) device_.download(*kept_, kept.data(), kept.size() * sizeof(uint32_t));
        device_.download(*saturated_, &saturated, sizeof saturated);
        out.add_fixed_sums(sums, kept, samples_, full_pass_, saturated);
        return out;
    }
private:
    Device& device_;
    size_t pixels_;
    FixedFilm host_;
    FixedFilm::Mean mean_;
    std::unique_ptr<Buffer> fixed_, kept_, saturated_;
    Stage fold_, add_;
    int fold_film_slot_ = 0, fold_kept_slot_ = 0, add_unit_slot_ = 0;
    uint64_t samples_ = 0, full_pass_ = 1;
};

}  // namespace

struct UnitRender::Worker {
    int index = 0;
    uint32_t chain = 0;  // its chain's number among every process's (ppm, sppm)
    DeviceChoice choice;
    std::thread thread;
    mutable std::mutex film_mutex;
    std::unique_ptr<WorkerFilm> film;  // on the worker's device
    FixedFilm snapshot;                // film's last read (film_mutex)
    std::vector<uint64_t> snapshot_units;  // the units in it (ppm, sppm: the chains finished)
    std::map<uint64_t, std::string> snapshot_states;  // ppm, sppm: the chains' states beside it
    uint64_t served = 0;               // the snapshot request it answers
    UnitPlan plan;
    bool ready = false, failed = false, running = false;
    bool chain_done = false;          // (mutex_) its chains are over: none of them can come back
    bool taking = false;              // (mutex_) waiting for a chain given back
    RenderSettings settings;          // the render's, or its chain's (seed, passes)
    std::atomic<uint64_t> live_work{0};  // a chain's passes so far
    // (film_mutex) its chains' last states between passes, for a checkpoint; the chains that ran
    // all their passes (finished units); the images of those stopped short, weighted
    std::map<uint64_t, std::string> chain_states;
    std::vector<uint64_t> complete_chains;
    FixedFilm stopped;
    WorkerReport report;
    std::atomic<uint64_t> rays{0};
    std::atomic<uint64_t> chain_rays{0};  // of the chains it has finished
};

uint32_t chain_seed(uint32_t seed, uint32_t chain) { return seed + chain * 0x9E3779B9u; }

bool devices_all_gpu(const std::vector<DeviceChoice>& devices) {
    std::vector<DeviceInfo> listed = list_devices();
    bool all = true;
    for (const DeviceChoice& c : devices) {
        bool gpu = false;
        for (const DeviceInfo& d : listed) gpu |= backend_name(d.backend) == c.backend && d.index == c.index && d.is_gpu;
        all &= gpu;
    }
    return all;
}

UnitRender::UnitRender(const Scene& scene, const RenderSettings& settings, UnitRenderOptions options)
    : scene_(scene), settings_(settings), options_(std::move(options)) {
    name_ = settings_.algo().name;
    chains_ = settings_.algo().spreads_as_chains;
    if (options_.devices.empty()) throw InputError("--devices", 0, "no device named");
    if (options_.ranks == 0 || options_.rank >= options_.ranks) throw std::logic_error("UnitRender: a rank outside the ranks");
    const bool alone = options_.total_workers == 0;
    const uint64_t chains = alone ? options_.devices.size() : options_.total_workers;
    const uint64_t passes = settings_.passes ? settings_.passes : settings_.spp;  // the family's rule
    if (chains_) {
        plan_.units = chains;
        plan_.work = passes;
        plan_.per_unit = (uint32_t)((passes + chains - 1) / chains);
        plan_.mean = FixedFilm::Mean::PerWeight;
    }
    // the unit's size from the kinds of the devices named (the same list, the same plan)
    settings_.unit_gpu_only = alone ? devices_all_gpu(options_.devices) : options_.all_gpu;
    settings_.unit_workers = (uint32_t)chains;
    for (size_t i = 0; i < options_.devices.size(); ++i) {
        auto w = std::make_unique<Worker>();
        w->index = (int)i;
        w->chain = (alone ? 0 : options_.first_worker) + (uint32_t)i;
        w->choice = options_.devices[i];
        w->settings = settings_;
        if (chains_) {
            w->settings.seed = chain_seed(settings_.seed, w->chain);
            w->settings.passes = (uint32_t)chain_passes(w->chain);
        }
        w->report.device = w->choice.backend + ":" + std::to_string(w->choice.index);
        workers_.push_back(std::move(w));
    }
}

uint64_t UnitRender::chain_passes(uint64_t chain) const {
    const uint64_t chains = plan_.units, passes = plan_.work;
    return passes / chains + (chain < passes % chains ? 1 : 0);
}

UnitRender::~UnitRender() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        quit_ = true;
        started_ = true;
    }
    cv_.notify_all();
    for (auto& w : workers_)
        if (w->thread.joinable()) w->thread.join();
}

void UnitRender::prepare() {
    for (auto& w : workers_) w->thread = std::thread([this, &w] { run(*w); });
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [&] { return ready_ == (int)workers_.size(); });
    if (input_error_) std::rethrow_exception(input_error_);
    std::string failures;
    const Worker* first = nullptr;
    for (const auto& w : workers_) {
        if (w->ready) {
            if (!first) first = w.get();
            // the plan depends on the settings alone: every device's integrator plans alike
            else if (w->plan.units != first->plan.units || w->plan.per_unit != first->plan.per_unit || w->plan.mean != first->plan.mean)
                throw std::logic_error("unit plans differ between devices");
        } else {
            failures += (failures.empty() ? "" : "; ") + w->report.device + ": " + w->report.failure;
        }
    }
    if (!first) throw DeviceError("no device of --devices could render: " + failures);
    if (!chains_) plan_ = first->plan;
    if (plan_.units == 0) throw InputError("--devices", 0, name_ + " does not spread over devices (its passes depend on each other): leave --devices out");
    if (const Checkpoint* c = options_.resume) {
        if (c->plan.units != plan_.units || c->plan.per_unit != plan_.per_unit || c->plan.mean != plan_.mean ||
            c->film.width() != settings_.width || c->film.height() != settings_.height)
            throw InputError("--resume", 0, "the checkpoint's units are not this render's");
        resumed_.assign(plan_.units, false);
        for (uint64_t u : c->units) {
            if (u >= plan_.units) throw InputError("--resume", 0, "the checkpoint holds unit " + std::to_string(u) + " of " + std::to_string(plan_.units));
            resumed_[u] = true;
            if (options_.resumed_elsewhere) continue;
            ++units_done_;
            work_done_ += chains_ ? chain_passes(u) : std::min<uint64_t>(plan_.per_unit, plan_.work - std::min(plan_.work, u * plan_.per_unit));
        }
        if (!options_.resumed_elsewhere) resumed_film_ = c->film;
    }
}

void UnitRender::start(bool has_deadline, std::chrono::steady_clock::time_point deadline) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        has_deadline_ = has_deadline;
        deadline_ = deadline;
        started_ = true;
    }
    cv_.notify_all();
}

bool UnitRender::wait(double seconds) {
    std::unique_lock<std::mutex> lock(mutex_);
    auto running = [&] {
        for (const auto& w : workers_)
            if (w->running) return true;
        return false;
    };
    const uint64_t done = units_done_;
    cv_.wait_for(lock, std::chrono::duration<double>(seconds), [&] { return !running() || units_done_ != done; });
    return running();
}

bool UnitRender::take(uint64_t& unit, uint64_t served) {
    unit = kNoUnit;
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
        if (quit_) return false;
        if (!given_back_.empty()) {
            unit = given_back_.front();
            given_back_.pop_front();
            ++in_flight_;
            return true;
        }
        // in the checkpoint, or another rank's
        while (next_unit_ < plan_.units && ((!resumed_.empty() && resumed_[next_unit_]) || next_unit_ % options_.ranks != options_.rank))
            ++next_unit_;
        if (next_unit_ < plan_.units) {
            unit = next_unit_++;
            ++in_flight_;
            return true;
        }
        if (in_flight_ == 0) return false;
        // a unit under way elsewhere may come back; the stop is polled meanwhile, and a snapshot
        // asked for is served (kNoUnit: the caller's serve_snapshot)
        if (options_.stop && options_.stop()) return false;
        if (snapshot_wanted_ > served) return true;
        cv_.wait_for(lock, std::chrono::milliseconds(20));
    }
}

void UnitRender::give_back(uint64_t unit) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        given_back_.push_back(unit);
        --in_flight_;
    }
    cv_.notify_all();
}

void UnitRender::finished() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        --in_flight_;
    }
    cv_.notify_all();
}

void UnitRender::run(Worker& w) {
    std::unique_ptr<Device> device;
    std::unique_ptr<RenderSession> session;
    auto end_setup = [&](bool ok) {
        std::lock_guard<std::mutex> lock(mutex_);
        w.ready = ok;
        w.failed = !ok;
        w.running = ok;
        ++ready_;
        cv_.notify_all();
    };
    // every device call on this thread, the session's end included (CUDA's context is current here)
    try {
        {
            // one device opened at a time: listing OpenCL's platforms from two threads at once
            // loses devices (PoCL)
            static std::mutex open_mutex;
            std::lock_guard<std::mutex> lock(open_mutex);
            device = open_device(w.choice.backend, w.choice.index);
        }
        w.report.device = device_name(device->info()) + " (" + device->info().name + ")";
        if (chains_ && w.settings.passes == 0) {
            w.chain_done = true;  // nothing to give back
            throw DeviceError("no pass left for its chain (more devices than passes)");
        }
        session = std::make_unique<RenderSession>(*device, scene_, w.settings, options_.cache_dir);
        session->prepare();
        w.report.compile_seconds = session->compile_seconds;
        if (chains_) {
            if (const std::string* state = resumed_state(w.chain)) {  // a chain under way in the checkpoint goes on from its state
                session->integrator().restore_state(*state);
                w.chain_states[w.chain] = *state;  // until a newer one is taken
            }
        }
        w.plan = chains_ ? plan_ : session->integrator().unit_plan();
        w.film = std::make_unique<WorkerFilm>(*device, session->programs(), session->settings().width, session->settings().height,
                                              w.plan.mean);
        w.snapshot = FixedFilm(session->settings().width, session->settings().height, w.plan.mean);
    } catch (const InputError&) {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            if (!input_error_) input_error_ = std::current_exception();
        }
        w.report.failure = "bad input";
        w.film.reset();  // before the device, on this thread
        end_setup(false);
        return;
    } catch (const std::exception& e) {
        w.report.failure = std::string("before its first unit: ") + e.what();
        w.film.reset();
        if (chains_ && !w.chain_done) give_back_chain(w, w.chain);  // another device runs it
        end_setup(false);
        return;
    }
    end_setup(true);
    {
        std::unique_lock<std::mutex> lock(mutex_);
        cv_.wait(lock, [&] { return started_; });
        if (has_deadline_) session->set_deadline(deadline_);
    }
    Integrator& integ = session->integrator();
    LaunchWindow& window = device->launches();
    window.set_stop([this] { return quit_ || (options_.stop && options_.stop()); });
    if (chains_) {
        // its own chain (unless the checkpoint holds it finished), then any a failed device gave back
        bool ok = (resumed_.size() > w.chain && resumed_[w.chain]) || run_chain(w, integ, *device, w.chain);
        for (uint64_t chain; ok && take_chain(w, chain);) {
            RenderSettings cs = settings_;
            cs.seed = chain_seed(settings_.seed, (uint32_t)chain);
            cs.passes = (uint32_t)chain_passes(chain);
            std::unique_ptr<RenderSession> other;
            std::string state;
            try {
                other = std::make_unique<RenderSession>(*device, scene_, cs, options_.cache_dir);
                other->prepare();
                if (has_deadline_) other->set_deadline(deadline_);
                {
                    std::lock_guard<std::mutex> lock(mutex_);
                    auto it = given_back_states_.find(chain);
                    if (it != given_back_states_.end()) state = std::move(it->second), given_back_states_.erase(it);
                }
                if (!state.empty()) {
                    other->integrator().restore_state(state);
                    std::lock_guard<std::mutex> lock(w.film_mutex);
                    w.chain_states[chain] = state;
                }
            } catch (const std::exception& e) {
                w.report.failure = std::string("taking a chain given back: ") + e.what();
                if (!state.empty()) {
                    std::lock_guard<std::mutex> lock(w.film_mutex);
                    w.chain_states[chain] = state;
                }
                give_back_chain(w, chain);
                break;
            }
            ok = run_chain(w, other->integrator(), *device, chain);
            other.reset();  // on this thread
        }
        {
            std::lock_guard<std::mutex> lock(mutex_);
            w.chain_done = true;  // no chain of it can come back now
        }
        cv_.notify_all();
    } else {
        run_units(w, integ);
    }
    window.set_stop(nullptr);
    try {
        device->finish();
        serve_snapshot(w, true);  // the worker's last film, for the image
    } catch (const std::exception& e) {
        if (w.report.failure.empty()) w.report.failure = e.what();
        if (!chains_) lose_film(w);  // (a chain's film is on the host)
    }
    try {
        if (!chains_) w.rays = integ.progress().rays;  // (a chain's are counted at its end: a worker may run several)
        w.report.summary = integ.summary();
    } catch (const std::exception&) {
    }
    w.report.rays = w.rays;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        w.running = false;  // the render's clock stops here: freeing the device's memory is not rendering
    }
    cv_.notify_all();
    // the film's buffers, the session's and the device itself, on this thread (CUDA's context is current here)
    w.film.reset();
    session.reset();
    device.reset();
}

void UnitRender::lose_film(Worker& w) {
    std::vector<uint64_t> lost;
    {
        std::lock_guard<std::mutex> lock(w.film_mutex);
        for (uint64_t u : w.report.units)
            if (std::find(w.snapshot_units.begin(), w.snapshot_units.end(), u) == w.snapshot_units.end()) lost.push_back(u);
        w.report.units = w.snapshot_units;  // what the last read-back holds stands
    }
    if (lost.empty()) return;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        for (uint64_t u : lost) {
            given_back_.push_back(u);
            --units_done_;
            work_done_ -= std::min<uint64_t>(plan_.per_unit, plan_.work - std::min(plan_.work, u * plan_.per_unit));
        }
        w.report.given_back += lost.size();
    }
    cv_.notify_all();
}

void UnitRender::serve_snapshot(Worker& w, bool always) {
    uint64_t wanted = snapshot_wanted_;
    if (!always && wanted <= w.served) return;
    std::vector<uint64_t> units;
    std::map<uint64_t, std::string> states;
    {
        std::lock_guard<std::mutex> lock(w.film_mutex);
        // every unit in the film read next (their folds are enqueued); a chain's worker reads its
        // film (on the host) on its own thread, so its finished chains and states match the film
        units = chains_ ? w.complete_chains : w.report.units;
        if (chains_) states = w.chain_states;
    }
    FixedFilm f = w.film->read();
    {
        std::lock_guard<std::mutex> lock(w.film_mutex);
        w.snapshot = std::move(f);
        w.snapshot_units = std::move(units);
        w.snapshot_states = std::move(states);
    }
    {
        std::lock_guard<std::mutex> lock(mutex_);
        w.served = std::max(w.served, wanted);
    }
    cv_.notify_all();
}

void UnitRender::run_units(Worker& w, Integrator& integ) {
    uint64_t unit = 0, taken = 0;
    auto rays_read = std::chrono::steady_clock::now();
    bool holding = false;
    try {
        while (take(unit, w.served)) {
            if (unit == kNoUnit) {  // a snapshot is wanted while this worker waits for units
                serve_snapshot(w, false);
                continue;
            }
            holding = true;
            integ.begin_unit(unit);
            bool fail = w.index == options_.fail_worker && taken == options_.fail_at_unit;
            ++taken;
            while (integ.iterate()) {
                if (fail) throw DeviceError("a launch failed (the test hook of this worker)");
            }
            if (fail) throw DeviceError("a launch failed (the test hook of this worker)");
            integ.add_unit(*w.film);  // folded on the device, behind the unit's launches
            {
                std::lock_guard<std::mutex> lock(w.film_mutex);
                w.report.units.push_back(unit);
            }
            holding = false;
            work_done_ += std::min<uint64_t>(plan_.per_unit, plan_.work - std::min(plan_.work, unit * plan_.per_unit));
            ++units_done_;
            finished();  // wakes wait()
            // the ray count is a read-back, which waits for the device: a few times a second
            if (std::chrono::steady_clock::now() - rays_read > std::chrono::milliseconds(200)) {
                w.rays = integ.progress().rays;
                rays_read = std::chrono::steady_clock::now();
            }
            serve_snapshot(w, false);
        }
    } catch (const LaunchCancelled&) {
        // the stop: the unit under way is dropped
        if (holding) finished();
    } catch (const std::exception& e) {
        w.report.failure = e.what();
        if (holding) {
            give_back(unit);  // the others render it
            std::lock_guard<std::mutex> lock(mutex_);
            ++w.report.given_back;
        }
        // the finished units are on the device: read them back, or give them back too
        try {
            serve_snapshot(w, true);
        } catch (const std::exception&) {
            lose_film(w);
        }
    }
}

void UnitRender::serve_chain_state(Worker& w, Integrator& integ, uint64_t chain) {
    if (integ.saves_state()) {
        std::string state = integ.save_state();
        if (state.empty()) return;  // inside a pass: at the next pass's start
        std::lock_guard<std::mutex> lock(w.film_mutex);
        w.chain_states[chain] = std::move(state);
    }
    serve_snapshot(w, true);  // the film of the chains it has finished, with the state beside it
}

bool UnitRender::run_chain(Worker& w, Integrator& integ, Device& device, uint64_t chain) {
    bool fail = w.index == options_.fail_worker && chain == w.chain;
    device.launches().set_stop([this] { return quit_ || (options_.stop && options_.stop()); });  // (the last chain's end cleared it)
    auto polled = std::chrono::steady_clock::now();
    try {
        while (integ.iterate()) {
            if (fail) throw DeviceError("a launch failed (the test hook of this worker)");
            if (snapshot_wanted_ > w.served) serve_chain_state(w, integ, chain);
            if (std::chrono::steady_clock::now() - polled > std::chrono::milliseconds(200)) {
                Progress p = integ.progress();
                w.live_work = p.passes;
                w.rays = w.chain_rays + p.rays;
                polled = std::chrono::steady_clock::now();
            }
        }
    } catch (const LaunchCancelled&) {
        // the stop: the chain's whole passes stand
    } catch (const std::exception& e) {
        w.report.failure = e.what();
        w.live_work = 0;
        give_back_chain(w, chain);  // from its last state: another device goes on with it
        return false;
    }
    // the chain's image: its resolve is a launch, which the stop must not cancel now
    device.launches().set_stop(nullptr);
    try {
        device.finish();
        Progress p = integ.progress();
        w.chain_rays += p.rays;
        w.rays = w.chain_rays.load();
        if (p.passes > 0) {
            Image image = integ.image();
            const bool complete = integ.done();
            std::lock_guard<std::mutex> lock(w.film_mutex);
            // a chain stopped short is in the image, but a checkpoint holds its state instead
            if (complete) {
                w.film->host().add_weighted_image(image, p.passes);
                w.complete_chains.push_back(chain);
                w.chain_states.erase(chain);
            } else {
                if (w.stopped.width() == 0) w.stopped = FixedFilm(image.width, image.height, FixedFilm::Mean::PerWeight);
                w.stopped.add_weighted_image(image, p.passes);
            }
            w.report.units.push_back(chain);
            work_done_ += p.passes;
            ++units_done_;
        }
    } catch (const std::exception& e) {
        w.report.failure = e.what();
        w.live_work = 0;
        give_back_chain(w, chain);
        return false;
    }
    w.live_work = 0;
    return !(options_.stop && options_.stop()) && !quit_;  // stopped: no other chain starts
}

void UnitRender::give_back_chain(Worker& w, uint64_t chain) {
    std::string state;
    {
        std::lock_guard<std::mutex> film_lock(w.film_mutex);
        auto it = w.chain_states.find(chain);
        if (it != w.chain_states.end()) {
            state = std::move(it->second);
            w.chain_states.erase(it);
        }
        w.snapshot_states.erase(chain);  // its state is the given-back one from here
    }
    {
        std::lock_guard<std::mutex> lock(mutex_);
        given_back_.push_back(chain);
        if (!state.empty()) given_back_states_[chain] = std::move(state);
        ++w.report.given_back;
    }
    cv_.notify_all();
}

bool UnitRender::take_chain(Worker& w, uint64_t& chain) {
    std::unique_lock<std::mutex> lock(mutex_);
    w.taking = true;
    for (;;) {
        // (a chain given back before the checkpoint was read may be one it holds finished)
        while (!given_back_.empty() && resumed_.size() > given_back_.front() && resumed_[given_back_.front()]) given_back_.pop_front();
        if (!quit_ && !(options_.stop && options_.stop()) && !given_back_.empty()) {
            chain = given_back_.front();
            given_back_.pop_front();
            w.taking = false;
            return true;
        }
        if (snapshot_wanted_ > w.served) {  // a checkpoint waits for this worker's film too
            lock.unlock();
            serve_snapshot(w, true);
            lock.lock();
            continue;
        }
        // another device's chain may still fail and come back (not from one that waits here too)
        bool pending = false;
        for (const auto& o : workers_) pending |= o.get() != &w && o->ready && !o->chain_done && !o->taking;
        if (quit_ || (options_.stop && options_.stop()) || !pending) {
            w.taking = false;
            return false;
        }
        cv_.wait_for(lock, std::chrono::milliseconds(20));
    }
}

const std::string* UnitRender::resumed_state(uint64_t chain) const {
    if (!options_.resume) return nullptr;
    for (const auto& [c, state] : options_.resume->chains)
        if (c == chain) return &state;
    return nullptr;
}

void UnitRender::gather(FixedFilm& sum, std::vector<uint64_t>* units, std::vector<std::pair<uint64_t, std::string>>* chain_states) {
    {
        // the films are on the workers' devices: every running worker reads its own back
        // (after its unit under way), and the caller waits for them
        std::unique_lock<std::mutex> lock(mutex_);
        uint64_t wanted = ++snapshot_wanted_;
        cv_.notify_all();
        cv_.wait(lock, [&] {
            for (const auto& w : workers_)
                if (w->running && w->served < wanted) return false;
            return true;
        });
    }
    sum = resumed_film_;
    if (units && options_.resume && !options_.resumed_elsewhere) *units = options_.resume->units;
    for (const auto& w : workers_) {
        std::lock_guard<std::mutex> lock(w->film_mutex);
        sum.add(w->snapshot);
        if (!chains_) {
            if (units) units->insert(units->end(), w->snapshot_units.begin(), w->snapshot_units.end());
        } else if (chain_states) {
            // for a checkpoint: the finished chains, and the state of the others where one was
            // taken, as they were when the film was read
            if (units) units->insert(units->end(), w->snapshot_units.begin(), w->snapshot_units.end());
            for (const auto& cs : w->snapshot_states) chain_states->push_back(cs);
        } else {
            sum.add(w->stopped);  // for the image: the chains stopped short too
        }
    }
    if (chain_states) {
        std::lock_guard<std::mutex> lock(mutex_);
        for (const auto& cs : given_back_states_) chain_states->push_back(cs);  // given back, not yet taken
        // one state a chain (a worker's snapshot may be a moment behind a give-back)
        std::sort(chain_states->begin(), chain_states->end(), [](const auto& a, const auto& b) { return a.first < b.first; });
        chain_states->erase(std::unique(chain_states->begin(), chain_states->end(), [](const auto& a, const auto& b) { return a.first == b.first; }),
                            chain_states->end());
    }
    if (units) std::sort(units->begin(), units->end());
}

Image UnitRender::image() {
    FixedFilm sum;
    gather(sum, nullptr, nullptr);
    if (sum.width() == 0) return Image{settings_.width, settings_.height, std::vector<float>((size_t)settings_.width * settings_.height * 3, 0.0f)};
    return sum.image();
}

Checkpoint UnitRender::checkpoint() {
    Checkpoint c;
    c.plan = plan_;
    gather(c.film, &c.units, &c.chains);
    if (c.film.width() == 0) c.film = FixedFilm(settings_.width, settings_.height, plan_.mean);
    return c;
}

FixedFilm UnitRender::stopped_chains() const {
    FixedFilm sum;
    for (const auto& w : workers_) {
        std::lock_guard<std::mutex> lock(w->film_mutex);
        sum.add(w->stopped);
    }
    return sum;
}

uint64_t UnitRender::discarded() const {
    uint64_t d = resumed_film_.discarded();
    for (const auto& w : workers_) {
        std::lock_guard<std::mutex> lock(w->film_mutex);
        d += w->snapshot.discarded();
    }
    return d;
}

uint64_t UnitRender::saturated() const {
    uint64_t d = resumed_film_.saturated();
    for (const auto& w : workers_) {
        std::lock_guard<std::mutex> lock(w->film_mutex);
        d += w->snapshot.saturated();
    }
    return d;
}

Progress UnitRender::progress() const {
    Progress p;
    uint64_t work = work_done_;
    for (const auto& w : workers_) work += w->live_work;
    if (plan_.mean != FixedFilm::Mean::PerPixel) p.passes = work;
    p.spp = work;
    p.target_spp = plan_.work;
    // (a chain is one unit: its passes say how far it is)
    p.fraction = chains_ ? (plan_.work ? (double)work / (double)plan_.work : 1.0) : plan_.units ? (double)units_done_ / (double)plan_.units : 1.0;
    for (const auto& w : workers_) p.rays += w->rays;
    p.stage = "units";
    return p;
}

std::vector<WorkerReport> UnitRender::reports() const {
    std::vector<WorkerReport> out;
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& w : workers_) {
        std::lock_guard<std::mutex> film_lock(w->film_mutex);
        out.push_back(w->report);
        out.back().rays = w->rays;
    }
    return out;
}

}  // namespace caustic
