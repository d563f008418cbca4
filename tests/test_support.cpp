#include "test_support.h"

#include <cstdlib>
#include <filesystem>
#include <unistd.h>

using namespace caustic;

Device& test_device() {
    static std::unique_ptr<Device> dev = [] {
        auto list = opencl_devices(nullptr);
        for (const auto& d : list)
            if (!d.is_gpu) return opencl_open(d.index);
        if (list.empty()) throw DeviceError("no OpenCL device: install pocl-opencl-icd");
        return opencl_open(list.front().index);
    }();
    return *dev;
}

std::string test_source_dir() { return CAUSTIC_SOURCE_DIR; }

std::string test_temp_dir() {
    static std::string dir = [] {
        std::string d = (std::filesystem::temp_directory_path() / ("caustic-test-" + std::to_string(getpid()))).string();
        std::filesystem::create_directories(d);
        return d;
    }();
    return dir;
}
