// The `caustic` command line: outputs, metadata, exit codes (0 success, 1 device, 2 bad input),
// messages that name the file and line, --time, Ctrl-C.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "render/image_io.h"
#include "test_support.h"

using namespace caustic;
namespace fs = std::filesystem;

namespace {
std::string scene(const std::string& name) { return test_source_dir() + "/scenes/" + name; }
std::string quick() { return " --width 24 --height 24 --spp 2 --quiet --kernel-cache " + test_temp_dir() + "/cli-cache "; }
}  // namespace

TEST_CASE("caustic --help, --version, devices, info", "[cli]") {
    std::string out;
    CHECK(run_caustic("--help", &out) == 0);
    CHECK(out.find("render") != std::string::npos);
    CHECK(run_caustic("render --help", &out) == 0);
    CHECK(out.find("--spp") != std::string::npos);
    CHECK(run_caustic("--version", &out) == 0);
    CHECK(out.find("commit") != std::string::npos);
    CHECK(run_caustic("devices", &out) == 0);
    CHECK(out.find("opencl") != std::string::npos);
    CHECK(out.find("CPU") != std::string::npos);
    CHECK(run_caustic("info " + scene("cornell-spheres.xml"), &out) == 0);
    CHECK(out.find("DIELECTRIC CONDUCTOR AREA_LIGHT ANALYTIC") != std::string::npos);
    CHECK(run_caustic("info " + scene("cornell-box.xml"), &out) == 0);
    CHECK(out.find("caustic photon map and caustic photon pass (no specular surface)") != std::string::npos);
}

TEST_CASE("caustic render writes every output, with metadata and a summary", "[cli]") {
    std::string dir = test_temp_dir() + "/out";
    fs::create_directories(dir);
    std::string out;
    int rc = run_caustic("render " + scene("cornell-spheres.xml") + quick() + "-o " + dir + "/a.png -o " + dir + "/a.exr -o " + dir +
                             "/a.pfm --stats-json " + dir + "/a.json --seed 3",
                         &out);
    INFO(out);
    REQUIRE(rc == 0);
    CHECK(out.find("rays/s") != std::string::npos);
    CHECK(out.find("kernel build") != std::string::npos);
    for (const char* f : {"a.png", "a.exr", "a.pfm", "a.json"}) CHECK(fs::exists(dir + "/" + f));
    Image exr = read_image(dir + "/a.exr"), pfm = read_image(dir + "/a.pfm");
    REQUIRE(exr.width == 24);
    CHECK(exr.rgb == pfm.rgb);
    auto meta = read_exr_metadata(dir + "/a.exr");
    CHECK(meta["caustic.algorithm"] == "whitted");
    CHECK(meta["caustic.spp"] == "2");
    CHECK(meta["caustic.seed"] == "3");
    CHECK(meta["caustic.command_line"].find("--seed 3") != std::string::npos);
    CHECK(!meta["caustic.version"].empty());
    std::ifstream js(dir + "/a.json");
    std::stringstream ss;
    ss << js.rdbuf();
    CHECK(ss.str().find("\"spp\": 2") != std::string::npos);
    // no temporary files are left behind
    for (auto& e : fs::directory_iterator(dir)) CHECK(e.path().string().find(".tmp") == std::string::npos);
}

TEST_CASE("bad input exits 2 with a message naming the file and line", "[cli]") {
    std::string out;
    CHECK(run_caustic("render " + test_temp_dir() + "/nothing.xml" + quick(), &out) == 2);
    CHECK(out.find("nothing.xml") != std::string::npos);
    std::string bad = write_temp_file("cli-bad.xml", "<scene version=\"3.0.0\">\n<shape type=\"sphere\">\n<float name=\"radius\" value=\"nan\"/>\n</shape>\n</scene>\n");
    CHECK(run_caustic("render " + bad + quick(), &out) == 2);
    CHECK(out.find("cli-bad.xml:3:") != std::string::npos);
    CHECK(out.find("not finite") != std::string::npos);
    CHECK(run_caustic("render " + scene("cornell-box.xml") + quick() + "-o x.tiff", &out) == 2);
    CHECK(run_caustic("render " + scene("cornell-box.xml") + quick() + "-o /nonexistent/dir/x.png", &out) == 2);
    CHECK(run_caustic("render " + scene("cornell-box.xml") + quick() + "--algo magic", &out) == 2);
    CHECK(out.find("unknown algorithm") != std::string::npos);
    CHECK(run_caustic("render " + scene("cornell-box.xml") + " --quiet --width 0", &out) == 2);
    CHECK(run_caustic("render " + scene("cornell-box.xml") + " --quiet --width 20000 --height 20000", &out) == 2);
    CHECK(out.find("too large") != std::string::npos);
    CHECK(run_caustic("render " + scene("cornell-box.xml") + quick() + "--camera 1,2,3", &out) == 2);
    CHECK(run_caustic("render " + scene("cornell-box.xml") + quick() + "-D spp", &out) == 2);
    CHECK(run_caustic("render " + scene("cornell-box.xml") + " --spp abc", &out) == 2);
    CHECK(run_caustic("render", &out) == 2);
    CHECK(run_caustic("frobnicate", &out) == 2);
}

