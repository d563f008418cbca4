// staged_timing.h - how the photon benches (bench tables, bench photons) time one configuration:
// runs back to back with no read-back inside one, then the same runs again with a wait after
// every stage, which splits the time by stage (the waits make that second total a little larger).
#pragma once

#include <functional>
#include <map>
#include <string>

namespace caustic {

class Device;
class Integrator;

struct StagedTiming {
    int runs = 0;                             // runs timed (each phase)
    double run_ms = 0.0;                      // one run, back to back
    std::map<std::string, double> stage_ms;   // one run, by the integrator's stage name
    // "stage=ms;stage=ms..." for a CSV cell
    std::string stages_cell() const;
};

// One run is integ.reset(Scene) and then `step` until it returns false (step does one iterate()
// and says whether the run goes on). A warm-up run comes first (first launches, capacity checks);
// then at least min_runs runs and about 0.3 s of them, at most 200 (GPU runs of a few ms timed
// five at a time varied by 30% between identical rows), one when the warm-up took over a second.
StagedTiming time_staged_runs(Device& dev, Integrator& integ, int min_runs, const std::function<bool()>& step);

}  // namespace caustic
