#include "program_cache.h"

#include "common/env_words.h"

#include <algorithm>

namespace caustic {

namespace {
// defines gets "NAME=VALUE" in place of any define of the same NAME
void set_define(std::vector<std::string>& defines, const std::string& define) {
    auto name_of = [](const std::string& d) { return d.substr(0, d.find('=')); };
    std::string name = name_of(define);
    defines.erase(std::remove_if(defines.begin(), defines.end(), [&](const std::string& d) { return name_of(d) == name; }), defines.end());
    defines.push_back(define);
}
}  // namespace

Program& ProgramCache::get(const std::vector<std::string>& defines, const std::string& program) {
    std::string key = program + ";";
    for (const auto& d : defines) key += d + ";";
    auto& slot = programs_[key];
    if (!slot) {
        BuildOptions o;
        o.program = program;
        o.defines = defines;
        // CAUSTIC_KERNEL_DEFINES="NAME=VALUE ...": extra -D flags for both compilers, for A/B runs
        // of kernel variants without a rebuild (they enter the kernel cache key like any other
        // option); a NAME the host defines too takes the extra's value
        static const std::vector<std::string> extra = env_words("CAUSTIC_KERNEL_DEFINES");
        for (const auto& e : extra) set_define(o.defines, e);
        // the work-group size the device launches with, which kernels that lay data out by it
        // are compiled to (the candidate heap in shared memory, cl/photon/knn.h): never overridden
        set_define(o.defines, "KNN_GROUP=" + std::to_string(device_.local_size()));
        o.cache_dir = cache_dir_;
        o.before_compile = notice_;
        slot = device_.build(o);
    }
    return *slot;
}

}  // namespace caustic