TEST_CASE("a backend that is not there is a runtime failure (exit 1), not a crash", "[cli]") {
    std::string out;
    int rc = run_caustic("render " + scene("cornell-box.xml") + quick() + "--backend opencl --device 99 -o " + test_temp_dir() + "/x.png", &out);
    CHECK(rc == 1);
    CHECK(out.find("no OpenCL device with index 99") != std::string::npos);
}

TEST_CASE("-D overrides defaults; --camera and --algo aliases work", "[cli]") {
    std::string dir = test_temp_dir() + "/defs";
    fs::create_directories(dir);
    std::string out;
    int rc = run_caustic("render " + scene("cornell-box.xml") + " --quiet --kernel-cache off -D resx=20 -D resy=10 -D spp=1 --algo Whitted "
                         "--camera \"0,0,3.9;0,0,0;0,1,0;40\" -o " + dir + "/d.exr", &out);
    INFO(out);
    REQUIRE(rc == 0);
    Image im = read_image(dir + "/d.exr");
    CHECK(im.width == 20);
    CHECK(im.height == 10);
}

TEST_CASE("CAUSTIC_KERNEL_DEFINES builds kernel variants that render the same image", "[cli]") {
    std::string dir = test_temp_dir() + "/variants";
    fs::create_directories(dir);
    std::string args = " render " + scene("cornell-spheres.xml") + quick() + "--algo pm --photons 5000 --seed 3 -o ";
    std::string out;
    REQUIRE(run_caustic(args + dir + "/default.exr", &out) == 0);
    // the density estimate's pixels in row order instead of 8x4 tiles
    REQUIRE(run_shell("CAUSTIC_KERNEL_DEFINES='PIXEL_TILE_W=1u PIXEL_TILE_H=1u' " + caustic_binary() + args + dir + "/variant.exr", &out) == 0);
    REQUIRE(run_caustic("compare " + dir + "/default.exr " + dir + "/variant.exr", &out) == 0);
    CHECK(out.find("rmse 0\n") != std::string::npos);
}

TEST_CASE("a candidate heap in shared memory gives the private heap's image", "[cli]") {
    // KNN_SHARED_HEAP (cl/photon/knn.h): 2 the candidates' distances and indices in the
    // work-group's shared memory (pm at k 20 sums from the indices), all of them or the first 5
    // (the rest private), 1 the distances alone (pm_accurate at k 50 searches again to sum, the
    // rescan; its gather rays search from final_gather_search). The kNN probe test checks the
    // distances against brute force.
    std::string dir = test_temp_dir() + "/shared-heap";
    fs::create_directories(dir);
    struct Case { const char* name; const char* args; const char* defines; };
    for (Case c : {Case{"pm k 20", "--algo pm --photons 5000 -D k=20", "KNN_SHARED_HEAP=2"},
                   Case{"pm k 20, the heap's top two levels shared", "--algo pm --photons 5000 -D k=20", "'KNN_SHARED_HEAP=2 KNN_SHARED_TOP=5'"},
                   Case{"pm_accurate, an estimate a gather ray", "--algo pm_accurate --photons 3000 -D final_gather_rays=4 -D gather_lookup=estimate",
                        "KNN_SHARED_HEAP=1"}}) {
        INFO(c.name << ", " << c.defines);
        std::string args = std::string(" render ") + scene("cornell-spheres.xml") + quick() + c.args + " --seed 3 -o ";
        std::string out;
        // the private heap named, as a GPU would take the shared one by default
        REQUIRE(run_shell("CAUSTIC_KERNEL_DEFINES=KNN_SHARED_HEAP=0 " + caustic_binary() + args + dir + "/private.exr", &out) == 0);
        REQUIRE(run_shell(std::string("CAUSTIC_KERNEL_DEFINES=") + c.defines + " " + caustic_binary() + args + dir + "/shared.exr",
                          &out) == 0);
        REQUIRE(run_caustic("compare " + dir + "/private.exr " + dir + "/shared.exr", &out) == 0);
        CHECK(out.find("rmse 0\n") != std::string::npos);
    }
}

TEST_CASE("pm_accurate's importance-sampled gathers give the same image every run", "[cli]") {
    // the histogram's weights come in the heap's order, which follows the photons' order within
    // a grid cell (atomics decide it); they are summed as whole numbers, exactly
    std::string dir = test_temp_dir() + "/importance-repeat";
    fs::create_directories(dir);
    std::string args = " render " + scene("cornell-spheres.xml") + quick() +
                       "--algo pm_accurate --photons 20000 -D final_gather_rays=4 -D gather_sampling=importance_weighted --seed 2 -o ";
    std::string out;
    for (const char* run : {"a", "b"}) REQUIRE(run_caustic(args + dir + "/" + run + ".exr", &out) == 0);
    REQUIRE(run_caustic("compare " + dir + "/a.exr " + dir + "/b.exr", &out) == 0);
    CHECK(out.find("rmse 0\n") != std::string::npos);
}

