// One render over the ranks of an MPI job (host/mpi/): `mpirun -n 2 caustic render --mpi` on PoCL
// gives the image of one process's render of the same units bit for bit, loads the scene on every
// rank from the bytes rank 0 read, ends within 30 s with the last outputs intact when a rank dies
// or mpirun is stopped, and resumes a checkpoint to the uninterrupted image. Each case skips (SKIP:)
// where caustic was built without MPI or mpirun is missing; CI builds with MPI.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "render/image_io.h"
#include "test_support.h"

using namespace caustic;
namespace fs = std::filesystem;

namespace {

std::string scene_path(const std::string& name) { return test_source_dir() + "/scenes/" + name; }
std::string cache() { return test_temp_dir() + "/mpi-cache"; }
std::string cpu() { return "opencl:" + std::to_string(test_device().info().index); }

// "" where MPI renders can run here, else why not
std::string no_mpi() {
    if (!fs::exists(fs::path(caustic_binary()).parent_path() / "caustic-mpi")) return "caustic was built without MPI (no caustic-mpi)";
    if (run_shell("command -v mpirun", nullptr) != 0) return "no mpirun";
    return "";
}

// mpirun as CI runs it (as root, two ranks on two cores), every rank on PoCL's CPU device
std::string mpirun(int ranks) {
    return "mpirun -n " + std::to_string(ranks) + " --oversubscribe --allow-run-as-root ";
}

bool finite(const Image& img) {
    for (float v : img.rgb)
        if (!std::isfinite(v)) return false;
    return !img.rgb.empty();
}

}  // namespace

TEST_CASE("mpirun -n 2: the image of one process's same units, bit for bit; the scene's files sent by rank 0", "[mpi-image][may-skip]") {
    if (std::string why = no_mpi(); !why.empty()) {
        WARN("SKIP: " << why);
        return;
    }
    std::string dir = test_temp_dir() + "/mpi-image";
    fs::create_directories(dir);
    std::string out;
    // caustic itself does not link MPI: it starts where MPI is not installed
    REQUIRE(run_shell("ldd " + caustic_binary(), &out) == 0);
    CHECK(out.find("libmpi") == std::string::npos);

    const std::string common = " --width 24 --height 24 --spp 4 --unit-samples 1 --quiet --kernel-cache " + cache() + " ";
    for (const char* algo : {"path", "ptracer", "pm", "pppm", "sppm"}) {
        INFO(algo);
        std::string args = "render " + scene_path("cornell-spheres.xml") + common + "--algo " + algo;
        int rc = run_shell(mpirun(2) + caustic_binary() + " " + args + " --mpi --devices " + cpu() + " -o " + dir + "/mpi-" + algo + ".exr", &out);
        INFO(out);
        REQUIRE(rc == 0);
        rc = run_caustic(args + " --devices " + cpu() + "," + cpu() + " -o " + dir + "/one-" + algo + ".exr", &out);
        REQUIRE(rc == 0);
        CHECK(read_image(dir + "/mpi-" + algo + ".exr").rgb == read_image(dir + "/one-" + algo + ".exr").rgb);
    }

    // ppm's and sppm's chains stopped by --time: in the image (a chain a rank)
    for (const char* algo : {"ppm", "sppm"}) {
        INFO(algo);
        int rc = run_shell(mpirun(2) + caustic_binary() + " render " + scene_path("cornell-spheres.xml") + " --mpi --algo " + algo +
                               " --width 24 --height 24 --photons 1000 --passes 1000000 --time 0.5 --quiet --kernel-cache " + cache() +
                               " --devices " + cpu() + " -o " + dir + "/timed-" + algo + ".exr",
                           &out);
        INFO(out);
        REQUIRE(rc == 0);
        CHECK(out.find("2 of 2 chains") != std::string::npos);
        double sum = 0;
        for (float v : read_image(dir + "/timed-" + algo + ".exr").rgb) sum += v;
        CHECK(sum > 0);
    }

    // rank 1 starts in an empty folder: the scene (a PLY, an OBJ, PNG and EXR textures) reaches it
    // as the bytes rank 0 read, and it writes nothing
    std::string here = dir + "/here", empty = dir + "/empty";
    fs::create_directories(here);
    fs::create_directories(empty);
    fs::copy_file(scene_path("textures.xml"), here + "/textures.xml");
    fs::copy(scene_path("meshes"), here + "/meshes", fs::copy_options::recursive);
    fs::copy(scene_path("textures"), here + "/textures", fs::copy_options::recursive);
    std::string args = "render textures.xml --mpi" + common + "--algo path --devices " + cpu() + " -o sent.exr";
    std::string cmd = "mpirun --oversubscribe --allow-run-as-root -n 1 -wdir " + here + " " + caustic_binary() + " " + args + " : -n 1 -wdir " +
                      empty + " " + caustic_binary() + " " + args;
    int rc = run_shell(cmd, &out);
    INFO(out);
    REQUIRE(rc == 0);
    CHECK(fs::is_empty(empty));
    rc = run_caustic("render " + here + "/textures.xml" + common + "--algo path --devices " + cpu() + "," + cpu() + " -o " + dir + "/local.exr", &out);
    REQUIRE(rc == 0);
    CHECK(read_image(here + "/sent.exr").rgb == read_image(dir + "/local.exr").rgb);

    // bad input: exit 2 from the rank that met it, nothing written
    rc = run_shell(mpirun(2) + caustic_binary() + " render " + dir + "/missing.xml --mpi --quiet -o " + dir + "/x.exr", &out);
    CHECK(rc == 2);
    CHECK(out.find("missing.xml: no such file") != std::string::npos);
    CHECK_FALSE(fs::exists(dir + "/x.exr"));
}

