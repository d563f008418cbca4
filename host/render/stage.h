// stage.h - one named entry point of the kernel program, as an integrator runs it: arguments
// bound by a running index (never hand-numbered positions), launched over a range of items so a
// long stage can run in chunks. The kernel ends with STAGE_RANGE (cl/stage.h); launch() binds it.
#pragma once
#include <cstdint>
#include <memory>
#include <string>

#include "backend.h"
#include "device_scene.h"

namespace caustic {

// PoCL (on a CPU, 64 items a work-group) compiles a kernel's "small grid" work-group function
// for launches narrower than 65,535 items and a generic one for wider launches.
inline bool pocl_small_grid(size_t items) { return (items + 63) / 64 * 64 < 65535; }
// The most items a chunked launch takes on a CPU (chunked_launch.h): the widest launch of PoCL's
// small grid class (a multiple of its 64-item work-groups), so that a chunked stage needs that
// class alone, whatever its total.
constexpr size_t kCpuMaxItemsPerLaunch = 65472;
// A launch this large gets PoCL's generic work-group function.
constexpr size_t kWarmUpLargeGrid = size_t(1) << 20;

class Stage {
public:
    Stage() = default;
    Stage(Program& program, const std::string& entry_point);
    bool valid() const { return (bool)kernel_; }
    const std::string& name() const { return name_; }

    // Append arguments in the kernel's order; each returns its slot, so a value that changes
    // between launches can be set again with set_*().
    int scene(DeviceScene& ds);  // SCENE_PARAMS: the SceneInfo and every scene array
    int buffer(Buffer& b);
    template <class... Buffers>
    void buffers(Buffers&... b) { (buffer(b), ...); }  // several in a row, in the kernel's order
    int u32(uint32_t v);
    int f32(float v);
    void set_buffer(int slot, Buffer& b) { kernel_->set_buffer(slot, b); }
    void set_u32(int slot, uint32_t v) { kernel_->set_u32(slot, v); }
    void set_f32(int slot, float v) { kernel_->set_f32(slot, v); }

    // Runs items [offset, offset + count) in one launch; returns its id (Device::launches()), 0
    // for no item.
    uint64_t launch(size_t count, size_t offset = 0);
    Device& device() const { return program_->device(); }
    uint64_t launches() const { return launches_; }
    // Launches over no item, so that the device compiles now, in prepare(), what it compiles at a
    // kernel's first launch, not inside the first timed frame. PoCL compiles a work-group
    // function for each grid class (pocl_small_grid) a kernel is launched with: fewest and most
    // are the smallest and largest launches this stage will make, so that only the classes it
    // uses are compiled (about 40% of a cold build at test sizes, docs/benchmarks.md). The default
    // covers any size.
    void warm_up(size_t fewest = 1, size_t most = kWarmUpLargeGrid);

private:
    Program* program_ = nullptr;
    std::unique_ptr<Kernel> kernel_;
    std::string name_;
    int next_ = 0;
    uint64_t launches_ = 0;
};

// Which kernels of which program have been launched (warm-ups included) in which grid class: a
// render that launches a new one after prepare() compiles inside its timed frames, which the
// test that prepare() warms up every kernel a render uses looks for.
void record_launch(const void* program, const std::string& kernel, size_t items);
size_t kernel_classes_launched();  // distinct (program, kernel, grid class) so far

}  // namespace caustic