TEST_CASE("sppm's deposits give the same image in batches of 1, 3 and 4 records", "[cli]") {
    // a photon's deposit loads PPM_DEPOSIT_BATCH = 4 grid records before it looks at any
    // (cl/progressive/ppm_deposit.h); 1 is a record at a time, 3 leaves a partial batch at most
    // rows' ends
    std::string dir = test_temp_dir() + "/deposit-batches";
    fs::create_directories(dir);
    for (const char* structure : {"grid", "kdtree", "brute_photons"}) {
        INFO(structure);
        std::string args = std::string(" render ") + scene("cornell-box.xml") + quick() + "--algo sppm --photons 4000 --seed 5 -D structure=" +
                           structure + " -o ";
        std::string out;
        REQUIRE(run_caustic(args + dir + "/four.exr", &out) == 0);
        for (const char* batch : {"1", "3"}) {
            INFO("PPM_DEPOSIT_BATCH=" << batch);
            REQUIRE(run_shell(std::string("CAUSTIC_KERNEL_DEFINES=PPM_DEPOSIT_BATCH=") + batch + " " + caustic_binary() + args + dir +
                                  "/batch.exr",
                              &out) == 0);
            REQUIRE(run_caustic("compare " + dir + "/four.exr " + dir + "/batch.exr", &out) == 0);
            CHECK(out.find("rmse 0\n") != std::string::npos);
        }
    }
}

TEST_CASE("--stage-times reports each stage's seconds and steps", "[cli]") {
    std::string dir = test_temp_dir() + "/stage-times";
    fs::create_directories(dir);
    std::string out;
    REQUIRE(run_caustic("render " + scene("cornell-box.xml") + quick() + "--algo sppm --photons 2000 --passes 3 --stage-times --stats-json " +
                            dir + "/s.json -o " + dir + "/s.png",
                        &out) == 0);
    INFO(out);
    CHECK(out.find("stages (--stage-times)") != std::string::npos);
    std::ifstream js(dir + "/s.json");
    std::stringstream ss;
    ss << js.rdbuf();
    std::string j = ss.str();
    INFO(j);
    // sppm's pass: the eye pass, the photons, the update; each ran once a pass at least
    for (const char* stage : {"eye_hit_points", "ppm_photons", "ppm_update"}) {
        size_t at = j.find(std::string("\"") + stage + "\": ", j.find("\"stage_steps\""));
        REQUIRE(at != std::string::npos);
        CHECK(std::stoi(j.substr(at + std::string(stage).size() + 4)) >= 3);
        CHECK(j.find(std::string("\"") + stage + "\": ", j.find("\"stage_seconds\"")) < j.find("\"stage_steps\""));
    }
    // without the flag the JSON has no stage fields
    REQUIRE(run_caustic("render " + scene("cornell-box.xml") + quick() + "--algo sppm --photons 2000 --passes 3 --stats-json " + dir +
                            "/plain.json -o " + dir + "/p.png",
                        &out) == 0);
    std::ifstream pj(dir + "/plain.json");
    std::stringstream ps;
    ps << pj.rdbuf();
    CHECK(ps.str().find("stage_seconds") == std::string::npos);
}

TEST_CASE("devices have names across backends: caustic devices lists them and --device takes them", "[cli]") {
    std::string out;
    REQUIRE(run_caustic("devices", &out) == 0);
    INFO(out);
    CHECK(out.find(" name ") != std::string::npos);
    CHECK(out.find(" pci") != std::string::npos);
    std::string dir = test_temp_dir() + "/device-names";
    fs::create_directories(dir);
    // the test device by its name (PoCL: an OpenCL device), with and without --backend
    std::string name = std::string(backend_name(test_device().info().backend)) + ":" + std::to_string(test_device().info().index);
    CHECK(out.find(name) != std::string::npos);
    std::string args = " render " + scene("cornell-box.xml") + quick() + "-o " + dir + "/a.png --device ";
    CHECK(run_caustic(args + name, &out) == 0);
    CHECK(run_caustic(args + name + " --backend " + backend_name(test_device().info().backend), &out) == 0);
    // bad input: exit 2, naming the option and what it takes
    for (const char* bad : {"gpu:0", "opencl:", "opencl:x", "cuda:0:1", "1x"}) {
        INFO(bad);
        CHECK(run_caustic(args + bad, &out) == 2);
        CHECK(out.find("--device: '") != std::string::npos);
    }
    CHECK(run_caustic(args + "opencl:0 --backend cuda", &out) == 2);
    CHECK(out.find("names the opencl backend, but --backend is cuda") != std::string::npos);
}

