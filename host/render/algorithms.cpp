#include "algorithms.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "camera_integrator.h"
#include "common/input_error.h"
#include "photon_map_integrator.h"
#include "ppm_integrator.h"
#include "ptracer_integrator.h"

namespace caustic {
namespace {

using P = ParamSpec;

// The parameters of the photon-map family (pm, pm_direct; later pm_accurate), one table.
std::vector<ParamSpec> photon_map_params() {
    return {
        P{"photon_count", P::Int, "262144", "emitted photon paths (--photons sets the same)"}.in(between(1, kMaxPathsPerMap)),
        P{"k", P::Int, "50", "photons per density estimate (at most knn_max_k)"}.in(between(1, kMaxKnnK)),
        P{"knn_max_k", P::Int, "0", "compile-time bound of k, the size of the candidate heap (0: k itself)"}.in(between(0, kMaxKnnK)),
        P{"max_hit_points_per_pixel", P::Int, "4", "diffuse hits of a pixel sample's specular tree kept for the estimate"}.in(between(1, kMaxHitPointsPerPixel)),
        P{"max_radius", P::Float, "0", "search radius bound; 0: 1/20 of the scene's bounding-box diagonal"}.in(at_least(0)),
        {"structure", P::Choice, "grid", "photon map structure", {"grid", "brute", "kdtree", "hashgrid"}},
        {"filter", P::Choice, "none", "density estimation kernel", {"none", "cone", "gaussian"}},
        P{"cone_k", P::Float, "1.1", "the cone filter's constant k"}.in(at_least(1)),
        P{"ellipsoid", P::Float, "1", "search sphere flattened along the normal by this factor (1: off; 3-5 against corner bleeding)"}.in(at_least(1)),
        P{"normal_filter", P::Int, "1", "skip photons arriving from behind the query's surface (1) or not (0)"}.in(between(0, 1)),
        {"store", P::Choice, "every_hit", "which diffuse hits store a photon", {"every_hit", "absorbed"}},
        {"flux", P::Choice, "incoming", "stored flux before or after the surface's reflectance", {"incoming", "outgoing"}},
        {"photon_sampling", P::Choice, "random", "directions at the light and the first diffuse bounce",
         {"random", "linear"}},
        P{"max_photon_depth", P::Int, "32", "photon path vertices at most"}.in(between(1, kMaxPhotonDepth)),
        P{"grid_cells", P::Int, "0", "uniform grid cells per dimension (0: fitted to the stored photons and k)"}.in(between(0, kMaxGridCells)),
        {"grid_expand", P::Choice, "neighbour", "kNN search growth on the grid", {"neighbour", "block"}},
        {"knn_heap", P::Choice, "on", "max-heap of candidates (on) or a sorted list (off)", {"on", "off"}},
        {"knn_sum", P::Choice, "auto", "estimate from the candidates' indices, or from a second search within the k-th distance "
         "(less state per thread); auto: rescan for k > 32", {"auto", "indices", "rescan"}},
        {"kd_split_axis", P::Choice, "photons", "longest extent of the node's box (the source's old rule) or of its photons (new)",
         {"node", "photons"}},
        {"kd_split", P::Choice, "median", "where a KD-tree node is split", {"center", "average", "median"}},
        P{"kd_min_leaf", P::Int, "8", "KD-tree leaves hold at most this many photons"}.in(at_least(1)),
        P{"kd_max_depth", P::Int, "32", "KD-tree depth bound"}.in(between(1, kMaxKdDepth)),
        {"kd_range_check", P::Choice, "on", "re-test a popped KD node against the current k-th distance", {"on", "off"}},
        {"hash_cell", P::Choice, "2r", "hash grid cell side: r (27-cell query) or 2r (8-cell query), r = max_radius",
         {"r", "2r"}},
        P{"hash_table_size", P::Int, "0", "hash grid buckets; 0: twice the photon count"}.in(between(0, 4.0 * kMaxPathsPerMap)),
    };
}

// The parts of the rendering equation (cl/integrators/components.h), by the eye's first vertex x.
ParamSpec components_param() {
    return {"components", P::Choice, "all",
            "render one part alone: direct (emission and direct light at x), specular (all seen through x's specular lobes), "
            "caustic (E D S+ L), indirect (light reflected diffusely again before x); the four add up to all",
            {"all", "direct", "specular", "caustic", "indirect"}};
}

// What final gathering adds (pm_accurate, fg1).
std::vector<ParamSpec> gather_params() {
    return {components_param(),
        P{"final_gather_rays", P::Int, "64", "gather rays per hit point"}.in(between(1, 65536)),
        {"gather_sampling", P::Choice, "random", "gather directions: random (cosine), stratified (jittered grid, one random shift per gather), "
         "linear (the same grid every time: biased, for comparison), importance / importance_weighted (from the nearest photons' "
         "directions, mixed half and half with the cosine pdf; pm_accurate only)",
         {"random", "stratified", "linear", "importance", "importance_weighted"}},
    };
}

std::vector<ParamSpec> accurate_params() {
    std::vector<ParamSpec> p = photon_map_params();
    for (auto& g : gather_params()) p.push_back(g);
    p.push_back(P{"caustic_photons", P::Int, "0", "photon paths of the caustic map (0: photon_count)"}.in(between(0, kMaxPathsPerMap)));
    p.push_back({"caustic_projection", P::Choice, "on", "aim the caustic map's photons at the specular objects' bounding spheres "
                 "(a projection map; point, spot and area lights)", {"on", "off"}});
    p.push_back(P{"gather_min_dist", P::Float, "0", "gather rays shorter than this use one path-traced bounce instead of the map (corners)"}.in(at_least(0)));
    p.push_back({"debug_map", P::Choice, "global", "the map the photons debug view draws", {"global", "caustic"}});
    p.push_back({"gather_lookup", P::Choice, "precomputed", "what a gather ray reads at its diffuse hit: the radiance precomputed "
                 "at one stored photon in irradiance_stride (the nearest on the ray's side), or a k-nearest estimate of its own",
                 {"precomputed", "estimate"}});
    p.push_back(P{"irradiance_stride", P::Int, "4", "precomputed irradiance at every N-th stored global photon"}.in(between(1, 1024)));
    return p;
}

std::vector<ParamSpec> fg1_params() {
    std::vector<ParamSpec> p = gather_params();
    p.push_back(P{"max_hit_points_per_pixel", P::Int, "4", "diffuse hits of a pixel sample's specular tree kept for the gather"}.in(between(1, kMaxHitPointsPerPixel)));
    return p;
}

// Progressive photon mapping's parameters (SCENES.md names).
std::vector<ParamSpec> ppm_params() {
    return {
        P{"photon_count", P::Int, "262144", "photon paths per pass (--photons sets the same)"}.in(between(1, kMaxPathsPerMap)),
        P{"alpha", P::Float, "0.7", "the share of a pass's photons a hit point keeps: its radius shrinks by it"}.in(strictly_between(0, 1)),
        P{"initial_radius", P::Float, "0", "every hit point's first radius; 0: footprint pixels at its distance"}.in(at_least(0)),
        P{"footprint", P::Float, "2", "the first radius in pixels' widths at the hit point's distance (initial_radius 0)"}.in(above(0)),
        {"structure", P::Choice, "grid", "hit-point lookup: a uniform grid over the hit points (cells >= the largest radius, 27 "
         "a photon), every hit point per photon, a hash grid (cells of twice the largest radius, 8 a photon), or the pass's "
         "photons stored and every photon per hit point, or a KD-tree over the hit points (split on their own extent, at the "
         "median)", {"grid", "brute_photons", "hashgrid", "brute_hitpoints", "kdtree"}},
        P{"max_hit_points_per_pixel", P::Int, "4", "diffuse hits of a pixel's specular tree kept as hit points"}.in(between(1, kMaxHitPointsPerPixel)),
        P{"max_photon_depth", P::Int, "32", "photon path vertices at most"}.in(between(1, kMaxPhotonDepth)),
        {"photon_end", P::Choice, "terminate", "a photon path that stores nothing (absorbed, or gone before a diffuse surface): "
         "ends, or is emitted again up to 8 times (every emission counted)", {"terminate", "reshoot"}},
        {"store", P::Choice, "every_hit", "where a photon is deposited: at every diffuse hit, or only where Russian roulette "
         "absorbs it (flux / P(absorbed))", {"every_hit", "absorbed"}},
        {"light_vertex", P::Choice, "off", "a photon also deposited where an area light emits it, its density there "
         "estimating the light's radiance (which the eye pass then leaves out where it stores a hit point)", {"off", "on"}},
        {"aggregate", P::Choice, "on", "a work-group's deposits to one hit point summed in shared memory before the global "
         "atomics (many photons into few hit points)", {"on", "off"}},
    };
}

// Probabilistic PPM: pm's photon maps, every photon within the pass's radius.
std::vector<ParamSpec> pppm_params() {
    std::vector<ParamSpec> p = photon_map_params();
    p.push_back(P{"alpha", P::Float, "0.7", "the radius sequence r_{i+1}^2 = r_i^2 (i + alpha) / (i + 1)"}.in(strictly_between(0, 1)));
    p.push_back(P{"initial_radius", P::Float, "0", "the first pass's radius; 0: the radius that would hold k photons spread evenly"}.in(at_least(0)));
    return p;
}

// The photon-map family: k within the compile-time heap it asks for.
ParamRule k_within_heap() {
    return {{"k", "knn_max_k"}, [](const AlgorithmInfo& a, const Params& p) -> std::string {
                int k = param_int(a, p, "k"), kmax = param_int(a, p, "knn_max_k");
                if (kmax == 0 || k <= kmax) return "";
                return "k=" + std::to_string(k) + " must be 1 .. knn_max_k (" + std::to_string(kmax) + ")";
            }};
}

std::vector<AlgorithmInfo> build_registry() {
    std::vector<AlgorithmInfo> r;
    auto camera = [](CameraIntegrator::Kind k) {
        return [k](RenderContext& ctx) -> std::unique_ptr<Integrator> { return std::make_unique<CameraIntegrator>(ctx, k); };
    };
    r.push_back({"whitted", {}, "Whitted ray tracing: direct light, specular reflection and refraction", 8, '1', {},
                 camera(CameraIntegrator::Whitted)});
    r.push_back({"path", {"pt"}, "unbiased path tracer with next-event estimation and MIS (the reference)", -1, '2',
                 {P{"rr_depth", P::Int, "5", "first depth at which Russian roulette may end a path"}.in(at_least(1)), components_param()},
                 camera(CameraIntegrator::Path)});
    r.push_back({"pm", {"photonmapper"}, "photon map visualised at the first diffuse hit (specular by ray tracing)", 8, '3',
                 photon_map_params(), make_photon_map_integrator(PhotonMapMode::Global)});
    r.push_back({"pm_direct", {}, "direct light by ray tracing, indirect from the photon map", 8, '4', photon_map_params(),
                 make_photon_map_integrator(PhotonMapMode::Direct)});
    r.push_back({"pm_accurate", {}, "direct light sampled, caustics from a caustic map, indirect light by final gathering (Jensen's accurate mode)",
                 8, '5', accurate_params(), make_photon_map_integrator(PhotonMapMode::Accurate)});
    r.push_back({"fg1", {}, "final gathering's rays as one path-traced bounce with next-event estimation (no photon map)", 8, '6',
                 fg1_params(), make_photon_map_integrator(PhotonMapMode::OneBounce),
                 {{{"gather_sampling"}, [](const AlgorithmInfo& a, const Params& p) -> std::string {
                     return param_choice(a, p, "gather_sampling") >= 3 ? "gather_sampling=importance needs a photon map: pm_accurate, not fg1" : "";
                 }}}});
    // a light's photon deposited at the hit points around it: a structure over the hit points
    const ParamRule light_vertex_lookup = {{"light_vertex", "structure"}, [](const AlgorithmInfo& a, const Params& p) -> std::string {
        return param_choice(a, p, "light_vertex") == 1 && param_choice(a, p, "structure") == 3
                   ? "light_vertex=on needs a structure over the hit points, not brute_hitpoints" : "";
    }};
    r.push_back({"ppm", {}, "progressive photon mapping: hit points stored once, photon passes shrink their radii", 8, '7',
                 ppm_params(), [](RenderContext& ctx) -> std::unique_ptr<Integrator> { return std::make_unique<PpmIntegrator>(ctx, false); },
                 {light_vertex_lookup}});
    r.push_back({"sppm", {}, "stochastic progressive photon mapping: the eye pass every pass, a statistic per pixel", 8, '8',
                 ppm_params(), [](RenderContext& ctx) -> std::unique_ptr<Integrator> { return std::make_unique<PpmIntegrator>(ctx, true); },
                 {light_vertex_lookup}});
    r.push_back({"pppm", {}, "probabilistic progressive photon mapping: independent photon-map passes, a shrinking radius, averaged",
                 8, '9', pppm_params(), make_photon_map_integrator(PhotonMapMode::Probabilistic)});
    for (auto& a : r)
        if (a.param("knn_max_k")) a.rules.push_back(k_within_heap());
    r.push_back({"ptracer", {"lighttracer"}, "light tracer: light paths connected to the camera (unbiased)", -1, '0',
                 {P{"photon_count", P::Int, "0", "light paths in all (--photons sets the same); 0: --spp passes of width x height"}.in(between(0, 2147483647)),
                  P{"max_photon_depth", P::Int, "1024", "light path vertices at most (Russian roulette ends paths)"}.in(between(1, 1024))},
                 [](RenderContext& ctx) -> std::unique_ptr<Integrator> { return std::make_unique<PtracerIntegrator>(ctx); }});
    r.back().photons_replace_spp = true;
    return r;
}

std::string canonical(const std::string& name) {
    std::string n = name;
    std::replace(n.begin(), n.end(), '-', '_');
    std::transform(n.begin(), n.end(), n.begin(), ::tolower);
    return n;
}

// Levenshtein distance, for "did you mean".
size_t edit_distance(const std::string& a, const std::string& b) {
    std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
        cur[0] = i;
        for (size_t j = 1; j <= b.size(); ++j)
            cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
        std::swap(prev, cur);
    }
    return prev[b.size()];
}

const ParamSpec* find_param(const AlgorithmInfo& a, const std::string& name) {
    for (const auto& p : common_params())
        if (p.name == name) return &p;
    return a.param(name);
}

const ParamSpec& spec_or_throw(const AlgorithmInfo& a, const std::string& name) {
    const ParamSpec* p = find_param(a, name);
    if (!p) throw std::logic_error("integrator parameter '" + name + "' is not in the registry entry of " + a.name);
    return *p;
}

std::string value_of(const ParamSpec& p, const std::map<std::string, std::string>& params) {
    auto it = params.find(p.name);
    return it == params.end() ? p.def : it->second;
}

// A bound as a user writes it: integers without a decimal point.
std::string number_text(double x) {
    char buf[32];
    if (x == std::floor(x) && std::fabs(x) < 1e15) std::snprintf(buf, sizeof buf, "%lld", (long long)x);
    else std::snprintf(buf, sizeof buf, "%g", x);
    return buf;
}

// A value against its spec; the error names `file` and `line` (the parameter's element, or
// "integrator" when it has none).
void check_value(const std::string& algo, const ParamSpec& p, const std::string& v, const std::string& file = "integrator",
                 int line = 0) {
    char* e = nullptr;
    double x = 0;
    if (p.type == P::Int) {
        x = (double)std::strtoll(v.c_str(), &e, 10);  // past long long: its limit, outside every range below
        if (v.empty() || *e != '\0') throw InputError(file, line, "parameter " + p.name + "='" + v + "' is not an integer");
    } else if (p.type == P::Float) {
        x = std::strtod(v.c_str(), &e);
        if (v.empty() || *e != '\0' || !std::isfinite(x))
            throw InputError(file, line, "parameter " + p.name + "='" + v + "' is not a finite number");
    } else {
        if (std::find(p.choices.begin(), p.choices.end(), v) == p.choices.end()) {
            std::string list;
            for (const auto& c : p.choices) list += (list.empty() ? "" : ", ") + c;
            throw InputError(file, line, "parameter " + p.name + "='" + v + "' for " + algo + " is not one of " + list);
        }
        return;
    }
    // an Int is read as an int: within the registry's range and int's
    ParamRange r = p.range;
    if (p.type == P::Int) r = {std::max(r.lo, (double)INT_MIN), std::min(r.hi, (double)INT_MAX), r.lo_open, r.hi_open};
    if (!r.contains(x)) throw InputError(file, line, "parameter " + p.name + "=" + v + " for " + algo + " must " + r.requirement());
}

}  // namespace