TEST_CASE("mpirun: a rank killed, or mpirun stopped, ends the job within 30 s with the last outputs intact", "[mpi-failure][may-skip]") {
    if (std::string why = no_mpi(); !why.empty()) {
        WARN("SKIP: " << why);
        return;
    }
    std::string dir = test_temp_dir() + "/mpi-failure";
    fs::create_directories(dir);
    const std::string args = " render " + scene_path("cornell-spheres.xml") + " --mpi --algo path --width 32 --height 32 --spp 1000000 --time 60 " +
                             "--unit-samples 1 --write-every 16 --quiet --kernel-cache " + cache() + " --devices " + cpu() + " ";
    std::string out;
    // rank 1 dies (SIGKILL) at its 10th tick, a second into the render: mpirun ends the job
    auto t0 = std::chrono::steady_clock::now();
    int rc = run_shell("CAUSTIC_TEST_KILL_RANK=1:10 " + mpirun(2) + caustic_binary() + args + "-o " + dir + "/killed.exr", &out);
    double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    INFO(out);
    CHECK(seconds < 30);
    CHECK(rc != 0);
    REQUIRE(fs::exists(dir + "/killed.exr"));
    CHECK(finite(read_image(dir + "/killed.exr")));

    // mpirun stopped (Ctrl-C and a dying rank reach the ranks as SIGTERM): rank 0 writes what the
    // ranks have finished
    t0 = std::chrono::steady_clock::now();
    rc = run_shell("( " + mpirun(2) + caustic_binary() + args + "-o " + dir + "/stopped.exr --stats-json " + dir + "/stopped.json & " +
                       "p=$!; for i in $(seq 200); do [ -e " + dir + "/stopped.exr ] && break; sleep 0.1; done; kill -TERM $p; wait $p )",
                   &out);
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    CHECK(seconds < 30);
    REQUIRE(fs::exists(dir + "/stopped.exr"));
    CHECK(finite(read_image(dir + "/stopped.exr")));
    CHECK(read_text(dir + "/stopped.json").find("\"interrupted\": true") != std::string::npos);
}

