#include "render_worker.h"

#include <chrono>
#include <cstdio>

#include "render/metrics.h"
#include "render/surface_pick.h"
#include "scene/material_description.h"
#include "common/input_error.h"

namespace caustic {

RenderWorker::RenderWorker(const Scene& scene, const RenderSettings& settings, const SessionOptions& options,
                           const Image* reference, bool record_frames)
    : scene_(scene), settings_(settings), options_(options), record_frames_(record_frames) {
    if (reference) reference_ = *reference;
    frame_.status = "preparing ...";
    frame_.algo = settings.algo().name;
    thread_ = std::thread([this] { run(); });
}

RenderWorker::~RenderWorker() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        quit_ = true;
    }
    wake_.notify_all();
    thread_.join();
}

void RenderWorker::set_camera(const SceneCamera& c) { std::lock_guard<std::mutex> l(mutex_); pending_camera_ = c; wake_.notify_all(); }
void RenderWorker::set_algorithm(const std::string& a) { std::lock_guard<std::mutex> l(mutex_); pending_algo_ = a; wake_.notify_all(); }
void RenderWorker::cycle_debug_view() { std::lock_guard<std::mutex> l(mutex_); pending_debug_ = true; wake_.notify_all(); }
void RenderWorker::set_debug_pixel(int x, int y) {
    std::lock_guard<std::mutex> l(mutex_);
    pending_pixel_ = std::make_pair(x, y);
    wake_.notify_all();
}
void RenderWorker::set_pick_pixel(int x, int y) {
    std::lock_guard<std::mutex> l(mutex_);
    if (std::make_pair(x, y) == pick_pixel_) return;
    pick_pixel_ = std::make_pair(x, y);
    pending_pick_ = pick_pixel_;
    wake_.notify_all();
}
void RenderWorker::hold() { std::lock_guard<std::mutex> l(mutex_); held_ = true; wake_.notify_all(); }
void RenderWorker::restart() { std::lock_guard<std::mutex> l(mutex_); pending_restart_ = true; wake_.notify_all(); }
void RenderWorker::save(const std::string& stem, double exposure) {
    std::lock_guard<std::mutex> l(mutex_);
    pending_save_ = stem;
    pending_save_exposure_ = exposure;
    wake_.notify_all();
}

std::vector<RenderWorker::FrameTime> RenderWorker::frame_times() {
    std::lock_guard<std::mutex> l(mutex_);
    return frame_times_;
}

bool RenderWorker::take_frame(PublishedFrame& out) {
    std::lock_guard<std::mutex> l(mutex_);
    if (!frame_dirty_) return false;
    out = frame_;
    frame_dirty_ = false;
    return true;
}

void RenderWorker::start_session() {
    session_ = std::make_unique<RenderSession>(scene_, settings_, options_);
    {
        std::lock_guard<std::mutex> l(mutex_);
        const DeviceInfo& d = session_->device().info();
        frame_.device = std::string(backend_name(d.backend)) + " / " + d.name;
        frame_.status = "preparing " + frame_.device + " ...";
        frame_dirty_ = true;
    }
    // the status says "compiling" only when a program is compiled, not when it comes from a cache
    session_->programs().set_compile_notice([this] {
        std::lock_guard<std::mutex> l(mutex_);
        frame_.status = "compiling kernels for " + settings_.algo().name + " on " + frame_.device + " ...";
        frame_dirty_ = true;
    });
    session_->prepare();
    debug_view_ = 0;
}

