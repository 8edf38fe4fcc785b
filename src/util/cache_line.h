#pragma once
#include <cstddef>
#include <new>
#include <vector>

namespace fdtess {

// The span of memory that two threads writing at once must not share (x86-64 and most ARM
// cores): data on one line would pass between the cores at every write (false sharing). Not
// std::hardware_destructive_interference_size, which GCC warns may differ between compilers.
inline constexpr std::size_t kCacheLine = 64;

// An allocator whose blocks start on a cache line and fill their last one: an array from it
// shares no line with any other allocation. The buffers that workers fill are made one after
// another on one thread, so a general allocator puts them side by side, and the line where one
// ends and the next begins passes between the cores at every fill (measured with perf: the
// stores into a worker's row buffer took half again the time at -j 2).
template <class T>
struct CacheLineAllocator {
  using value_type = T;
  CacheLineAllocator() = default;
  template <class U>
  CacheLineAllocator(const CacheLineAllocator<U>&) {}
  T* allocate(std::size_t n) { return static_cast<T*>(::operator new(bytes(n), std::align_val_t{kCacheLine})); }
  // The unsized delete: Clang declares the sized one only with -fsized-deallocation.
  void deallocate(T* p, std::size_t) { ::operator delete(p, std::align_val_t{kCacheLine}); }
  static std::size_t bytes(std::size_t n) { return (n * sizeof(T) + kCacheLine - 1) / kCacheLine * kCacheLine; }
  friend bool operator==(const CacheLineAllocator&, const CacheLineAllocator&) { return true; }
};

// A vector on lines of its own, for the buffers of parallel workers.
template <class T>
using CacheLineVector = std::vector<T, CacheLineAllocator<T>>;

}  // namespace fdtess
