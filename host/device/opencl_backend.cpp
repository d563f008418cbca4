// opencl_backend.cpp - the OpenCL 1.2 implementation of backend.h (PoCL in CI, any vendor's GPU).
#define CL_TARGET_OPENCL_VERSION 120
#include <CL/cl.h>
#include <CL/cl_ext.h>

#include <cstring>
#include <vector>

#include "backend.h"
#include "kernel_cache.h"
#include "kernel_source.h"

namespace caustic {
namespace {

std::string cl_error_name(cl_int e) {
    switch (e) {
    case CL_OUT_OF_RESOURCES: return "CL_OUT_OF_RESOURCES";
    case CL_OUT_OF_HOST_MEMORY: return "CL_OUT_OF_HOST_MEMORY";
    case CL_MEM_OBJECT_ALLOCATION_FAILURE: return "CL_MEM_OBJECT_ALLOCATION_FAILURE (out of device memory)";
    case CL_INVALID_BUFFER_SIZE: return "CL_INVALID_BUFFER_SIZE";
    case CL_BUILD_PROGRAM_FAILURE: return "CL_BUILD_PROGRAM_FAILURE";
    case CL_INVALID_KERNEL_NAME: return "CL_INVALID_KERNEL_NAME";
    case CL_INVALID_KERNEL_ARGS: return "CL_INVALID_KERNEL_ARGS";
    case CL_INVALID_WORK_GROUP_SIZE: return "CL_INVALID_WORK_GROUP_SIZE";
    case CL_INVALID_ARG_SIZE: return "CL_INVALID_ARG_SIZE";
    case CL_INVALID_BINARY: return "CL_INVALID_BINARY";
    default: return "OpenCL error " + std::to_string(e);
    }
}

void check(cl_int e, const char* what) {
    if (e != CL_SUCCESS) throw DeviceError(std::string("OpenCL: ") + what + " failed: " + cl_error_name(e));
}

std::string device_string(cl_device_id d, cl_device_info param) {
    size_t n = 0;
    clGetDeviceInfo(d, param, 0, nullptr, &n);
    std::string s(n, '\0');
    clGetDeviceInfo(d, param, n, s.data(), nullptr);
    while (!s.empty() && (s.back() == '\0' || s.back() == ' ')) s.pop_back();
    return s;
}

std::string platform_string(cl_platform_id p, cl_platform_info param) {
    size_t n = 0;
    clGetPlatformInfo(p, param, 0, nullptr, &n);
    std::string s(n, '\0');
    clGetPlatformInfo(p, param, n, s.data(), nullptr);
    while (!s.empty() && s.back() == '\0') s.pop_back();
    return s;
}

struct ClDeviceRef {
    cl_platform_id platform;
    cl_device_id device;
    DeviceInfo info;
};

// The device's PCI location: cl_khr_pci_bus_info, or NVIDIA's attribute query (whose slot holds
// the device number above the function's three bits); "" for neither (PoCL's CPU).
std::string pci_bus_location(cl_device_id d) {
    std::string ext = device_string(d, CL_DEVICE_EXTENSIONS);
    if (ext.find("cl_khr_pci_bus_info") != std::string::npos) {
        cl_device_pci_bus_info_khr info{};
        if (clGetDeviceInfo(d, CL_DEVICE_PCI_BUS_INFO_KHR, sizeof info, &info, nullptr) == CL_SUCCESS)
            return pci_location(info.pci_domain, info.pci_bus, info.pci_device, info.pci_function);
    }
    if (ext.find("cl_nv_device_attribute_query") != std::string::npos) {
        const cl_device_info kBusNv = 0x4008, kSlotNv = 0x4009, kDomainNv = 0x400A;  // CL_DEVICE_PCI_*_ID_NV
        cl_uint bus = 0, slot = 0, domain = 0;
        if (clGetDeviceInfo(d, kBusNv, sizeof bus, &bus, nullptr) == CL_SUCCESS &&
            clGetDeviceInfo(d, kSlotNv, sizeof slot, &slot, nullptr) == CL_SUCCESS) {
            if (clGetDeviceInfo(d, kDomainNv, sizeof domain, &domain, nullptr) != CL_SUCCESS) return "";  // a guessed domain could mislead
            return pci_location(domain, bus, slot >> 3, slot & 7u);
        }
    }
    return "";
}

std::vector<ClDeviceRef> enumerate(std::string* note) {
    std::vector<ClDeviceRef> out;
    cl_uint np = 0;
    cl_int e = clGetPlatformIDs(0, nullptr, &np);
    if (e != CL_SUCCESS || np == 0) {
        if (note) *note = "OpenCL: no platform found (is an ICD such as pocl-opencl-icd installed?)";
        return out;
    }
    std::vector<cl_platform_id> platforms(np);
    clGetPlatformIDs(np, platforms.data(), nullptr);
    for (auto p : platforms) {
        cl_uint nd = 0;
        if (clGetDeviceIDs(p, CL_DEVICE_TYPE_ALL, 0, nullptr, &nd) != CL_SUCCESS || nd == 0) continue;
        std::vector<cl_device_id> devs(nd);
        clGetDeviceIDs(p, CL_DEVICE_TYPE_ALL, nd, devs.data(), nullptr);
        for (auto d : devs) {
            ClDeviceRef r{p, d, {}};
            r.info.backend = BackendKind::OpenCL;
            r.info.index = (int)out.size();
            r.info.platform = platform_string(p, CL_PLATFORM_NAME);
            r.info.name = device_string(d, CL_DEVICE_NAME);
            r.info.driver = device_string(d, CL_DRIVER_VERSION) + " / " + device_string(d, CL_DEVICE_VERSION);
            cl_device_type type = 0;
            clGetDeviceInfo(d, CL_DEVICE_TYPE, sizeof type, &type, nullptr);
            r.info.is_gpu = (type & CL_DEVICE_TYPE_GPU) != 0;
            cl_uint cu = 0;
            clGetDeviceInfo(d, CL_DEVICE_MAX_COMPUTE_UNITS, sizeof cu, &cu, nullptr);
            r.info.compute_units = (int)cu;
            cl_ulong mem = 0;
            clGetDeviceInfo(d, CL_DEVICE_GLOBAL_MEM_SIZE, sizeof mem, &mem, nullptr);
            r.info.memory_bytes = mem;
            r.info.pci = pci_bus_location(d);
            out.push_back(r);
        }
    }
    return out;
}

class ClBuffer : public Buffer {
public:
    ClBuffer(cl_mem m, size_t bytes) : mem(m) { size_ = bytes; }
    ~ClBuffer() override { if (mem) clReleaseMemObject(mem); }
    cl_mem mem;
};

// A launch's event: its status, and its device time from the queue's profiling counters.
class ClLaunchEvent : public LaunchEvent {
public:
    explicit ClLaunchEvent(cl_event e) : event_(e) {}
    ~ClLaunchEvent() override { clReleaseEvent(event_); }
    bool complete() override {
        cl_int status = CL_COMPLETE;
        clGetEventInfo(event_, CL_EVENT_COMMAND_EXECUTION_STATUS, sizeof status, &status, nullptr);
        return status == CL_COMPLETE || status < 0;  // a failed launch is over too (its error comes at the next call)
    }
    void wait() override { clWaitForEvents(1, &event_); }
    double seconds() override {
        cl_ulong start = 0, end = 0;
        if (clGetEventProfilingInfo(event_, CL_PROFILING_COMMAND_START, sizeof start, &start, nullptr) != CL_SUCCESS ||
            clGetEventProfilingInfo(event_, CL_PROFILING_COMMAND_END, sizeof end, &end, nullptr) != CL_SUCCESS || end < start)
            return 0.0;
        return (double)(end - start) * 1e-9;
    }
private:
    cl_event event_;
};

class ClKernel : public Kernel {
public:
    ClKernel(cl_kernel k, cl_command_queue q, size_t local, LaunchWindow& window)
        : kernel_(k), queue_(q), local_(local), window_(window) {}
    ~ClKernel() override { clReleaseKernel(kernel_); }
    void set_buffer(int index, Buffer& buffer) override {
        cl_mem m = static_cast<ClBuffer&>(buffer).mem;
        check(clSetKernelArg(kernel_, (cl_uint)index, sizeof m, &m), "clSetKernelArg");
    }
    void set_bytes(int index, const void* data, size_t bytes) override {
        check(clSetKernelArg(kernel_, (cl_uint)index, bytes, data), "clSetKernelArg");
    }
    uint64_t launch(size_t items) override {
        if (items == 0) return 0;
        window_.before_launch();
        size_t global = (items + local_ - 1) / local_ * local_;
        cl_event event = nullptr;
        check(clEnqueueNDRangeKernel(queue_, kernel_, 1, nullptr, &global, &local_, 0, nullptr, &event),
              "clEnqueueNDRangeKernel");
        return window_.after_launch(std::make_unique<ClLaunchEvent>(event));
    }
    size_t local_size() const override { return local_; }
private:
    cl_kernel kernel_;
    cl_command_queue queue_;
    size_t local_;
    LaunchWindow& window_;
};

class ClProgram : public Program {
public:
    ClProgram(cl_program p, cl_command_queue q, size_t local, Device& device)
        : program_(p), queue_(q), local_(local), device_(device) {}
    ~ClProgram() override { clReleaseProgram(program_); }
    std::unique_ptr<Kernel> kernel(const std::string& name) override {
        cl_int e;
        cl_kernel k = clCreateKernel(program_, name.c_str(), &e);
        check(e, ("clCreateKernel(" + name + ")").c_str());
        return std::make_unique<ClKernel>(k, queue_, local_, device_.launches());
    }
    Device& device() override { return device_; }
private:
    cl_program program_;
    cl_command_queue queue_;
    size_t local_;
    Device& device_;
};

class ClDevice : public Device {
public:
    explicit ClDevice(const ClDeviceRef& ref) : ref_(ref) {
        cl_int e;
        cl_context_properties props[] = {CL_CONTEXT_PLATFORM, (cl_context_properties)ref.platform, 0};
        context_ = clCreateContext(props, 1, &ref.device, nullptr, nullptr, &e);
        check(e, "clCreateContext");
        // profiling: each launch's device time (launch_window.h)
        queue_ = clCreateCommandQueue(context_, ref.device, CL_QUEUE_PROFILING_ENABLE, &e);
        check(e, "clCreateCommandQueue");
        local_ = ref.info.is_gpu ? 128 : 64;
        size_t max_wg = 0;
        clGetDeviceInfo(ref.device, CL_DEVICE_MAX_WORK_GROUP_SIZE, sizeof max_wg, &max_wg, nullptr);
        if (max_wg && local_ > max_wg) local_ = max_wg;
    }
    ~ClDevice() override {
        clFinish(queue_);
        window_.retire_all();
        clReleaseCommandQueue(queue_);
        clReleaseContext(context_);
    }
    const DeviceInfo& info() const override { return ref_.info; }
    size_t local_size() const override { return local_; }
    std::unique_ptr<Buffer> alloc(size_t bytes) override {
        cl_int e;
        size_t n = bytes ? bytes : 16;
        cl_mem m = clCreateBuffer(context_, CL_MEM_READ_WRITE, n, nullptr, &e);
        check(e, ("clCreateBuffer(" + std::to_string(n) + " bytes)").c_str());
        return counted(std::make_unique<ClBuffer>(m, n));
    }
    void upload(Buffer& b, const void* data, size_t bytes, size_t offset) override {
        if (!bytes) return;
        check(clEnqueueWriteBuffer(queue_, static_cast<ClBuffer&>(b).mem, CL_TRUE, offset, bytes, data, 0, nullptr, nullptr),
              "clEnqueueWriteBuffer");
    }
    void download(Buffer& b, void* data, size_t bytes, size_t offset) override {
        if (!bytes) return;
        check(clEnqueueReadBuffer(queue_, static_cast<ClBuffer&>(b).mem, CL_TRUE, offset, bytes, data, 0, nullptr, nullptr),
              "clEnqueueReadBuffer");
    }
    void fill_zero(Buffer& b) override {
        cl_uint zero = 0;
        size_t n = b.size();
        if (n % sizeof zero == 0) {
            check(clEnqueueFillBuffer(queue_, static_cast<ClBuffer&>(b).mem, &zero, sizeof zero, 0, n, 0, nullptr, nullptr),
                  "clEnqueueFillBuffer");
        } else {
            std::vector<unsigned char> zeros(n, 0);
            upload(b, zeros.data(), n, 0);
        }
    }
    void copy(Buffer& src, Buffer& dst, size_t bytes, size_t src_offset, size_t dst_offset) override {
        if (!bytes) return;
        check(clEnqueueCopyBuffer(queue_, static_cast<ClBuffer&>(src).mem, static_cast<ClBuffer&>(dst).mem, src_offset,
                                  dst_offset, bytes, 0, nullptr, nullptr),
              "clEnqueueCopyBuffer");
    }
    void finish() override {
        check(clFinish(queue_), "clFinish");
        window_.retire_all();
    }

