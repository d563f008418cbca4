// device_scene.h - a GpuScene uploaded to a device, and the kernel program built for its
// feature mask (one build per feature set per process; the disk cache makes reruns fast).
#pragma once
#include <map>
#include <memory>

#include "backend.h"
#include "scene/gpu_scene.h"

namespace caustic {

class DeviceScene {
public:
    DeviceScene(Device& device, const GpuScene& scene);
    // Binds the scene arrays (SCENE_PARAMS of cl/kernels.cl) as arguments first, first+1, ...;
    // returns the index of the next argument.
    int bind(Kernel& k, int first = 0);
    Buffer& info() { return *info_; }
    Buffer& nodes() { return *nodes_; }
    Buffer& prims() { return *prims_; }
    Buffer& normals() { return *normals_; }
    Buffer& shapes() { return *shapes_; }
    size_t bytes() const { return bytes_; }
    void update_info(const SceneInfo& info);  // e.g. the camera moved
private:
    Device& device_;
    std::unique_ptr<Buffer> info_, nodes_, prims_, normals_, shapes_, materials_, lights_, light_cdf_, light_of_prim_;
    size_t bytes_ = 0;
};

// The kernel programs of one device, one per feature set, built on first use.
class ProgramCache {
public:
    ProgramCache(Device& device, std::string cache_dir) : device_(device), cache_dir_(std::move(cache_dir)) {}
    Program& get(const std::vector<std::string>& defines);
    Device& device() { return device_; }
private:
    Device& device_;
    std::string cache_dir_;
    std::map<std::string, std::unique_ptr<Program>> programs_;
};

}  // namespace caustic
