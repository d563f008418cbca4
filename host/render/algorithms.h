// algorithms.h - the one registry of rendering algorithms: name, aliases, parameters with their
// types and defaults, the default max_depth, the preview key, and the factory. Each family's
// entry, with its parameter table, is at the top of its own file (host/render/integrators/);
// the registry lists the families (integrators/families.h) and nothing else. The CLI, the
// preview window, the benchmarks and `caustic info` read it; nothing else spells the list.
#pragma once
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "choices.h"

namespace caustic {

class Integrator;
struct AlgorithmInfo;
struct RenderContext;

// The values a numeric parameter takes: checked once, where every value is read (check_params
// before an integrator is made, and each typed read), so integrators hold no range checks.
struct ParamRange {
    double lo = -HUGE_VAL, hi = HUGE_VAL;
    bool lo_open = false, hi_open = false;  // (lo, ...) and (..., hi)
    bool contains(double v) const { return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi); }
    std::string requirement() const;  // what follows "must": "be 1 .. 64", "be in (0, 1)", "not be negative"
    std::string text() const;         // as a listing shows it: "1 .. 64", "(0, 1)", ">= 0"; "" when unbounded
};
inline ParamRange between(double lo, double hi) { return {lo, hi, false, false}; }
inline ParamRange strictly_between(double lo, double hi) { return {lo, hi, true, true}; }
inline ParamRange at_least(double lo) { return {lo, HUGE_VAL, false, false}; }
inline ParamRange above(double lo) { return {lo, HUGE_VAL, true, false}; }

struct ParamSpec {
    enum Type { Int, Float, Choice };
    std::string name;
    Type type = Int;
    std::string def;                   // default, as a user would write it
    std::string doc;
    std::vector<std::string> choices = {};  // Choice only
    ParamRange range = {};             // Int and Float; an Int is also within int
    ParamSpec in(ParamRange r) const { ParamSpec p = *this; p.range = r; return p; }
    std::string values() const;        // what it takes, for listings: "integer 1 .. 64", "grid|brute", "number"
};

using Params = std::map<std::string, std::string>;

// What one range cannot say: how parameters go together (k at most knn_max_k), or a value that
// is refused for one algorithm alone. `broken` returns what is wrong, "" when nothing is; the
// error names the file and line of the first of `names` that was written.
struct ParamRule {
    std::vector<std::string> names;
    std::function<std::string(const AlgorithmInfo&, const Params&)> broken;
};

struct AlgorithmInfo {
    std::string name;                  // canonical CLI name
    std::vector<std::string> aliases;
    std::string summary;
    int default_max_depth = 8;         // -1: unlimited
    char preview_key = 0;              // caustic-view key ('1'..'9', '0')
    std::vector<ParamSpec> params;     // beside the common ones (max_depth)
    std::function<std::unique_ptr<Integrator>(RenderContext&)> make;
    std::vector<ParamRule> rules = {};  // beside the common ones (max_depth)
    bool photons_replace_spp = false;  // a set photon_count counts every path (ptracer): --spp is unused
    bool light_paths_to_camera = false;  // every path starts at a light and ends at the camera (ptracer):
                                         // its BSDFs are seen from the light's side, so a view-dependent
                                         // rule (a normal map's flip) is decided from there
    // over several devices (--devices, unit_render.h): each device runs a chain of its own passes
    // (another seed) and the chains' images are averaged by passes, where the others hand out units
    // (Integrator::unit_plan); ppm and sppm carry their statistics from pass to pass
    bool spreads_as_chains = false;
    bool is_default = false;           // what a scene without <integrator> renders (one entry)
    bool is_reference = false;         // the unbiased reference the others are measured against (one entry)
    // the kernel program its integrator builds: its family's (in_program, integrators/families.h),
    // which holds the entry points that family launches and no other family's code
    std::string program = "cl/kernels.cl";
    const ParamSpec* param(const std::string& name) const;
};

