#include "program_cache.h"

#include <cstdlib>
#include <sstream>

namespace caustic {
namespace {
// CAUSTIC_KERNEL_DEFINES="NAME=VALUE ...": extra -D flags for both compilers, for A/B runs of
// kernel variants without a rebuild (they enter the kernel cache key like any other option).
std::vector<std::string> extra_kernel_defines() {
    std::vector<std::string> out;
    if (const char* e = std::getenv("CAUSTIC_KERNEL_DEFINES")) {
        std::istringstream in(e);
        for (std::string d; in >> d;) out.push_back(d);
    }
    return out;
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
        static const std::vector<std::string> extra = extra_kernel_defines();
        o.defines.insert(o.defines.end(), extra.begin(), extra.end());
        o.cache_dir = cache_dir_;
        o.before_compile = notice_;
        slot = device_.build(o);
    }
    return *slot;
}

}  // namespace caustic
