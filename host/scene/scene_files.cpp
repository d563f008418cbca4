#include "scene_files.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace caustic {

namespace {

thread_local SceneFileScope* g_scope = nullptr;

bool read_disk(const std::string& path, std::string& bytes) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return false;  // a folder opens as a stream on Linux
    std::ifstream in(path, std::ios::binary);
    if (!in) return false;
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    return !in.bad();
}

}  // namespace

SceneFileScope::SceneFileScope(Keep keep) : outer_(g_scope), keep_(keep) { g_scope = this; }

SceneFileScope::SceneFileScope(std::map<std::string, std::string> sent)
    : outer_(g_scope), sent_(true), keep_(Keep::Bytes), bytes_(std::move(sent)) {
    g_scope = this;
}

SceneFileScope::~SceneFileScope() { g_scope = outer_; }

void SceneFileScope::record(const std::string& path, const std::string& bytes) {
    if (std::find(paths_.begin(), paths_.end(), path) != paths_.end()) return;
    paths_.push_back(path);
    if (keep_ == Keep::Bytes && !sent_) bytes_[path] = bytes;
}

bool SceneFileScope::read(const std::string& path, std::string& bytes) {
    bool ok;
    if (sent_) {
        auto it = bytes_.find(path);
        ok = it != bytes_.end();
        if (ok) bytes = it->second;
    } else {
        ok = outer_ ? outer_->read(path, bytes) : read_disk(path, bytes);
    }
    if (ok) record(path, bytes);
    return ok;
}

bool SceneFileScope::exists(const std::string& path) const {
    if (sent_) return bytes_.count(path) > 0;
    if (outer_) return outer_->exists(path);
    std::error_code ec;
    return std::filesystem::is_regular_file(path, ec);
}

bool read_scene_file(const std::string& path, std::string& bytes) {
    return g_scope ? g_scope->read(path, bytes) : read_disk(path, bytes);
}

bool scene_file_exists(const std::string& path) {
    if (g_scope) return g_scope->exists(path);
    std::error_code ec;
    return std::filesystem::is_regular_file(path, ec);
}

}  // namespace caustic
