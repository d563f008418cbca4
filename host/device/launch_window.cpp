#include "launch_window.h"

#include <algorithm>

namespace caustic {

void LaunchWindow::retire_front() {
    InFlight& f = in_flight_.front();
    double s = f.event->seconds();
    stats_.longest_seconds = std::max(stats_.longest_seconds, s);
    done_[f.id % kRemembered] = {f.id, s};
    in_flight_.pop_front();
}

void LaunchWindow::before_launch() {
    if (stop_ && stop_()) throw LaunchCancelled{};
    // an in-order queue completes its launches in order: the front is the oldest
    while (!in_flight_.empty() && in_flight_.front().event->complete()) retire_front();
    if (in_flight_.size() < kMaxInFlight) return;
    while (in_flight_.size() >= kMaxInFlight) {
        in_flight_.front().event->wait();
        retire_front();
    }
    // a stop asked for while the host waited
    if (stop_ && stop_()) throw LaunchCancelled{};
}

uint64_t LaunchWindow::after_launch(std::unique_ptr<LaunchEvent> event) {
    uint64_t id = next_id_++;
    in_flight_.push_back({id, std::move(event)});
    ++stats_.launches;
    stats_.max_in_flight = std::max<uint32_t>(stats_.max_in_flight, (uint32_t)in_flight_.size());
    if (stop_ && stop_()) ++stats_.after_stop;
    return id;
}

void LaunchWindow::retire_all() {
    while (!in_flight_.empty()) {
        in_flight_.front().event->wait();  // complete already: returns at once
        retire_front();
    }
}

double LaunchWindow::seconds(uint64_t id) {
    while (!in_flight_.empty() && in_flight_.front().event->complete()) retire_front();
    const auto& d = done_[id % kRemembered];
    return d.first == id ? d.second : -1.0;
}

}  // namespace caustic
