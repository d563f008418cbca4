#include "algorithms.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "common/input_error.h"
#include "render/integrators/families.h"

namespace caustic {
namespace {

using P = ParamSpec;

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

// A switch (switch_param) written as a scene file's <boolean>: true is on, false off.
std::string as_written(const ParamSpec& p, const std::string& v) {
    bool is_switch = p.type == ParamSpec::Choice && p.choices.size() == 2 &&
                     std::find(p.choices.begin(), p.choices.end(), "on") != p.choices.end() &&
                     std::find(p.choices.begin(), p.choices.end(), "off") != p.choices.end();
    if (is_switch && v == "true") return "on";
    if (is_switch && v == "false") return "off";
    return v;
}

std::string value_of(const ParamSpec& p, const std::map<std::string, std::string>& params) {
    auto it = params.find(p.name);
    return as_written(p, it == params.end() ? p.def : it->second);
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
    static const std::vector<AlgorithmInfo> r = [] {
        std::vector<AlgorithmInfo> all;
        for (AlgorithmFamily family : algorithm_families())
            for (AlgorithmInfo& a : family()) all.push_back(std::move(a));
        return all;
    }();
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

std::string algorithm_list() {
    std::string list;
    for (const auto& a : algorithms()) {
        list += (list.empty() ? "" : ", ") + a.name;
        if (!a.aliases.empty()) list += " (" + a.aliases.front() + ")";
    }
    return list;
}

std::string algorithm_names(const std::function<bool(const AlgorithmInfo&)>& which) {
    std::vector<std::string> names;
    for (const auto& a : algorithms())
        if (which(a)) names.push_back(a.name);
    std::string list;
    for (size_t i = 0; i < names.size(); ++i)
        list += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
    return list;
}

const AlgorithmInfo& first_algorithm(const std::function<bool(const AlgorithmInfo&)>& which) {
    for (const auto& a : algorithms())
        if (which(a)) return a;
    throw std::logic_error("no registered algorithm has the capability asked for");
}

const AlgorithmInfo& default_algorithm() { return first_algorithm([](const AlgorithmInfo& a) { return a.is_default; }); }
const AlgorithmInfo& reference_algorithm() { return first_algorithm([](const AlgorithmInfo& a) { return a.is_reference; }); }
const AlgorithmInfo& algorithm_or_default(const std::string& name) { return name.empty() ? default_algorithm() : require_algorithm(name); }

const AlgorithmInfo& require_algorithm(const std::string& name) {
    const AlgorithmInfo* a = find_algorithm(name);
    if (!a) throw InputError("--algo", 0, "unknown algorithm '" + name + "' (one of " + algorithm_list() + ")");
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
            if (!(p->name == "max_depth" && kv.second.empty())) check_value(algo.name, *p, as_written(*p, kv.second), file, line);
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

int param_choice_index(const AlgorithmInfo& algo, const std::map<std::string, std::string>& params, const std::string& name,
                       const std::vector<std::string>& names) {
    const ParamSpec& p = spec_or_throw(algo, name);
    if (p.type != P::Choice || p.choices != names)
        throw std::logic_error("integrator parameter '" + name + "' of " + algo.name + " is not read as the choices it lists");
    std::string v = value_of(p, params);
    check_value(algo.name, p, v);
    return (int)(std::find(p.choices.begin(), p.choices.end(), v) - p.choices.begin());
}

bool param_on(const AlgorithmInfo& algo, const std::map<std::string, std::string>& params, const std::string& name) {
    const ParamSpec& p = spec_or_throw(algo, name);
    if (p.type != P::Choice || p.choices.size() != 2 || p.choices[0] == p.choices[1] ||
        (p.choices[0] != "on" && p.choices[0] != "off") || (p.choices[1] != "on" && p.choices[1] != "off"))
        throw std::logic_error("integrator parameter '" + name + "' of " + algo.name + " is not an on/off switch");
    std::string v = value_of(p, params);
    check_value(algo.name, p, v);
    return v == "on";
}

ParamSpec switch_param(const std::string& name, bool def, const std::string& doc) {
    return {name, P::Choice, def ? "on" : "off", doc, def ? std::vector<std::string>{"on", "off"} : std::vector<std::string>{"off", "on"}};
}

}  // namespace caustic