TEST_CASE("--time stops the render and Ctrl-C writes what has accumulated", "[cli]") {
    std::string dir = test_temp_dir() + "/time";
    fs::create_directories(dir);
    std::string out;
    auto t0 = std::chrono::steady_clock::now();
    int rc = run_caustic("render " + scene("cornell-spheres.xml") + " --width 32 --height 32 --time 1 --quiet --kernel-cache " + test_temp_dir() +
                             "/cli-cache -o " + dir + "/t.exr",
                         &out);
    double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    CHECK(rc == 0);
    CHECK(s < 60.0);
    auto meta = read_exr_metadata(dir + "/t.exr");
    CHECK(std::stoi(meta["caustic.spp"]) >= 1);
    CHECK(std::stod(meta["caustic.seconds"]) < 3.0);
    // SIGINT after 4 s (compilation included): exit 130, and the image is written
    rc = run_shell("timeout --preserve-status -s INT 4 " + std::string(CAUSTIC_BINARY) + " render " + scene("cornell-spheres.xml") +
                         " --width 32 --height 32 --spp 1000000 --quiet --kernel-cache " + test_temp_dir() + "/cli-cache -o " + dir + "/i.exr",
                     &out);
    INFO(out);
    CHECK(rc == 130);
    CHECK(fs::exists(dir + "/i.exr"));
}

TEST_CASE("the hostile corpus: exit 2 with a message naming the file, within 10 s and 2 GB", "[badinput]") {
    // tests/data/badinput/: one file per kind of hostile input; plus an OBJ of 10^6 identical lines
    std::string dir = test_source_dir() + "/tests/data/badinput";
    std::vector<std::string> files;
    for (auto& e : fs::directory_iterator(dir)) files.push_back(e.path().string());
    std::string million = test_temp_dir() + "/million-lines.obj";
    {
        std::ofstream out(million);
        for (int i = 0; i < 1000000; ++i) out << "f 1 2 3\n";
    }
    files.push_back(million);
    CHECK(files.size() >= 12);
    for (const auto& f : files) {
        std::string out;
        auto t0 = std::chrono::steady_clock::now();
        int rc = run_shell("ulimit -v 2097152; timeout 10 " + std::string(CAUSTIC_BINARY) + " info " + f, &out);
        double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        INFO(f << ": " << out);
        CHECK(rc == 2);
        CHECK(s < 10.0);
        // the file the problem is in: the scene, or the mesh it loads
        std::string name = fs::path(f).filename().string();
        std::string expect = name == "mesh-with-nan.xml" ? "nan-vertex.obj:2:" : name;
        CHECK(out.find(expect) != std::string::npos);
    }
}

TEST_CASE("compare, error logs and the convergence benchmark", "[cli]") {
    std::string dir = test_temp_dir() + "/errors";
    fs::create_directories(dir);
    std::string scene_file = scene("cornell-box.xml");
    std::string out;
    std::string cache = " --kernel-cache " + test_temp_dir() + "/cli-cache";
    REQUIRE(run_caustic("render " + scene_file + " --algo path --width 24 --height 24 --spp 16 --seed 7 --quiet -o " + dir + "/ref.exr -o " + dir + "/ref.pfm" + cache, &out) == 0);
    REQUIRE(run_caustic("render " + scene_file + " --algo path --width 24 --height 24 --spp 4 --quiet -o " + dir + "/x.exr --reference " + dir +
                            "/ref.exr --error-log " + dir + "/log.csv" + cache, &out) == 0);
    std::ifstream log(dir + "/log.csv");
    std::string header;
    std::getline(log, header);
    CHECK(header == "seconds,passes,photons,spp,radius,rmse,relmse,mape,smape");
    int rows = 0;
    std::string line;
    while (std::getline(log, line)) ++rows;
    CHECK(rows >= 2);
    // compare: the same image is error-free; a different one is not; mismatched sizes are exit 2
    REQUIRE(run_caustic("compare " + dir + "/ref.exr " + dir + "/ref.pfm", &out) == 0);
    CHECK(out.find("rmse 0\n") != std::string::npos);
    CHECK(out.find("psnr inf") != std::string::npos);
    REQUIRE(run_caustic("compare " + dir + "/x.exr " + dir + "/ref.exr --map " + dir + "/map.png", &out) == 0);
    CHECK(out.find("relmse") != std::string::npos);
    CHECK(fs::exists(dir + "/map.png"));
    REQUIRE(run_caustic("render " + scene_file + " --width 16 --height 16 --spp 1 --quiet -o " + dir + "/small.exr" + cache, &out) == 0);
    CHECK(run_caustic("compare " + dir + "/small.exr " + dir + "/ref.exr", &out) == 2);
    CHECK(out.find("differs") != std::string::npos);
    CHECK(run_caustic("compare " + dir + "/nothing.exr " + dir + "/ref.exr", &out) == 2);
    CHECK(run_caustic("render " + scene_file + " --width 16 --height 16 --spp 1 --quiet --reference " + dir + "/ref.exr --error-log " + dir + "/e.csv", &out) == 2);
    // the convergence benchmark: CSV, SVG and PNG
    REQUIRE(run_caustic("bench convergence " + scene_file + " --algos path,whitted --time 0.3 --reference " + dir + "/ref.exr --out " + dir + "/conv" + cache, &out) == 0);
    for (const char* ext : {".csv", ".svg", ".png"}) CHECK(fs::exists(dir + "/conv" + ext));
    CHECK(run_caustic("bench convergence " + scene_file + " --algos magic --time 1 --reference " + dir + "/ref.exr", &out) == 2);
}

