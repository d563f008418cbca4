#include "prefix_sum.h"

#include "cl/util/scan_chunk.h"
#include "stage.h"

namespace caustic {

PrefixSum::PrefixSum(Device& device, Program& program)
    : device_(device), program_(&program), sums_(program.kernel("scan_tile_sums")), apply_(program.kernel("scan_tile_apply")) {
    if (apply_->local_size() > SCAN_GROUP_MAX)
        throw DeviceError("the prefix sum's work-groups hold at most " + std::to_string(SCAN_GROUP_MAX) + " threads, not " +
                          std::to_string(apply_->local_size()));
    scratch_total_ = device.alloc(sizeof(uint32_t));
}

void PrefixSum::warm_up() {
    Buffer& b = *scratch_total_;
    // both grid classes (stage.h): a photon map's cells, and so the scan's size, may change after
    // the first pass (fitted to the photons or hit points there are); the kernels are small
    sums_->set_buffer(0, b); sums_->set_buffer(1, b); sums_->set_u32(2, 0u);
    apply_->set_buffer(0, b); apply_->set_buffer(1, b); apply_->set_u32(2, 0u); apply_->set_u32(3, 0u);
    apply_->set_buffer(4, b); apply_->set_buffer(5, b);
    for (size_t n : {size_t(1), kWarmUpLargeGrid}) {
        sums_->launch(n);
        apply_->launch(n);
        record_launch(program_, "scan_tile_sums", n);
        record_launch(program_, "scan_tile_apply", n);
    }
}

void PrefixSum::run(Buffer& data, uint32_t n, Buffer& total, Buffer* copy) {
    if (n == 0) {
        device_.fill_zero(total);
        return;
    }
    scan_level(data, n, total, copy ? *copy : data, 0);
}

void PrefixSum::scan_level(Buffer& data, uint32_t n, Buffer& total, Buffer& copy, size_t level) {
    uint32_t tiles = (n + SCAN_TILE - 1) / SCAN_TILE;
    size_t threads = (size_t)tiles * apply_->local_size();  // one work-group a tile
    Buffer* offsets = &data;  // unread without offsets
    if (tiles > 1) {
        if (levels_.size() <= level) levels_.resize(level + 1);
        if (!levels_[level] || levels_[level]->size() < tiles * sizeof(uint32_t))
            levels_[level] = device_.alloc(tiles * sizeof(uint32_t));
        Buffer& sums = *levels_[level];
        sums_->set_buffer(0, data);
        sums_->set_buffer(1, sums);
        sums_->set_u32(2, n);
        sums_->launch(threads);
        record_launch(program_, "scan_tile_sums", threads);
        scan_level(sums, tiles, *scratch_total_, sums, level + 1);  // the tiles' offsets
        offsets = &sums;
    }
    apply_->set_buffer(0, data);
    apply_->set_buffer(1, *offsets);
    apply_->set_u32(2, n);
    apply_->set_u32(3, tiles > 1 ? 1u : 0u);
    apply_->set_buffer(4, total);
    apply_->set_buffer(5, copy);
    apply_->launch(threads);
    record_launch(program_, "scan_tile_apply", threads);
}

}  // namespace caustic
