// Counts every heap allocation of the calling thread: operator new
// (libstdc++ calls malloc), OpenCV's aligned buffers, C code alike. Two ways,
// one counter:
// - Plain builds interpose malloc in the executable: every shared library
//   resolves malloc to the executable's definition first; the real work is
//   glibc's (__libc_*).
// - Sanitizer builds leave malloc to the sanitizer (replacing it would hide
//   the heap from ASan) and install its allocator hook instead, which the
//   sanitizer calls on every allocation (malloc, calloc, realloc, new,
//   memalign). The sanitizer's realloc always moves, so a realloc counts
//   there even where glibc would grow in place.
// A thread-local counter costs one increment either way.
#include "cli/allocation_counter.h"

#include <cerrno>
#include <cstddef>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define OPENSF_SANITIZER_ALLOCATOR 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define OPENSF_SANITIZER_ALLOCATOR 1
#endif
#endif
#ifndef OPENSF_SANITIZER_ALLOCATOR
#define OPENSF_SANITIZER_ALLOCATOR 0
#endif

namespace {
// initial-exec: no lazy TLS set-up (which could itself call malloc).
__attribute__((tls_model("initial-exec"))) thread_local std::uint64_t t_allocations = 0;
}  // namespace

#if OPENSF_SANITIZER_ALLOCATOR

// <sanitizer/allocator_interface.h> (GCC 12 does not ship it; libasan,
// libtsan and clang's runtimes export the function).
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, std::size_t),
                                                         void (*free_hook)(const volatile void*));

namespace {
void countAllocation(const volatile void*, std::size_t) { ++t_allocations; }
void ignoreFree(const volatile void*) {}
// Installed before main; 0 when the sanitizer has no slot left.
const bool g_hook_installed = __sanitizer_install_malloc_and_free_hooks(countAllocation, ignoreFree) != 0;
}  // namespace

namespace opensf::cli {
bool allocationCountingEnabled() { return g_hook_installed; }
std::uint64_t threadAllocations() { return t_allocations; }
}  // namespace opensf::cli

#elif defined(__GLIBC__)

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
