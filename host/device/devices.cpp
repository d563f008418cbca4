// devices.cpp - device listing and the --backend auto order: CUDA GPU, OpenCL GPU, OpenCL CPU.
#include "backend.h"

namespace caustic {

const char* backend_name(BackendKind kind) { return kind == BackendKind::CUDA ? "cuda" : "opencl"; }

#ifndef CAUSTIC_HAVE_CUDA
std::vector<DeviceInfo> cuda_devices(std::string* note) {
    if (note) *note = "CUDA: backend not compiled in (CAUSTIC_CUDA=OFF)";
    return {};
}
std::unique_ptr<Device> cuda_open(int) { throw DeviceError("this build has no CUDA backend (CAUSTIC_CUDA=OFF)"); }
#endif

std::vector<DeviceInfo> list_devices(std::vector<std::string>* notes) {
    std::string n1, n2;
    auto out = cuda_devices(&n1);
    auto cl = opencl_devices(&n2);
    out.insert(out.end(), cl.begin(), cl.end());
    if (notes) {
        if (!n1.empty()) notes->push_back(n1);
        if (!n2.empty()) notes->push_back(n2);
    }
    return out;
}

std::unique_ptr<Device> open_device(const std::string& backend, int index) {
    if (backend == "cuda") return cuda_open(index < 0 ? 0 : index);
    if (backend == "opencl") {
        if (index >= 0) return opencl_open(index);
        auto cl = opencl_devices(nullptr);
        for (const auto& d : cl) if (d.is_gpu) return opencl_open(d.index);
        if (!cl.empty()) return opencl_open(cl.front().index);
        throw DeviceError("no OpenCL device found (install pocl-opencl-icd for the CPU)");
    }
    if (backend != "auto") throw DeviceError("unknown backend '" + backend + "' (auto, cuda or opencl)");
    std::string note;
    auto cu = cuda_devices(&note);
    if (!cu.empty()) {
        try { return cuda_open(index < 0 ? 0 : index); } catch (const DeviceError&) { if (index >= 0) throw; }
    }
    return open_device("opencl", index);
}

}  // namespace caustic