TEST_CASE("mpirun: --checkpoint then --resume ends with the uninterrupted image; a corrupt or another render's checkpoint is exit 2",
          "[mpi-checkpoint][may-skip]") {
    if (std::string why = no_mpi(); !why.empty()) {
        WARN("SKIP: " << why);
        return;
    }
    std::string dir = test_temp_dir() + "/mpi-checkpoint";
    fs::create_directories(dir);
    const std::string base = mpirun(2) + caustic_binary() + " render " + scene_path("cornell-spheres.xml") +
                             " --mpi --algo path --width 32 --height 32 --spp 4096 --unit-samples 1 --quiet --kernel-cache " + cache() +
                             " --devices " + cpu() + " ";
    std::string out;
    // the first job dies a second in, with checkpoints every tenth of a second
    run_shell("CAUSTIC_TEST_KILL_RANK=1:10 " + base + "--checkpoint " + dir + "/c.bin --checkpoint-every 0.1 -o " + dir + "/a.exr", &out);
    INFO(out);
    REQUIRE(fs::exists(dir + "/c.bin"));
    std::string before = read_text(dir + "/c.bin");
    int rc = run_shell(base + "--resume " + dir + "/c.bin -o " + dir + "/resumed.exr --stats-json " + dir + "/resumed.json", &out);
    REQUIRE(rc == 0);
    // the killed job had finished some units, not all
    size_t at = out.find("resumed ");
    REQUIRE(at != std::string::npos);
    uint64_t resumed = std::stoull(out.substr(out.find_first_not_of(' ', at + 8)));
    CHECK(resumed > 0);
    CHECK(resumed < 4096);
    rc = run_shell(base + "-o " + dir + "/whole.exr", &out);
    REQUIRE(rc == 0);
    CHECK(read_image(dir + "/resumed.exr").rgb == read_image(dir + "/whole.exr").rgb);

    // refused with the checkpoint named as the one to write as well: it is left as it was
    rc = run_shell(base + "--seed 5 --resume " + dir + "/c.bin --checkpoint " + dir + "/c.bin -o " + dir + "/x.exr", &out);
    CHECK(rc == 2);
    CHECK(out.find("the seed: '0' in the checkpoint, '5' here") != std::string::npos);
    std::string corrupt = before;
    corrupt[corrupt.size() / 2] ^= 0x5a;
    { std::ofstream(dir + "/bad.bin", std::ios::binary) << corrupt; }
    rc = run_shell(base + "--resume " + dir + "/bad.bin --checkpoint " + dir + "/c.bin -o " + dir + "/x.exr", &out);
    CHECK(rc == 2);
    CHECK(out.find("corrupt") != std::string::npos);
    CHECK_FALSE(fs::exists(dir + "/x.exr"));
    CHECK(read_text(dir + "/c.bin") == before);

    // sppm: a chain a rank, their states in the checkpoint
    const std::string sppm = mpirun(2) + caustic_binary() + " render " + scene_path("cornell-spheres.xml") +
                             " --mpi --algo sppm --width 24 --height 24 --photons 1000 --passes 6000 --quiet --kernel-cache " + cache() +
                             " --devices " + cpu() + " ";
    run_shell("CAUSTIC_TEST_KILL_RANK=1:4 " + sppm + "--time 100 --checkpoint " + dir + "/s.bin --checkpoint-every 0.1 -o " + dir + "/s-a.exr", &out);
    REQUIRE(fs::exists(dir + "/s.bin"));
    rc = run_shell(sppm + "--time 100 --resume " + dir + "/s.bin -o " + dir + "/s-resumed.exr", &out);
    REQUIRE(rc == 0);
    CHECK(out.find("2 chains under way") != std::string::npos);
    rc = run_shell(sppm + "-o " + dir + "/s-whole.exr", &out);
    REQUIRE(rc == 0);
    CHECK(read_image(dir + "/s-resumed.exr").rgb == read_image(dir + "/s-whole.exr").rgb);
}

TEST_CASE("caustic render --mpi where caustic-mpi is not beside caustic: exit 2, saying why", "[cli]") {
    std::string dir = test_temp_dir() + "/no-mpi";
    fs::create_directories(dir);
    fs::copy_file(caustic_binary(), dir + "/caustic");
    std::string out;
    int rc = run_shell(dir + "/caustic render " + scene_path("cornell-spheres.xml") + " --mpi -o " + dir + "/x.exr", &out);
    INFO(out);
    CHECK(rc == 2);
    CHECK(out.find("built without MPI") != std::string::npos);
    CHECK_FALSE(fs::exists(dir + "/x.exr"));
}
