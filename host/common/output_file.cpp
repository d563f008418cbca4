#include "common/output_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "common/input_error.h"

namespace caustic {
namespace fs = std::filesystem;

OutputFile::OutputFile(const std::string& path) : path_(path) {
    fs::path p(path);
    fs::path dir = p.parent_path();
    std::error_code ec;
    if (!dir.empty() && !fs::is_directory(dir, ec)) {
        path_.clear();
        throw InputError(path, 0, "the output folder does not exist");
    }
    std::string ext = p.extension().string();
    temp_ = (dir / ("." + p.filename().string() + ".tmp" + std::to_string(getpid()) + ext)).string();
    try {
        create_temp();
    } catch (const std::runtime_error& e) {
        path_.clear();
        temp_.clear();
        throw InputError(path, 0, e.what());
    }
}

OutputFile& OutputFile::operator=(OutputFile&& o) noexcept {
    if (this != &o) {
        remove_temp();
        path_ = std::move(o.path_);
        temp_ = std::move(o.temp_);
        o.path_.clear();
        o.temp_.clear();
    }
    return *this;
}

OutputFile::~OutputFile() { remove_temp(); }

void OutputFile::remove_temp() {
    if (temp_.empty()) return;
    std::error_code ec;
    fs::remove(temp_, ec);
    temp_.clear();
}

void OutputFile::create_temp() {
    FILE* f = std::fopen(temp_.c_str(), "wb");
    if (!f) throw std::runtime_error(std::string("cannot be written: ") + std::strerror(errno));
    std::fclose(f);
}

void OutputFile::commit(bool again) {
    std::error_code ec;
    fs::rename(temp_, path_, ec);
    if (ec) throw std::runtime_error("cannot write " + path_ + ": " + ec.message());
    if (!again) {
        temp_.clear();
        return;
    }
    try {
        create_temp();
    } catch (const std::runtime_error& e) {
        temp_.clear();
        throw std::runtime_error("cannot write " + path_ + " again: " + e.what());
    }
}

void OutputFile::write_text(const std::string& text) {
    {
        std::ofstream out(temp_, std::ios::binary | std::ios::trunc);
        out << text;
        out.flush();
        if (!out) throw std::runtime_error("cannot write " + path_ + ": " + std::strerror(errno));
    }
    commit();
}

OutputStream::OutputStream(const std::string& path) {
    if (path.empty()) return;
    file_ = OutputFile(path);
    stream_.open(file_.temp_path(), std::ios::binary | std::ios::trunc);
    if (!stream_) throw InputError(path, 0, std::string("cannot be written: ") + std::strerror(errno));
}

void OutputStream::close() {
    if (!file_.claimed()) return;
    stream_.close();
    if (!stream_) throw std::runtime_error("cannot write " + file_.path());
    file_.commit();
}

}  // namespace caustic
