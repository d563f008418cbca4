#include "kernel_source.h"

#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "embedded_kernels.h"  // generated: caustic::embedded_files()

namespace caustic {
namespace {

std::string dirname_of(const std::string& path) {
    auto slash = path.rfind('/');
    return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

std::string normalise(const std::string& path) {
    std::vector<std::string> parts;
    std::stringstream ss(path);
    std::string part;
    while (std::getline(ss, part, '/')) {
        if (part.empty() || part == ".") continue;
        if (part == ".." && !parts.empty()) parts.pop_back();
        else parts.push_back(part);
    }
    std::string out;
    for (size_t i = 0; i < parts.size(); ++i) out += (i ? "/" : "") + parts[i];
    return out;
}

void expand(const std::string& path, std::set<std::string>& seen, std::string& out) {
    const auto& files = embedded_files();
    auto it = files.find(path);
    if (it == files.end()) throw std::runtime_error("kernel source not embedded: " + path);
    // every header has include guards: once is enough. So no header may be included inside an
    // #if (its one copy could be compiled out where a later include needs it): a test checks that
    if (!seen.insert(path).second) return;
    std::istringstream in(it->second);
    std::string line;
    while (std::getline(in, line)) {
        auto pos = line.find("#include \"");
        if (pos != std::string::npos && line.find_first_not_of(" \t") == pos) {
            auto end = line.find('"', pos + 10);
            std::string inc = normalise(dirname_of(path) + line.substr(pos + 10, end - pos - 10));
            expand(inc, seen, out);
            continue;
        }
        out += line;
        out += '\n';
    }
}

}  // namespace

std::string expand_embedded(const std::string& path) {
    std::set<std::string> seen;
    std::string out;
    expand(path, seen, out);
    return out;
}

std::string kernel_program_source(Dialect dialect, const std::string& program) {
    std::string prelude = dialect == Dialect::OpenCL ? "cl/prelude_opencl.h" : "cuda/prelude_cuda.h";
    return expand_embedded(prelude) + expand_embedded(program);
}

const std::vector<std::string>& embedded_source_names() {
    static std::vector<std::string> names = [] {
        std::vector<std::string> n;
        for (const auto& kv : embedded_files()) n.push_back(kv.first);
        return n;
    }();
    return names;
}

std::string content_hash(const std::string& data) {
    uint64_t a = 1469598103934665603ull, b = 0x84222325cbf29ce4ull;
    for (unsigned char c : data) {
        a = (a ^ c) * 1099511628211ull;
        b = (b ^ (c + 0x9e)) * 0x100000001b3ull;
        b ^= b >> 29;
    }
    char buf[33];
    snprintf(buf, sizeof buf, "%016llx%016llx", (unsigned long long)a, (unsigned long long)b);
    return buf;
}

}  // namespace caustic
