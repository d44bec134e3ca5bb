// Scratch vectors whose data start on a cache line, as cv::Mat's do: a vector load of a 64-byte
// target from a 16-byte-aligned buffer splits a cache line on every load, so an unaligned
// scratch made a kernel's time depend on where the heap happened to put it (the field's
// convolution rows: 0.27 or 0.34 ms per frame between builds that did not touch it).
#pragma once

#include <cstddef>
#include <new>
#include <vector>

namespace trailswarm {

inline constexpr std::size_t kCacheLine = 64;

template <typename T>
struct CacheLineAllocator {
  using value_type = T;
  CacheLineAllocator() = default;
  template <typename U>
  CacheLineAllocator(const CacheLineAllocator<U>&) {}  // NOLINT: rebinding, as std::allocator
  T* allocate(std::size_t n) {
    return static_cast<T*>(::operator new (n * sizeof(T), std::align_val_t{kCacheLine}));
  }
  // (the unsized form: clang declares the sized one only with -fsized-deallocation)
  void deallocate(T* p, std::size_t) { ::operator delete (p, std::align_val_t{kCacheLine}); }
  template <typename U>
  bool operator==(const CacheLineAllocator<U>&) const {
    return true;
  }
};

template <typename T>
using AlignedVector = std::vector<T, CacheLineAllocator<T>>;

}  // namespace trailswarm