std::string ParamRange::requirement() const {
    bool no_hi = std::isinf(hi), no_lo = std::isinf(lo);
    if (no_hi && no_lo) return "be finite";
    if (no_hi) {
        if (lo == 0) return lo_open ? "be positive" : "not be negative";
        return (lo_open ? "be greater than " : "be at least ") + number_text(lo);
    }
    if (no_lo) return (hi_open ? "be less than " : "be at most ") + number_text(hi);
    if (!lo_open && !hi_open) return "be " + number_text(lo) + " .. " + number_text(hi);
    return std::string("be in ") + (lo_open ? "(" : "[") + number_text(lo) + ", " + number_text(hi) + (hi_open ? ")" : "]");
}

std::string ParamRange::text() const {
    bool no_hi = std::isinf(hi), no_lo = std::isinf(lo);
    if (no_hi && no_lo) return "";
    if (no_hi) return (lo_open ? "> " : ">= ") + number_text(lo);
    if (no_lo) return (hi_open ? "< " : "<= ") + number_text(hi);
    if (!lo_open && !hi_open) return number_text(lo) + " .. " + number_text(hi);
    return (lo_open ? "(" : "[") + number_text(lo) + ", " + number_text(hi) + (hi_open ? ")" : "]");
}

std::string ParamSpec::values() const {
    if (type == Choice) {
        std::string list;
        for (const auto& c : choices) list += (list.empty() ? "" : "|") + c;
        return list;
    }
    std::string r = range.text();
    return r.empty() ? (type == Int ? "integer" : "number") : (type == Int ? "integer " : "number ") + r;
}

