#include "program_cache.h"

#include "common/env_words.h"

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
        // of kernel variants without a rebuild (they enter the kernel cache key like any other option)
        static const std::vector<std::string> extra = env_words("CAUSTIC_KERNEL_DEFINES");
        o.defines.insert(o.defines.end(), extra.begin(), extra.end());
        o.cache_dir = cache_dir_;
        o.before_compile = notice_;
        slot = device_.build(o);
    }
    return *slot;
}

}  // namespace caustic
