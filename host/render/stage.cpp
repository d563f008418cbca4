#include "stage.h"

namespace caustic {

Stage::Stage(Program& program, const std::string& entry_point) : kernel_(program.kernel(entry_point)), name_(entry_point) {}

int Stage::scene(DeviceScene& ds) {
    int first = next_;
    next_ = ds.bind(*kernel_, next_);
    return first;
}
int Stage::buffer(Buffer& b) { kernel_->set_buffer(next_, b); return next_++; }
int Stage::u32(uint32_t v) { kernel_->set_u32(next_, v); return next_++; }
int Stage::f32(float v) { kernel_->set_f32(next_, v); return next_++; }

void Stage::launch(size_t count, size_t offset) {
    if (count == 0) return;
    if (offset + count > 0xffffffffull) throw DeviceError("stage " + name_ + ": item range beyond 2^32");
    kernel_->set_u32(next_, (uint32_t)offset);
    kernel_->set_u32(next_ + 1, (uint32_t)count);
    kernel_->launch(count);
    ++launches_;
}

}  // namespace caustic
