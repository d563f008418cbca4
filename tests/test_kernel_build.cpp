// The kernel program compiles for both backends: OpenCL on PoCL, and CUDA through NVRTC
// (which needs no GPU, so CUDA breakage is caught in CI too).
#include <catch2/catch.hpp>

#include <iostream>
#include <set>
#include <sstream>

#include "backend.h"
#include "embedded_kernels.h"
#include "kernel_source.h"
#include "render/algorithms.h"
#include "test_support.h"
#ifdef CAUSTIC_HAVE_CUDA
#include "cuda_loader.h"
#include "scene/gpu_scene.h"
#include "scene/scene.h"
#endif

using namespace caustic;

TEST_CASE("the kernel program builds on OpenCL with every feature and with none", "[kernels]") {
    auto& dev = test_device();
    BuildOptions all;
    REQUIRE_NOTHROW(dev.build(all));
    BuildOptions none;
    for (const char* f : {"DIELECTRIC", "CONDUCTOR", "MIXTURE", "AREA_LIGHT", "DELTA_LIGHT", "ENV_LIGHT", "THINLENS",
                          "ANALYTIC", "VERTEX_NORMALS"})
        none.defines.push_back(std::string("CS_FEATURE_") + f + "=0");
    REQUIRE_NOTHROW(dev.build(none));
    // the tests' probes and the ray benchmark's stages, programs of their own
    for (const char* program : {kProbeProgram, kBenchRaysProgram}) {
        BuildOptions o;
        o.program = program;
        INFO(program);
        CHECK_NOTHROW(dev.build(o));
    }
}

TEST_CASE("no kernel source includes a file inside a conditional (the program holds each file once, at its first include)", "[unit]") {
    // bvh.h once included masks.h under #if CS_FEATURE_MASKS: without masks, masks.h's rng.h was
    // compiled out there, and a program whose first rng.h came that way did not compile
    for (const auto& file : embedded_files()) {
        const std::string& name = file.first;
        if (name.rfind("cl/", 0) != 0) continue;
        std::istringstream in(file.second);
        std::string line;
        int depth = 0, line_no = 0;
        const int guard = name.compare(name.size() - 2, 2, ".h") == 0 ? 1 : 0;  // a header's include guard
        while (std::getline(in, line)) {
            ++line_no;
            size_t p = line.find_first_not_of(" \t");
            if (p == std::string::npos || line[p] != '#') continue;
            std::string d = line.substr(p + 1);
            d = d.substr(d.find_first_not_of(" \t") == std::string::npos ? 0 : d.find_first_not_of(" \t"));
            if (d.rfind("if", 0) == 0) ++depth;
            else if (d.rfind("endif", 0) == 0) --depth;
            else if (d.rfind("include", 0) == 0) {
                INFO(name << ":" << line_no << ": " << line);
                CHECK(depth <= guard);
            }
        }
    }
}

TEST_CASE("the kernel program compiles through NVRTC (no GPU needed)", "[nvrtc][may-skip][nvrtc-build]") {
#ifdef CAUSTIC_HAVE_CUDA
    const Nvrtc& nv = nvrtc();
    if (!nv.ok) { std::cout << "SKIP: " << nv.error << "\n"; return; }
    // every family's program (cl/kernels.cl) for the default scene's features, a CUBIN for the
    // device's own architecture (its entry points' names are in the CUBIN's string table), and
    // with every feature as PTX (NVVM's work; ptxas on every feature took as long again, 2026-12-24)
    std::string cubin;
    uint32_t features = analyse_features(load_scene(test_source_dir() + "/scenes/cornell-spheres.xml"));
    REQUIRE_NOTHROW(cubin = nvrtc_compile(kernel_program_source(Dialect::CUDA), "sm_90", feature_defines(features)));
    CHECK(cubin.find("render_camera") != std::string::npos);
    CHECK(cubin.find("light_trace") != std::string::npos);
    CHECK(cubin.find("trace_rays") == std::string::npos);  // the benchmark's and the tests' programs are their own
    std::string ptx;
    REQUIRE_NOTHROW(ptx = nvrtc_compile(kernel_program_source(Dialect::CUDA), "compute_90", {}));
    CHECK(ptx.find("render_camera") != std::string::npos);
    for (const char* program : {kProbeProgram, kBenchRaysProgram}) {
        INFO(program);
        CHECK_NOTHROW(nvrtc_compile(kernel_program_source(Dialect::CUDA, program), "compute_90", {}));
    }
    // every cl/ header alone after the CUDA prelude: each includes what it uses (the build checks
    // the same as host C++, the header_check target). The front end's checks are what matter:
    // code generation for the family headers' entry points took 28 s of the 30
    std::vector<std::string> syntax_only = {"-fdevice-syntax-only"};
    for (const std::string& name : embedded_source_names()) {
        if (name.rfind("cl/", 0) != 0 || name.size() < 2 || name.compare(name.size() - 2, 2, ".h") != 0 || name == "cl/prelude_opencl.h")
            continue;
        INFO(name);
        CHECK_NOTHROW(nvrtc_compile(expand_embedded("cuda/prelude_cuda.h") + expand_embedded(name), "compute_90", {}, syntax_only));
    }
    // every family's program alone (what a render builds: the registry's AlgorithmInfo::program)
    std::set<std::string> programs;
    for (const AlgorithmInfo& a : algorithms()) programs.insert(a.program);
    CHECK(programs.size() >= 5);
    // with every feature and with none: a file a program needs may sit behind a feature elsewhere
    for (const std::string& program : programs)
        for (uint32_t mask : {~0u, 0u}) {
            INFO(program << (mask ? ", every feature" : ", no feature"));
            CHECK_NOTHROW(nvrtc_compile(kernel_program_source(Dialect::CUDA, program), "compute_90", feature_defines(mask), syntax_only));
        }
    // the photon families' programs with the candidate heap in shared memory (cl/photon/knn.h):
    // as a GPU takes it at k 24, its top levels alone at k 100 (with, in the same build, the
    // precomputed irradiance looked up cell by cell: its variant to time, cl/photon/irradiance.h),
    // and refused past 48 KiB a block
    for (const char* program : {"cl/programs/photon_map.cl", "cl/programs/accurate.cl"}) {
        INFO(program);
        auto with = [&](std::vector<std::string> heap) {
            std::vector<std::string> d = feature_defines(~0u);
            d.insert(d.end(), heap.begin(), heap.end());
            return d;
        };
        CHECK_NOTHROW(nvrtc_compile(kernel_program_source(Dialect::CUDA, program), "compute_90",
                                    with({"KNN_MAX_K=24", "KNN_GROUP=128", "KNN_SHARED_HEAP=2"}), syntax_only));
        CHECK_NOTHROW(nvrtc_compile(kernel_program_source(Dialect::CUDA, program), "compute_90",
                                    with({"KNN_MAX_K=100", "KNN_GROUP=128", "KNN_SHARED_HEAP=1", "KNN_SHARED_TOP=21", "IRRADIANCE_BY_CELLS=1"}),
                                    syntax_only));
        CHECK_THROWS(nvrtc_compile(kernel_program_source(Dialect::CUDA, program), "compute_90",
                                   with({"KNN_MAX_K=64", "KNN_GROUP=128", "KNN_SHARED_HEAP=2"}), syntax_only));
    }
#else
    std::cout << "SKIP: built without the CUDA backend\n";
#endif
}
