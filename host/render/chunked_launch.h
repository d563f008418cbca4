// chunked_launch.h - a stage over many independent items (pixels, photon paths) launched a chunk
// at a time, one chunk a call, each chunk sized from the stage's measured device time per item so
// that it takes about the render's target (100 ms; 30 ms in the preview). So no launch runs long
// enough to hold up a deadline, a Ctrl-C or a preview frame: pm_accurate's gather of 64 rays at
// every pixel of a 512^2 film, one launch of 5 s on two CPU cores, becomes some fifty. The
// chunked stages' results do not depend on the split (a pixel's sums are its own; photon deposits
// and splats are fixed-point sums; photon maps are read in an order-free way), so the image is the
// same bit for bit whatever the chunks (tested).
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>

#include "stage.h"

namespace caustic {

struct LaunchPolicy {
    double target_seconds = 0.1;   // what a launch should take
    size_t first_items = 1024;     // a stage's first launches, before any of its launches is timed
    size_t max_items = ~size_t(0); // the most a launch takes (a CPU: kCpuMaxItemsPerLaunch)
    size_t fixed_items = 0;        // nonzero: every launch takes this many (tests), time plays no part
};

class ChunkedLaunch {
public:
    ChunkedLaunch() = default;
    // `stage` is an integrator's member, launched through this pointer: a stage made again (its
    // buffers bound anew) is assigned to the same member, so the pointer and the timing stand.
    ChunkedLaunch(Stage& stage, const LaunchPolicy& policy) : stage_(&stage), policy_(policy) {}
    // Launches the next chunk of items [0, total) (offset by `base`: the items are base + i);
    // true once the whole range has been launched, and the next call starts it again. `work`:
    // how much each item does this time, relative to other calls (the pixel sampler's samples per
    // pixel), so that the time per item learnt from one pass sizes the next.
    bool step(size_t total, size_t base = 0, double work = 1.0);
    void rewind() { next_ = 0; }
    bool at_start() const { return next_ == 0; }
    size_t position() const { return next_; }  // the items launched of the range under way
    // The warm-up of a stage launched this way over `total` items: the launch sizes it will use.
    void warm_up(size_t total);
    size_t most_items(size_t total) const;  // the largest launch over `total` items
private:
    size_t chunk_items(size_t remaining, double work);
    Stage* stage_ = nullptr;
    LaunchPolicy policy_;
    size_t next_ = 0, chunk_ = 0;
    uint64_t launches_ = 0;
    // the last few launches, to read their device times once they complete
    struct Timed { uint64_t id = 0; double work = 0; };  // work: items times their work
    std::array<Timed, 4> recent_{};
    double seconds_per_work_ = 0;
};

}  // namespace caustic
