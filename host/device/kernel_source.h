// kernel_source.h - a kernel program as one translation unit: the backend's prelude followed by
// the program's root file (cl/programs/camera.cl, ...) with every #include "..." expanded from the sources
// embedded in the binary at build time. The expanded text is what both compilers see and what the cache key hashes.
#pragma once
#include <string>
#include <vector>

namespace caustic {

enum class Dialect { OpenCL, CUDA };
// program: its root file (a family's cl/programs/*.cl, or backend.h's k*Program).
std::string kernel_program_source(Dialect dialect, const std::string& program = "cl/kernels.cl");
// Expands the includes of an embedded file ("cl/..." or "cuda/..."); throws on a missing one.
std::string expand_embedded(const std::string& path);
const std::vector<std::string>& embedded_source_names();

// 128-bit hash as 32 hex digits (two FNV-1a 64 variants): the kernel cache's key.
std::string content_hash(const std::string& data);

}  // namespace caustic
