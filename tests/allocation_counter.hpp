// Counts every heap allocation made on any thread while counting is on. The executable that
// includes this header (exactly one source file of it) replaces glibc's malloc family, for the
// libraries too (operator new and cv::fastMalloc end in it), and forwards to glibc's own. Not
// under a sanitizer, which brings its own allocator: there kCountsAllocations is false and the
// tests that need the counter skip.
#pragma once

#include <atomic>
#include <cerrno>
#include <cstddef>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define TRAILSWARM_COUNTS_ALLOCATIONS 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define TRAILSWARM_COUNTS_ALLOCATIONS 0
#endif
#endif
#ifndef TRAILSWARM_COUNTS_ALLOCATIONS
#define TRAILSWARM_COUNTS_ALLOCATIONS 1
#endif

namespace allocation_counter {
inline constexpr bool kCountsAllocations = TRAILSWARM_COUNTS_ALLOCATIONS;
inline std::atomic<bool> counting = false;
inline std::atomic<long> allocations = 0;
inline void count() {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1);
}

// Calls fn with counting on; returns the number of allocations it made.
template <typename Fn>
long allocations_in(const Fn& fn) {
  const long before = allocations.load();
  counting = true;
  fn();
  counting = false;
  return allocations.load() - before;
}
}  // namespace allocation_counter

#if TRAILSWARM_COUNTS_ALLOCATIONS
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* p);

void* malloc(std::size_t size) noexcept {
  allocation_counter::count();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) noexcept {
  allocation_counter::count();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  allocation_counter::count();
  return __libc_realloc(p, size);
}
void* memalign(std::size_t alignment, std::size_t size) noexcept {
  allocation_counter::count();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  allocation_counter::count();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  allocation_counter::count();
  void* p = __libc_memalign(alignment, size);
  if (!p) return ENOMEM;
  *out = p;
  return 0;
}
void free(void* p) noexcept {
  __libc_free(p);
}
}
#endif
