// test_support.h - shared helpers: the OpenCL test device (PoCL in CI), one program per feature
// set per process, and small scene builders.
#pragma once
#include <memory>
#include <string>

#include "backend.h"

caustic::Device& test_device();  // the first OpenCL CPU device, else any OpenCL device
std::string test_source_dir();
std::string test_temp_dir();     // a fresh folder per test process