std::vector<const ParamSpec*> params_of(const AlgorithmInfo& algo) {
    std::vector<const ParamSpec*> list;
    for (const auto& p : common_params()) list.push_back(&p);
    for (const auto& p : algo.params) list.push_back(&p);
    return list;
}

const ParamSpec* AlgorithmInfo::param(const std::string& n) const {
    for (const auto& p : params)
        if (p.name == n) return &p;
    return nullptr;
}

const std::vector<AlgorithmInfo>& algorithms() {
    static const std::vector<AlgorithmInfo> r = build_registry();
    return r;
}

const std::vector<ParamSpec>& common_params() {
    static const std::vector<ParamSpec> p = {
        P{"max_depth", P::Int, "", "path vertices at most, -1 unlimited (default per algorithm; 0 is refused)"}.in(at_least(-1)),
    };
    return p;
}

const std::vector<ParamRule>& common_rules() {
    static const std::vector<ParamRule> r = {
        {{"max_depth"}, [](const AlgorithmInfo& a, const Params& p) -> std::string {  // < -1: the range's
             auto it = p.find("max_depth");
             return it != p.end() && !it->second.empty() && param_int(a, p, "max_depth") == 0
                        ? "max_depth must be -1 (unlimited) or positive" : "";
         }},
    };
    return r;
}

