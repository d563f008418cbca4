// cuda_api.h - the few CUDA driver API and NVRTC types, constants and entry points that the CUDA
// backend uses, declared here so that building needs no CUDA toolkit (as Blender's cuew does):
// both libraries are loaded at run time (cuda_loader.cpp). The values are the driver API's and
// NVRTC's stable ABI; the entry points are the _v2 symbols where cuda.h maps names to them.
#pragma once
#include <cstddef>

namespace caustic {

using CUresult = int;
constexpr CUresult CUDA_SUCCESS = 0;
constexpr CUresult CUDA_ERROR_OUT_OF_MEMORY = 2;
constexpr CUresult CUDA_ERROR_NOT_READY = 600;
using CUdevice = int;
using CUdeviceptr = unsigned long long;  // 64-bit since CUDA 3.2 (the _v2 API)
using CUcontext = struct CUctx_st*;
using CUmodule = struct CUmod_st*;
using CUfunction = struct CUfunc_st*;
using CUstream = struct CUstream_st*;
using CUevent = struct CUevent_st*;
constexpr unsigned int CU_EVENT_DEFAULT = 0;
using CUdevice_attribute = int;
constexpr CUdevice_attribute CU_DEVICE_ATTRIBUTE_MULTIPROCESSOR_COUNT = 16;
constexpr CUdevice_attribute CU_DEVICE_ATTRIBUTE_PCI_BUS_ID = 33;
constexpr CUdevice_attribute CU_DEVICE_ATTRIBUTE_PCI_DEVICE_ID = 34;
constexpr CUdevice_attribute CU_DEVICE_ATTRIBUTE_PCI_DOMAIN_ID = 50;
constexpr CUdevice_attribute CU_DEVICE_ATTRIBUTE_COMPUTE_CAPABILITY_MAJOR = 75;
constexpr CUdevice_attribute CU_DEVICE_ATTRIBUTE_COMPUTE_CAPABILITY_MINOR = 76;
using CUjit_option = int;

using nvrtcResult = int;
constexpr nvrtcResult NVRTC_SUCCESS = 0;
using nvrtcProgram = struct _nvrtcProgram*;

// Function types of the entry points, named after them.
namespace cuapi {
using cuInit = CUresult (*)(unsigned int);
using cuDriverGetVersion = CUresult (*)(int*);
using cuDeviceGetCount = CUresult (*)(int*);
using cuDeviceGet = CUresult (*)(CUdevice*, int);
using cuDeviceGetName = CUresult (*)(char*, int, CUdevice);
using cuDeviceTotalMem = CUresult (*)(size_t*, CUdevice);
using cuDeviceGetAttribute = CUresult (*)(int*, CUdevice_attribute, CUdevice);
using cuDevicePrimaryCtxRetain = CUresult (*)(CUcontext*, CUdevice);
using cuDevicePrimaryCtxRelease = CUresult (*)(CUdevice);
using cuCtxSetCurrent = CUresult (*)(CUcontext);
using cuCtxSynchronize = CUresult (*)();
using cuMemAlloc = CUresult (*)(CUdeviceptr*, size_t);
using cuMemFree = CUresult (*)(CUdeviceptr);
using cuMemcpyHtoD = CUresult (*)(CUdeviceptr, const void*, size_t);
using cuMemcpyDtoH = CUresult (*)(void*, CUdeviceptr, size_t);
using cuMemcpyDtoD = CUresult (*)(CUdeviceptr, CUdeviceptr, size_t);
using cuMemsetD8 = CUresult (*)(CUdeviceptr, unsigned char, size_t);
using cuModuleLoadDataEx = CUresult (*)(CUmodule*, const void*, unsigned int, CUjit_option*, void**);
using cuModuleUnload = CUresult (*)(CUmodule);
using cuModuleGetFunction = CUresult (*)(CUfunction*, CUmodule, const char*);
using cuLaunchKernel = CUresult (*)(CUfunction, unsigned int, unsigned int, unsigned int, unsigned int, unsigned int,
                                    unsigned int, unsigned int, CUstream, void**, void**);
using cuGetErrorString = CUresult (*)(CUresult, const char**);
using cuEventCreate = CUresult (*)(CUevent*, unsigned int);
using cuEventDestroy = CUresult (*)(CUevent);
using cuEventRecord = CUresult (*)(CUevent, CUstream);
using cuEventQuery = CUresult (*)(CUevent);
using cuEventSynchronize = CUresult (*)(CUevent);
using cuEventElapsedTime = CUresult (*)(float*, CUevent, CUevent);

using nvrtcVersion = nvrtcResult (*)(int*, int*);
using nvrtcCreateProgram = nvrtcResult (*)(nvrtcProgram*, const char*, const char*, int, const char* const*,
                                           const char* const*);
using nvrtcCompileProgram = nvrtcResult (*)(nvrtcProgram, int, const char* const*);
using nvrtcDestroyProgram = nvrtcResult (*)(nvrtcProgram*);
using nvrtcGetProgramLogSize = nvrtcResult (*)(nvrtcProgram, size_t*);
using nvrtcGetProgramLog = nvrtcResult (*)(nvrtcProgram, char*);
using nvrtcGetPTXSize = nvrtcResult (*)(nvrtcProgram, size_t*);
using nvrtcGetPTX = nvrtcResult (*)(nvrtcProgram, char*);
using nvrtcGetCUBINSize = nvrtcResult (*)(nvrtcProgram, size_t*);
using nvrtcGetCUBIN = nvrtcResult (*)(nvrtcProgram, char*);
using nvrtcGetErrorString = const char* (*)(nvrtcResult);
}  // namespace cuapi

}  // namespace caustic
