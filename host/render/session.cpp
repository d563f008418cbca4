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

int resolve_max_depth(const AlgorithmInfo& algo, const std::map<std::string, std::string>& params) {
    auto it = params.find("max_depth");
    if (it == params.end()) return algo.default_max_depth;
    check_rules(algo, params);  // 0 is refused
    return param_int(algo, params, "max_depth");
}

void RenderSession::init(const RenderSettings& s, const std::string& cache_dir) {
    auto t0 = std::chrono::steady_clock::now();
    RenderSettings settings = s;
    if (settings.width <= 0) settings.width = scene_.width;
    if (settings.height <= 0) settings.height = scene_.height;
    const AlgorithmInfo& algo = settings.algo();
    settings.algorithm = &algo;
    gpu_ = build_gpu_scene(scene_, settings.width, settings.height, settings.max_depth);
    programs_ = std::make_unique<ProgramCache>(*device_, cache_dir);
    dscene_ = std::make_unique<DeviceScene>(*device_, gpu_);
    ++uploads_;
    ctx_ = std::make_unique<RenderContext>(RenderContext{*device_, *programs_, scene_, gpu_, *dscene_, settings, algo});
    integrator_ = algo.make(*ctx_);
    setup_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void RenderSession::set_integrator(const RenderSettings& s) {
    RenderSettings settings = s;
    settings.width = ctx_->settings.width;
    settings.height = ctx_->settings.height;
    const AlgorithmInfo& algo = settings.algo();
    settings.algorithm = &algo;
    integrator_.reset();
    if (gpu_.info.max_depth != settings.max_depth) {  // the only per-algorithm part of the scene
        gpu_.info.max_depth = settings.max_depth;
        dscene_->update_info(gpu_.info);
    }
    ctx_ = std::make_unique<RenderContext>(RenderContext{*device_, *programs_, scene_, gpu_, *dscene_, settings, algo});
    integrator_ = algo.make(*ctx_);
}

void RenderSession::prepare() {
    auto t0 = std::chrono::steady_clock::now();
    integrator_->prepare();
    device_->finish();
    compile_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void RenderSession::set_camera(const SceneCamera& camera) {
    scene_.camera = camera;
    fill_camera(camera, ctx_->settings.width, ctx_->settings.height, gpu_.world_offset, gpu_.info);
    dscene_->update_info(gpu_.info);
    integrator_->reset(ResetScope::Camera);
}

Image render_image(Device& device, const Scene& scene, const RenderSettings& settings, uint64_t* discarded,
                   const std::string& cache_dir) {
    RenderSession session(device, scene, settings, cache_dir);
    session.prepare();
    while (session.integrator().iterate()) {}
    if (discarded) *discarded = session.integrator().discarded_samples();
    return session.integrator().image();
}

}  // namespace caustic