void RenderWorker::run() {
    try {
        start_session();
    } catch (const std::exception& e) {
        std::lock_guard<std::mutex> l(mutex_);
        frame_.error = e.what();
        frame_dirty_ = true;
        return;
    }
    for (;;) {
        std::optional<SceneCamera> cam;
        std::optional<std::string> algo, save;
        std::optional<std::pair<int, int>> pixel, pick;
        std::pair<int, int> pick_at;
        bool debug = false, restart = false;
        double save_ev = 0;
        {
            std::unique_lock<std::mutex> lock(mutex_);
            // sleep while there is nothing to do: the image is complete and no request is waiting
            wake_.wait(lock, [&] {
                return quit_ || (!held_ && (pending_camera_ || pending_algo_ || pending_save_ || pending_debug_ || pending_restart_ ||
                                            pending_pixel_ || pending_pick_ || !idle_));
            });
            if (quit_) return;
            std::swap(cam, pending_camera_);
            std::swap(algo, pending_algo_);
            std::swap(save, pending_save_);
            std::swap(pixel, pending_pixel_);
            std::swap(pick, pending_pick_);
            pick_at = pick_pixel_;
            save_ev = pending_save_exposure_;
            debug = pending_debug_;
            restart = pending_restart_;
            pending_debug_ = pending_restart_ = false;
        }
        try {
            if (algo) {
                const AlgorithmInfo* a = find_algorithm(*algo);
                if (!a) {
                    std::lock_guard<std::mutex> l(mutex_);
                    frame_.status = "unknown algorithm '" + *algo + "'";
                    frame_dirty_ = true;
                } else if (a != &settings_.algo()) {
                    // a new integrator on the uploaded scene, with that algorithm's own max_depth
                    // default unless the scene or -D set one
                    settings_.algorithm = a;
                    for (const auto& w : check_params(*a, settings_.params, scene_.integrator_param_lines))
                        std::fprintf(stderr, "%s\n", w.c_str());
                    settings_.max_depth = resolve_max_depth(*a, settings_.params);
                    {
                        std::lock_guard<std::mutex> l(mutex_);
                        frame_.status = "preparing " + a->name + " ...";
                        frame_dirty_ = true;
                    }
                    session_->set_integrator(settings_);
                    session_->prepare();
                    debug_view_ = 0;
                    idle_ = false;
                }
            }
            if (cam) {
                scene_.camera = *cam;
                session_->set_camera(*cam);
                idle_ = false;
            }
            if (restart) {
                session_->integrator().reset(ResetScope::Camera);
                idle_ = false;
            }
            Integrator& integ = session_->integrator();
            if (pixel) integ.set_debug_pixel(pixel->first, pixel->second);
            // the surface under the cursor, when the cursor or the camera moved (on the host, through
            // the kernels' code on the scene's own arrays: the render thread owns them)
            if (pick || cam) {
                std::string text;
                if (pick_at.first >= 0 && pick_at.first < settings_.width && pick_at.second < settings_.height) {
                    SurfacePick sp = pick_surface(session_->gpu(), pick_at.first, pick_at.second);
                    if (sp.hit) {
                        const SceneShape& shape = scene_.shapes[sp.shape];
                        text = shape.type + (shape.origin.empty() ? "" : " (" + shape.origin + ")") + ": " +
                               describe_material(scene_.materials[sp.material]);
                    } else {
                        text = "nothing (the environment)";
                    }
                }
                std::lock_guard<std::mutex> l(mutex_);
                frame_.under_cursor = text;
                frame_dirty_ = true;
            }
            auto views = integ.debug_views();
            if (debug && !views.empty()) debug_view_ = (debug_view_ + 1) % (int)views.size();
            bool rendered = false;
            std::string stage;
            if (!integ.done()) {
                stage = integ.progress().stage;
                integ.iterate();
                ++iterations_;
                rendered = true;
            }
            idle_ = integ.done();
            Image img = debug_view_ == 0 ? integ.image() : integ.debug_view(debug_view_);
            if (save) {
                std::map<std::string, std::string> meta = {{"caustic.algorithm", integ.name()},
                                                           {"caustic.spp", std::to_string(integ.progress().spp)}};
                write_image(*save + ".exr", integ.image(), meta, save_ev);
                write_image(*save + ".png", integ.image(), meta, save_ev);
            }
            double err = -1;
            if (reference_ && reference_->width == img.width && reference_->height == img.height && debug_view_ == 0)
                err = compute_metrics(img, *reference_).relmse;
            std::lock_guard<std::mutex> l(mutex_);
            frame_.image = std::move(img);
            frame_.progress = integ.progress();
            frame_.algo = integ.name();
            frame_.debug_views = views;
            frame_.debug_view = debug_view_;
            frame_.iterations = iterations_;
            frame_.error_relmse = err;
            frame_.ready = true;
            frame_.done = idle_;
            frame_.status = save ? "saved " + *save + ".exr and .png" : (idle_ ? "done" : "rendering");
            frame_dirty_ = true;
            if (rendered && record_frames_)
                frame_times_.push_back({std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(), stage});
        } catch (const std::exception& e) {
            std::lock_guard<std::mutex> l(mutex_);
            frame_.error = e.what();
            frame_dirty_ = true;
            idle_ = true;
            return;
        }
    }
}

}  // namespace caustic
