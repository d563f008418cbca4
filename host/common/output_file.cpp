#include "common/output_file.h"

#include <unistd.h>

#include <csignal>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <stdexcept>

#include "common/input_error.h"

namespace caustic {
namespace fs = std::filesystem;

namespace {
// The temporary files claimed now, for a signal handler to remove: fixed slots and unlink(), which
// a handler may call (a file past the slots or the length is left to the destructors).
constexpr int kTempSlots = 64;
constexpr size_t kTempPathMax = 4096;
char g_temp_paths[kTempSlots][kTempPathMax];
volatile std::sig_atomic_t g_temp_used[kTempSlots];
std::mutex g_temp_mutex;  // claims from two threads (the preview's saves)

int register_temp(const std::string& path) {
    if (path.size() >= kTempPathMax) return -1;
    std::lock_guard<std::mutex> lock(g_temp_mutex);
    for (int i = 0; i < kTempSlots; ++i)
        if (!g_temp_used[i]) {
            std::memcpy(g_temp_paths[i], path.c_str(), path.size() + 1);
            g_temp_used[i] = 1;
            return i;
        }
    return -1;
}

void unregister_temp(int slot) {
    if (slot < 0) return;
    std::lock_guard<std::mutex> lock(g_temp_mutex);
    g_temp_used[slot] = 0;
}

extern "C" void remove_claimed_and_die(int sig) {
    for (int i = 0; i < kTempSlots; ++i)
        if (g_temp_used[i]) unlink(g_temp_paths[i]);
    std::signal(sig, SIG_DFL);
    std::raise(sig);
}
}  // namespace

void remove_claimed_files_on_signals() {
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) std::signal(sig, remove_claimed_and_die);
}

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
        slot_ = o.slot_;
        o.path_.clear();
        o.temp_.clear();
        o.slot_ = -1;
    }
    return *this;
}

OutputFile::~OutputFile() { remove_temp(); }

void OutputFile::remove_temp() {
    if (temp_.empty()) return;
    std::error_code ec;
    fs::remove(temp_, ec);
    unregister_temp(slot_);
    slot_ = -1;
    temp_.clear();
}

void OutputFile::create_temp() {
    FILE* f = std::fopen(temp_.c_str(), "wb");
    if (!f) throw std::runtime_error(std::string("cannot be written: ") + std::strerror(errno));
    std::fclose(f);
    slot_ = register_temp(temp_);
}

void OutputFile::commit(bool again) {
    std::error_code ec;
    fs::rename(temp_, path_, ec);
    if (ec) throw std::runtime_error("cannot write " + path_ + ": " + ec.message());
    unregister_temp(slot_);
    slot_ = -1;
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
