// cuda_loader.h - the CUDA driver API and NVRTC, loaded at run time with dlopen, so the binary
// starts on machines with neither: no libcuda.so.1 simply means no CUDA devices.
#pragma once
#include <string>
#include <vector>

#include "cuda_api.h"

namespace caustic {

struct CudaDriver {
#define CS_CU_FN(name) cuapi::name name = nullptr;
    CS_CU_FN(cuInit) CS_CU_FN(cuDriverGetVersion) CS_CU_FN(cuDeviceGetCount) CS_CU_FN(cuDeviceGet)
    CS_CU_FN(cuDeviceGetName) CS_CU_FN(cuDeviceTotalMem) CS_CU_FN(cuDeviceGetAttribute)
    CS_CU_FN(cuDevicePrimaryCtxRetain) CS_CU_FN(cuDevicePrimaryCtxRelease) CS_CU_FN(cuCtxSetCurrent)
    CS_CU_FN(cuCtxSynchronize) CS_CU_FN(cuMemAlloc) CS_CU_FN(cuMemFree) CS_CU_FN(cuMemcpyHtoD)
    CS_CU_FN(cuMemcpyDtoH) CS_CU_FN(cuMemcpyDtoD) CS_CU_FN(cuMemsetD8) CS_CU_FN(cuModuleLoadDataEx) CS_CU_FN(cuModuleUnload)
    CS_CU_FN(cuModuleGetFunction) CS_CU_FN(cuLaunchKernel) CS_CU_FN(cuGetErrorString)
    CS_CU_FN(cuEventCreate) CS_CU_FN(cuEventDestroy) CS_CU_FN(cuEventRecord) CS_CU_FN(cuEventQuery)
    CS_CU_FN(cuEventSynchronize) CS_CU_FN(cuEventElapsedTime)
#undef CS_CU_FN
    bool ok = false;
    std::string error;  // why it is not available
};

struct Nvrtc {
#define CS_NV_FN(name) cuapi::name name = nullptr;
    CS_NV_FN(nvrtcVersion) CS_NV_FN(nvrtcCreateProgram) CS_NV_FN(nvrtcCompileProgram)
    CS_NV_FN(nvrtcDestroyProgram) CS_NV_FN(nvrtcGetProgramLogSize) CS_NV_FN(nvrtcGetProgramLog)
    CS_NV_FN(nvrtcGetPTXSize) CS_NV_FN(nvrtcGetPTX) CS_NV_FN(nvrtcGetCUBINSize) CS_NV_FN(nvrtcGetCUBIN)
    CS_NV_FN(nvrtcGetErrorString)
#undef CS_NV_FN
    bool ok = false;
    std::string error;
    std::string version;
};

const CudaDriver& cuda_driver();  // loaded once
const Nvrtc& nvrtc();             // loaded once

// Compiles the kernel program with NVRTC for the given architecture ("sm_90" gives a CUBIN,
// "compute_90" PTX). Throws DeviceError with NVRTC's log on failure. No GPU needed. options:
// more of NVRTC's flags (-fdevice-syntax-only: the front end's checks alone, nothing returned).
std::string nvrtc_compile(const std::string& source, const std::string& arch,
                          const std::vector<std::string>& defines, const std::vector<std::string>& options = {});

}  // namespace caustic
