#pragma once
// `fdtess tessellate`: reads a control mesh, tessellates its limit surface and streams the result
// to a .glb, .gltf (+ .bin), .obj or .ply file or to standard output (src/out/mesh_writer.h).
#include <optional>
#include <string>

#include "draco_options.h"
#include "io/polygon_soup.h"
#include "subd/crease.h"
#include "subd/uv_mode.h"
#include "out/mesh_writer.h"
#include "progress_bar.h"

namespace fdtess::cli {

// The depth when -d is not given: 8 x 8 quads per face, smooth at a glance and still small.
inline constexpr int kDefaultTessellateDepth = 3;
// Most threads -j takes: far more than any machine this runs on has cores.
inline constexpr int kMaxThreads = 256;

struct TessellateOptions {
  std::string input;         // a path, or "-" for standard input
  std::string output;        // a path, or "-" for standard output
  std::string format;        // "", "glb", "gltf", "obj" or "ply"; "" = from the output's name
  std::string input_format;  // "", "obj", "gltf" or "glb"
  int depth = kDefaultTessellateDepth;
  std::optional<BoundaryMode> boundary;  // unset: the file's tag, else edge-and-corner
  std::optional<CreaseMethod> crease_method;  // unset: the file's creasemethod tag, else uniform
  UvMode uv = UvMode::kBoundaries;       // how texture coordinates are subdivided; kNone drops them
  bool triangles = false;                // OBJ and PLY: triangles instead of quads
  bool stats = false;                    // one JSON line on standard error at the end
  bool quiet = false;                    // no warnings
  int threads = 1;                       // tessellation threads; the output is the same for all
  bool allow_external_paths = false;     // glTF buffers outside the input's folder
  std::uint64_t max_output_bytes = kDefaultMaxOutputBytes;  // refuse a larger predicted output
  bool verbose = false;                  // a line on stderr per stage
  ProgressMode progress = ProgressMode::kAuto;  // a bar over the faces written
  DracoFlags draco;                      // --draco and its settings (glb and gltf only)
  bool copy_images = false;              // asset conversion: copy image files beside the output
  bool single_mesh = false;              // glTF input: one merged mesh instead of the asset
};

// Runs `tessellate`. Returns the exit code; throws InputError, UsageError or OutputError. A reader
// that closed the output (EPIPE) ends the run with kOutputError and no message; SIGINT or SIGTERM
// while writing removes the partial output and returns kInterrupted.
int run_tessellate(const TessellateOptions& options);

// The process's peak resident memory so far, for --stats.
std::uint64_t peak_rss_bytes();

// Whether `tessellate` converts the input as an asset (cli/asset_run.cpp): a glTF or GLB input
// (by --input-format, the extension or the content) to glb or gltf output, unless --draco or
// --single-mesh asks for one merged mesh.
bool converts_asset(const TessellateOptions& options, OutputFormat format);

// `tessellate` for an asset (src/asset/asset_conversion.h). Returns the exit code as
// run_tessellate does.
int run_asset_conversion(const TessellateOptions& options, OutputFormat format);

// Whether an OBJ read as `soup` is converted as an asset (asset/obj_asset.h): it has
// materials and goes to glb or gltf, not merged by --single-mesh or --draco.
bool converts_obj_asset(const TessellateOptions& options, OutputFormat format, const PolygonSoup& soup);
// Converts the OBJ soup as an asset; as run_asset_conversion.
int run_obj_asset_conversion(const TessellateOptions& options, OutputFormat format, const PolygonSoup& soup);

}  // namespace fdtess::cli
