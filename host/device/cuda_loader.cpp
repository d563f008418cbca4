#include "cuda_loader.h"

#include <algorithm>

#include <dlfcn.h>
#include <vector>

#include "backend.h"

#include <cstdlib>
#include <filesystem>

// The folder of the build that scripts/install-deps.sh fills with NVRTC from PyPI, if any.
#ifndef CAUSTIC_NVRTC_DIR
#define CAUSTIC_NVRTC_DIR ""
#endif

namespace caustic {
namespace {

void* open_first(const std::vector<std::string>& names, std::string& tried) {
    for (const auto& n : names) {
        if (void* h = dlopen(n.c_str(), RTLD_NOW | RTLD_LOCAL)) return h;
        tried += (tried.empty() ? "" : ", ") + n;
    }
    return nullptr;
}

template <class F>
bool bind(void* lib, const char* symbol, F& fn, std::string& error) {
    fn = reinterpret_cast<F>(dlsym(lib, symbol));
    if (!fn) error = std::string("missing symbol ") + symbol;
    return fn != nullptr;
}

}  // namespace

const CudaDriver& cuda_driver() {
    static CudaDriver d = [] {
        CudaDriver c;
        std::string tried;
        void* lib = open_first({"libcuda.so.1", "libcuda.so"}, tried);
        if (!lib) { c.error = "no CUDA driver (" + tried + " not found)"; return c; }
        bool ok = true;
        // cuda.h maps several names to their _v2 versions; bind those symbols.
        ok &= bind(lib, "cuInit", c.cuInit, c.error);
        ok &= bind(lib, "cuDriverGetVersion", c.cuDriverGetVersion, c.error);
        ok &= bind(lib, "cuDeviceGetCount", c.cuDeviceGetCount, c.error);
        ok &= bind(lib, "cuDeviceGet", c.cuDeviceGet, c.error);
        ok &= bind(lib, "cuDeviceGetName", c.cuDeviceGetName, c.error);
        ok &= bind(lib, "cuDeviceTotalMem_v2", c.cuDeviceTotalMem, c.error);
        ok &= bind(lib, "cuDeviceGetAttribute", c.cuDeviceGetAttribute, c.error);
        ok &= bind(lib, "cuDevicePrimaryCtxRetain", c.cuDevicePrimaryCtxRetain, c.error);
        ok &= bind(lib, "cuDevicePrimaryCtxRelease_v2", c.cuDevicePrimaryCtxRelease, c.error);
        ok &= bind(lib, "cuCtxSetCurrent", c.cuCtxSetCurrent, c.error);
        ok &= bind(lib, "cuCtxSynchronize", c.cuCtxSynchronize, c.error);
        ok &= bind(lib, "cuMemAlloc_v2", c.cuMemAlloc, c.error);
        ok &= bind(lib, "cuMemFree_v2", c.cuMemFree, c.error);
        ok &= bind(lib, "cuMemcpyHtoD_v2", c.cuMemcpyHtoD, c.error);
        ok &= bind(lib, "cuMemcpyDtoH_v2", c.cuMemcpyDtoH, c.error);
        ok &= bind(lib, "cuMemcpyDtoD_v2", c.cuMemcpyDtoD, c.error);
        ok &= bind(lib, "cuMemsetD8_v2", c.cuMemsetD8, c.error);
        ok &= bind(lib, "cuModuleLoadDataEx", c.cuModuleLoadDataEx, c.error);
        ok &= bind(lib, "cuModuleUnload", c.cuModuleUnload, c.error);
        ok &= bind(lib, "cuModuleGetFunction", c.cuModuleGetFunction, c.error);
        ok &= bind(lib, "cuLaunchKernel", c.cuLaunchKernel, c.error);
        ok &= bind(lib, "cuGetErrorString", c.cuGetErrorString, c.error);
        ok &= bind(lib, "cuEventCreate", c.cuEventCreate, c.error);
        ok &= bind(lib, "cuEventDestroy_v2", c.cuEventDestroy, c.error);
        ok &= bind(lib, "cuEventRecord", c.cuEventRecord, c.error);
        ok &= bind(lib, "cuEventQuery", c.cuEventQuery, c.error);
        ok &= bind(lib, "cuEventSynchronize", c.cuEventSynchronize, c.error);
        ok &= bind(lib, "cuEventElapsedTime", c.cuEventElapsedTime, c.error);
        if (!ok) return c;
        CUresult r = c.cuInit(0);
        if (r != CUDA_SUCCESS) {
            const char* s = nullptr;
            c.cuGetErrorString(r, &s);
            c.error = std::string("cuInit failed: ") + (s ? s : "unknown error");
            return c;
        }
        c.ok = true;
        return c;
    }();
    return d;
}

const Nvrtc& nvrtc() {
    static Nvrtc n = [] {
        Nvrtc v;
        std::string tried;
        // search order: CAUSTIC_NVRTC (a path to the library), the system's libnvrtc (the loader's
        // path, then the toolkit's usual place), then the NVRTC wheel the build installed
        std::vector<std::string> names;
        if (const char* e = std::getenv("CAUSTIC_NVRTC"); e && *e) names.push_back(e);
        for (const char* n : {"libnvrtc.so.13", "libnvrtc.so.12", "libnvrtc.so"}) names.push_back(n);
        for (const char* n : {"/usr/local/cuda/lib64/libnvrtc.so.13", "/usr/local/cuda/lib64/libnvrtc.so.12"}) names.push_back(n);
        std::string dir = CAUSTIC_NVRTC_DIR;
        std::error_code ec;
        if (!dir.empty() && std::filesystem::is_directory(dir, ec))
            for (const auto& entry : std::filesystem::recursive_directory_iterator(dir, ec)) {
                std::string f = entry.path().filename().string();
                if (f.rfind("libnvrtc.so.", 0) == 0 && f.find("builtins") == std::string::npos) names.push_back(entry.path().string());
            }
        void* lib = nullptr;
        for (const auto& n : names) {
            // NVRTC opens its builtins library by name at compile time: a libnvrtc loaded by its
            // path (CAUSTIC_NVRTC, the wheel) would not find the one beside it, so that one first
            std::error_code ec2;
            if (n.find('/') != std::string::npos && std::filesystem::is_regular_file(n, ec2))
                for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::path(n).parent_path(), ec2)) {
                    std::string f = entry.path().filename().string();
                    if (f.rfind("libnvrtc-builtins.so.", 0) == 0) dlopen(entry.path().c_str(), RTLD_NOW | RTLD_GLOBAL);
                }
            if ((lib = dlopen(n.c_str(), RTLD_NOW | RTLD_LOCAL))) break;
            tried += (tried.empty() ? "" : ", ") + n;
        }
        if (!lib) { v.error = "NVRTC not found (" + tried + ")"; return v; }
        bool ok = true;
        ok &= bind(lib, "nvrtcVersion", v.nvrtcVersion, v.error);
        ok &= bind(lib, "nvrtcCreateProgram", v.nvrtcCreateProgram, v.error);
        ok &= bind(lib, "nvrtcCompileProgram", v.nvrtcCompileProgram, v.error);
        ok &= bind(lib, "nvrtcDestroyProgram", v.nvrtcDestroyProgram, v.error);
        ok &= bind(lib, "nvrtcGetProgramLogSize", v.nvrtcGetProgramLogSize, v.error);
        ok &= bind(lib, "nvrtcGetProgramLog", v.nvrtcGetProgramLog, v.error);
        ok &= bind(lib, "nvrtcGetPTXSize", v.nvrtcGetPTXSize, v.error);
        ok &= bind(lib, "nvrtcGetPTX", v.nvrtcGetPTX, v.error);
        ok &= bind(lib, "nvrtcGetCUBINSize", v.nvrtcGetCUBINSize, v.error);
        ok &= bind(lib, "nvrtcGetCUBIN", v.nvrtcGetCUBIN, v.error);
        ok &= bind(lib, "nvrtcGetErrorString", v.nvrtcGetErrorString, v.error);
        if (!ok) return v;
        int major = 0, minor = 0;
        v.nvrtcVersion(&major, &minor);
        v.version = std::to_string(major) + "." + std::to_string(minor);
        v.ok = true;
        return v;
    }();
    return n;
}

