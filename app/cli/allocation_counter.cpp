// malloc interposed in the opensf executable: every shared library resolves
// malloc to the executable's definition first, so this sees operator new
// (libstdc++ calls malloc) and OpenCV's aligned buffers alike. The real work
// is glibc's (__libc_*); a thread-local counter costs one increment.
//
// Under AddressSanitizer the sanitizer owns malloc; replacing it would hide
// the heap from ASan, so the sanitizer builds count nothing.
#include "cli/allocation_counter.h"

#include <cerrno>
#include <cstddef>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define OPENSF_COUNT_ALLOCATIONS 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define OPENSF_COUNT_ALLOCATIONS 0
#endif
#endif
#if !defined(OPENSF_COUNT_ALLOCATIONS) && defined(__GLIBC__)
#define OPENSF_COUNT_ALLOCATIONS 1
#endif
#ifndef OPENSF_COUNT_ALLOCATIONS
#define OPENSF_COUNT_ALLOCATIONS 0
#endif

#if OPENSF_COUNT_ALLOCATIONS

namespace {
// initial-exec: no lazy TLS set-up (which could itself call malloc).
__attribute__((tls_model("initial-exec"))) thread_local std::uint64_t t_allocations = 0;
}  // namespace

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t size) {
  ++t_allocations;
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  ++t_allocations;
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  if (p == nullptr) ++t_allocations;  // realloc(nullptr, n) is malloc; growing in place is not counted apart
  return __libc_realloc(p, size);
}
void free(void* p) { __libc_free(p); }
void* memalign(std::size_t alignment, std::size_t size) {
  ++t_allocations;
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  ++t_allocations;
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  if (alignment < sizeof(void*) || (alignment & (alignment - 1)) != 0) return EINVAL;
  ++t_allocations;
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr && size != 0) return ENOMEM;
  *out = p;
  return 0;
}
}  // extern "C"

namespace opensf::cli {
bool allocationCountingEnabled() { return true; }
std::uint64_t threadAllocations() { return t_allocations; }
}  // namespace opensf::cli

#else

namespace opensf::cli {
bool allocationCountingEnabled() { return false; }
std::uint64_t threadAllocations() { return 0; }
}  // namespace opensf::cli

#endif
