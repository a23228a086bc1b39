#pragma once
// Counts heap allocations made by the calling thread, for `opensf bench`.
// The opensf binary interposes malloc and friends (allocation_counter.cpp),
// so every allocation is seen: operator new, OpenCV's cv::fastMalloc, C code.
// Sanitizer builds keep their own allocator and count nothing
// (allocationCountingEnabled() is false there).
#include <cstdint>

namespace opensf::cli {

bool allocationCountingEnabled();
// Allocations (malloc, calloc, realloc to a new block, aligned variants) made
// by this thread since it started.
std::uint64_t threadAllocations();

}  // namespace opensf::cli
