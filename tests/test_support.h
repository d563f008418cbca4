// test_support.h - shared helpers: the OpenCL test device (PoCL in CI), one program per feature
// set per process, and small scene builders.
#pragma once
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "backend.h"
#include "render/image_io.h"

caustic::Device& test_device();  // the first OpenCL CPU device, else any OpenCL device
std::string test_source_dir();
// A text file's contents ("" when it cannot be read).
std::string read_text(const std::filesystem::path& path);
std::string test_temp_dir();     // a fresh folder per test process

#include "scene/scene.h"

// Programmatic scenes for tests.
caustic::Scene test_scene(int width, int height, glm::dvec3 eye, glm::dvec3 target, double fov_deg);
int add_material(caustic::Scene& s, const caustic::SceneMaterial& m);
int add_diffuse(caustic::Scene& s, glm::vec3 albedo, bool twosided = false);
void add_sphere(caustic::Scene& s, glm::dvec3 centre, double radius, int material);
// The rectangle [-1,1]^2 (normal +z), or the cube [-1,1]^3, under to_world.
void add_rectangle(caustic::Scene& s, const glm::dmat4& to_world, int material);
void add_cube(caustic::Scene& s, const glm::dmat4& to_world, int material);
caustic::SceneShape& last_shape(caustic::Scene& s);
// A point light of the given intensity (W/sr); returns it for further settings.
caustic::SceneLight& add_point_light(caustic::Scene& s, glm::dvec3 position, glm::vec3 intensity);
// Writes text to a file in the test temp folder; returns its path.
std::string write_temp_file(const std::string& name, const std::string& text);
// Writes a scene file of `body` (its shapes and emitters) seen from (0, 0, 3) towards the origin,
// y up, by a size x size film whose view spans exactly [-1, 1]^2 at z = 0 (image right is +x,
// the top row y = 1); returns its path.
std::string write_top_down_scene(const std::string& name, const std::string& body, int size);
std::string caustic_binary();  // the caustic executable under test (CAUSTIC_BINARY overrides)
// Runs the caustic binary; returns the exit code, with stdout+stderr in *output.
int run_caustic(const std::string& args, std::string* output);
int run_shell(const std::string& command, std::string* output);

#include "render/integrator.h"
// A test render's settings, in one expression, from an algorithm's name: a square or w x h film,
// samples, passes, photons, seed, max_depth (8 unless set), integrator parameters:
//     RenderSettings s = render_settings("pm").size(64).spp(4).photons(20000).param("k", "30");
struct RenderSettingsBuilder {
    caustic::RenderSettings settings;
    RenderSettingsBuilder& size(int w, int h = 0) { settings.width = w; settings.height = h ? h : w; return *this; }
    RenderSettingsBuilder& spp(uint32_t n) { settings.spp = n; return *this; }
    // the progressive algorithms' passes (--passes); sets spp too (spp counts passes where
    // passes is not read), so call spp() after it for another sample count
    RenderSettingsBuilder& passes(uint32_t n) { settings.passes = n; settings.spp = n; return *this; }
    RenderSettingsBuilder& photons(uint64_t n) { settings.photons = n; return *this; }
    RenderSettingsBuilder& seed(uint32_t n) { settings.seed = n; return *this; }
    RenderSettingsBuilder& max_depth(int d) { settings.max_depth = d; return *this; }
    RenderSettingsBuilder& param(const std::string& name, const std::string& value) { settings.params[name] = value; return *this; }
    RenderSettingsBuilder& params(const std::map<std::string, std::string>& p) { settings.params = p; return *this; }
    // the algorithm's own default max_depth, as the CLI gives it (after the parameters are set)
    RenderSettingsBuilder& default_depth();
    operator caustic::RenderSettings() const { return settings; }
};
RenderSettingsBuilder render_settings(const std::string& algo);
// Whether --photons counts each pass's photons (the progressive families: ppm, sppm, pppm)
// rather than all of a render's, so a test can give every algorithm the same photons in all.
bool photons_per_pass(const std::string& algo);
// Chi-square tests of a sampler over bins of directions. weight_chi_square: per bin the sum and
// the sum of squares of n samples' weights against the bin's integral (the quadrature's error
// allowed as 1% of it), bins of fewer than 64 effective samples pooled into one.
// count_chi_square: the samples counted per bin against n times the bin's integrated density,
// Poisson, bins expecting fewer than 20 pooled.
struct ChiSquare { double chi2 = 0; int dof = 0; };
ChiSquare weight_chi_square(const std::vector<double>& sum, const std::vector<double>& sum2, const std::vector<double>& integral, int n);
ChiSquare count_chi_square(const std::vector<double>& hits, const std::vector<double>& probability, int n);
// A BSDF sampler against its evaluation and its stated density, over nc bins of cos theta (of
// the upper hemisphere, or of the sphere) by np of phi: n samples (sample(i): a direction, its
// weight, whether a lobe (not the diffuse part) drew it; invalid ones are skipped), integrated
// over each bin by a midpoint rule of sub x sub points of f |cos| (eval) and of the lobes'
// density (lobe_pdf); the two chi-squares, and the sampled and integrated albedo.
struct SampledDirection { float3 dir = MAKE_FLOAT3(0.0f, 0.0f, 1.0f); double weight = 0; bool lobe = false, valid = false; };
struct BinnedSampler { double sampled_total = 0, expected_total = 0; ChiSquare weights, counts; };
BinnedSampler binned_sampler_test(int nc, int np, int sub, int n, bool sphere, const std::function<SampledDirection(int)>& sample,
                                  const std::function<double(float3)>& eval, const std::function<double(float3)>& lobe_pdf);
