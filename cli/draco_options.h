#pragma once
// The Draco options of `tessellate` and `batch`: --draco and its quantization, level and chunk
// size (src/out/draco_writer.h), named after gltf-transform's and gltfpack's where they match.
#include <CLI/CLI.hpp>
#include <cstdint>

#include "out/mesh_writer.h"

namespace fdtess::cli {

struct DracoFlags {
  bool enabled = false;
  int position_bits = 14, normal_bits = 10, uv_bits = 12, level = 7;
  std::uint64_t chunk_vertices = std::uint64_t{1} << 20;
};

// Adds --draco, --draco-chunk, --draco-position-bits, --draco-normal-bits, --draco-uv-bits,
// --draco-level (with CLI11 range checks) to `app`.
void add_draco_options(CLI::App& app, DracoFlags& flags);

// Sets write.draco when flags.enabled; throws UsageError (src/util/error.h) if the format is
// not glb/gltf.
void apply_draco_options(const DracoFlags& flags, WriteOptions& write);

}  // namespace fdtess::cli