namespace {
std::vector<std::string> csv_fields(const std::string& line) {
    std::vector<std::string> f;
    std::string cell;
    bool quoted = false;
    for (char c : line) {
        if (c == '"') quoted = !quoted;
        else if (c == ',' && !quoted) { f.push_back(cell); cell.clear(); }
        else cell += c;
    }
    f.push_back(cell);
    return f;
}
}  // namespace

TEST_CASE("bench photons: the photon maps alone, the same photons as a render's", "[cli]") {
    std::string dir = test_temp_dir() + "/bench-photons";
    fs::create_directories(dir);
    std::string cache = " --kernel-cache " + test_temp_dir() + "/cli-cache";
    std::string out;
    REQUIRE(run_caustic("bench photons " + scene("cornell-spheres.xml") + " --photons 10000 --max-photons 20000 --structures grid,kdtree --repeats 1 --csv " +
                            dir + "/p.csv" + cache,
                        &out) == 0);
    INFO(out);
    CHECK(out.find("bench photons:") != std::string::npos);
    // a row per structure and count (10,000 and 20,000 paths), each map's photons as pm's render stores them
    CHECK(run_caustic("render " + scene("cornell-spheres.xml") + quick() + "--algo pm --photons 20000 -o " + dir + "/a.png", &out) == 0);
    auto at = out.find("photon map: 20000 paths, ");
    REQUIRE(at != std::string::npos);
    std::string stored = out.substr(at + 25, out.find(' ', at + 25) - at - 25);
    std::ifstream csv(dir + "/p.csv");
    std::string line;
    std::getline(csv, line);
    CHECK(line.rfind("algorithm,structure,paths,map_ms,paths_per_s,trace_ms,build_ms,stored,", 0) == 0);
    std::vector<std::string> rows;
    while (std::getline(csv, line)) rows.push_back(line);
    REQUIRE(rows.size() == 4);
    CHECK(rows[0].rfind("pm,grid,10000,", 0) == 0);
    CHECK(rows[3].rfind("pm,kdtree,20000,", 0) == 0);
    for (int r : {1, 3}) {
        std::vector<std::string> f = csv_fields(rows[r]);
        REQUIRE(f.size() >= 10);
        CHECK(f[7] == stored);  // the same seed stores the same photons, whatever the structure
        CHECK(f[9] == "0");     // no overflow
        CHECK(std::stod(f[3]) > 0);
    }
    // what it cannot time is bad input
    CHECK(run_caustic("bench photons " + scene("cornell-spheres.xml") + " --structures octree" + cache, &out) == 2);
    CHECK(out.find("'octree' is not a structure of pm (grid, brute, kdtree, hashgrid)") != std::string::npos);
    CHECK(run_caustic("bench photons " + scene("cornell-spheres.xml") + " --algo sppm" + cache, &out) == 2);
}

TEST_CASE("bench tables: whole frames of pm by configuration, and ppm's seconds to each tenth", "[cli]") {
    std::string dir = test_temp_dir() + "/bench-tables";
    fs::create_directories(dir);
    std::string cache = " --kernel-cache " + test_temp_dir() + "/cli-cache";
    std::string out;
    // table 6: the four k-nearest-neighbour variants of the grid, one photon map each frame
    REQUIRE(run_caustic("bench tables " + scene("cornell-spheres.xml") + " --algo pm --tables 6 --width 16 --height 16 --photons 10000 --repeats 1 --csv " +
                            dir + "/t6.csv" + cache,
                        &out) == 0);
    INFO(out);
    CHECK(out.find("bench tables:") != std::string::npos);
    std::ifstream csv(dir + "/t6.csv");
    std::string line;
    std::getline(csv, line);
    CHECK(line == "table,configuration,photons,k,width,height,frame_ms,fps,trace_ms,build_ms,gather_ms,stored,eye_ms,stages");
    std::vector<std::vector<std::string>> rows;
    while (std::getline(csv, line)) rows.push_back(csv_fields(line));
    REQUIRE(rows.size() == 4);
    for (const auto& f : rows) {
        REQUIRE(f.size() == 14);
        CHECK(f[0] == "6");
        CHECK(f[2] == "10000");
        CHECK(f[11] == rows[0][11]);  // the heap and the expansion change the search, not the map
        double frame = std::stod(f[6]), trace = std::stod(f[8]), build = std::stod(f[9]), gather = std::stod(f[10]);
        CHECK(frame > 0);
        CHECK(std::stod(f[7]) == Approx(1000.0 / frame).epsilon(1e-3));
        CHECK(trace > 0);
        CHECK(build > 0);
        CHECK(gather > 0);
        // the staged split: the stages it names, each timed
        for (const char* stage : {"photon_trace=", "grid_build=", "eye_hit_points="}) CHECK(f[13].find(stage) != std::string::npos);
    }
    CHECK(rows[0][1] == "grid heap=on expand=neighbour");
    CHECK(rows[3][1] == "grid heap=off expand=block");
    // the progressive tables: table 10, three structures, the seconds at each tenth of 20,000
    // photons traced in passes of 5,000 (a tenth is reached by the pass that passes it)
    REQUIRE(run_caustic("bench tables " + scene("cornell-spheres.xml") + " --algo sppm --tables 10 --width 16 --height 16 --photons 5000 --max-photons 20000 --csv " +
                            dir + "/t10.csv" + cache,
                        &out) == 0);
    std::ifstream csv10(dir + "/t10.csv");
    std::getline(csv10, line);
    CHECK(line == "table,configuration,photons_per_pass,width,height,photons,seconds");
    rows.clear();
    while (std::getline(csv10, line)) rows.push_back(csv_fields(line));
    REQUIRE(rows.size() == 30);
    for (size_t i = 0; i < rows.size(); ++i) {
        CHECK(rows[i][0] == "10");
        CHECK(std::stoll(rows[i][5]) == 2000 * (long long)(i % 10 + 1));
        if (i % 10) CHECK(std::stod(rows[i][6]) >= std::stod(rows[i - 1][6]));
    }
    CHECK(rows[0][1] == "grid terminate absorbed");
    CHECK(rows[29][1] == "hashgrid terminate absorbed");
    // a table the algorithm has not is bad input
    CHECK(run_caustic("bench tables " + scene("cornell-spheres.xml") + " --algo pm --tables 10" + cache, &out) == 2);
    CHECK(out.find("pm_accurate") != std::string::npos);
}

