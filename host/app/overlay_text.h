// overlay_text.h - what the preview's overlay needs that does not need a window, so the tests can
// check it: words wrapped to a width, and a frame rate that stays right when frames are slow.
#pragma once
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace caustic {

// Breaks text at spaces into lines no wider than max_width as `width` measures them (a long
// device name ran past the window's edge); a single word wider than that stays whole.
inline std::vector<std::string> wrap_words(const std::string& text, double max_width,
                                           const std::function<double(const std::string&)>& width) {
    std::vector<std::string> out;
    std::string line, word;
    auto flush = [&] {
        if (word.empty()) return;
        std::string joined = line.empty() ? word : line + " " + word;
        if (!line.empty() && width(joined) > max_width) {
            out.push_back(line);
            line = word;
        } else {
            line = joined;
        }
        word.clear();
    };
    for (char c : text) {
        if (c == ' ') flush();
        else word += c;
    }
    flush();
    if (!line.empty() || out.empty()) out.push_back(line);
    return out;
}

// Frames per second over at least 0.5 s of new frames. While no frame comes (one slower than
// 0.5 s, or an idle preview) the rate shown is at most one frame over the time waited so far,
// not 0 and then a burst.
class FrameRate {
public:
    using Clock = std::chrono::steady_clock;
    explicit FrameRate(Clock::time_point start) : since_(start) {}
    double update(uint64_t frames, Clock::time_point now, bool done) {
        double waited = std::chrono::duration<double>(now - since_).count();
        if (frames != last_frames_ && waited > 0.5) {
            fps_ = (frames - last_frames_) / waited;
            last_frames_ = frames;
            since_ = now;
        } else if (frames == last_frames_ && waited > 0.5 && !done) {
            fps_ = std::min(fps_, 1.0 / waited);
        }
        return fps_;
    }
private:
    Clock::time_point since_;
    uint64_t last_frames_ = 0;
    double fps_ = 0;
};

}  // namespace caustic
