// device_scene.h - a GpuScene uploaded to a device: the SceneInfo and the scene arrays of
// cl/scene_refs.h, bound to a kernel in that file's order.
#pragma once
#include <memory>
#include <vector>

#include "backend.h"
#include "program_cache.h"
#include "scene/gpu_scene.h"

namespace caustic {

class DeviceScene {
public:
    DeviceScene(Device& device, const GpuScene& scene);
    // Binds SCENE_PARAMS (cl/scene_refs.h) as arguments first, first+1, ...; returns the index of
    // the next argument.
    int bind(Kernel& k, int first = 0);
    static int array_count();  // the SceneInfo and every array: the arguments bind() sets
    Buffer& info() { return *info_; }
    Buffer& nodes() { return *arrays_[0]; }
    Buffer& prims() { return *arrays_[1]; }
    Buffer& instances() { return *arrays_.back(); }  // the last of CS_SCENE_ARRAYS
    size_t bytes() const { return bytes_; }  // scene_device_bytes(scene)'s total
    void update_info(const SceneInfo& info);  // e.g. the camera moved
private:
    Device& device_;
    std::unique_ptr<Buffer> info_;
    std::vector<std::unique_ptr<Buffer>> arrays_;  // in CS_SCENE_ARRAYS order
    size_t bytes_ = 0;
};

}  // namespace caustic