const std::vector<AlgorithmInfo>& algorithms();
// Parameters every algorithm takes (max_depth), and their rules.
const std::vector<ParamSpec>& common_params();
const std::vector<ParamRule>& common_rules();

// Lower-cases, accepts '-' for '_', resolves aliases; nullptr when unknown.
const AlgorithmInfo* find_algorithm(const std::string& name);
// The algorithm of that name, or an InputError naming the choices.
const AlgorithmInfo& require_algorithm(const std::string& name);
// What a scene without <integrator> renders (is_default), and the unbiased reference the others
// are measured against (is_reference).
const AlgorithmInfo& default_algorithm();
const AlgorithmInfo& reference_algorithm();
// The name given, or the default's when it is empty (a scene without <integrator>).
const AlgorithmInfo& algorithm_or_default(const std::string& name);
// The parameters an algorithm reads, the common ones first.
std::vector<const ParamSpec*> params_of(const AlgorithmInfo& algo);
// Every name with its first alias, comma-separated: for messages and --help.
std::string algorithm_list();
// The names of the algorithms that `which` takes, as a message lists them ("a, b or c").
std::string algorithm_names(const std::function<bool(const AlgorithmInfo&)>& which);
// The first algorithm that `which` takes (a command's default); a logic_error when none does.
const AlgorithmInfo& first_algorithm(const std::function<bool(const AlgorithmInfo&)>& which);

// Where each parameter was written: name -> (file, line); a name left out is reported as
// "integrator" (a -D value, a benchmark's row).
using ParamLines = std::map<std::string, std::pair<std::string, int>>;

// Checks integrator parameters against the running algorithm: a name no algorithm knows is an
// InputError ("did you mean ...?"); a value of the wrong type or outside its range is an
// InputError; a name that only other algorithms read is a warning, returned. Errors and warnings
// name the file and line that `lines` gives.
std::vector<std::string> check_params(const AlgorithmInfo& algo, const std::map<std::string, std::string>& params,
                                      const ParamLines& lines = {});

// The rules alone (check_params ends with them; an integrator's prepare runs them again for the
// callers that set parameters without check_params): an InputError at the rule's first written
// parameter, "integrator" when none has a line.
void check_rules(const AlgorithmInfo& algo, const Params& params, const ParamLines& lines = {});

// A value given elsewhere than as the parameter (a flag such as --photons) against the
// parameter's range: an InputError naming `source` when outside it; nothing when the algorithm
// has no such parameter.
void check_range(const AlgorithmInfo& algo, const std::string& name, double value, const std::string& source);

// Typed access with the registry's default: throws InputError on a bad value or one out of range.
int param_int(const AlgorithmInfo& algo, const std::map<std::string, std::string>& params, const std::string& name);
double param_float(const AlgorithmInfo& algo, const std::map<std::string, std::string>& params, const std::string& name);
// A Choice parameter as its enum (choices.h); a logic_error when the table's choices are not the
// enum's names in its order.
template <class Enum>
Enum param_enum(const AlgorithmInfo& algo, const std::map<std::string, std::string>& params, const std::string& name) {
    return static_cast<Enum>(param_choice_index(algo, params, name, choice_names(Enum{})));
}
// An on/off switch (switch_param) as a bool.
bool param_on(const AlgorithmInfo& algo, const std::map<std::string, std::string>& params, const std::string& name);
// The index of a Choice parameter's value, its choices checked against `names` (param_enum's).
int param_choice_index(const AlgorithmInfo& algo, const std::map<std::string, std::string>& params, const std::string& name,
                       const std::vector<std::string>& names);

// Parameter tables' shorthands: a Choice parameter whose values are an enum's (choices.h), and
// an on/off switch (its default listed first).
template <class Enum>
ParamSpec choice_param(const std::string& name, Enum def, const std::string& doc) {
    std::vector<std::string> names = choice_names(Enum{});
    return {name, ParamSpec::Choice, names[(size_t)def], doc, names};
}
ParamSpec switch_param(const std::string& name, bool def, const std::string& doc);

}  // namespace caustic
