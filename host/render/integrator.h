// integrator.h - the interface every algorithm implements: a short host class that runs its
// pass as a list of named kernel stages (host/render/pass.h). The CLI, the preview window and the
// benchmarks drive integrators only through this interface, one bounded chunk of work at a
// time, so progressive algorithms plug in like whitted does. The algorithms themselves are listed
// in the registry (algorithms.h).
#pragma once
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "algorithms.h"
#include "backend.h"
#include "chunked_launch.h"
#include "device_scene.h"
#include "fixed_film.h"
#include "image_io.h"
#include "program_cache.h"
#include "scene/gpu_scene.h"

namespace caustic {

struct RenderSettings {
    // The algorithm by its name or alias (an InputError when unknown); "" for the default.
    void set_algorithm(const std::string& name) { algorithm = &algorithm_or_default(name); }
    const AlgorithmInfo& algo() const { return algorithm ? *algorithm : default_algorithm(); }
    const AlgorithmInfo* algorithm = nullptr;  // the registry's entry, resolved once; null: default_algorithm()
    int width = 0, height = 0;
    uint32_t spp = 16;        // whitted, path, pm*, fg1
    uint64_t photons = 0;     // photon mappers: emitted photon paths (0: the algorithm's default)
    uint32_t passes = 0;      // progressive photon mappers
    uint32_t seed = 0;
    int max_depth = 8;
    bool specialise = true;   // compile only the features the scene needs
    // Work per launch. A stage over many pixels or photon paths runs in chunks of about
    // launch_target_ms each (chunked_launch.h), which leaves the image as it is: 100 ms, so that
    // a deadline or Ctrl-C waits for little, and launches are few (each ends with part of a CPU
    // idle). The samples a
    // pass over the film takes are deterministic by default: they double from 1 up to a cap set
    // by the device type and film size, so the same seed gives the same image bit for bit
    // (per-pass float sums are folded into double, so that split must not depend on timing).
    // The preview sets adaptive_launches (the samples follow the time too) and 30 ms.
    bool adaptive_launches = false;
    double launch_target_ms = 100.0;
    uint32_t max_samples_per_launch = 0;  // 0: 2^24 samples (GPU) or 2^20 (CPU) over the film
    size_t launch_items = 0;              // nonzero: every chunked launch this many items (tests)
    uint32_t unit_samples = 0;            // --unit-samples: samples (passes) a unit over devices; 0: pixel_unit_plan's
    bool unit_gpu_only = false;           // every device of the render is a GPU: larger units (pixel_unit_plan)
    uint32_t unit_workers = 1;            // the render's workers: at least 4 units each where the work allows
    // --time: launches adapt to launch_target_ms, and none is planned past the deadline (set by
    // the caller when the clock starts: RenderSession::set_deadline)
    bool has_deadline = false;
    std::chrono::steady_clock::time_point deadline{};
    std::map<std::string, std::string> params;  // integrator parameters as written
    std::vector<std::string> kernel_defines;    // -D flags beside the feature mask's (the tests' CS_TEST_*)
};

struct Progress {
    std::string stage;        // the stage that runs next
    uint64_t spp = 0, passes = 0, photons = 0;
    double radius = 0;
    uint64_t rays = 0;
    uint64_t target_spp = 0, target_passes = 0;
    double fraction = 0;      // of the requested work, 0..1
};

// A render spread over devices (unit_render.h) takes the requested work in numbered units, each a
// pure function of (seed, index): samples [i * per_unit, (i + 1) * per_unit) of every pixel (the
// last unit may have fewer), or the light tracer's pass i. No units: the algorithm's passes hang
// together (ppm and sppm carry each hit point's statistics from one pass to the next).
struct UnitPlan {
    uint64_t units = 0;
    uint64_t work = 0;      // samples per pixel (passes) in all
    uint32_t per_unit = 1;  // samples (passes) a unit
    FixedFilm::Mean mean = FixedFilm::Mean::PerPixel;
};

class DeviceFilm;
// Where a finished unit goes: its worker's fixed-point film (unit_render.cpp), on the unit's device.
class UnitSink {
public:
    virtual ~UnitSink() = default;
    // A per-pixel unit: the film's sums and kept samples, of film.samples_per_pixel() samples.
    virtual void add_pixel_unit(DeviceFilm& film) = 0;
    // A light-tracing unit: its film on the device in fixed point (FixedFilm::kScale), of `paths` paths.
    virtual void add_pass_unit(Buffer& fixed, uint64_t paths, uint64_t full_pass) = 0;
};

// What a reset throws away: the camera moved (redo the eye-side work), or the scene changed
// (also rebuild what depends on the lights and geometry, such as photon maps).
enum class ResetScope { Camera, Scene };

class Integrator {
public:
    virtual ~Integrator() = default;
    virtual std::string name() const = 0;
    // Builds kernels and allocates buffers (kernel compilation happens here, untimed).
    virtual void prepare() = 0;
    // One bounded chunk of work (one preview frame at most). False once done.
    virtual bool iterate() = 0;
    virtual bool done() const = 0;
    virtual void reset(ResetScope scope) = 0;
    virtual Image image() const = 0;
    virtual Progress progress() const = 0;
    virtual uint64_t discarded_samples() const = 0;
    // Lines for the end-of-render summary (photon-map sizes, overflow, ...); may read back.
    virtual std::vector<std::string> summary() const { return {}; }
    // Debug views this integrator offers (the preview cycles through them).
    virtual std::vector<std::string> debug_views() const { return {}; }
    virtual Image debug_view(int index) { return image(); }
    // The pixel a debug view looks at (the gather view's; the preview's cursor). -1: the centre.
    virtual void set_debug_pixel(int x, int y) { (void)x; (void)y; }
    // --- spreading over devices (unit_render.h). The plan depends on the settings only, never
    // on the device, so every device's integrator plans alike.
    virtual UnitPlan unit_plan() const { return {}; }
    // From here iterate() renders unit `index` alone (done() once it is), into a film of its own;
    // add_unit() hands the finished unit's film to the sink. A unit cut short by a stop is not added.
    virtual void begin_unit(uint64_t index) { (void)index; }
    virtual void add_unit(UnitSink& sink) { (void)sink; }
    // A chain's state between two passes, for a checkpoint (ppm, sppm: every statistic): "" where
    // the integrator keeps none or is inside a pass. restore_state puts a saved state back after
    // prepare() and before the first iterate(), and the chain goes on as it would have.
    virtual bool saves_state() const { return false; }
    virtual std::string save_state() { return ""; }
    virtual void restore_state(const std::string& state) { (void)state; throw std::logic_error(name() + ": no state to restore"); }
};

// The plan of the per-pixel estimators: spp samples in units of per_unit, a pure function of the
// settings: --unit-samples, else about 2^18 samples a unit (2^22 where every device is a GPU: a
// unit then takes milliseconds there, where a CPU's takes a tenth of a second), 1 to 256 a pixel,
// and small enough for 4 units a worker where spp allows (no device idle while another works).
UnitPlan pixel_unit_plan(const RenderSettings& settings, uint64_t spp);

// What an integrator gets: the device, its programs, the uploaded scene.
struct RenderContext {
    Device& device;
    ProgramCache& programs;
    const Scene& scene;
    GpuScene& gpu;
    DeviceScene& dscene;
    RenderSettings settings;
    const AlgorithmInfo& algorithm;
    std::vector<std::string> defines() const;  // feature -D flags (all on when !specialise)
    Program& program() const { return programs.get(defines(), algorithm.program); }  // the family's (AlgorithmInfo::program)
    // How the chunked stages size their launches on this device.
    LaunchPolicy launch_policy() const;
    int param_int(const std::string& name) const { return caustic::param_int(algorithm, settings.params, name); }
    double param_float(const std::string& name) const { return caustic::param_float(algorithm, settings.params, name); }
    template <class Enum>
    Enum param_enum(const std::string& name) const { return caustic::param_enum<Enum>(algorithm, settings.params, name); }
    bool param_on(const std::string& name) const { return caustic::param_on(algorithm, settings.params, name); }
};

}  // namespace caustic
