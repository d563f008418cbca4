// families.h - the algorithm families, a file pair each in this folder; a family with entry
// points of its own has its kernel file in cl/integrators/ (pm, pm_direct and pppm run the shared
// stages of cl/photon/), and every family a program of its own in cl/programs/ (the entry points
// it launches, so that a render compiles no other family's code), named by its entries
// (in_program below). Each family's .cpp starts with its registry entries: names, summaries,
// parameter tables, factories. The registry (render/algorithms.cpp) lists the families here and
// knows nothing else of them. Adding a family: a file pair here, its function below and in
// algorithm_families(), its kernels in cl/integrators/ (docs/architecture.md, "Adding an
// integrator").
#pragma once
#include <vector>

#include "render/algorithms.h"

namespace caustic {

std::vector<AlgorithmInfo> camera_algorithms();       // camera.cpp: whitted, path
std::vector<AlgorithmInfo> photon_map_algorithms();   // photon_map.cpp: pm, pm_direct
std::vector<AlgorithmInfo> accurate_algorithms();     // accurate.cpp: pm_accurate, fg1
std::vector<AlgorithmInfo> progressive_algorithms();  // progressive.cpp: ppm, sppm
std::vector<AlgorithmInfo> pppm_algorithms();         // pppm.cpp: pppm
std::vector<AlgorithmInfo> ptracer_algorithms();      // ptracer.cpp: ptracer

// A family's entries, each given the family's kernel program (its root file in cl/programs/):
// what each FAMILY_algorithms() returns.
inline std::vector<AlgorithmInfo> in_program(std::vector<AlgorithmInfo> entries, const char* program) {
    for (AlgorithmInfo& a : entries) a.program = program;
    return entries;
}

using AlgorithmFamily = std::vector<AlgorithmInfo> (*)();
// In the order listings show them (and the preview's keys run).
const std::vector<AlgorithmFamily>& algorithm_families();

}  // namespace caustic
