#include "test_support.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

#include "render/integrators/families.h"
#include "render/session.h"

using namespace caustic;

Device& test_device() {
    static std::unique_ptr<Device> dev = [] {
        auto list = opencl_devices(nullptr);
        for (const auto& d : list)
            if (!d.is_gpu) return opencl_open(d.index);
        if (list.empty()) throw DeviceError("no OpenCL device: install pocl-opencl-icd");
        return opencl_open(list.front().index);
    }();
    return *dev;
}

RenderSettingsBuilder& RenderSettingsBuilder::default_depth() {
    settings.max_depth = caustic::resolve_max_depth(settings.algo(), settings.params);
    return *this;
}

RenderSettingsBuilder render_settings(const std::string& algo) {
    RenderSettingsBuilder b;
    b.settings.set_algorithm(algo);
    b.settings.max_depth = 8;
    return b;
}

bool photons_per_pass(const std::string& algo) {
    for (auto family : {caustic::progressive_algorithms, caustic::pppm_algorithms})
        for (const caustic::AlgorithmInfo& a : family())
            if (a.name == caustic::require_algorithm(algo).name) return true;
    return false;
}

ChiSquare weight_chi_square(const std::vector<double>& sum, const std::vector<double>& sum2, const std::vector<double>& integral, int n) {
    auto z2 = [&](double s1, double s2, double integ) {
        double mean = s1 / n, var = (s2 / n - mean * mean) / n;
        return (mean - integ) * (mean - integ) / (std::max(var, 1e-12) + 1e-4 * integ * integ);  // 1%: the quadrature
    };
    ChiSquare c;
    double pool[3] = {0, 0, 0};
    for (size_t b = 0; b < sum.size(); ++b) {
        if (sum2[b] > 0 && sum[b] * sum[b] / sum2[b] >= 64) {
            c.chi2 += z2(sum[b], sum2[b], integral[b]);
            ++c.dof;
        } else {
            pool[0] += sum[b]; pool[1] += sum2[b]; pool[2] += integral[b];
        }
    }
    c.chi2 += z2(pool[0], pool[1], pool[2]);
    ++c.dof;
    return c;
}

ChiSquare count_chi_square(const std::vector<double>& hits, const std::vector<double>& probability, int n) {
    ChiSquare c;
    double pool_hits = 0, pool_expected = 0;
    for (size_t b = 0; b < hits.size(); ++b) {
        double expected = probability[b] * n;
        if (expected >= 20) {
            c.chi2 += (hits[b] - expected) * (hits[b] - expected) / (expected + 1e-4 * expected * expected);
            ++c.dof;
        } else {
            pool_hits += hits[b];
            pool_expected += expected;
        }
    }
    if (pool_expected > 0) { c.chi2 += (pool_hits - pool_expected) * (pool_hits - pool_expected) / pool_expected; ++c.dof; }
    return c;
}

