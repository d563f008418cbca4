// cuda_backend.cpp - the CUDA implementation of backend.h: driver API + NVRTC, both dlopen'ed.
// The kernels are the same cl/ sources as OpenCL's, with cuda/prelude_cuda.h in front, compiled
// by NVRTC at run time to a CUBIN for the device's own architecture and cached on disk.
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "backend.h"
#include "common/env_words.h"
#include "cuda_loader.h"
#include "kernel_cache.h"
#include "kernel_source.h"

namespace caustic {
namespace {

void check(CUresult r, const char* what) {
    if (r == CUDA_SUCCESS) return;
    const char* s = nullptr;
    cuda_driver().cuGetErrorString(r, &s);
    std::string msg = std::string("CUDA: ") + what + " failed: " + (s ? s : "unknown error");
    if (r == CUDA_ERROR_OUT_OF_MEMORY) msg += " (out of device memory)";
    throw DeviceError(msg);
}

DeviceInfo describe(int index) {
    const CudaDriver& cu = cuda_driver();
    CUdevice dev;
    check(cu.cuDeviceGet(&dev, index), "cuDeviceGet");
    DeviceInfo info;
    info.backend = BackendKind::CUDA;
    info.index = index;
    char name[256] = {0};
    cu.cuDeviceGetName(name, sizeof name, dev);
    info.name = name;
    int version = 0;
    cu.cuDriverGetVersion(&version);
    int major = 0, minor = 0, sms = 0;
    cu.cuDeviceGetAttribute(&major, CU_DEVICE_ATTRIBUTE_COMPUTE_CAPABILITY_MAJOR, dev);
    cu.cuDeviceGetAttribute(&minor, CU_DEVICE_ATTRIBUTE_COMPUTE_CAPABILITY_MINOR, dev);
    cu.cuDeviceGetAttribute(&sms, CU_DEVICE_ATTRIBUTE_MULTIPROCESSOR_COUNT, dev);
    info.platform = "CUDA " + std::to_string(version / 1000) + "." + std::to_string(version % 1000 / 10);
    info.driver = "driver API " + std::to_string(version) + ", sm_" + std::to_string(major) + std::to_string(minor) +
                  ", NVRTC " + nvrtc().version;
    info.is_gpu = true;
    info.compute_units = sms;
    size_t mem = 0;
    cu.cuDeviceTotalMem(&mem, dev);
    info.memory_bytes = mem;
    int domain = 0, bus = 0, device = 0;
    if (cu.cuDeviceGetAttribute(&domain, CU_DEVICE_ATTRIBUTE_PCI_DOMAIN_ID, dev) == CUDA_SUCCESS &&
        cu.cuDeviceGetAttribute(&bus, CU_DEVICE_ATTRIBUTE_PCI_BUS_ID, dev) == CUDA_SUCCESS &&
        cu.cuDeviceGetAttribute(&device, CU_DEVICE_ATTRIBUTE_PCI_DEVICE_ID, dev) == CUDA_SUCCESS)
        info.pci = pci_location((unsigned)domain, (unsigned)bus, (unsigned)device, 0u);  // CUDA devices are function 0
    return info;
}

class CuBuffer : public Buffer {
public:
    CuBuffer(CUdeviceptr p, size_t bytes) : ptr(p) { size_ = bytes; }
    ~CuBuffer() override { if (ptr) cuda_driver().cuMemFree(ptr); }
    CUdeviceptr ptr;
};

// Events recorded around launches, kept for reuse (creating one costs more than recording it).
// An event is shared: a launch's end event is also the start of the launch enqueued behind it
// while it runs (the device goes from one to the next), so a launch costs one record, not two.
class CuEventPool {
public:
    using Event = std::shared_ptr<CUevent_st>;
    ~CuEventPool() {
        last_end_.reset();
        for (CUevent e : free_) cuda_driver().cuEventDestroy(e);
    }
    Event take() {
        CUevent e;
        if (free_.empty()) {
            check(cuda_driver().cuEventCreate(&e, CU_EVENT_DEFAULT), "cuEventCreate");
        } else {
            e = free_.back();
            free_.pop_back();
        }
        return Event(e, [this](CUevent done) { free_.push_back(done); });
    }
    // the end event of the most recent launch
    Event last_end_;
private:
    std::vector<CUevent> free_;
};

// A launch between two events of the default stream: complete when the second is, its device
// time the time between them.
class CuLaunchEvent : public LaunchEvent {
public:
    CuLaunchEvent(CuEventPool::Event start, CuEventPool::Event end) : start_(std::move(start)), end_(std::move(end)) {}
    bool complete() override { return cuda_driver().cuEventQuery(end_.get()) != CUDA_ERROR_NOT_READY; }
    void wait() override { cuda_driver().cuEventSynchronize(end_.get()); }
    double seconds() override {
        float ms = 0.0f;
        return cuda_driver().cuEventElapsedTime(&ms, start_.get(), end_.get()) == CUDA_SUCCESS ? ms * 1e-3 : 0.0;
    }
private:
    CuEventPool::Event start_, end_;
};

// threads per block: 128, or CAUSTIC_CUDA_BLOCK for tuning experiments
size_t cuda_block_size() {
    static const unsigned block = [] {
        const char* e = std::getenv("CAUSTIC_CUDA_BLOCK");
        int v = e ? std::atoi(e) : 0;
        return v >= 32 && v <= 1024 ? (unsigned)v : 128u;
    }();
    return block;
}

class CuKernel : public Kernel {
public:
    CuKernel(CUfunction f, LaunchWindow& window, CuEventPool& events) : fn_(f), window_(window), events_(events) {}
    void set_buffer(int index, Buffer& buffer) override {
        CUdeviceptr p = static_cast<CuBuffer&>(buffer).ptr;
        set_bytes(index, &p, sizeof p);
    }
    void set_bytes(int index, const void* data, size_t bytes) override {
        if ((int)args_.size() <= index) args_.resize(index + 1);
        args_[index].assign(static_cast<const unsigned char*>(data), static_cast<const unsigned char*>(data) + bytes);
    }
    uint64_t launch(size_t items) override {
        if (items == 0) return 0;
        window_.before_launch();
        std::vector<void*> ptrs;
        for (auto& a : args_) ptrs.push_back(a.data());
        unsigned block = (unsigned)local_size();
        unsigned grid = (unsigned)((items + block - 1) / block);
        const CudaDriver& cu = cuda_driver();
        // behind a launch still in flight this one starts when that one ends (in order, one
        // stream): its end event is this one's start. A copy or memset queued between the two
        // counts towards this launch's time (a few microseconds, and sizing only errs short)
        CuEventPool::Event start = window_.in_flight() > 0 ? events_.last_end_ : nullptr;
        if (!start) {
            start = events_.take();
            check(cu.cuEventRecord(start.get(), nullptr), "cuEventRecord");
        }
        CuEventPool::Event end = events_.take();
        check(cu.cuLaunchKernel(fn_, grid, 1, 1, block, 1, 1, 0, nullptr, ptrs.data(), nullptr), "cuLaunchKernel");
        check(cu.cuEventRecord(end.get(), nullptr), "cuEventRecord");
        events_.last_end_ = end;
        auto event = std::make_unique<CuLaunchEvent>(std::move(start), std::move(end));
        return window_.after_launch(std::move(event));
    }
    size_t local_size() const override { return cuda_block_size(); }
private:
    CUfunction fn_;
    LaunchWindow& window_;
    CuEventPool& events_;
    std::vector<std::vector<unsigned char>> args_;
};

class CuProgram : public Program {
public:
    CuProgram(CUmodule m, Device& device, CuEventPool& events) : module_(m), device_(device), events_(events) {}
    ~CuProgram() override { cuda_driver().cuModuleUnload(module_); }
    std::unique_ptr<Kernel> kernel(const std::string& name) override {
        CUfunction f;
        check(cuda_driver().cuModuleGetFunction(&f, module_, name.c_str()), ("cuModuleGetFunction(" + name + ")").c_str());
        return std::make_unique<CuKernel>(f, device_.launches(), events_);
    }
    Device& device() override { return device_; }
private:
    CUmodule module_;
    Device& device_;
    CuEventPool& events_;
};

class CuDevice : public Device {
public:
    explicit CuDevice(int index) : info_(describe(index)) {
        const CudaDriver& cu = cuda_driver();
        check(cu.cuDeviceGet(&dev_, index), "cuDeviceGet");
        check(cu.cuDevicePrimaryCtxRetain(&ctx_, dev_), "cuDevicePrimaryCtxRetain");
        check(cu.cuCtxSetCurrent(ctx_), "cuCtxSetCurrent");
        int major = 0, minor = 0;
        cu.cuDeviceGetAttribute(&major, CU_DEVICE_ATTRIBUTE_COMPUTE_CAPABILITY_MAJOR, dev_);
        cu.cuDeviceGetAttribute(&minor, CU_DEVICE_ATTRIBUTE_COMPUTE_CAPABILITY_MINOR, dev_);
        arch_ = "sm_" + std::to_string(major) + std::to_string(minor);
    }
    ~CuDevice() override {
        cuda_driver().cuCtxSynchronize();
        window_.retire_all();
        events_.reset();  // the events before their context
        cuda_driver().cuDevicePrimaryCtxRelease(dev_);
    }
    const DeviceInfo& info() const override { return info_; }
    size_t local_size() const override { return cuda_block_size(); }
    std::unique_ptr<Buffer> alloc(size_t bytes) override {
        CUdeviceptr p;
        size_t n = bytes ? bytes : 16;
        check(cuda_driver().cuMemAlloc(&p, n), ("cuMemAlloc(" + std::to_string(n) + " bytes)").c_str());
        return counted(std::make_unique<CuBuffer>(p, n));
    }
    void upload(Buffer& b, const void* data, size_t bytes, size_t offset) override {
        if (!bytes) return;
        check(cuda_driver().cuMemcpyHtoD(static_cast<CuBuffer&>(b).ptr + offset, data, bytes), "cuMemcpyHtoD");
    }
    void download(Buffer& b, void* data, size_t bytes, size_t offset) override {
        if (!bytes) return;
        check(cuda_driver().cuMemcpyDtoH(data, static_cast<CuBuffer&>(b).ptr + offset, bytes), "cuMemcpyDtoH");
    }
    void fill_zero(Buffer& b) override {
        check(cuda_driver().cuMemsetD8(static_cast<CuBuffer&>(b).ptr, 0, b.size()), "cuMemsetD8");
    }
    void copy(Buffer& src, Buffer& dst, size_t bytes, size_t src_offset, size_t dst_offset) override {
        if (!bytes) return;
        check(cuda_driver().cuMemcpyDtoD(static_cast<CuBuffer&>(dst).ptr + dst_offset,
                                         static_cast<CuBuffer&>(src).ptr + src_offset, bytes),
              "cuMemcpyDtoD");
    }
    void finish() override {
        check(cuda_driver().cuCtxSynchronize(), "cuCtxSynchronize");
        window_.retire_all();
    }

