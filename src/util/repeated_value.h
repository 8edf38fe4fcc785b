#pragma once
// Whether a short list names one thing twice: a face's corners, which must be distinct
// vertices (the OBJ reader, which names the vertex in its message, and the mesh builder).
#include <algorithm>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace fdtess {

// A value that occurs more than once in `values`, or none. Up to kPairwiseRepeatCheck values
// (every face of an ordinary mesh) are compared pair by pair, with no allocation, and the
// first value that occurs again later is given; longer lists are sorted in a copy, and the
// smallest repeated value is given.
inline constexpr std::size_t kPairwiseRepeatCheck = 16;

inline std::optional<std::uint32_t> repeated_value(std::span<const std::uint32_t> values) {
  if (values.size() <= kPairwiseRepeatCheck) {
    for (std::size_t i = 0; i < values.size(); ++i)
      for (std::size_t j = i + 1; j < values.size(); ++j)
        if (values[i] == values[j]) return values[i];
    return std::nullopt;
  }
  std::vector<std::uint32_t> sorted(values.begin(), values.end());
  std::sort(sorted.begin(), sorted.end());
  const auto it = std::adjacent_find(sorted.begin(), sorted.end());
  if (it == sorted.end()) return std::nullopt;
  return *it;
}

}  // namespace fdtess
