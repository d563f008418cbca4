#include "device_scene.h"

#include <cstdlib>
#include <sstream>

namespace caustic {

template <class T>
static std::unique_ptr<Buffer> upload_vector(Device& d, const std::vector<T>& v, size_t& total) {
    size_t bytes = std::max<size_t>(v.size() * sizeof(T), sizeof(T));
    auto b = d.alloc(bytes);
    if (!v.empty()) d.upload(*b, v.data(), v.size() * sizeof(T));
    total += bytes;
    return b;
}

DeviceScene::DeviceScene(Device& device, const GpuScene& s) : device_(device) {
    info_ = device.alloc(sizeof(SceneInfo));
    device.upload(*info_, &s.info, sizeof(SceneInfo));
    bytes_ += sizeof(SceneInfo);
    nodes_ = upload_vector(device, s.nodes, bytes_);
    prims_ = upload_vector(device, s.prims, bytes_);
    normals_ = upload_vector(device, s.normals, bytes_);
    shapes_ = upload_vector(device, s.shapes, bytes_);
    materials_ = upload_vector(device, s.materials, bytes_);
    std::vector<Light> lights = s.lights;
    if (lights.empty()) lights.push_back(Light{});
    lights_ = upload_vector(device, lights, bytes_);
    light_cdf_ = upload_vector(device, s.light_cdf, bytes_);
    light_of_prim_ = upload_vector(device, s.light_of_prim, bytes_);
}

int DeviceScene::bind(Kernel& k, int first) {
    k.set_buffer(first + 0, *info_);
    k.set_buffer(first + 1, *nodes_);
    k.set_buffer(first + 2, *prims_);
    k.set_buffer(first + 3, *normals_);
    k.set_buffer(first + 4, *shapes_);
    k.set_buffer(first + 5, *materials_);
    k.set_buffer(first + 6, *lights_);
    k.set_buffer(first + 7, *light_cdf_);
    k.set_buffer(first + 8, *light_of_prim_);
    return first + 9;
}

void DeviceScene::update_info(const SceneInfo& info) { device_.upload(*info_, &info, sizeof(SceneInfo)); }

namespace {
// CAUSTIC_KERNEL_DEFINES="NAME=VALUE ...": extra -D flags for both compilers, for A/B runs of
// kernel variants without a rebuild (they enter the kernel cache key like any other option).
std::vector<std::string> extra_kernel_defines() {
    std::vector<std::string> out;
    if (const char* e = std::getenv("CAUSTIC_KERNEL_DEFINES")) {
        std::istringstream in(e);
        for (std::string d; in >> d;) out.push_back(d);
    }
    return out;
}
}  // namespace

Program& ProgramCache::get(const std::vector<std::string>& defines) {
    std::string key;
    for (const auto& d : defines) key += d + ";";
    auto& slot = programs_[key];
    if (!slot) {
        BuildOptions o;
        o.defines = defines;
        static const std::vector<std::string> extra = extra_kernel_defines();
        o.defines.insert(o.defines.end(), extra.begin(), extra.end());
        o.cache_dir = cache_dir_;
        slot = device_.build(o);
    }
    return *slot;
}

}  // namespace caustic