    std::unique_ptr<Program> build(const BuildOptions& options) override {
        std::string source = kernel_program_source(Dialect::CUDA, options.program);
        std::string flags;
        for (const auto& d : options.defines) flags += " -D" + d;
        // CAUSTIC_NVRTC_OPTIONS="-lineinfo ...": extra compiler options, for profiling (Nsight
        // Compute's source view); they enter the cache key
        std::vector<std::string> extra = env_words("CAUSTIC_NVRTC_OPTIONS");
        for (const auto& o : extra) flags += " " + o;
        KernelCache cache(options.cache_dir);
        std::string key = content_hash("cuda\n" + source + "\n" + flags + "\n" + arch_ + "\n" + info_.name + "\n" + info_.driver);
        std::string blob;
        CUmodule module = nullptr;
        if (cache.load(key, blob) && cuda_driver().cuModuleLoadDataEx(&module, blob.data(), 0, nullptr, nullptr) == CUDA_SUCCESS)
            return std::make_unique<CuProgram>(module, *this, *events_);
        if (options.before_compile) options.before_compile();
        blob = nvrtc_compile(source, arch_, options.defines, extra);
        check(cuda_driver().cuModuleLoadDataEx(&module, blob.data(), 0, nullptr, nullptr), "cuModuleLoadDataEx");
        cache.store(key, blob);
        return std::make_unique<CuProgram>(module, *this, *events_);
    }

private:
    DeviceInfo info_;
    std::unique_ptr<CuEventPool> events_ = std::make_unique<CuEventPool>();
    CUdevice dev_ = 0;
    CUcontext ctx_ = nullptr;
    std::string arch_;
};

}  // namespace

std::vector<DeviceInfo> cuda_devices(std::string* note) {
    std::vector<DeviceInfo> out;
    const CudaDriver& cu = cuda_driver();
    if (!cu.ok) { if (note) *note = "CUDA: " + cu.error; return out; }
    if (!nvrtc().ok) { if (note) *note = "CUDA: " + nvrtc().error + ", so CUDA devices cannot be used"; return out; }
    int n = 0;
    if (cu.cuDeviceGetCount(&n) != CUDA_SUCCESS) return out;
    for (int i = 0; i < n; ++i) out.push_back(describe(i));
    return out;
}

std::unique_ptr<Device> cuda_open(int index) {
    const CudaDriver& cu = cuda_driver();
    if (!cu.ok) throw DeviceError("CUDA backend unavailable: " + cu.error);
    int n = 0;
    cu.cuDeviceGetCount(&n);
    if (index < 0 || index >= n)
        throw DeviceError("no CUDA device with index " + std::to_string(index) + " (see `caustic devices`)");
    return std::make_unique<CuDevice>(index);
}

}  // namespace caustic
