// Every file a scene reads goes through scene/scene_files.h: a load lists them (a checkpoint's key
// hashes them), and a load from the bytes another load read (an MPI render's ranks but 0) needs
// none of them on disk.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>

#include "common/input_error.h"
#include "scene/scene.h"
#include "scene/scene_files.h"
#include "test_support.h"

using namespace caustic;
namespace fs = std::filesystem;

TEST_CASE("a scene loads from the bytes another load read, with none of its files on disk", "[scene]") {
    std::string dir = test_temp_dir() + "/scene-files";
    fs::create_directories(dir);
    const std::string scenes = test_source_dir() + "/scenes";
    fs::copy_file(scenes + "/textures.xml", dir + "/textures.xml");
    fs::copy(scenes + "/meshes", dir + "/meshes", fs::copy_options::recursive);
    fs::copy(scenes + "/textures", dir + "/textures", fs::copy_options::recursive);
    const std::string path = dir + "/textures.xml";

    std::map<std::string, std::string> bytes;
    Scene read;
    {
        SceneFileScope scope(SceneFileScope::Keep::Bytes);
        read = load_scene(path);
        bytes = scope.take_bytes();
    }
    // the scene, its PLY and OBJ meshes, the PNG and EXR textures, each listed once
    auto listed = [&](const std::string& end) {
        return std::count_if(read.files.begin(), read.files.end(), [&](const std::string& f) { return f.size() >= end.size() && f.compare(f.size() - end.size(), end.size(), end) == 0; });
    };
    CHECK(read.files.front() == path);
    for (const char* end : {"textures.xml", "bunny.ply", "sign.obj", "letter-f.png", "letter-f.exr"}) {
        INFO(end);
        CHECK(listed(end) == 1);
    }
    CHECK(bytes.size() == read.files.size());

    fs::remove_all(dir);
    Scene sent;
    {
        SceneFileScope scope(bytes);
        sent = load_scene(path);
    }
    CHECK(sent.files == read.files);
    CHECK(sent.triangle_count() == read.triangle_count());
    REQUIRE(sent.textures.size() == read.textures.size());
    for (size_t i = 0; i < sent.textures.size(); ++i) {
        CHECK(sent.textures[i].rgba8 == read.textures[i].rgba8);
        CHECK(sent.textures[i].rgba32f == read.textures[i].rgba32f);
    }
    // a file not among the bytes is missing, with the message a missing file on disk gets
    const std::string missing = read.files.back();
    bytes.erase(bytes.find(missing));
    SceneFileScope scope(bytes);
    try {
        load_scene(path);
        FAIL("loaded without " << missing);
    } catch (const InputError& e) {
        CHECK(std::string(e.what()).find("not found: " + missing) != std::string::npos);
    }
}
