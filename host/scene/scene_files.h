// scene_files.h - every file a scene reads, through one door. A load reads from disk and lists
// what it read, once each, in order (Scene::files: a checkpoint's key hashes them). The ranks of
// an MPI render other than rank 0 read the bytes rank 0 read and sent instead, so other hosts
// need not have the files; rank 0 keeps the bytes it read to send them.
//
// The scopes nest on a thread: the innermost records, and reads from its sent bytes, or from the
// scope around it, or from disk.
#pragma once
#include <map>
#include <string>
#include <vector>

namespace caustic {

// The file's bytes; false where it cannot be opened (or was not among the bytes sent).
bool read_scene_file(const std::string& path, std::string& bytes);
// A regular file that can be read (or one of the bytes sent).
bool scene_file_exists(const std::string& path);

class SceneFileScope {
public:
    enum class Keep { Paths, Bytes };
    explicit SceneFileScope(Keep keep = Keep::Paths);                 // from disk (or the scope around)
    explicit SceneFileScope(std::map<std::string, std::string> sent);  // from these bytes only
    ~SceneFileScope();
    SceneFileScope(const SceneFileScope&) = delete;
    SceneFileScope& operator=(const SceneFileScope&) = delete;
    const std::vector<std::string>& paths() const { return paths_; }  // read, once each, in order
    std::map<std::string, std::string> take_bytes() { return std::move(bytes_); }  // Keep::Bytes: what was read, by path
    bool read(const std::string& path, std::string& bytes);
    bool exists(const std::string& path) const;
private:
    void record(const std::string& path, const std::string& bytes);
    SceneFileScope* outer_ = nullptr;
    bool sent_ = false;
    Keep keep_ = Keep::Paths;
    std::map<std::string, std::string> bytes_;  // sent, or kept
    std::vector<std::string> paths_;
};

}  // namespace caustic
