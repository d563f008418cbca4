#include "camera_control.h"

#include <algorithm>
#include <cmath>

namespace caustic {

CameraControl::CameraControl(const SceneCamera& start, double scene_radius)
    : cam_(start), start_(start), radius_(std::max(scene_radius, 1e-6)) {
    // orbit about the point the camera looks at, about a scene radius away
    target_ = start.origin + start.forward * radius_;
    start_target_ = target_;
}

void CameraControl::look_at_target() {
    glm::dvec3 dir = target_ - cam_.origin;
    if (glm::length(dir) < 1e-12) return;
    cam_.forward = glm::normalize(dir);
    glm::dvec3 world_up = std::fabs(cam_.forward.y) > 0.999 ? cam_.up : glm::dvec3(0, 1, 0);
    cam_.left = glm::normalize(glm::cross(world_up, cam_.forward));
    cam_.up = glm::cross(cam_.forward, cam_.left);
}

void CameraControl::orbit(double dx, double dy) {
    glm::dvec3 offset = cam_.origin - target_;
    double r = glm::length(offset);
    double theta = std::atan2(offset.x, offset.z) - dx * 0.005;
    double phi = std::asin(std::clamp(offset.y / r, -1.0, 1.0)) + dy * 0.005;
    phi = std::clamp(phi, -1.55, 1.55);
    cam_.origin = target_ + r * glm::dvec3(std::cos(phi) * std::sin(theta), std::sin(phi), std::cos(phi) * std::cos(theta));
    look_at_target();
}

void CameraControl::pan(double dx, double dy, int window_height) {
    double dist = glm::length(target_ - cam_.origin);
    double scale = 2.0 * dist * std::tan(glm::radians(cam_.fov_deg) * 0.5) / std::max(window_height, 1);
    glm::dvec3 move = cam_.left * (dx * scale) + cam_.up * (dy * scale);
    cam_.origin += move;
    target_ += move;
}

void CameraControl::zoom(double steps) {
    glm::dvec3 d = target_ - cam_.origin;
    double f = std::pow(0.9, steps);
    cam_.origin = target_ - d * f;
}

void CameraControl::change_fov(double steps) {
    cam_.fov_deg = std::clamp(cam_.fov_deg * std::pow(0.95, steps), 1.0, 170.0);
}

void CameraControl::fly(double right, double up, double forward, double seconds) {
    double speed = radius_ * 0.8 * seconds;
    glm::dvec3 move = (-cam_.left * right + cam_.up * up + cam_.forward * forward) * speed;
    cam_.origin += move;
    target_ += move;
}

}  // namespace caustic
