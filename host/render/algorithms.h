// algorithms.h - the one registry of rendering algorithms: name, aliases, parameters with their
// types and defaults, the default max_depth, the preview key, and the factory. The CLI, the
// preview window, the benchmarks and `caustic info` read it; nothing else spells the list.
#pragma once
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace caustic {

class Integrator;
struct RenderContext;

struct ParamSpec {
    enum Type { Int, Float, Choice };
    std::string name;
    Type type = Int;
    std::string def;                   // default, as a user would write it
    std::string doc;
    std::vector<std::string> choices = {};  // Choice only
};

struct AlgorithmInfo {
    std::string name;                  // canonical CLI name
    std::vector<std::string> aliases;
    std::string summary;
    int default_max_depth = 8;         // -1: unlimited
    char preview_key = 0;              // caustic-view key ('1'..'9', '0')
    std::vector<ParamSpec> params;     // beside the common ones (max_depth)
    std::function<std::unique_ptr<Integrator>(RenderContext&)> make;  // empty: not implemented yet
    bool implemented() const { return (bool)make; }
    const ParamSpec* param(const std::string& name) const;
};

const std::vector<AlgorithmInfo>& algorithms();
// Parameters every algorithm takes (max_depth).
const std::vector<ParamSpec>& common_params();

// Lower-cases, accepts '-' for '_', resolves aliases; nullptr when unknown.
const AlgorithmInfo* find_algorithm(const std::string& name);
// The implemented algorithm of that name, or an InputError naming the choices.
const AlgorithmInfo& require_algorithm(const std::string& name);
// "path (pt), whitted, ...": the implemented ones, for messages and --help.
std::string algorithm_list(bool implemented_only = true);

// Checks integrator parameters against the running algorithm: a name no algorithm knows is an
// InputError ("did you mean ...?"); a value of the wrong type is an InputError; a name that only
// other algorithms read is a warning, returned.
std::vector<std::string> check_params(const AlgorithmInfo& algo, const std::map<std::string, std::string>& params);

// Typed access with the registry's default: throws InputError on a bad value.
int param_int(const AlgorithmInfo& algo, const std::map<std::string, std::string>& params, const std::string& name);
double param_float(const AlgorithmInfo& algo, const std::map<std::string, std::string>& params, const std::string& name);
// A Choice parameter: the index of its value among the choices.
int param_choice(const AlgorithmInfo& algo, const std::map<std::string, std::string>& params, const std::string& name);

}  // namespace caustic
