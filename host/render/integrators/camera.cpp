// camera.cpp - whitted and path: their registry entries and parameters, then the integrator.
#include "camera.h"

#include <algorithm>

#include "families.h"
#include "render/components.h"

namespace caustic {

std::vector<AlgorithmInfo> camera_algorithms() {
    using P = ParamSpec;
    auto make = [](CameraIntegrator::Kind k) {
        return [k](RenderContext& ctx) -> std::unique_ptr<Integrator> { return std::make_unique<CameraIntegrator>(ctx, k); };
    };
    AlgorithmInfo whitted{"whitted", {}, "Whitted ray tracing: direct light, specular reflection and refraction", 8, '1', {},
                          make(CameraIntegrator::Whitted)};
    whitted.is_default = true;
    AlgorithmInfo path{"path", {"pt"}, "unbiased path tracer with next-event estimation and MIS (the reference)", -1, '2',
                       {
                           P{"rr_depth", P::Int, "5", "first depth at which Russian roulette may end a path"}.in(at_least(1)),
                           switch_param("envmap_sampling", true,
                                        "sample an environment map's directions for next-event estimation (off: only BSDF samples find it)"),
                           components_param(),
                       },
                       make(CameraIntegrator::Path)};
    path.is_reference = true;
    return in_program({whitted, path}, "cl/programs/camera.cl");
}

void CameraIntegrator::prepare() {
    const auto& s = ctx_.settings;
    int rr_depth = kind_ == Path ? ctx_.param_int("rr_depth") : 5;
    bool envmap_nee = kind_ == Path ? ctx_.param_on("envmap_sampling") : true;
    Program& prog = ctx_.program();  // after the parameters' checks: bad input costs no compile
    sampler_ = std::make_unique<PixelSampler>(ctx_, prog);

    render_ = Stage(prog, "render_camera");
    render_.scene(ctx_.dscene);
    render_.buffers(sampler_->film().sums(), sampler_->ray_counter());
    int first = render_.u32(0);
    int count = render_.u32(1);
    render_.u32(s.seed);
    render_.u32((uint32_t)kind_);
    render_.u32((uint32_t)rr_depth);
    render_.u32(envmap_nee ? 1u : 0u);
    sampler_->bind(&render_, first, count);
    pass_.add("render_camera", [this] { return sampler_->run_chunk(); });

    sampler_->warm_up();  // the pass's chunks of pixels; the heat map's kernel is built when first shown
}

bool CameraIntegrator::iterate() {
    if (done()) return false;
    pass_.run_next();
    return !done();
}

Progress CameraIntegrator::progress() const {
    Progress p;
    p.stage = pass_.current();
    sampler_->fill_progress(p);
    return p;
}

Image CameraIntegrator::debug_view(int index) {
    if (index == 0) return image();
    const auto& s = ctx_.settings;
    size_t pixels = (size_t)s.width * s.height;
    if (!heatmap_.valid()) {
        // a buffer of its own: the film's pass sums may hold a pass under way
        heatmap_out_ = ctx_.device.alloc(pixels * sizeof(float4));
        heatmap_ = Stage(ctx_.program(), "bvh_heatmap");
        heatmap_.scene(ctx_.dscene);
        heatmap_.buffer(*heatmap_out_);
    }
    heatmap_.launch(pixels);
    std::vector<float4> visits(pixels);
    ctx_.device.download(*heatmap_out_, visits.data(), pixels * sizeof(float4));
    float mx = 1.0f;
    for (const auto& v : visits) mx = std::max(mx, v.x);
    Image img{s.width, s.height, std::vector<float>(pixels * 3)};
    for (size_t i = 0; i < pixels; ++i) {
        float t = visits[i].x / mx;  // blue -> red by node visits
        img.rgb[3 * i] = t;
        img.rgb[3 * i + 1] = 1.0f - std::abs(2.0f * t - 1.0f);
        img.rgb[3 * i + 2] = 1.0f - t;
    }
    return img;
}

}  // namespace caustic