TEST_CASE("a light too dim for a single path of the pass is named in the summary", "[cli]") {
    std::string dir = test_temp_dir() + "/dim-light";
    fs::create_directories(dir);
    std::ifstream in(scene("cornell-box.xml"));
    std::stringstream ss;
    ss << in.rdbuf();
    std::string xml = ss.str();
    // a point light of 1e-9 of the area light's power: no path of 10,000 is its share
    xml.insert(xml.rfind("</scene>"), "    <emitter type=\"point\"><point name=\"position\" x=\"0\" y=\"0\" z=\"0\"/>"
                                       "<rgb name=\"intensity\" value=\"1e-9\"/></emitter>\n");
    std::ofstream(dir + "/dim.xml") << xml;
    std::string out;
    for (const char* algo : {"pm", "ptracer"}) {
        CHECK(run_caustic("render " + dir + "/dim.xml --width 24 --height 24 --quiet --kernel-cache " + test_temp_dir() +
                              "/cli-cache --algo " + algo + " --photons 10000 -o " + dir + "/a.png",
                          &out) == 0);
        INFO(algo << ": " << out);
        // pm: of the map's 10,000 paths; ptracer: of a pass's (10,000 at 24^2 are 18 passes of 555 or 556)
        std::string paths = std::string(algo) == "pm" ? "10000" : "555";
        CHECK(out.find("warning: light 2 gets no path of " + paths + " (its power share is too small): its light is missing") !=
              std::string::npos);
    }
    CHECK(out.find("light paths: 10000 in 18 passes of 555-556") != std::string::npos);
    CHECK(out.find(", ptracer, 18 spp, 10000 photon paths on ") != std::string::npos);  // the summary's first line
}

TEST_CASE("integrator parameters are checked against the registry; pm reports its photon map", "[cli]") {
    std::string dir = test_temp_dir() + "/params";
    fs::create_directories(dir);
    std::string out;
    // a misspelt parameter is bad input, with the near name
    CHECK(run_caustic("render " + scene("cornell-box.xml") + quick() + "--algo path -D max_dpeth=1 -o " + dir + "/a.png", &out) == 2);
    CHECK(out.find("unknown parameter 'max_dpeth' for path; did you mean 'max_depth'?") != std::string::npos);
    CHECK(!fs::exists(dir + "/a.png"));
    // a parameter of another algorithm warns and renders
    CHECK(run_caustic("render " + scene("cornell-box.xml") + " --width 24 --height 24 --spp 2 --kernel-cache " + test_temp_dir() +
                          "/cli-cache --algo path -D k=5 -o " + dir + "/b.png",
                      &out) == 0);
    CHECK(out.find("'k' is read by pm, pm_direct, pm_accurate, pppm, not by path") != std::string::npos);
    // a value of the wrong kind is bad input
    CHECK(run_caustic("render " + scene("cornell-box.xml") + quick() + "--algo pm -D structure=octree -o " + dir + "/c.png", &out) == 2);
    CHECK(out.find("structure='octree' for pm is not one of grid, brute, kdtree, hashgrid") != std::string::npos);
    // k beyond the compile-time heap: its own bound, or the largest heap caustic compiles
    CHECK(run_caustic("render " + scene("cornell-box.xml") + quick() + "--algo pm -D k=30 -D knn_max_k=20 -o " + dir + "/c.png", &out) == 2);
    CHECK(out.find("k=30 must be 1 .. knn_max_k (20)") != std::string::npos);
    CHECK(run_caustic("render " + scene("cornell-box.xml") + quick() + "--algo pm -D k=5000 -o " + dir + "/c.png", &out) == 2);
    CHECK(out.find("parameter k=5000 for pm must be 1 .. 1024") != std::string::npos);
    // pm: the summary names the map, the EXR records the photons
    CHECK(run_caustic("render " + scene("cornell-box.xml") + " --width 24 --height 24 --spp 2 --kernel-cache " + test_temp_dir() +
                          "/cli-cache --algo pm --photons 20000 -o " + dir + "/d.exr",
                      &out) == 0);
    CHECK(out.find("photon map: 20000 paths") != std::string::npos);
    CHECK(read_exr_metadata(dir + "/d.exr")["caustic.photons"] == "20000");
    CHECK(run_caustic("info " + scene("cornell-box.xml"), &out) == 0);
    CHECK(out.find("ptracer") != std::string::npos);
    // ptracer: --photons counts its light paths in all, in place of --spp
    CHECK(run_caustic("render " + scene("cornell-box.xml") + quick() + "--algo ptracer --photons 1500 -o " + dir + "/e.exr", &out) == 0);
    CHECK(out.find("--spp is not used by ptracer when photon_count (--photons) is set") != std::string::npos);
    CHECK(read_exr_metadata(dir + "/e.exr")["caustic.photons"] == "1500");
    // info lists an algorithm's parameters: the value given (marked), what it takes, the default
    CHECK(run_caustic("info " + scene("cornell-box.xml") + " --algo sppm -D alpha=0.5", &out) == 0);
    CHECK(out.find("parameters  of sppm") != std::string::npos);
    CHECK(out.find("alpha                    0.5*       number (0, 1);") != std::string::npos);
    CHECK(out.find("max_hit_points_per_pixel 4          integer 1 .. 64;") != std::string::npos);
    CHECK(out.find("structure                grid       grid|brute_photons|hashgrid|brute_hitpoints|kdtree;") != std::string::npos);
    CHECK(run_caustic("info " + scene("cornell-box.xml") + " --algo pm -D k=2000", &out) == 2);
    CHECK(out.find("parameter k=2000 for pm must be 1 .. 1024") != std::string::npos);
}

