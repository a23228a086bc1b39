#pragma once
// Counts heap allocations made by the calling thread, for `opensf bench` and
// the steady-state allocation test. Every allocation is seen: operator new,
// OpenCV's cv::fastMalloc, C code. The opensf binary interposes malloc and
// friends (allocation_counter.cpp); sanitizer builds count through the
// sanitizer's allocator hook instead. allocationCountingEnabled() is false
// only where neither works (not glibc, or no hook slot left).
#include <cstdint>

namespace opensf::cli {

bool allocationCountingEnabled();
// Allocations (malloc, calloc, realloc to a new block, aligned variants) made
// by this thread since it started.
std::uint64_t threadAllocations();

}  // namespace opensf::cli
