// staged_timing.cpp - the photon benches' run timing (see staged_timing.h).
#include "staged_timing.h"

#include <algorithm>
#include <chrono>

#include "render/session.h"

namespace caustic {
namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

std::string StagedTiming::stages_cell() const {
    std::string cell;
    for (const auto& kv : stage_ms) cell += (cell.empty() ? "" : ";") + kv.first + "=" + std::to_string(kv.second);
    return cell;
}

StagedTiming time_staged_runs(Device& dev, Integrator& integ, int min_runs, const std::function<bool()>& step) {
    auto run = [&] {
        integ.reset(ResetScope::Scene);
        while (step()) {}
    };
    auto t0 = std::chrono::steady_clock::now();
    run();  // warm-up
    dev.finish();
    double warm_ms = ms_since(t0);
    StagedTiming t;
    t.runs = std::max(1, std::min(200, std::max(min_runs, (int)(300.0 / std::max(warm_ms, 1e-3)))));
    if (warm_ms > 1000.0) t.runs = 1;
    t0 = std::chrono::steady_clock::now();
    for (int r = 0; r < t.runs; ++r) run();
    dev.finish();
    t.run_ms = ms_since(t0) / t.runs;
    for (int r = 0; r < t.runs; ++r) {
        integ.reset(ResetScope::Scene);
        for (bool more = true; more;) {
            std::string stage = integ.progress().stage;
            auto s0 = std::chrono::steady_clock::now();
            more = step();
            dev.finish();
            t.stage_ms[stage] += ms_since(s0) / t.runs;
        }
    }
    return t;
}

}  // namespace caustic
