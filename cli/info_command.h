#pragma once
// `fdtess info`: reads a control mesh and prints its topology (src/mesh/topology_report.h),
// as a readable block or as one JSON object.
//
// A soup that is not a manifold surface is still reported, with exit status 0: info is the
// diagnostic tool, so it prints the counts the soup's own analysis can give, lists the
// non-manifold findings and leaves the facts that need a mesh null. Only an input that cannot be
// read at all is an error (exit 1).
#include <optional>
#include <string>

#include "io/polygon_soup.h"

namespace fdtess::cli {

struct InfoOptions {
  std::string input;               // a path, or "-" for standard input
  std::string input_format;        // "", "obj", "gltf" or "glb"
  bool json = false;
  std::optional<int> depth;        // also count the output at this depth
  std::optional<BoundaryMode> boundary;
};

// Deepest depth info counts: 2^30 quads per side keeps N^2 per face inside 64 bits.
inline constexpr int kMaxInfoDepth = 30;

// Runs `info` and prints to standard output. Returns the exit code; throws InputError,
// UsageError or OutputError.
int run_info(const InfoOptions& options);

}  // namespace fdtess::cli
