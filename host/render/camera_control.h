// camera_control.h - how the preview's mouse and keys move the camera: orbit about a target
// (left drag), pan (right drag), zoom / field of view (wheel, shift+wheel), fly (WASD, QE).
#pragma once
#include "scene/scene.h"

namespace caustic {

class CameraControl {
public:
    explicit CameraControl(const SceneCamera& start, double scene_radius);
    const SceneCamera& camera() const { return cam_; }
    void reset() { cam_ = start_; target_ = start_target_; }
    void orbit(double dx_pixels, double dy_pixels);  // drag in window pixels
    void pan(double dx_pixels, double dy_pixels, int window_height);
    void zoom(double wheel_steps);
    void change_fov(double wheel_steps);
    void fly(double right, double up, double forward, double seconds);  // -1..1 each
private:
    void look_at_target();
    SceneCamera cam_, start_;
    glm::dvec3 target_, start_target_;
    double radius_;
};

}  // namespace caustic
