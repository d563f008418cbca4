#include "prefix_sum.h"

#include "cl/util/scan_chunk.h"
#include "stage.h"

namespace caustic {

PrefixSum::PrefixSum(Device& device, Program& program)
    : device_(device), program_(&program), sums_(program.kernel("scan_chunk_sums")), apply_(program.kernel("scan_chunk_apply")),
      serial_(program.kernel("scan_serial")) {
    scratch_total_ = device.alloc(sizeof(uint32_t));
}

void PrefixSum::warm_up() {
    Buffer& b = *scratch_total_;
    // both grid classes (stage.h): a photon map's cells, and so the scan's size, may change after
    // the first pass (fitted to the photons or hit points there are); the kernels are small
    sums_->set_buffer(0, b); sums_->set_buffer(1, b); sums_->set_u32(2, 0u);
    apply_->set_buffer(0, b); apply_->set_buffer(1, b); apply_->set_buffer(2, b); apply_->set_u32(3, 0u);
    apply_->set_u32(4, 0u); apply_->set_buffer(5, b);
    for (size_t n : {size_t(1), kWarmUpLargeGrid}) {
        sums_->launch(n);
        apply_->launch(n);
        record_launch(program_, "scan_chunk_sums", n);
        record_launch(program_, "scan_chunk_apply", n);
    }
    serial_->set_buffer(0, b); serial_->set_u32(1, 0u); serial_->set_buffer(2, b);
    serial_->launch(1);
    record_launch(program_, "scan_serial", 1);
}

void PrefixSum::run(Buffer& data, uint32_t n, Buffer& total) {
    if (n == 0) {
        device_.fill_zero(total);
        return;
    }
    scan_level(data, n, total, 0);
}

void PrefixSum::scan_level(Buffer& data, uint32_t n, Buffer& total, size_t level) {
    if (n <= SCAN_CHUNK) {
        serial_->set_buffer(0, data);
        serial_->set_u32(1, n);
        serial_->set_buffer(2, total);
        serial_->launch(1);
        record_launch(program_, "scan_serial", 1);
        return;
    }
    uint32_t chunks = (n + SCAN_CHUNK - 1) / SCAN_CHUNK;
    if (levels_.size() <= level) levels_.resize(level + 1);
    if (!levels_[level] || levels_[level]->size() < chunks * sizeof(uint32_t))
        levels_[level] = device_.alloc(chunks * sizeof(uint32_t));
    Buffer& sums = *levels_[level];
    sums_->set_buffer(0, data);
    sums_->set_buffer(1, sums);
    sums_->set_u32(2, n);
    sums_->launch(chunks);
    record_launch(program_, "scan_chunk_sums", chunks);
    scan_level(sums, chunks, *scratch_total_, level + 1);  // the chunk offsets
    apply_->set_buffer(0, data);
    apply_->set_buffer(1, sums);
    apply_->set_buffer(2, data);
    apply_->set_u32(3, n);
    apply_->set_u32(4, 1u);
    apply_->set_buffer(5, total);
    apply_->launch(chunks);
    record_launch(program_, "scan_chunk_apply", chunks);
}

}  // namespace caustic