    std::unique_ptr<Program> build(const BuildOptions& options) override {
        std::string source = kernel_program_source(Dialect::OpenCL, options.program);
        std::string flags = "-cl-std=CL1.2";
        // On a CPU, float denormals cost about a hundred cycles an operation: flushing them to zero
        // made the path tracer 1.56 times faster on PoCL (docs/benchmarks.md). GPUs handle them at
        // full speed, and CUDA keeps its default, so they keep IEEE denormals.
        if (!ref_.info.is_gpu) flags += " -cl-denorms-are-zero";
        for (const auto& d : options.defines) flags += " -D" + d;
        KernelCache cache(options.cache_dir);
        // PoCL keeps what it compiles in a cache of its own (POCL_CACHE_DIR), and asking it for the
        // program's binary compiles every kernel of the program for every launch shape: 12 of the
        // 14.5 s of a first 512^2 whitted render (docs/benchmarks.md). So on PoCL caustic's cache
        // keeps only a stamp that says the program was built here before (no "compiling" notice
        // then), and the build goes to PoCL's cache.
        const bool pocl = ref_.info.platform.find("Portable Computing Language") != std::string::npos;
        std::string key = content_hash(std::string(pocl ? "opencl-pocl-stamp\n" : "opencl\n") + source + "\n" + flags + "\n" +
                                       ref_.info.platform + "\n" + ref_.info.name + "\n" + ref_.info.driver);
        cl_int e;
        std::string blob;
        const bool built_before = cache.load(key, blob);
        if (built_before && !pocl) {
            const unsigned char* bin = reinterpret_cast<const unsigned char*>(blob.data());
            size_t len = blob.size();
            cl_int status;
            cl_program p = clCreateProgramWithBinary(context_, 1, &ref_.device, &len, &bin, &status, &e);
            if (e == CL_SUCCESS && status == CL_SUCCESS &&
                clBuildProgram(p, 1, &ref_.device, flags.c_str(), nullptr, nullptr) == CL_SUCCESS)
                return std::make_unique<ClProgram>(p, queue_, local_, *this);
            if (p) clReleaseProgram(p);  // a stale or foreign binary: rebuild from source
        }
        if (options.before_compile && !(pocl && built_before)) options.before_compile();  // a compile from source
        const char* src = source.c_str();
        size_t len = source.size();
        cl_program p = clCreateProgramWithSource(context_, 1, &src, &len, &e);
        check(e, "clCreateProgramWithSource");
        e = clBuildProgram(p, 1, &ref_.device, flags.c_str(), nullptr, nullptr);
        if (e != CL_SUCCESS) {
            size_t n = 0;
            clGetProgramBuildInfo(p, ref_.device, CL_PROGRAM_BUILD_LOG, 0, nullptr, &n);
            std::string log(n, '\0');
            clGetProgramBuildInfo(p, ref_.device, CL_PROGRAM_BUILD_LOG, n, log.data(), nullptr);
            clReleaseProgram(p);
            throw DeviceError("OpenCL: kernel build failed on " + ref_.info.name + " (" + flags + "):\n" + log);
        }
        if (cache.enabled() && pocl) {
            if (!built_before) cache.store(key, "built by PoCL, which keeps the binary in its own cache\n");
        } else if (cache.enabled()) {
            size_t bin_size = 0;
            clGetProgramInfo(p, CL_PROGRAM_BINARY_SIZES, sizeof bin_size, &bin_size, nullptr);
            if (bin_size) {
                std::string bin(bin_size, '\0');
                unsigned char* ptr = reinterpret_cast<unsigned char*>(bin.data());
                if (clGetProgramInfo(p, CL_PROGRAM_BINARIES, sizeof ptr, &ptr, nullptr) == CL_SUCCESS)
                    cache.store(key, bin);
            }
        }
        return std::make_unique<ClProgram>(p, queue_, local_, *this);
    }

private:
    ClDeviceRef ref_;
    cl_context context_ = nullptr;
    cl_command_queue queue_ = nullptr;
    size_t local_ = 64;
};

}  // namespace

std::vector<DeviceInfo> opencl_devices(std::string* note) {
    std::vector<DeviceInfo> out;
    for (auto& r : enumerate(note)) out.push_back(r.info);
    return out;
}

std::unique_ptr<Device> opencl_open(int index) {
    auto refs = enumerate(nullptr);
    if (index < 0 || index >= (int)refs.size())
        throw DeviceError("no OpenCL device with index " + std::to_string(index) + " (see `caustic devices`)");
    return std::make_unique<ClDevice>(refs[index]);
}

}  // namespace caustic
