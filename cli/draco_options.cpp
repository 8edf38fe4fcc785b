#include "draco_options.h"

#include <string>

#include "out/draco_chunks.h"
#include "out/draco_writer.h"
#include "util/error.h"

namespace fdtess::cli {

void add_draco_options(CLI::App& app, DracoFlags& flags) {
  const std::string group = "Draco compression (glb, gltf)";
  app.add_flag("--draco", flags.enabled,
               "Compress the mesh with KHR_draco_mesh_compression, in chunks of at most "
               "--draco-chunk vertices, each a primitive")
      ->group(group);
  app.add_option("--draco-chunk", flags.chunk_vertices,
                 "Most vertices a Draco chunk holds; bounds the memory a run needs")
      ->check(CLI::Range(kMinChunkVertices, std::uint64_t{0xFFFFFFFF}))
      ->capture_default_str()
      ->group(group);
  app.add_option("--draco-position-bits", flags.position_bits,
                 "Quantization bits of POSITION, on one grid over the whole surface")
      ->check(CLI::Range(1, kMaxDracoQuantizationBits))
      ->capture_default_str()
      ->group(group);
  app.add_option("--draco-normal-bits", flags.normal_bits, "Quantization bits of NORMAL")
      ->check(CLI::Range(1, kMaxDracoQuantizationBits))
      ->capture_default_str()
      ->group(group);
  app.add_option("--draco-uv-bits", flags.uv_bits, "Quantization bits of TEXCOORD_0")
      ->check(CLI::Range(1, kMaxDracoQuantizationBits))
      ->capture_default_str()
      ->group(group);
  app.add_option("--draco-level", flags.level,
                 "Compression level, 0 (fastest) to 10 (smallest), as draco_encoder's -cl")
      ->check(CLI::Range(0, kMaxDracoLevel))
      ->capture_default_str()
      ->group(group);
}

void apply_draco_options(const DracoFlags& flags, WriteOptions& write) {
  if (!flags.enabled) return;
  if (write.format != OutputFormat::kGlb && write.format != OutputFormat::kGltf)
    throw UsageError(std::string("--draco needs glb or gltf output, not ") +
                     output_format_name(write.format));
  DracoOptions d;
  d.position_bits = flags.position_bits;
  d.normal_bits = flags.normal_bits;
  d.uv_bits = flags.uv_bits;
  d.level = flags.level;
  d.chunk_vertices = flags.chunk_vertices;
  write.draco = d;
}

}  // namespace fdtess::cli
