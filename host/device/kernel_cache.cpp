#include "kernel_cache.h"

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace caustic {

std::string default_kernel_cache_dir() {
    if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
        return std::string(xdg) + "/caustic/kernels";
    if (const char* home = std::getenv("HOME"); home && *home)
        return std::string(home) + "/.cache/caustic/kernels";
    return "";
}

bool KernelCache::load(const std::string& key, std::string& blob) const {
    if (dir_.empty()) return false;
    std::ifstream in(dir_ + "/" + key + ".bin", std::ios::binary);
    if (!in) return false;
    std::ostringstream ss;
    ss << in.rdbuf();
    blob = ss.str();
    return !blob.empty();
}

void KernelCache::store(const std::string& key, const std::string& blob) const {
    if (dir_.empty()) return;
    std::error_code ec;
    std::filesystem::create_directories(dir_, ec);
    std::string final_path = dir_ + "/" + key + ".bin";
    // a name of this process and store: two devices of one render may store the same key at once
    static std::atomic<unsigned> stores{0};
    std::string tmp = final_path + ".tmp" + std::to_string(getpid()) + "." + std::to_string(stores++);
    {
        std::ofstream out(tmp, std::ios::binary);
        if (!out) return;
        out.write(blob.data(), (std::streamsize)blob.size());
        if (!out) { std::filesystem::remove(tmp, ec); return; }
    }
    std::filesystem::rename(tmp, final_path, ec);
    if (ec) std::filesystem::remove(tmp, ec);
}

}  // namespace caustic
