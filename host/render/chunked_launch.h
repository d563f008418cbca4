// chunked_launch.h - a stage over many independent items (pixels, photon paths) launched a chunk
// at a time, one chunk a call, each chunk sized from the stage's measured device time per item so
// that it takes about the render's target (50 ms; 30 ms in the preview). So no launch runs long
// enough to hold up a deadline, a Ctrl-C or a preview frame: pm_accurate's gather of 64 rays at
// every pixel of a 512^2 film, one 12.6 s launch on two CPU cores, becomes a few hundred. The
// chunked stages' results do not depend on the split (a pixel's sums are its own; photon
// deposits and splats are fixed-point sums; photon maps are read in an order-free way), so the
// image is the same bit for bit whatever the chunks (tested).
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>

#include "stage.h"

namespace caustic {

struct LaunchPolicy {
    double target_seconds = 0.05;  // what a launch should take
    size_t first_items = 1024;     // a stage's first launches, before any of its launches is timed
    size_t max_items = ~size_t(0); // the most a launch takes (a CPU: kCpuMaxItemsPerLaunch)
    size_t fixed_items = 0;        // nonzero: every launch takes this many (tests), time plays no part
};

class ChunkedLaunch {
public:
    ChunkedLaunch() = default;
    ChunkedLaunch(Stage& stage, const LaunchPolicy& policy) : stage_(&stage), policy_(policy) {}
    // The stage was made again (new buffers bound): the timing carries over.
    void set_stage(Stage& stage) { stage_ = &stage; }
    // Launches the next chunk of items [0, total) (offset by `base`: the items are base + i);
    // true once the whole range has been launched, and the next call starts it again.
    bool step(size_t total, size_t base = 0);
    // The whole range now, chunk after chunk (from where it stands).
    void run(size_t total, size_t base = 0) { while (!step(total, base)) {} }
    void rewind() { next_ = 0; }
    bool at_start() const { return next_ == 0; }
    size_t position() const { return next_; }  // the items launched of the range under way
    // The warm-up of a stage launched this way over `total` items: the launch sizes it will use.
    void warm_up(size_t total);
    size_t most_items(size_t total) const;  // the largest launch over `total` items
    uint64_t launches() const { return launches_; }
private:
    size_t chunk_items(size_t remaining);
    Stage* stage_ = nullptr;
    LaunchPolicy policy_;
    size_t next_ = 0, chunk_ = 0;
    uint64_t launches_ = 0;
    // the last few launches, to read their device times once they complete
    struct Timed { uint64_t id = 0; size_t items = 0; };
    std::array<Timed, 4> recent_{};
    double seconds_per_item_ = 0;
};

}  // namespace caustic