const AlgorithmInfo* find_algorithm(const std::string& name) {
    std::string n = canonical(name);
    for (const auto& a : algorithms()) {
        if (a.name == n) return &a;
        for (const auto& al : a.aliases)
            if (al == n) return &a;
    }
    return nullptr;
}

std::string algorithm_list(bool implemented_only) {
    std::string list;
    for (const auto& a : algorithms()) {
        if (implemented_only && !a.implemented()) continue;
        list += (list.empty() ? "" : ", ") + a.name;
        if (!a.aliases.empty()) list += " (" + a.aliases.front() + ")";
    }
    return list;
}

const AlgorithmInfo& require_algorithm(const std::string& name) {
    const AlgorithmInfo* a = find_algorithm(name);
    if (!a) throw InputError("--algo", 0, "unknown algorithm '" + name + "' (one of " + algorithm_list(false) + ")");
    if (!a->implemented())
        throw InputError("--algo", 0, "algorithm '" + a->name + "' is not implemented yet in this version (available: " +
                                          algorithm_list() + ")");
    return *a;
}

std::vector<std::string> check_params(const AlgorithmInfo& algo, const std::map<std::string, std::string>& params,
                                      const ParamLines& lines) {
    std::vector<std::string> warnings;
    for (const auto& kv : params) {
        auto at = lines.find(kv.first);
        std::string file = at == lines.end() ? "integrator" : at->second.first;
        int line = at == lines.end() ? 0 : at->second.second;
        if (const ParamSpec* p = find_param(algo, kv.first)) {
            if (!(p->name == "max_depth" && kv.second.empty())) check_value(algo.name, *p, kv.second, file, line);
            continue;
        }
        std::vector<std::string> users;
        for (const auto& a : algorithms())
            if (a.param(kv.first)) users.push_back(a.name);
        if (!users.empty()) {
            std::string list;
            for (const auto& u : users) list += (list.empty() ? "" : ", ") + u;
            std::string where = at == lines.end() ? "" : InputError::format(file, line, "");
            warnings.push_back(where + "warning: integrator parameter '" + kv.first + "' is read by " + list + ", not by " +
                               algo.name + ": ignored");
            continue;
        }
        std::string best;
        size_t best_d = 3;  // suggest only close names
        auto consider = [&](const std::string& n) {
            size_t d = edit_distance(kv.first, n);
            if (d < best_d) { best_d = d; best = n; }
        };
        for (const auto& p : common_params()) consider(p.name);
        for (const auto& a : algorithms())
            for (const auto& p : a.params) consider(p.name);
        throw InputError(file, line, "unknown parameter '" + kv.first + "' for " + algo.name +
                                              (best.empty() ? std::string() : "; did you mean '" + best + "'?"));
    }
    check_rules(algo, params, lines);
    return warnings;
}

