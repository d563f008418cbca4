#include "chunked_launch.h"

#include <algorithm>

namespace caustic {

size_t ChunkedLaunch::most_items(size_t total) const {
    if (policy_.fixed_items) return std::min(total, policy_.fixed_items);
    return std::min(total, policy_.max_items);
}

void ChunkedLaunch::warm_up(size_t total) {
    size_t most = std::max<size_t>(1, most_items(total));
    stage_->warm_up(1, most);
}

size_t ChunkedLaunch::chunk_items(size_t remaining, double work) {
    if (policy_.fixed_items) return std::min(remaining, policy_.fixed_items);
    // the newest of the recent launches whose device time is known gives the time per unit of work
    LaunchWindow& window = stage_->device().launches();
    for (size_t k = 0; k < recent_.size(); ++k) {
        size_t i = (launches_ + recent_.size() - 1 - k) % recent_.size();
        Timed& t = recent_[i];
        if (!t.id) continue;
        double s = window.seconds(t.id);
        if (s < 0) continue;
        if (s > 0 && t.work > 0) seconds_per_work_ = s / t.work;
        for (Timed& older : recent_) if (older.id && older.id <= t.id) older = Timed{};  // read
        break;
    }
    size_t want = chunk_ ? chunk_ : policy_.first_items;
    if (seconds_per_work_ > 0) {
        double fit = policy_.target_seconds / (seconds_per_work_ * work);
        // grow by at most 8 times a launch: a short launch's time is mostly overhead
        double most = chunk_ ? 8.0 * (double)chunk_ : fit;
        want = (size_t)std::max(1.0, std::min({fit, most, 1e15}));
    }
    const size_t group = 64;  // whole work-groups
    if (want > group) want -= want % group;
    want = std::clamp<size_t>(want, 1, policy_.max_items);
    chunk_ = want;
    if (remaining <= want) return remaining;
    // the rest in launches of equal size, not full ones and a sliver: each launch ends with some
    // of the device idle (its last work-groups), so fewer and even launches waste least
    size_t launches = (remaining + want - 1) / want;
    size_t even = (remaining + launches - 1) / launches;
    even = (even + group - 1) / group * group;
    return std::min({even, want, remaining});
}

bool ChunkedLaunch::step(size_t total, size_t base, double work) {
    if (next_ >= total) {  // nothing (left) to launch
        next_ = 0;
        return true;
    }
    size_t n = chunk_items(total - next_, work);
    uint64_t id = stage_->launch(n, base + next_);
    recent_[launches_ % recent_.size()] = Timed{id, (double)n * work};
    ++launches_;
    next_ += n;
    if (next_ < total) return false;
    next_ = 0;
    return true;
}

}  // namespace caustic
