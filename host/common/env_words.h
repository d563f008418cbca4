// env_words.h - an environment variable read as a list of words separated by white space (the
// developer knobs CAUSTIC_KERNEL_DEFINES and CAUSTIC_NVRTC_OPTIONS); empty when it is not set.
#pragma once

#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

namespace caustic {

inline std::vector<std::string> env_words(const char* name) {
    std::vector<std::string> out;
    if (const char* e = std::getenv(name)) {
        std::istringstream in(e);
        for (std::string w; in >> w;) out.push_back(w);
    }
    return out;
}

}  // namespace caustic
