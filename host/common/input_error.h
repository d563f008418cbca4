// input_error.h - bad input: names the file, the line (0 when there is none) and the problem.
// The CLI turns it into exit code 2.
#pragma once
#include <stdexcept>
#include <string>

namespace caustic {

struct InputError : std::runtime_error {
    InputError(const std::string& file, int line, const std::string& what)
        : std::runtime_error(format(file, line, what)), file(file), line(line) {}
    static std::string format(const std::string& file, int line, const std::string& what) {
        if (file.empty()) return what;
        return file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + what;
    }
    std::string file;
    int line;
};

}  // namespace caustic
