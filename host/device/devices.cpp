// devices.cpp - device listing and the --backend auto order: CUDA GPU, OpenCL GPU, OpenCL CPU.
#include "backend.h"

#include <algorithm>
#include <cstdio>

#include "common/input_error.h"

namespace caustic {

const char* backend_name(BackendKind kind) { return kind == BackendKind::CUDA ? "cuda" : "opencl"; }

std::string device_name(const DeviceInfo& d) { return std::string(backend_name(d.backend)) + ":" + std::to_string(d.index); }

std::string pci_location(unsigned domain, unsigned bus, unsigned device, unsigned function) {
    char s[32];
    std::snprintf(s, sizeof s, "%04x:%02x:%02x.%x", domain, bus, device, function);
    return s;
}

DeviceChoice parse_device_choice(const std::string& backend, const std::string& device) {
    DeviceChoice c{backend, -1};
    if (device.empty() || device == "-1") return c;  // -1: none given, as the option's old integer had it
    auto number = [](const std::string& s, int* out) {
        if (s.empty() || s.size() > 6 || s.find_first_not_of("0123456789") != std::string::npos) return false;
        *out = std::stoi(s);
        return true;
    };
    if (number(device, &c.index)) return c;
    size_t colon = device.find(':');
    std::string kind = device.substr(0, colon);
    if (colon == std::string::npos || (kind != "cuda" && kind != "opencl") || !number(device.substr(colon + 1), &c.index))
        throw InputError("--device", 0, "'" + device + "' is not a device: an index within the backend, or a name that `caustic devices` lists (cuda:0, opencl:1, ...)");
    if (backend != "auto" && backend != kind)
        throw InputError("--device", 0, "'" + device + "' names the " + kind + " backend, but --backend is " + backend);
    c.backend = kind;
    return c;
}

DeviceChoice resolve_device_choice(const std::string& backend, const std::string& device) {
    DeviceChoice c = parse_device_choice(backend, device);
    std::vector<DeviceInfo> listed = list_devices();
    auto first = [&](const char* kind, bool gpu_only) -> int {
        for (const DeviceInfo& d : listed)
            if (backend_name(d.backend) == std::string(kind) && (!gpu_only || d.is_gpu)) return d.index;
        return -1;
    };
    if (c.backend == "auto") {
        // as open_device: CUDA where a CUDA device opens, else OpenCL
        bool cuda = first("cuda", false) >= 0;
        if (cuda) {
            try {
                cuda_open(c.index >= 0 ? c.index : first("cuda", false));
            } catch (const DeviceError&) {
                cuda = false;
            }
        }
        if (cuda) return {"cuda", c.index >= 0 ? c.index : first("cuda", false)};
        c.backend = "opencl";
    }
    if (c.index < 0) c.index = c.backend == "opencl" && first("opencl", true) >= 0 ? first("opencl", true) : first(c.backend.c_str(), false);
    if (c.index < 0) throw DeviceError("no " + c.backend + " device found");
    return c;
}

std::vector<DeviceChoice> every_gpu_once(const std::vector<DeviceInfo>& devices, const std::string& backend) {
    std::vector<DeviceChoice> out;
    std::vector<std::string> seen;  // PCI locations taken
    for (const DeviceInfo& d : devices) {
        if (!d.is_gpu || (backend != "auto" && backend != backend_name(d.backend))) continue;
        if (!d.pci.empty() && std::find(seen.begin(), seen.end(), d.pci) != seen.end()) continue;  // the card's CUDA entry came first
        if (!d.pci.empty()) seen.push_back(d.pci);
        out.push_back({backend_name(d.backend), d.index});
    }
    return out;
}

std::vector<DeviceChoice> parse_device_list(const std::string& backend, const std::string& list) {
    std::vector<DeviceChoice> out;
    size_t at = 0;
    for (;;) {
        size_t comma = list.find(',', at);
        std::string entry = list.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
        if (entry.empty()) throw InputError("--devices", 0, "'" + list + "' has an empty entry (names or indices, separated by commas)");
        if (entry == "all") {
            std::vector<DeviceChoice> gpus = every_gpu_once(list_devices(), backend);
            out.insert(out.end(), gpus.begin(), gpus.end());
            if (gpus.empty())
                throw InputError("--devices", 0, "'all' takes every GPU, and this host has none" +
                                                     std::string(backend == "auto" ? "" : " under --backend " + backend) +
                                                     ": name the CPU's device instead (`caustic devices` lists them, e.g. opencl:0)");
        } else {
            DeviceChoice c;
            try {
                c = parse_device_choice(backend, entry);
            } catch (const InputError& e) {
                // its reason, under --devices: "'x' is not a device: ...", or another backend than --backend's
                std::string why = e.what(), prefix = "--device: ";
                throw InputError("--devices", 0, why.rfind(prefix, 0) == 0 ? why.substr(prefix.size()) : why);
            }
            if (c.backend == "auto")
                throw InputError("--devices", 0, "'" + entry + "' is an index: say the backend (--backend cuda|opencl), or name the device (cuda:0, opencl:1)");
            bool listed = false;
            for (const DeviceInfo& d : list_devices()) listed |= backend_name(d.backend) == c.backend && d.index == c.index;
            if (!listed) throw InputError("--devices", 0, "'" + entry + "' is not a device of this host (`caustic devices` lists them)");
            out.push_back(c);
        }
        if (comma == std::string::npos) break;
        at = comma + 1;
    }
    return out;
}

std::unique_ptr<Device> open_device(const std::string& backend, const std::string& device) {
    DeviceChoice c = parse_device_choice(backend, device);
    return open_device(c.backend, c.index);
}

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
