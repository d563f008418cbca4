// prefix_sum.h - the host driver of the device's exclusive prefix sum (cl/util/scan.h): the
// tiles' totals, a recursive scan of them, and each tile scanned from its offset. Temporary buffers are kept between calls; nothing is read back.
#pragma once
#include <memory>
#include <vector>

#include "backend.h"

namespace caustic {

class PrefixSum {
public:
    PrefixSum(Device& device, Program& program);
    // data[0..n) becomes its exclusive prefix sum; total[0] gets the sum of all n values. With
    // copy, copy[0..n) gets the prefix sum too (the photon grid's fill counters start there).
    void run(Buffer& data, uint32_t n, Buffer& total, Buffer* copy = nullptr);
    void warm_up();  // each kernel launched over nothing, in both grid classes (see Stage::warm_up)
private:
    void scan_level(Buffer& data, uint32_t n, Buffer& total, Buffer& copy, size_t level);
    Device& device_;
    const void* program_;
    std::unique_ptr<Kernel> sums_, apply_;
    std::vector<std::unique_ptr<Buffer>> levels_;  // tile totals of each recursion level
    std::unique_ptr<Buffer> scratch_total_;
};

}  // namespace caustic
