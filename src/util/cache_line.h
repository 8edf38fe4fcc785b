#pragma once
#include <cstddef>

namespace fdtess {

// The span of memory that two threads writing at once must not share (x86-64 and most ARM
// cores): data on one line would pass between the cores at every write (false sharing). Not
// std::hardware_destructive_interference_size, which GCC warns may differ between compilers.
inline constexpr std::size_t kCacheLine = 64;

}  // namespace fdtess