BinnedSampler binned_sampler_test(int nc, int np, int sub, int n, bool sphere, const std::function<SampledDirection(int)>& sample,
                                  const std::function<double(float3)>& eval, const std::function<double(float3)>& lobe_pdf) {
    std::vector<double> sum(nc * np, 0.0), sum2(nc * np, 0.0), integral(nc * np, 0.0), hits(nc * np, 0.0), density(nc * np, 0.0);
    const double z0 = sphere ? -1.0 : 0.0, dz = (1.0 - z0) / nc;
    auto bin = [&](float3 d) {
        int a = std::min(nc - 1, std::max(0, (int)((d.z - z0) / dz)));
        int b = std::min(np - 1, (int)((std::atan2((double)d.y, (double)d.x) + M_PI) / (2 * M_PI) * np));
        return a * np + b;
    };
    for (int i = 0; i < n; ++i) {
        SampledDirection s = sample(i);
        if (!s.valid || (!sphere && !(s.dir.z > 0.0f))) continue;
        int b = bin(s.dir);
        if (s.lobe) hits[b] += 1.0;
        sum[b] += s.weight;
        sum2[b] += s.weight * s.weight;
    }
    BinnedSampler t;
    for (int a = 0; a < nc; ++a)
        for (int b = 0; b < np; ++b) {
            double e = 0, p = 0;
            for (int i = 0; i < sub; ++i)
                for (int j = 0; j < sub; ++j) {
                    double z = z0 + (a + (i + 0.5) / sub) * dz, phi = (b + (j + 0.5) / sub) / np * 2 * M_PI - M_PI;
                    double rxy = std::sqrt(std::max(0.0, 1 - z * z));
                    float3 d = MAKE_FLOAT3((float)(rxy * std::cos(phi)), (float)(rxy * std::sin(phi)), (float)z);
                    e += eval(d);
                    p += lobe_pdf(d);
                }
            double cell = (dz / sub) * (2 * M_PI / (np * sub));
            integral[a * np + b] = e * cell;
            density[a * np + b] = p * cell;
            t.expected_total += integral[a * np + b];
            t.sampled_total += sum[a * np + b] / n;
        }
    t.weights = weight_chi_square(sum, sum2, integral, n);
    t.counts = count_chi_square(hits, density, n);
    return t;
}

std::string uniform_sky_plane_scene(const std::string& name, const std::string& bsdf, double degrees, double fov, double half_size) {
    double t = degrees * M_PI / 180.0;
    char eye[96];
    std::snprintf(eye, sizeof eye, "%.9g, 0, %.9g", 3.0 * std::sin(t), 3.0 * std::cos(t));
    std::string view = std::to_string(fov), size = std::to_string(half_size);
    return write_temp_file(name, std::string("<scene version=\"3.0.0\">\n") +
                                     "<sensor type=\"perspective\"><float name=\"fov\" value=\"" + view + "\"/>\n"
                                     "<transform name=\"to_world\"><lookat origin=\"" + eye + "\" target=\"0, 0, 0\" up=\"0, 1, 0\"/></transform>\n"
                                     "<film type=\"hdrfilm\"><integer name=\"width\" value=\"16\"/><integer name=\"height\" value=\"16\"/></film></sensor>\n"
                                     "<shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"" + size + "\"/></transform>" + bsdf + "</shape>\n"
                                     "<emitter type=\"constant\"><rgb name=\"radiance\" value=\"1\"/></emitter>\n</scene>\n");
}