TEST_CASE("a scene's integrator parameter is checked with its file and line; -D takes its place", "[cli]") {
    std::string dir = test_temp_dir() + "/param-lines";
    fs::create_directories(dir);
    std::ifstream in(scene("cornell-box.xml"));
    std::stringstream text;
    text << in.rdbuf();
    std::string xml = text.str(), depth = "<integer name=\"max_depth\" value=\"8\"/>";
    REQUIRE(xml.find(depth) != std::string::npos);
    // the alpha element goes on the line after max_depth's
    int line = 1 + (int)std::count(xml.begin(), xml.begin() + (long)xml.find(depth), '\n') + 1;
    xml.replace(xml.find(depth), depth.size(), depth + "\n        <float name=\"alpha\" value=\"1.5\"/>");
    std::string file = dir + "/bad-alpha.xml";
    std::ofstream(file) << xml;
    std::string out, at = file + ":" + std::to_string(line) + ": ";
    CHECK(run_caustic("info " + file + " --algo ppm", &out) == 2);
    CHECK(out.find(at + "parameter alpha=1.5 for ppm must be in (0, 1)") != std::string::npos);
    CHECK(run_caustic("render " + file + " --algo sppm --width 8 --height 8 --spp 1 -o " + dir + "/a.png", &out) == 2);
    CHECK(out.find(at + "parameter alpha=1.5 for sppm must be in (0, 1)") != std::string::npos);
    CHECK(!fs::exists(dir + "/a.png"));
    // read by others only: a warning at the same place
    CHECK(run_caustic("info " + file + " --algo path", &out) == 0);
    CHECK(out.find(at + "warning: integrator parameter 'alpha' is read by ppm, sppm, pppm, not by path: ignored") != std::string::npos);
    // a -D value replaces the file's, and a bad one is the command line's, not the file's line
    CHECK(run_caustic("info " + file + " --algo ppm -D alpha=0.5", &out) == 0);
    CHECK(out.find("alpha                    0.5*") != std::string::npos);
    CHECK(run_caustic("info " + file + " --algo ppm -D alpha=2", &out) == 2);
    CHECK(out.find("integrator: parameter alpha=2 for ppm must be in (0, 1)") != std::string::npos);
    // parameters that do not go together: the line of the rule's first parameter the file wrote
    std::string pair = xml, alpha = "<float name=\"alpha\" value=\"1.5\"/>";
    pair.replace(pair.find(alpha), alpha.size(),
                 "<integer name=\"knn_max_k\" value=\"20\"/>\n        <integer name=\"k\" value=\"30\"/>");
    std::string pair_file = dir + "/k-past-heap.xml";
    std::ofstream(pair_file) << pair;
    CHECK(run_caustic("info " + pair_file + " --algo pm", &out) == 2);
    CHECK(out.find(pair_file + ":" + std::to_string(line + 1) + ": k=30 must be 1 .. knn_max_k (20)") != std::string::npos);
    CHECK(run_caustic("info " + pair_file + " --algo pm -D k=10", &out) == 0);
    CHECK(run_caustic("info " + pair_file + " --algo pm -D k=40", &out) == 2);
    CHECK(out.find(pair_file + ":" + std::to_string(line) + ": k=40 must be 1 .. knn_max_k (20)") != std::string::npos);
}

