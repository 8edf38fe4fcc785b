#pragma once
// The GLB container's fixed numbers (glTF 2.0, 4.4) and glTF's index limits, shared by every
// writer of GLB: the single-mesh, Draco and asset writers.
#include <cstdint>

namespace fdtess::glb {

inline constexpr std::uint32_t kMagic = 0x46546C67;      // "glTF"
inline constexpr std::uint32_t kVersion = 2;
inline constexpr std::uint32_t kChunkJson = 0x4E4F534A;  // "JSON"
inline constexpr std::uint32_t kChunkBin = 0x004E4942;   // "BIN\0"
inline constexpr std::uint64_t kHeaderBytes = 12, kChunkHeaderBytes = 8;
// Index values glTF reserves (primitive restart): every index must be below them.
inline constexpr std::uint64_t kMaxUint16Vertices = 0xFFFF, kMaxUint32Vertices = 0xFFFFFFFFull;

}  // namespace fdtess::glb
