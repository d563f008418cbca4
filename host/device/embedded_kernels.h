// embedded_kernels.h - the cl/ and cuda/ sources compiled into the binary (see
// cmake/embed_kernels.cmake); path relative to the repository root -> file text.
#pragma once
#include <map>
#include <string>

namespace caustic {
const std::map<std::string, std::string>& embedded_files();
}
