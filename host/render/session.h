// session.h - everything one render needs, set up in order: device, scene flattening and BVH,
// upload, integrator (kernel build). The uploaded scene outlives the integrator: switching the
// algorithm (the preview's number keys) swaps the integrator only. Shared by the CLI, the
// preview window and the tests.
#pragma once
#include <chrono>
#include <memory>
#include <string>

#include "integrator.h"

namespace caustic {

struct SessionOptions {
    std::string backend = "auto";
    std::string device;     // --device: an index within the backend or a name ("cuda:0"); empty: the first suitable
    std::string cache_dir;  // empty: no kernel cache
};

class RenderSession {
public:
    // Opens the device and uploads the scene; no kernel is compiled yet.
    RenderSession(const Scene& scene, const RenderSettings& settings, const SessionOptions& options);
    // Opens an already chosen device (tests run several sessions on one device).
    RenderSession(Device& device, const Scene& scene, const RenderSettings& settings, const std::string& cache_dir);
    ~RenderSession();
    void prepare();  // kernel build (untimed), buffers
    // A new integrator on the uploaded scene (settings.algorithm and params may differ); prepare() again.
    void set_integrator(const RenderSettings& settings);
    Integrator& integrator() { return *integrator_; }
    Device& device() { return *device_; }
    GpuScene& gpu() { return gpu_; }
    DeviceScene& device_scene() { return *dscene_; }
    const RenderSettings& settings() const { return ctx_->settings; }
    ProgramCache& programs() { return *programs_; }
    std::vector<std::string> defines() const { return ctx_->defines(); }
    void set_camera(const SceneCamera& camera);  // re-uploads the scene info and resets
    // No launch is planned to end after t (the integrators size their launches by the last one).
    void set_deadline(std::chrono::steady_clock::time_point t) { ctx_->settings.has_deadline = true; ctx_->settings.deadline = t; }
    uint64_t scene_uploads() const { return uploads_; }
    double setup_seconds = 0, compile_seconds = 0;
private:
    void init(const RenderSettings& settings, const std::string& cache_dir);
    std::unique_ptr<Device> owned_;
    Device* device_ = nullptr;
    Scene scene_;
    GpuScene gpu_;
    std::unique_ptr<ProgramCache> programs_;
    std::unique_ptr<DeviceScene> dscene_;
    std::unique_ptr<RenderContext> ctx_;
    std::unique_ptr<Integrator> integrator_;
    uint64_t uploads_ = 0;
};

// The max_depth a render uses: the parameter if given, else the algorithm's default.
int resolve_max_depth(const AlgorithmInfo& algo, const std::map<std::string, std::string>& params);

// Renders to completion on the test device (or any): the mean image. For tests and tools;
// cache_dir: a kernel cache folder ("": none, every call builds its program).
Image render_image(Device& device, const Scene& scene, const RenderSettings& settings, uint64_t* discarded = nullptr,
                   const std::string& cache_dir = "");

}  // namespace caustic
