// process_memory.h - this process's resident memory, where /proc says it (Linux): what the
// render summary and the bounded-memory checks report.
#pragma once
#include <cstdio>
#include <string_view>

namespace caustic {

// VmRSS (field "VmRSS") or VmHWM (field "VmHWM", the peak) in KiB; -1 where there is no /proc.
inline long process_memory_kib(const char* field = "VmRSS") {
    FILE* f = std::fopen("/proc/self/status", "r");
    if (!f) return -1;
    char line[256], name[64];
    long kib = -1, v = 0;
    while (std::fgets(line, sizeof line, f))
        if (std::sscanf(line, "%63[^:]: %ld kB", name, &v) == 2 && std::string_view(name) == field) {
            kib = v;
            break;
        }
    std::fclose(f);
    return kib;
}

}  // namespace caustic
