// render_worker.h - the preview's render thread. It owns the device and the integrator (a CUDA
// context is current on one thread), compiles kernels while the window stays responsive, then
// runs one bounded launch (~30 ms) per iteration and publishes the image. The window thread only
// posts requests (camera, algorithm, debug view, reset, save) and draws what was published.
#pragma once
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "render/image_io.h"
#include "render/session.h"

namespace caustic {

struct PublishedFrame {
    Image image;
    Progress progress;
    std::string algo, device, status;
    std::vector<std::string> debug_views;
    int debug_view = 0;
    uint64_t iterations = 0;
    double error_relmse = -1;  // against --reference
    bool ready = false;        // kernels built and rendering
    bool done = false;         // the integrator reached its target (spp, passes)
    std::string error;         // a failure (shown in the window)
    std::string under_cursor;  // the shape and material the pixel under the cursor shows first
};

class RenderWorker {
public:
    // record_frames: keep each rendered frame's time for frame_times() (--frame-log)
    RenderWorker(const Scene& scene, const RenderSettings& settings, const SessionOptions& options, const Image* reference,
                 bool record_frames = false);
    ~RenderWorker();
    void set_camera(const SceneCamera& camera);
    void set_algorithm(const std::string& algo);
    void cycle_debug_view();
    void set_debug_pixel(int x, int y);  // the pixel the gather view looks at
    void set_pick_pixel(int x, int y);   // the pixel under the cursor (-1: none): its surface named
    void restart();
    // No more iterations (--frames reached its count): the frame published last stays.
    void hold();
    void save(const std::string& stem, double exposure);  // stem.exr and stem.png
    // Copies the newest frame if it changed since the last call; returns whether it did.
    bool take_frame(PublishedFrame& out);
    uint64_t iterations() const { return iterations_; }
    // When each rendered frame (an iteration and its published image) was ready, in seconds of the
    // steady clock: the preview's responsiveness (--frame-log).
    struct FrameTime { double seconds; std::string stage; };  // the stage the frame's iteration ran
    std::vector<FrameTime> frame_times();
    bool idle() const { return idle_; }  // ready, and the integrator has finished its target
private:
    void run();
    void start_session();
    Scene scene_;
    RenderSettings settings_;
    SessionOptions options_;
    std::optional<Image> reference_;
    std::unique_ptr<RenderSession> session_;
    std::thread thread_;
    std::mutex mutex_;
    std::condition_variable wake_;
    bool quit_ = false, frame_dirty_ = false, held_ = false, record_frames_ = false;
    std::optional<SceneCamera> pending_camera_;
    std::optional<std::string> pending_algo_, pending_save_;
    std::optional<std::pair<int, int>> pending_pixel_, pending_pick_;
    std::pair<int, int> pick_pixel_{-1, -1};
    double pending_save_exposure_ = 0;
    bool pending_debug_ = false, pending_restart_ = false;
    int debug_view_ = 0;
    PublishedFrame frame_;
    std::vector<FrameTime> frame_times_;
    std::atomic<uint64_t> iterations_{0};
    std::atomic<bool> idle_{false};
};

}  // namespace caustic
