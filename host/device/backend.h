// backend.h - the one interface integrators see: devices, buffers, programs, kernels, launches.
// Two implementations: OpenCL (opencl_backend.cpp) and CUDA through the driver API and NVRTC,
// both loaded at run time (cuda_backend.cpp). Integrators never know which one runs them.
#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "launch_window.h"

namespace caustic {

// A device-side failure (build error, out of memory, launch failure): exit code 1.
struct DeviceError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

enum class BackendKind { OpenCL, CUDA };
const char* backend_name(BackendKind kind);

struct DeviceInfo {
    BackendKind backend = BackendKind::OpenCL;
    int index = 0;            // within its backend
    std::string platform;     // OpenCL platform name, or "CUDA <driver version>"
    std::string name;
    bool is_gpu = false;
    int compute_units = 0;
    uint64_t memory_bytes = 0;
    std::string driver;       // driver version (part of the kernel-cache key)
    // where the device sits on the PCI bus, "domain:bus:device.function" in hex as lspci writes
    // it ("0000:1b:00.0"); empty where the driver does not say (a CPU). One card seen by CUDA
    // and by NVIDIA's OpenCL has one location.
    std::string pci;
};

// A device's name across backends: "cuda:0", "opencl:1" (its backend and index there).
std::string device_name(const DeviceInfo& d);
// "domain:bus:device.function" as DeviceInfo::pci has it
std::string pci_location(unsigned domain, unsigned bus, unsigned device, unsigned function);

// A --device argument: an index within the backend chosen by --backend, or a name of
// device_name's form, which chooses the backend too. index -1: none given.
struct DeviceChoice {
    std::string backend;
    int index = -1;
};
// Throws InputError (bad input, exit 2) for anything else, or a name whose backend differs
// from an explicit --backend.
DeviceChoice parse_device_choice(const std::string& backend, const std::string& device);
// A --devices argument: names or indices (as --device), separated by commas; a device named twice
// gets two workers. "all": every GPU once, a card that CUDA and NVIDIA's OpenCL
// both list (one PCI location) under CUDA; the CPU only where named beside it ("all,opencl:0").
// InputError for a bad entry, a device this host does not list, or "all" on a host without a GPU.
std::vector<DeviceChoice> parse_device_list(const std::string& backend, const std::string& list);
// The device open_device(backend, device) would open, as a choice (DeviceError if none fits).
DeviceChoice resolve_device_choice(const std::string& backend, const std::string& device);
// What "all" takes of these devices (list_devices' order: CUDA's first): every GPU of the backend
// ("auto": any), one per PCI location.
std::vector<DeviceChoice> every_gpu_once(const std::vector<DeviceInfo>& devices, const std::string& backend);

// The bytes a device's buffers hold now and at most (shared with the buffers, which may outlive
// their device's object).
struct MemoryCount {
    size_t live = 0, peak = 0;
};

class Buffer {
public:
    virtual ~Buffer() {
        if (count_) count_->live -= size_;
    }
    size_t size() const { return size_; }
protected:
    friend class Device;
    size_t size_ = 0;
    std::shared_ptr<MemoryCount> count_;
};

class Kernel {
public:
    virtual ~Kernel() = default;
    virtual void set_buffer(int index, Buffer& buffer) = 0;
    virtual void set_bytes(int index, const void* data, size_t bytes) = 0;
    void set_u32(int index, uint32_t v) { set_bytes(index, &v, sizeof v); }
    void set_f32(int index, float v) { set_bytes(index, &v, sizeof v); }
    // One thread per item; the local size is fixed per device. Goes through the device's launch
    // window (launch_window.h): may wait for an earlier launch, or throw LaunchCancelled. Returns
    // the launch's id (0: no launch, for no item).
    virtual uint64_t launch(size_t items) = 0;
    // The threads of a work-group (a CUDA block) that launch() runs: kernels that share work
    // within a group (cl/util/scan.h) need it to size their launches.
    virtual size_t local_size() const = 0;
};

class Device;

class Program {
public:
    virtual ~Program() = default;
    virtual std::unique_ptr<Kernel> kernel(const std::string& name) = 0;
    virtual Device& device() = 0;  // the device it was built for
};

// The programs a device builds, each a root file of cl/ and what it includes. A render builds its
// family's (cl/programs/, AlgorithmInfo::program); kRenderProgram holds every family's at once
// (the tests' builds); the tests' probes and the ray benchmark's stages are programs of their own.
constexpr const char* kRenderProgram = "cl/kernels.cl";
constexpr const char* kProbeProgram = "cl/probes.cl";
constexpr const char* kBenchRaysProgram = "cl/bench_rays.cl";

struct BuildOptions {
    std::string program = kRenderProgram;  // the root file
    std::vector<std::string> defines;  // "NAME=VALUE", given to both compilers as -D
    std::string cache_dir;             // empty: no on-disk cache
    std::function<void()> before_compile;  // called when the program is compiled (not on a cache hit)
};

class Device {
public:
    virtual ~Device() = default;
    virtual const DeviceInfo& info() const = 0;
    // the work-group size its kernels launch with (Kernel::local_size), for kernels compiled
    // to it (a heap laid out in shared memory by it: cl/photon/knn.h)
    virtual size_t local_size() const = 0;
    virtual std::unique_ptr<Buffer> alloc(size_t bytes) = 0;
    virtual void upload(Buffer& buffer, const void* data, size_t bytes, size_t offset = 0) = 0;
    virtual void download(Buffer& buffer, void* data, size_t bytes, size_t offset = 0) = 0;
    virtual void fill_zero(Buffer& buffer) = 0;
    // Device-side copy of bytes from src (at src_offset) to dst (at dst_offset), in queue order.
    virtual void copy(Buffer& src, Buffer& dst, size_t bytes, size_t src_offset = 0, size_t dst_offset = 0) = 0;
    // Builds a kernel program (options.program with this backend's prelude), using the cache.
    virtual std::unique_ptr<Program> build(const BuildOptions& options) = 0;
    virtual void finish() = 0;  // waits for every launch and copy
    // Every kernel launch of this device goes through this window: at most two in flight, their
    // device times, the stop condition.
    LaunchWindow& launches() { return window_; }
    // Device memory in buffers now, and the most there has been since the device was opened.
    size_t memory_in_use() const { return memory_->live; }
    size_t memory_peak() const { return memory_->peak; }
    // A new buffer holding bytes of data (at least one byte is allocated).
    std::unique_ptr<Buffer> upload_new(const void* data, size_t bytes) {
        auto b = alloc(bytes);
        upload(*b, data, bytes);
        return b;
    }
protected:
    // Every backend's alloc passes its new buffer through here.
    std::unique_ptr<Buffer> counted(std::unique_ptr<Buffer> b) {
        b->count_ = memory_;
        memory_->live += b->size_;
        memory_->peak = std::max(memory_->peak, memory_->live);
        return b;
    }
    LaunchWindow window_;
private:
    std::shared_ptr<MemoryCount> memory_ = std::make_shared<MemoryCount>();
};

// Every device of every backend that is usable here; a missing driver is no error.
std::vector<DeviceInfo> list_devices(std::vector<std::string>* notes = nullptr);

// backend: "auto" | "cuda" | "opencl"; index < 0: the first suitable one (auto: CUDA GPU, then
// OpenCL GPU, then OpenCL CPU). Throws DeviceError if nothing fits.
std::unique_ptr<Device> open_device(const std::string& backend, int index);
// The same for a --device argument (parse_device_choice): "" is the first suitable one.
std::unique_ptr<Device> open_device(const std::string& backend, const std::string& device);

// Per-backend entry points (used by list_devices / open_device).
std::vector<DeviceInfo> opencl_devices(std::string* note);
std::unique_ptr<Device> opencl_open(int index);
std::vector<DeviceInfo> cuda_devices(std::string* note);
std::unique_ptr<Device> cuda_open(int index);

}  // namespace caustic
