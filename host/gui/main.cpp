// main.cpp - caustic-view, the interactive preview (GLFW + OpenGL). The window opens at once;
// kernels compile on the render thread behind a "compiling" message; each frame shows the
// newest image of the integrator, which the render thread advances one bounded launch at a time.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <epoxy/gl.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "render/camera_control.h"
#include "render/error_log.h"
#include "app/render_flags.h"
#include "gl_view.h"
#include "app/image_fit.h"
#include "app/overlay_text.h"
#include "render_worker.h"
#include "common/input_error.h"
#include "common/output_file.h"
#include <stb_image_write.h>

using namespace caustic;

namespace {

const char* kHelp[] = {
    "left drag: orbit    right drag: pan    wheel: zoom    shift+wheel: field of view",
    "W A S D: fly forward/left/back/right    Q E: down/up",
    "+ / -: exposure    R: reset camera and restart    0-9: algorithm    [ ]: previous/next algorithm",
    "V: debug view (gather: move the mouse)",
    "P: save EXR + PNG    Tab: stats on/off    H: this help    Esc: quit"};


struct ViewState {
    CameraControl* camera = nullptr;
    RenderWorker* worker = nullptr;
    double exposure = 0;
    bool help = false, stats = true;
    bool dragging_left = false, dragging_right = false;
    double last_x = 0, last_y = 0;
    bool camera_moved = false, exposure_changed = false;
    bool gather_view = false;     // the view shows the gather rays of the pixel under the cursor
    int image_w = 0, image_h = 0;  // the published image's size
    std::string scene_name;
    std::string algo;  // the algorithm asked for last (the first frame's until a key asks)
    int saves = 0;
};

// The algorithm `step` places from `current` in the registry's order, wrapping: [ and ] reach
// every algorithm, those without a digit key too.
std::string neighbour_algorithm(const std::string& current, int step) {
    const auto& all = algorithms();
    int n = (int)all.size(), at = 0;
    for (int i = 0; i < n; ++i)
        if (all[i].name == current) at = i;
    return all[(size_t)(((at + step) % n + n) % n)].name;
}

ViewState* state(GLFWwindow* w) { return static_cast<ViewState*>(glfwGetWindowUserPointer(w)); }

void on_key(GLFWwindow* w, int key, int, int action, int) {
    if (action != GLFW_PRESS && action != GLFW_REPEAT) return;
    ViewState* s = state(w);
    switch (key) {
    case GLFW_KEY_ESCAPE: glfwSetWindowShouldClose(w, 1); break;
    case GLFW_KEY_H: s->help = !s->help; break;
    case GLFW_KEY_TAB: s->stats = !s->stats; break;
    case GLFW_KEY_EQUAL: case GLFW_KEY_KP_ADD: s->exposure += 0.5; s->exposure_changed = true; break;
    case GLFW_KEY_MINUS: case GLFW_KEY_KP_SUBTRACT: s->exposure -= 0.5; s->exposure_changed = true; break;
    case GLFW_KEY_R: s->camera->reset(); s->camera_moved = true; break;
    case GLFW_KEY_V: s->worker->cycle_debug_view(); break;
    case GLFW_KEY_P: s->worker->save(s->scene_name + "-view-" + std::to_string(++s->saves), s->exposure); break;
    case GLFW_KEY_LEFT_BRACKET: s->algo = neighbour_algorithm(s->algo, -1); s->worker->set_algorithm(s->algo); break;
    case GLFW_KEY_RIGHT_BRACKET: s->algo = neighbour_algorithm(s->algo, +1); s->worker->set_algorithm(s->algo); break;
    default:
        if (key >= GLFW_KEY_0 && key <= GLFW_KEY_9)
            for (const auto& a : algorithms())  // the registry says which key runs which algorithm
                if (a.preview_key == (char)('0' + (key - GLFW_KEY_0))) {
                    s->algo = a.name;
                    s->worker->set_algorithm(a.name);
                }
    }
}

void on_mouse_button(GLFWwindow* w, int button, int action, int) {
    ViewState* s = state(w);
    glfwGetCursorPos(w, &s->last_x, &s->last_y);
    if (button == GLFW_MOUSE_BUTTON_LEFT) s->dragging_left = action == GLFW_PRESS;
    if (button == GLFW_MOUSE_BUTTON_RIGHT) s->dragging_right = action == GLFW_PRESS;
}

void on_cursor(GLFWwindow* w, double x, double y) {
    ViewState* s = state(w);
    double dx = x - s->last_x, dy = y - s->last_y;
    s->last_x = x;
    s->last_y = y;
    int ww, wh;
    glfwGetWindowSize(w, &ww, &wh);
    if (s->dragging_left) { s->camera->orbit(dx, dy); s->camera_moved = true; }
    else if (s->dragging_right) { s->camera->pan(dx, dy, wh); s->camera_moved = true; }
    else {
        int px, py;
        bool inside = window_to_pixel(fit_image(s->image_w, s->image_h, ww, wh), s->image_w, s->image_h, x, y, &px, &py);
        if (inside && s->gather_view) s->worker->set_debug_pixel(px, py);
        // the overlay names the surface under the cursor
        if (inside) s->worker->set_pick_pixel(px, py);
        else s->worker->set_pick_pixel(-1, -1);
    }
}

void on_scroll(GLFWwindow* w, double, double dy) {
    ViewState* s = state(w);
    if (glfwGetKey(w, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS || glfwGetKey(w, GLFW_KEY_RIGHT_SHIFT) == GLFW_PRESS) s->camera->change_fov(dy);
    else s->camera->zoom(dy);
    s->camera_moved = true;
}

std::string fmt(double v, int prec = 2) {
    std::ostringstream o;
    o.setf(std::ios::fixed);
    o.precision(prec);
    o << v;
    return o.str();
}

// --frame-log: each rendered frame's time (from the first), the interval since the one before and
// the stage its iteration ran, and a line on stdout with the median, 95th percentile and longest interval.
int write_frame_log(OutputFile& file, const std::vector<RenderWorker::FrameTime>& times) {
    std::ostringstream csv;
    csv << "frame,seconds,interval_ms,stage\n";
    std::vector<double> intervals;
    for (size_t i = 0; i < times.size(); ++i) {
        double ms = i ? (times[i].seconds - times[i - 1].seconds) * 1e3 : 0.0;
        if (i) intervals.push_back(ms);
        csv << i << "," << times[i].seconds - times[0].seconds << "," << ms << "," << times[i].stage << "\n";
    }
    try {
        file.write_text(csv.str());
    } catch (const std::exception& e) {
        std::cerr << "caustic-view: error: " << e.what() << "\n";
        return 1;
    }
    std::sort(intervals.begin(), intervals.end());
    auto at = [&](double q) { return intervals.empty() ? 0.0 : intervals[std::min(intervals.size() - 1, (size_t)(q * intervals.size()))]; };
    std::cout << "frame intervals: " << intervals.size() << ", median " << fmt(at(0.5), 1) << " ms, 95th percentile " << fmt(at(0.95), 1)
              << " ms, longest " << fmt(intervals.empty() ? 0.0 : intervals.back(), 1) << " ms\n";
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    remove_claimed_files_on_signals();  // a signal leaves no temporary output file behind
    CLI::App app{"caustic-view - the interactive preview of caustic"};
    RenderCommand rc;
    add_render_options(app, rc);
    int frames = 0;
    std::string screenshot;
    bool overlay_in_screenshot = false;
    app.add_option("--frames", frames, "render N frames (integrator iterations), then exit (with --screenshot)");
    app.add_option("--screenshot", screenshot, "save what the window shows as PNG after --frames");
    app.add_flag("--overlay", overlay_in_screenshot, "keep the stats overlay on in --frames mode");
    std::vector<int> pick;
    app.add_option("--pick", pick, "name the surface and material that pixel X Y shows first (the overlay's line; printed at exit)")
        ->expected(2);
    std::string frame_log;
    app.add_option("--frame-log", frame_log,
                   "at exit, write FILE.csv: when each rendered frame was ready and the interval since the one before (ms)");
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        app.exit(e);
        return 2;
    }
    std::string reference_path = rc.reference;
    rc.reference.clear();  // the window shows the error itself; --error-log is the CLI's
    PreparedRender pr;
    Image reference;
    OutputFile screenshot_file, frame_log_file;  // claimed before any work
    try {
        if (!screenshot.empty() && frames <= 0) throw InputError("--screenshot", 0, "needs --frames N (N > 0)");
        if (!pick.empty() && (pick[0] < 0 || pick[1] < 0))
            throw InputError("--pick", 0, "pixel " + std::to_string(pick[0]) + " " + std::to_string(pick[1]) + " is off the film");
        if (!screenshot.empty()) screenshot_file = OutputFile(screenshot);
        if (!frame_log.empty()) frame_log_file = OutputFile(frame_log);
        pr = prepare_render(rc);
        if (!reference_path.empty()) {
            reference = read_image(reference_path);
            // a reference of another size would silently show no error: refuse it
            check_reference_size(reference, reference_path, pr.settings.width, pr.settings.height);
        }
    } catch (const InputError& e) {
        std::cerr << "caustic-view: error: " << e.what() << "\n";
        return 2;
    }
    for (const auto& w : pr.scene.warnings) std::cerr << w << "\n";
    pr.settings.adaptive_launches = true;  // launches of about 30 ms keep the window responsive
    pr.settings.launch_target_ms = 30.0;

    if (!glfwInit()) {
        std::cerr << "caustic-view: error: cannot initialise GLFW (no display?)\n";
        return 1;
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    if (!screenshot.empty()) glfwWindowHint(GLFW_RESIZABLE, GLFW_FALSE);
    // the window shows the film at 1:1 when it fits, scaled down otherwise
    int ww = pr.settings.width, wh = pr.settings.height;
    double fit = std::min(1.0, std::min(1600.0 / ww, 1000.0 / wh));
    if (screenshot.empty()) { ww = std::max(320, (int)(ww * fit)); wh = std::max(240, (int)(wh * fit)); }
    GLFWwindow* window = glfwCreateWindow(ww, wh, ("caustic-view - " + pr.scene.name).c_str(), nullptr, nullptr);
    if (!window) {
        std::cerr << "caustic-view: error: cannot open an OpenGL 3.3 window\n";
        glfwTerminate();
        return 1;
    }
    glfwMakeContextCurrent(window);
    glfwSwapInterval(screenshot.empty() ? 1 : 0);
    int status = 0;
    {
        GlView view;
        glm::dvec3 lo, hi;
        pr.scene.bounds(lo, hi);
        CameraControl camera(pr.scene.camera, glm::length(hi - lo) * 0.5);
        SessionOptions so;
        so.backend = rc.backend;
        so.device = rc.device;
        so.cache_dir = resolve_cache_dir(rc.kernel_cache);
        RenderWorker worker(pr.scene, pr.settings, so, reference_path.empty() ? nullptr : &reference, frame_log_file.claimed());
        ViewState vs;
        vs.camera = &camera;
        vs.worker = &worker;
        vs.exposure = rc.exposure;
        vs.scene_name = pr.scene.name;
        vs.stats = screenshot.empty() || overlay_in_screenshot;
        if (!pick.empty()) worker.set_pick_pixel(pick[0], pick[1]);
        glfwSetWindowUserPointer(window, &vs);
        glfwSetKeyCallback(window, on_key);
        glfwSetMouseButtonCallback(window, on_mouse_button);
        glfwSetCursorPosCallback(window, on_cursor);
        glfwSetScrollCallback(window, on_scroll);

        PublishedFrame frame;
        auto last = std::chrono::steady_clock::now();
        FrameRate frame_rate(last);
        while (!glfwWindowShouldClose(window)) {
            if (screenshot.empty()) glfwWaitEventsTimeout(0.03);
            else glfwPollEvents();
            auto now = std::chrono::steady_clock::now();
            double dt = std::chrono::duration<double>(now - last).count();
            last = now;
            double fx = (glfwGetKey(window, GLFW_KEY_D) == GLFW_PRESS) - (glfwGetKey(window, GLFW_KEY_A) == GLFW_PRESS);
            double fz = (glfwGetKey(window, GLFW_KEY_W) == GLFW_PRESS) - (glfwGetKey(window, GLFW_KEY_S) == GLFW_PRESS);
            double fy = (glfwGetKey(window, GLFW_KEY_E) == GLFW_PRESS) - (glfwGetKey(window, GLFW_KEY_Q) == GLFW_PRESS);
            if (fx || fy || fz) { camera.fly(fx, fy, fz, dt); vs.camera_moved = true; }
            if (vs.camera_moved) { worker.set_camera(camera.camera()); vs.camera_moved = false; }
            bool fresh = worker.take_frame(frame);
            if (vs.algo.empty()) vs.algo = frame.algo;  // the render's own, until a key asks for another
            if (fresh || vs.exposure_changed) {
                if (frame.ready) view.set_image(frame.image, vs.exposure);
                vs.image_w = frame.image.width;
                vs.image_h = frame.image.height;
                vs.gather_view = frame.debug_view > 0 && frame.debug_view < (int)frame.debug_views.size() &&
                                 frame.debug_views[frame.debug_view] == "gather";
                vs.exposure_changed = false;
            }
            double fps = frame_rate.update(frame.iterations, now, frame.done);
            std::vector<std::string> lines;
            if (vs.stats) {
                lines.push_back(pr.scene.name + "  " + frame.algo + "  " + frame.device);
                if (frame.ready) {
                    const Progress& p = frame.progress;
                    std::string l = fmt(fps, 1) + " frames/s   " + std::to_string(p.spp) + " spp";
                    if (p.passes) l += "   " + std::to_string(p.passes) + " passes";
                    if (p.photons) l += "   " + std::to_string(p.photons) + " photons";
                    if (p.radius > 0) l += "   radius " + fmt(p.radius, 5);
                    l += "   exposure " + fmt(vs.exposure, 1) + " EV";
                    lines.push_back(l);
                    if (frame.error_relmse >= 0) lines.push_back("relMSE vs reference " + fmt(frame.error_relmse, 6));
                    if (!frame.debug_views.empty()) lines.push_back("view: " + frame.debug_views[frame.debug_view] + " (V)");
                    if (!frame.under_cursor.empty()) lines.push_back("under the cursor: " + frame.under_cursor);
                }
                lines.push_back(frame.status + "   (H: help)");
            }
            if (vs.help) for (const char* h : kHelp) lines.push_back(h);
            std::string centre;
            if (!frame.error.empty()) centre = "error: " + frame.error;
            else if (!frame.ready) centre = frame.status.empty() ? "preparing ..." : frame.status;
            int fbw, fbh, winw, winh;
            glfwGetFramebufferSize(window, &fbw, &fbh);
            glfwGetWindowSize(window, &winw, &winh);
            view.draw(fbw, fbh, lines, centre, winw > 0 ? std::max(1.0f, (float)fbw / winw) : 1.0f);
            if (!screenshot.empty() || frames > 0) {
                if (!frame.error.empty()) {
                    std::cerr << "caustic-view: " << frame.error << "\n";
                    status = 1;
                    break;
                }
                // --frames: N integrator iterations (or the integrator finishing), then exit once the
                // frame shown is the last one published
                if (frame.ready && frames > 0 && frame.iterations >= (uint64_t)frames) worker.hold();
                if (frame.ready && (frame.iterations >= (uint64_t)frames || frame.done) && !fresh) {
                    if (!screenshot.empty()) {
                        auto px = view.read_pixels(fbw, fbh);
                        try {
                            if (!stbi_write_png(screenshot_file.temp_path().c_str(), fbw, fbh, 3, px.data(), fbw * 3))
                                throw std::runtime_error("cannot write " + screenshot);
                            screenshot_file.commit();
                        } catch (const std::exception& e) {
                            std::cerr << "caustic-view: error: " << e.what() << "\n";
                            status = 1;
                        }
                    }
                    break;
                }
            }
            glfwSwapBuffers(window);
        }
        if (frame_log_file.claimed() && write_frame_log(frame_log_file, worker.frame_times()) != 0) status = 1;
        if (!pick.empty()) std::cout << "under the cursor: " << (frame.under_cursor.empty() ? "(off the film)" : frame.under_cursor) << "\n";
    }
    glfwDestroyWindow(window);
    glfwTerminate();
    return status;
}