// A square of `bsdf` (half size half_size, in the plane z = 0) under a uniform sky of radiance 1,
// seen at `degrees` from its normal from 3 away through a 16 x 16 film of field of view `fov`
// degrees: the scene file's path.
std::string uniform_sky_plane_scene(const std::string& name, const std::string& bsdf, double degrees, double fov = 1.0,
                                    double half_size = 1.0);

#include "render/device_scene.h"
// A kernel program for a feature mask on the test device (built once per process): the render
// program, or kProbeProgram (the probes), kBenchRaysProgram (trace-only stages).
caustic::Program& test_program(uint32_t features, const char* program = caustic::kRenderProgram);
// n samples of cl/probes.cl's sampling_probe (mode `which`, point or direction p, material) in
// scene g, all features on.
std::vector<float4> sampling_probe(const caustic::GpuScene& g, uint32_t which, uint32_t n, glm::vec3 p, uint32_t material);

// An image against a reference of the same size: the ratio of their means and the relMSE of
// docs/cli.md (mean of (x - r)^2 / (r^2 + 0.01) over pixels and channels).
struct RefError { double mean_ratio = 0, relmse = 0; };
// The mean over all pixels and channels.
double mean_value(const caustic::Image& img);
// The unpolarised Fresnel reflectance of a dielectric interface of relative index eta at cos_i
// (1 past the critical angle), in double precision: the tests' closed forms.
double fresnel_reflectance(double cos_i, double eta);
glm::dvec3 image_mean(const caustic::Image& img);  // per channel
glm::dvec3 lower_half_mean(const caustic::Image& img);  // per channel, over the film's lower half
// The image's means over blocks of b x b pixels (all channels), and the largest relative
// difference of its 8 x 8 block means from ref's (ref: block_means(other, 8)).
std::vector<double> block_means(const caustic::Image& img, int b);
double worst_block_difference(const caustic::Image& img, const std::vector<double>& ref);
// The photon mappers' white furnace: the camera inside a sphere of albedo 0.8 emitting 0.2
// inwards, so L = 0.2 / (1 - 0.8) = 1 everywhere (16 x 16 film).
caustic::Scene photon_furnace_scene();
RefError reference_error(const caustic::Image& img, const caustic::Image& ref);

// ppm on tests/data/one-hit-point.xml: `photons` photon paths (in passes of at most `per_pass`)
// into a single hit point, every deposit of the same flux f. The statistics' arithmetic should
// keep tau = N f exactly (the recurrence preserves it for any alpha), and N / alpha counts the
// deposits, a sixth of the photons (the square's solid angle from the light, 2 pi / 3).
struct OnePointResult {
    double tau_error = 0;     // max over channels of |tau / (N f) - 1|
    double deposits = 0;      // N / alpha
    double emitted = 0;       // photon paths emitted
    double seconds = 0;       // the passes, device finished
};
OnePointResult ppm_one_hit_point(caustic::Device& device, uint64_t photons, uint32_t per_pass, bool aggregate);

// The upper tail of a chi-square statistic with dof degrees of freedom (Wilson-Hilferty's normal
// approximation: good to a few percent of the p-value down to 1e-6, which is what a test needs).
double chi2_p_value(double chi2, int dof);