void check_rules(const AlgorithmInfo& algo, const Params& params, const ParamLines& lines) {
    auto check = [&](const ParamRule& rule) {
        std::string broken = rule.broken(algo, params);
        if (broken.empty()) return;
        for (const auto& n : rule.names) {
            auto at = lines.find(n);
            if (params.count(n) && at != lines.end()) throw InputError(at->second.first, at->second.second, broken);
        }
        throw InputError("integrator", 0, broken);
    };
    for (const auto& rule : common_rules()) check(rule);
    for (const auto& rule : algo.rules) check(rule);
}

void check_range(const AlgorithmInfo& algo, const std::string& name, double value, const std::string& source) {
    const ParamSpec* p = find_param(algo, name);
    if (p && !p->range.contains(value))
        throw InputError(source, 0, name + "=" + number_text(value) + " for " + algo.name + " must " + p->range.requirement());
}

int param_int(const AlgorithmInfo& algo, const std::map<std::string, std::string>& params, const std::string& name) {
    const ParamSpec& p = spec_or_throw(algo, name);
    std::string v = value_of(p, params);
    check_value(algo.name, p, v);
    return (int)std::strtoll(v.c_str(), nullptr, 10);  // check_value: within int
}

double param_float(const AlgorithmInfo& algo, const std::map<std::string, std::string>& params, const std::string& name) {
    const ParamSpec& p = spec_or_throw(algo, name);
    std::string v = value_of(p, params);
    check_value(algo.name, p, v);
    return std::strtod(v.c_str(), nullptr);
}

int param_choice(const AlgorithmInfo& algo, const std::map<std::string, std::string>& params, const std::string& name) {
    const ParamSpec& p = spec_or_throw(algo, name);
    std::string v = value_of(p, params);
    check_value(algo.name, p, v);
    return (int)(std::find(p.choices.begin(), p.choices.end(), v) - p.choices.begin());
}

}  // namespace caustic
