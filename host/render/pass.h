// pass.h - an integrator's pass as it reads in the papers: a list of named steps (kernel stages,
// or a few stages that belong together) run in order. Each step does one bounded chunk per call
// and says when it is complete, so a long photon pass runs over several preview frames.
#pragma once
#include <functional>
#include <string>
#include <vector>

namespace caustic {

class Pass {
public:
    // chunk() does one bounded piece of the step and returns true once the step is complete.
    void add(const std::string& name, std::function<bool()> chunk) { steps_.push_back({name, std::move(chunk)}); }
    // Runs one chunk of the current step; true when that completed the last step (the cursor
    // then goes back to the first).
    bool run_next() {
        if (steps_.empty()) return true;
        if (!steps_[cursor_].chunk()) return false;
        if (++cursor_ < steps_.size()) return false;
        cursor_ = 0;
        return true;
    }
    void rewind() { cursor_ = 0; }
    // Back to the step of that name (the steps before it stand as they are).
    void rewind_to(const std::string& name) {
        for (size_t i = 0; i < steps_.size(); ++i)
            if (steps_[i].name == name) { cursor_ = i; return; }
        cursor_ = 0;
    }
    bool at_start() const { return cursor_ == 0; }
    const std::string& current() const { static const std::string none; return steps_.empty() ? none : steps_[cursor_].name; }
private:
    struct Step { std::string name; std::function<bool()> chunk; };
    std::vector<Step> steps_;
    size_t cursor_ = 0;
};

}  // namespace caustic