std::string nvrtc_compile(const std::string& source, const std::string& arch,
                          const std::vector<std::string>& defines, const std::vector<std::string>& options) {
    const Nvrtc& nv = nvrtc();
    if (!nv.ok) throw DeviceError("CUDA: " + nv.error);
    nvrtcProgram prog;
    nvrtcResult r = nv.nvrtcCreateProgram(&prog, source.c_str(), "kernels.cu", 0, nullptr, nullptr);
    if (r != NVRTC_SUCCESS) throw DeviceError(std::string("NVRTC: ") + nv.nvrtcGetErrorString(r));
    std::vector<std::string> opts = {"--gpu-architecture=" + arch, "--device-as-default-execution-space",
                                     "--std=c++17"};
    for (const auto& d : defines) opts.push_back("-D" + d);
    opts.insert(opts.end(), options.begin(), options.end());
    bool syntax_only = std::find(options.begin(), options.end(), "-fdevice-syntax-only") != options.end();
    std::vector<const char*> argv;
    for (auto& o : opts) argv.push_back(o.c_str());
    r = nv.nvrtcCompileProgram(prog, (int)argv.size(), argv.data());
    size_t log_size = 0;
    nv.nvrtcGetProgramLogSize(prog, &log_size);
    std::string log(log_size, '\0');
    if (log_size) nv.nvrtcGetProgramLog(prog, log.data());
    if (r != NVRTC_SUCCESS) {
        nv.nvrtcDestroyProgram(&prog);
        throw DeviceError("NVRTC: kernel build failed for " + arch + ":\n" + log);
    }
    std::string out;
    size_t n = 0;
    if (syntax_only) {
    } else if (arch.rfind("sm_", 0) == 0) {
        nv.nvrtcGetCUBINSize(prog, &n);
        out.resize(n);
        nv.nvrtcGetCUBIN(prog, out.data());
    } else {
        nv.nvrtcGetPTXSize(prog, &n);
        out.resize(n);
        nv.nvrtcGetPTX(prog, out.data());
    }
    nv.nvrtcDestroyProgram(&prog);
    return out;
}

}  // namespace caustic
