#include "session.h"

namespace caustic {

RenderSession::RenderSession(const Scene& scene, const RenderSettings& settings, const SessionOptions& options)
    : scene_(scene) {
    owned_ = open_device(options.backend, options.device);
    device_ = owned_.get();
    init(settings, options.cache_dir);
}

RenderSession::RenderSession(Device& device, const Scene& scene, const RenderSettings& settings, const std::string& cache_dir)
    : device_(&device), scene_(scene) {
    init(settings, cache_dir);
}

RenderSession::~RenderSession() = default;

void RenderSession::init(const RenderSettings& s, const std::string& cache_dir) {
    auto t0 = std::chrono::steady_clock::now();
    RenderSettings settings = s;
    if (settings.width <= 0) settings.width = scene_.width;
    if (settings.height <= 0) settings.height = scene_.height;
    gpu_ = build_gpu_scene(scene_, settings.width, settings.height, settings.max_depth);
    programs_ = std::make_unique<ProgramCache>(*device_, cache_dir);
    dscene_ = std::make_unique<DeviceScene>(*device_, gpu_);
    ctx_ = std::make_unique<RenderContext>(RenderContext{*device_, *programs_, scene_, gpu_, *dscene_, settings});
    integrator_ = make_integrator(*ctx_);
    setup_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void RenderSession::prepare() {
    auto t0 = std::chrono::steady_clock::now();
    integrator_->prepare();
    device_->finish();
    compile_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void RenderSession::set_camera(const SceneCamera& camera) {
    scene_.camera = camera;
    fill_camera(camera, ctx_->settings.width, ctx_->settings.height, gpu_.info);
    dscene_->update_info(gpu_.info);
    integrator_->reset();
}

Image render_image(Device& device, const Scene& scene, const RenderSettings& settings, uint64_t* discarded) {
    RenderSession session(device, scene, settings, "");
    session.prepare();
    while (session.integrator().iterate()) {}
    if (discarded) *discarded = session.integrator().discarded_samples();
    return session.integrator().image();
}

}  // namespace caustic