TEST_CASE("bad integrator parameters are refused before any kernel is compiled", "[cli]") {
    // each integrator checks every parameter before its kernel build (20 s on PoCL), so a typo
    // costs nothing: exit 2, the parameter named, no "compiling kernels", the kernel cache empty
    std::string cache = test_temp_dir() + "/bad-param-cache";
    fs::remove_all(cache);
    for (const char* args : {"--algo path -D rr_depth=0", "--algo ptracer -D max_photon_depth=0", "--algo pm -D k=5000",
                             "--algo pm -D k=30 -D knn_max_k=20", "--algo pm -D ellipsoid=0.5", "--algo pm_direct -D kd_min_leaf=0",
                             "--algo pm_accurate -D final_gather_rays=0", "--algo pm_accurate -D caustic_photons=-1",
                             "--algo pm_accurate -D irradiance_stride=0", "--algo fg1 -D gather_sampling=importance",
                             "--algo pppm -D alpha=1.5", "--algo ppm -D footprint=0",
                             "--algo ppm -D light_vertex=on -D structure=brute_hitpoints", "--algo sppm -D max_hit_points_per_pixel=0"}) {
        std::string out;
        int rc = run_caustic("render " + scene("cornell-box.xml") + " --width 8 --height 8 --spp 1 --kernel-cache " + cache + " " + args +
                                 " -o " + test_temp_dir() + "/bad-param.png",
                             &out);
        INFO(args << ": " << out);
        CHECK(rc == 2);
        CHECK(out.find("error: integrator: ") != std::string::npos);
        CHECK(out.find("compiling kernels") == std::string::npos);
        CHECK((!fs::exists(cache) || fs::is_empty(cache)));
    }
}

TEST_CASE("an output that cannot be written costs no other output", "[cli]") {
    std::string dir = test_temp_dir() + "/partial";
    fs::create_directories(dir);
    std::string out;
    // a folder that does not exist: refused before rendering, nothing written
    CHECK(run_caustic("render " + scene("cornell-box.xml") + quick() + "-o " + dir + "/none/a.png -o " + dir + "/b.png", &out) == 2);
    CHECK(out.find(dir + "/none/a.png") != std::string::npos);
    CHECK(!fs::exists(dir + "/b.png"));
    // the other commands' outputs are checked the same way, before any work
    CHECK(run_caustic("compare " + scene("refs/cornell-box-64.exr") + " " + scene("refs/cornell-box-64.exr") + " --map " + dir +
                          "/none/m.png", &out) == 2);
    CHECK(out.find(dir + "/none/m.png: the output folder does not exist") != std::string::npos);
    CHECK(run_caustic("bench rays " + scene("cornell-box.xml") + " --csv " + dir + "/none/r.csv", &out) == 2);
    CHECK(run_caustic("bench tables " + scene("cornell-box.xml") + " --csv " + dir + "/none/t.csv", &out) == 2);
    // a folder whose permission bits allow the file but whose file system does not (sysfs): found
    // by making the temporary file, before rendering; nothing written (tests/test_stop.cpp has the rest)
    if (FILE* f = std::fopen("/sys/caustic-probe.png", "wb")) {
        std::fclose(f);  // writable here: nothing to test
    } else {
        CHECK(run_caustic("render " + scene("cornell-box.xml") + quick() + "-o " + dir + "/c.png -o /sys/a.png", &out) == 2);
        CHECK(out.find("/sys/a.png: cannot be written: ") != std::string::npos);
        CHECK(!fs::exists(dir + "/c.png"));
    }
}

TEST_CASE("\"compiling kernels\" is said only when kernels are compiled", "[cli]") {
    std::string cache = test_temp_dir() + "/compile-notice-cache";
    fs::remove_all(cache);
    std::string out, cmd = "render " + scene("cornell-box.xml") + " --width 8 --height 8 --spp 1 --kernel-cache " + cache + " -o " +
                           test_temp_dir() + "/notice.png";
    REQUIRE(run_caustic(cmd, &out) == 0);
    CHECK(out.find("compiling kernels") != std::string::npos);  // an empty cache: compiled
    REQUIRE(run_caustic(cmd, &out) == 0);
    CHECK(out.find("compiling kernels") == std::string::npos);  // from the cache
}

TEST_CASE("--write-every writes the outputs every K passes; the EXR records passes and photons", "[cli]") {
    std::string dir = test_temp_dir() + "/write-every";
    fs::create_directories(dir);
    std::string out;
    int rc = run_caustic("render " + scene("cornell-box.xml") + quick() + "--algo ppm --passes 5 --photons 2000 --write-every 2 -o " + dir +
                             "/p.exr",
                         &out);
    INFO(out);
    REQUIRE(rc == 0);
    CHECK(out.find("--write-every 2: outputs also written after passes 2 4\n") != std::string::npos);
    auto meta = read_exr_metadata(dir + "/p.exr");
    CHECK(meta["caustic.passes"] == "5");
    CHECK(meta["caustic.photons"] == "10000");
    for (auto& e : fs::directory_iterator(dir)) CHECK(e.path().string().find(".tmp") == std::string::npos);
    CHECK(run_caustic("render " + scene("cornell-box.xml") + quick() + "--algo ppm --write-every -1 -o " + dir + "/q.exr", &out) == 2);
    CHECK(out.find("--write-every") != std::string::npos);
}