std::string read_text(const std::filesystem::path& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// The checkout the tests read scenes from; CAUSTIC_SOURCE_DIR in the environment overrides the
// build-time path (the test binary is copied to the GPU machine and run there).
std::string test_source_dir() {
    const char* env = std::getenv("CAUSTIC_SOURCE_DIR");
    return env && *env ? env : CAUSTIC_SOURCE_DIR;
}

// mkdtemp, not the pid: a pid comes back on a machine that has run many test processes, and a
// folder named by it still held the files of the earlier one (a kernel cache test counted them).
// Removed when the process ends, unless CAUSTIC_KEEP_TEST_FILES is set.
std::string test_temp_dir() {
    struct TempDir {
        std::string path;
        TempDir() {
            std::string pattern = (std::filesystem::temp_directory_path() / "caustic-test-XXXXXX").string();
            if (!mkdtemp(pattern.data())) throw std::runtime_error("cannot create a folder for the tests' files: " + pattern);
            path = pattern;
        }
        ~TempDir() {
            const char* keep = std::getenv("CAUSTIC_KEEP_TEST_FILES");
            std::error_code ec;
            if (!(keep && *keep)) std::filesystem::remove_all(path, ec);
        }
    };
    static TempDir dir;
    return dir.path;
}

#include <array>
#include <cstdio>
#include <fstream>
#include <glm/gtc/matrix_transform.hpp>
#include <chrono>
#include "render/integrators/progressive.h"
#include "render/session.h"

using caustic::Scene;
using caustic::SceneMaterial;
using caustic::SceneShape;

Scene test_scene(int width, int height, glm::dvec3 eye, glm::dvec3 target, double fov_deg) {
    Scene s;
    s.path = "test";
    s.name = "test";
    s.width = width;
    s.height = height;
    s.spp = 4;
    auto& c = s.camera;
    c.defined = true;
    c.origin = eye;
    c.forward = glm::normalize(target - eye);
    glm::dvec3 up(0, 1, 0);
    if (std::fabs(glm::dot(up, c.forward)) > 0.999) up = glm::dvec3(0, 0, 1);
    c.left = glm::normalize(glm::cross(up, c.forward));
    c.up = glm::cross(c.forward, c.left);
    c.fov_deg = fov_deg;
    c.fov_axis = "x";
    c.near_clip = 0.0;
    return s;
}

int add_material(Scene& s, const SceneMaterial& m) {
    s.materials.push_back(m);
    return (int)s.materials.size() - 1;
}

int add_diffuse(Scene& s, glm::vec3 albedo, bool twosided) {
    SceneMaterial m;
    m.diffuse = albedo;
    m.twosided = twosided;
    return add_material(s, m);
}

void add_sphere(Scene& s, glm::dvec3 centre, double radius, int material) {
    SceneShape sh;
    sh.kind = SceneShape::Sphere;
    sh.type = "sphere";
    sh.origin = "test sphere";
    sh.centre = centre;
    sh.radius = radius;
    sh.material = material;
    s.shapes.push_back(sh);
}

static void quad(SceneShape& s, const glm::dmat4& m, glm::dvec3 a, glm::dvec3 b, glm::dvec3 c, glm::dvec3 d) {
    uint32_t base = (uint32_t)s.positions.size();
    for (auto v : {a, b, c, d}) s.positions.push_back(glm::dvec3(m * glm::dvec4(v, 1.0)));
    s.triangles.push_back({base, base + 1, base + 2});
    s.triangles.push_back({base, base + 2, base + 3});
}

void add_rectangle(Scene& s, const glm::dmat4& m, int material) {
    SceneShape sh;
    sh.type = "rectangle";
    sh.origin = "test rectangle";
    sh.material = material;
    quad(sh, m, {-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0});
    s.shapes.push_back(sh);
}

void add_cube(Scene& s, const glm::dmat4& m, int material) {
    SceneShape sh;
    sh.type = "cube";
    sh.origin = "test cube";
    sh.material = material;
    quad(sh, m, {-1, -1, 1}, {1, -1, 1}, {1, 1, 1}, {-1, 1, 1});
    quad(sh, m, {1, -1, -1}, {-1, -1, -1}, {-1, 1, -1}, {1, 1, -1});
    quad(sh, m, {1, -1, 1}, {1, -1, -1}, {1, 1, -1}, {1, 1, 1});
    quad(sh, m, {-1, -1, -1}, {-1, -1, 1}, {-1, 1, 1}, {-1, 1, -1});
    quad(sh, m, {-1, 1, 1}, {1, 1, 1}, {1, 1, -1}, {-1, 1, -1});
    quad(sh, m, {-1, -1, -1}, {1, -1, -1}, {1, -1, 1}, {-1, -1, 1});
    s.shapes.push_back(sh);
}

SceneShape& last_shape(Scene& s) { return s.shapes.back(); }

std::string write_temp_file(const std::string& name, const std::string& text) {
    std::string path = test_temp_dir() + "/" + name;
    std::filesystem::create_directories(std::filesystem::path(path).parent_path());
    std::ofstream(path, std::ios::binary) << text;
    return path;
}

std::string write_top_down_scene(const std::string& name, const std::string& body, int size) {
    double fov = 2.0 * std::atan(1.0 / 3.0) * 180.0 / M_PI;  // half-angle atan(1 / 3): [-1, 1] at 3 away
    return write_temp_file(name, "<scene version=\"3.0.0\">\n"
                                 "  <sensor type=\"perspective\"><float name=\"fov\" value=\"" + std::to_string(fov) + "\"/>\n"
                                 "    <transform name=\"to_world\"><lookat origin=\"0,0,3\" target=\"0,0,0\" up=\"0,1,0\"/></transform>\n"
                                 "    <film type=\"hdrfilm\"><integer name=\"width\" value=\"" + std::to_string(size) +
                                 "\"/><integer name=\"height\" value=\"" + std::to_string(size) + "\"/></film></sensor>\n" + body +
                                 "\n</scene>\n");
}

SceneLight& add_point_light(Scene& s, glm::dvec3 position, glm::vec3 intensity) {
    SceneLight l;
    l.type = SceneLight::Point;
    l.position = position;
    l.intensity = intensity;
    s.lights.push_back(l);
    return s.lights.back();
}

std::string caustic_binary() {
    const char* env = std::getenv("CAUSTIC_BINARY");
    return env && *env ? env : CAUSTIC_BINARY;
}

int run_caustic(const std::string& args, std::string* output) { return run_shell(caustic_binary() + " " + args, output); }

int run_shell(const std::string& command, std::string* output) {
    std::string cmd = command + " 2>&1";
    FILE* p = popen(cmd.c_str(), "r");
    if (!p) return -1;
    std::array<char, 4096> buf;
    std::string out;
    size_t n;
    while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
    int status = pclose(p);
    if (output) *output = out;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

caustic::Program& test_program(uint32_t features, const char* program) {
    static caustic::ProgramCache cache(test_device(), "");
    return cache.get(caustic::feature_defines(features), program);
}

std::vector<float4> sampling_probe(const caustic::GpuScene& g, uint32_t which, uint32_t n, glm::vec3 p, uint32_t material) {
    caustic::DeviceScene ds(test_device(), g);
    auto out = test_device().alloc(n * sizeof(float4));
    auto k = test_program(FEATURE_ALL, caustic::kProbeProgram).kernel("sampling_probe");
    int a = ds.bind(*k);
    k->set_buffer(a, *out);
    k->set_u32(a + 1, n);
    k->set_u32(a + 2, which);
    k->set_f32(a + 3, p.x);
    k->set_f32(a + 4, p.y);
    k->set_f32(a + 5, p.z);
    k->set_u32(a + 6, material);
    k->launch(n);
    std::vector<float4> r(n);
    test_device().download(*out, r.data(), n * sizeof(float4));
    return r;
}

caustic::Scene photon_furnace_scene() {
    caustic::Scene s = test_scene(16, 16, {0, 0, 0}, {0, 0, -1}, 70);
    int m = add_diffuse(s, glm::vec3(0.8f));
    add_sphere(s, {0, 0, 0}, 1.0, m);
    caustic::SceneShape& sh = last_shape(s);
    sh.flip_normals = true;
    sh.emitter = true;
    sh.radiance = glm::vec3(0.2f);
    return s;
}

double fresnel_reflectance(double cos_i, double eta) {
    double sin2_t = (1.0 - cos_i * cos_i) / (eta * eta);
    if (sin2_t >= 1.0) return 1.0;
    double cos_t = std::sqrt(1.0 - sin2_t);
    double rs = (cos_i - eta * cos_t) / (cos_i + eta * cos_t), rp = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
    return 0.5 * (rs * rs + rp * rp);
}

double mean_value(const caustic::Image& img) {
    double t = 0;
    for (float v : img.rgb) t += v;
    return img.rgb.empty() ? 0.0 : t / img.rgb.size();
}

glm::dvec3 image_mean(const caustic::Image& img) {
    glm::dvec3 m(0.0);
    for (size_t i = 0; i < img.rgb.size() / 3; ++i) m += glm::dvec3(img.rgb[3 * i], img.rgb[3 * i + 1], img.rgb[3 * i + 2]);
    return img.rgb.empty() ? m : m / (double)(img.rgb.size() / 3);
}

std::vector<double> block_means(const caustic::Image& img, int b) {
    int bw = img.width / b, bh = img.height / b;
    std::vector<double> out((size_t)bw * bh, 0.0);
    for (int y = 0; y < bh * b; ++y)
        for (int x = 0; x < bw * b; ++x)
            for (int c = 0; c < 3; ++c) out[(y / b) * bw + x / b] += img.rgb[3 * ((size_t)y * img.width + x) + c] / (3.0 * b * b);
    return out;
}

double worst_block_difference(const caustic::Image& img, const std::vector<double>& ref) {
    std::vector<double> b = block_means(img, 8);
    double w = 0;
    for (size_t i = 0; i < b.size(); ++i) w = std::max(w, std::fabs(b[i] / ref[i] - 1.0));
    return w;
}

glm::dvec3 lower_half_mean(const caustic::Image& img) {
    glm::dvec3 m(0.0);
    size_t first = (size_t)(img.height / 2) * img.width, end = (size_t)img.height * img.width;
    for (size_t i = first; i < end; ++i) m += glm::dvec3(img.rgb[3 * i], img.rgb[3 * i + 1], img.rgb[3 * i + 2]);
    return end > first ? m / (double)(end - first) : m;
}

RefError reference_error(const caustic::Image& img, const caustic::Image& ref) {
    double mi = 0, mr = 0, rel = 0;
    for (size_t i = 0; i < img.rgb.size(); ++i) {
        mi += img.rgb[i];
        mr += ref.rgb[i];
        double d = img.rgb[i] - ref.rgb[i];
        rel += d * d / ((double)ref.rgb[i] * ref.rgb[i] + 0.01);
    }
    return {mi / mr, rel / img.rgb.size()};
}

OnePointResult ppm_one_hit_point(caustic::Device& device, uint64_t photons, uint32_t per_pass, bool aggregate) {
    using namespace caustic;
    Scene s = load_scene(test_source_dir() + "/tests/data/one-hit-point.xml");
    uint64_t pass_photons = std::min<uint64_t>(photons, per_pass);
    RenderSettings rs = render_settings("ppm").size(1).max_depth(4).photons(pass_photons)
                            .passes((uint32_t)((photons + pass_photons - 1) / pass_photons))
                            .param("initial_radius", "100").param("alpha", "0.7").param("aggregate", aggregate ? "on" : "off");
    // f: one pass's sums, traced and not folded (every deposit the same: the sum divides exactly)
    double f[3] = {0, 0, 0};
    {
        RenderSession one(device, s, rs, "");
        one.prepare();
        auto& ppm = dynamic_cast<PpmIntegrator&>(one.integrator());
        ppm.trace_pass_only();
        std::vector<uint64_t> sums = ppm.pass_sums();
        for (int c = 0; c < 3; ++c) f[c] = sums[0] ? (double)(sums[1 + c] / sums[0]) / 4294967296.0 : 0.0;
    }
    RenderSession session(device, s, rs, "");
    session.prepare();
    auto& ppm = dynamic_cast<PpmIntegrator&>(session.integrator());
    auto t0 = std::chrono::steady_clock::now();
    while (ppm.iterate()) {}
    session.device().finish();
    OnePointResult r;
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    PpmStat st = ppm.statistics()[0];
    double tau[3] = {st.tau_r, st.tau_g, st.tau_b};
    for (int c = 0; c < 3; ++c) r.tau_error = std::max(r.tau_error, f[c] > 0 ? std::fabs(tau[c] / (st.n * f[c]) - 1.0) : 1.0);
    r.deposits = st.n / 0.7;
    r.emitted = (double)ppm.progress().photons;
    return r;
}

double chi2_p_value(double chi2, int dof) {
    double k = dof;
    double z = (std::pow(chi2 / k, 1.0 / 3.0) - (1.0 - 2.0 / (9.0 * k))) / std::sqrt(2.0 / (9.0 * k));
    return 0.5 * std::erfc(z / std::sqrt(2.0));
}
