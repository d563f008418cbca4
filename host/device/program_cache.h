// program_cache.h - the kernel programs of one device, one per -D set, built on first use and
// shared by every integrator of the process (the disk cache makes later processes fast).
#pragma once
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "backend.h"

namespace caustic {

class ProgramCache {
public:
    ProgramCache(Device& device, std::string cache_dir) : device_(device), cache_dir_(std::move(cache_dir)) {}
    // The program of that root file (a family's cl/programs/*.cl: AlgorithmInfo::program, or
    // backend.h's k*Program) for these -D flags.
    Program& get(const std::vector<std::string>& defines, const std::string& program = kRenderProgram);
    Device& device() { return device_; }
    // Called before a program is compiled, not when it comes from a cache (progress messages).
    void set_compile_notice(std::function<void()> notice) { notice_ = std::move(notice); }
private:
    Device& device_;
    std::string cache_dir_;
    std::function<void()> notice_;
    std::map<std::string, std::unique_ptr<Program>> programs_;
};

}  // namespace caustic
