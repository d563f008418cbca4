#include "device_scene.h"

#include "cl/types.h"
#include "cl/scene_refs.h"

namespace caustic {
namespace {

template <class T>
std::unique_ptr<Buffer> upload_vector(Device& d, const std::vector<T>& v, size_t& total) {
    size_t bytes = std::max<size_t>(v.size() * sizeof(T), sizeof(T));
    total += bytes;
    if (v.empty()) return d.alloc(bytes);
    return d.upload_new(v.data(), bytes);
}

}  // namespace

DeviceScene::DeviceScene(Device& device, const GpuScene& s) : device_(device) {
    info_ = device.alloc(sizeof(SceneInfo));
    device.upload(*info_, &s.info, sizeof(SceneInfo));
    bytes_ += sizeof(SceneInfo);
    std::vector<Light> lights = s.lights;
    if (lights.empty()) lights.push_back(Light{});  // never a zero-sized buffer
    // the host array of each entry of CS_SCENE_ARRAYS, looked up by its name
    auto get = [&](const std::string& n) -> std::unique_ptr<Buffer> {
        if (n == "nodes") return upload_vector(device, s.nodes, bytes_);
        if (n == "prims") return upload_vector(device, s.prims, bytes_);
        if (n == "normals") return upload_vector(device, s.normals, bytes_);
        if (n == "uvs") return upload_vector(device, s.uvs, bytes_);
        if (n == "textures") return upload_vector(device, s.textures, bytes_);
        if (n == "texels") return upload_vector(device, s.texels, bytes_);
        if (n == "shapes") return upload_vector(device, s.shapes, bytes_);
        if (n == "materials") return upload_vector(device, s.materials, bytes_);
        if (n == "lights") return upload_vector(device, lights, bytes_);
        if (n == "light_cdf") return upload_vector(device, s.light_cdf, bytes_);
        if (n == "light_of_prim") return upload_vector(device, s.light_of_prim, bytes_);
        if (n == "instances") return upload_vector(device, s.instances, bytes_);
        if (n == "material_textures") return upload_vector(device, s.material_textures, bytes_);
        throw DeviceError("DeviceScene: no host array for scene array '" + n + "'");
    };
#define CS_UPLOAD_(T, name) arrays_.push_back(get(#name));
    CS_SCENE_ARRAYS(CS_UPLOAD_)
#undef CS_UPLOAD_
}

int DeviceScene::array_count() {
    int n = 1;
#define CS_COUNT_(T, name) ++n;
    CS_SCENE_ARRAYS(CS_COUNT_)
#undef CS_COUNT_
    return n;
}

int DeviceScene::bind(Kernel& k, int first) {
    k.set_buffer(first, *info_);
    for (size_t i = 0; i < arrays_.size(); ++i) k.set_buffer(first + 1 + (int)i, *arrays_[i]);
    return first + 1 + (int)arrays_.size();
}

void DeviceScene::update_info(const SceneInfo& info) { device_.upload(*info_, &info, sizeof(SceneInfo)); }

}  // namespace caustic
