// launch_window.h - what every backend's kernel launches go through. At most two launches are in
// flight: one is enqueued only when no more than one other is still queued or running, so the
// host runs at most one launch ahead of the device, and a clock or a Ctrl-C checked on the host
// is checked against work that has run, not work that has been queued (PoCL's queue has no bound:
// sppm passes queued by the thousand made `--time 2` run for minutes). The window also keeps
// each launch's device time, which sizes the chunked stages (host/render/chunked_launch.h), and
// stops launches once a stop is asked for: a launch asked for after that throws LaunchCancelled
// and nothing is enqueued.
#pragma once
#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>

namespace caustic {

// Thrown instead of enqueueing a launch once the window's stop condition holds. Not a
// std::exception: no handler of errors may take a stop for a failure.
struct LaunchCancelled {};

struct LaunchStats {
    uint64_t launches = 0;          // enqueued
    uint32_t max_in_flight = 0;     // the most launches queued or running at once
    double longest_seconds = 0;     // the longest launch's device time
    uint64_t after_stop = 0;        // launches whose enqueue ended after the stop condition held
};

// One launch as its backend follows it (an OpenCL event, a pair of CUDA events).
class LaunchEvent {
public:
    virtual ~LaunchEvent() = default;
    virtual bool complete() = 0;   // without waiting
    virtual void wait() = 0;
    virtual double seconds() = 0;  // device time, once complete
};

class LaunchWindow {
public:
    static constexpr size_t kMaxInFlight = 2;
    // Before an enqueue: throws LaunchCancelled if the stop condition holds; retires the launches
    // that have completed and waits for the oldest while kMaxInFlight are in flight.
    void before_launch();
    // After the enqueue: the launch's event. Returns the launch's id (ids start at 1).
    uint64_t after_launch(std::unique_ptr<LaunchEvent> event);
    // After the device finished everything: every launch in flight is complete.
    void retire_all();
    // A launch's device time once known (it completed and was retired), else -1. The most recent
    // kRemembered are kept.
    double seconds(uint64_t id);
    // The stop condition (empty: none). Checked before and after every enqueue.
    void set_stop(std::function<bool()> stop) { stop_ = std::move(stop); }
    // Launches queued or running, as far as the last check found (before_launch checks).
    size_t in_flight() const { return in_flight_.size(); }
    const LaunchStats& stats() const { return stats_; }
    void reset_stats() { stats_ = LaunchStats{}; }
private:
    void retire_front();
    static constexpr size_t kRemembered = 64;
    struct InFlight { uint64_t id; std::unique_ptr<LaunchEvent> event; };
    std::deque<InFlight> in_flight_;
    std::array<std::pair<uint64_t, double>, kRemembered> done_{};  // (id, seconds), by id % kRemembered
    uint64_t next_id_ = 1;
    std::function<bool()> stop_;
    LaunchStats stats_;
};

}  // namespace caustic
