#include "program_cache.h"

#include "common/env_words.h"

#include <algorithm>

namespace caustic {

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
        auto name_of = [](const std::string& d) { return d.substr(0, d.find('=')); };
        for (const auto& e : extra) {
            std::string name = name_of(e);
            o.defines.erase(std::remove_if(o.defines.begin(), o.defines.end(), [&](const std::string& d) { return name_of(d) == name; }),
                            o.defines.end());
        }
        o.defines.insert(o.defines.end(), extra.begin(), extra.end());
        // the work-group size the device launches with, which kernels that lay data out by it
        // are compiled to (the candidate heap in shared memory, cl/photon/knn.h): never overridden
        o.defines.erase(std::remove_if(o.defines.begin(), o.defines.end(), [&](const std::string& d) { return name_of(d) == "KNN_GROUP"; }),
                        o.defines.end());
        o.defines.push_back("KNN_GROUP=" + std::to_string(device_.local_size()));
        o.cache_dir = cache_dir_;
        o.before_compile = notice_;
        slot = device_.build(o);
    }
    return *slot;
}

}  // namespace caustic
