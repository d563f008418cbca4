// kernel_cache.h - compiled kernel binaries on disk, keyed by a hash of the full expanded
// source, the build options, the device and the driver. A missing or unwritable folder only
// means no caching.
#pragma once
#include <string>

namespace caustic {

std::string default_kernel_cache_dir();  // $XDG_CACHE_HOME/caustic/kernels, or ~/.cache/...

class KernelCache {
public:
    explicit KernelCache(std::string dir) : dir_(std::move(dir)) {}
    bool enabled() const { return !dir_.empty(); }
    bool load(const std::string& key, std::string& blob) const;
    void store(const std::string& key, const std::string& blob) const;  // atomic rename
private:
    std::string dir_;
};

}  // namespace caustic
