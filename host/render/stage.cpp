#include "stage.h"

#include <algorithm>
#include <mutex>
#include <set>
#include <tuple>

namespace caustic {

namespace {
std::mutex g_launch_mutex;
std::set<std::tuple<const void*, std::string, bool>> g_launched;  // program, kernel, small grid
}  // namespace

void record_launch(const void* program, const std::string& kernel, size_t items) {
    std::lock_guard<std::mutex> lock(g_launch_mutex);
    g_launched.insert({program, kernel, pocl_small_grid(items)});
}
size_t kernel_classes_launched() {
    std::lock_guard<std::mutex> lock(g_launch_mutex);
    return g_launched.size();
}

Stage::Stage(Program& program, const std::string& entry_point)
    : program_(&program), kernel_(program.kernel(entry_point)), name_(entry_point) {}

void Stage::warm_up(size_t fewest, size_t most) {
    kernel_->set_u32(next_, 0u);
    kernel_->set_u32(next_ + 1, 0u);
    // every thread past the (empty) range; a launch of each grid class the stage will use, the
    // large one no wider than it needs to be to be large
    fewest = std::max<size_t>(fewest, 1);
    most = std::max(most, fewest);
    kernel_->launch(fewest);
    record_launch(program_, name_, fewest);
    if (pocl_small_grid(fewest) != pocl_small_grid(most)) {
        size_t large = std::min(most, kWarmUpLargeGrid);
        kernel_->launch(large);
        record_launch(program_, name_, large);
    }
}

int Stage::scene(DeviceScene& ds) {
    int first = next_;
    next_ = ds.bind(*kernel_, next_);
    return first;
}
int Stage::buffer(Buffer& b) { kernel_->set_buffer(next_, b); return next_++; }
int Stage::u32(uint32_t v) { kernel_->set_u32(next_, v); return next_++; }
int Stage::f32(float v) { kernel_->set_f32(next_, v); return next_++; }

uint64_t Stage::launch(size_t count, size_t offset) {
    if (count == 0) return 0;
    if (offset + count > 0xffffffffull) throw DeviceError("stage " + name_ + ": item range beyond 2^32");
    kernel_->set_u32(next_, (uint32_t)offset);
    kernel_->set_u32(next_ + 1, (uint32_t)count);
    uint64_t id = kernel_->launch(count);
    ++launches_;
    record_launch(program_, name_, count);
    return id;
}

}  // namespace caustic
