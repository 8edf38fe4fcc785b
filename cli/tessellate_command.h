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
};

// Runs `tessellate`. Returns the exit code; throws InputError, UsageError or OutputError. A reader
// that closed the output (EPIPE) ends the run with kOutputError and no message; SIGINT or SIGTERM
// while writing removes the partial output and returns kInterrupted.
int run_tessellate(const TessellateOptions& options);

}  // namespace fdtess::cli
