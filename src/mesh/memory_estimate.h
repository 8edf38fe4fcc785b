#pragma once
// How much memory a tessellation run needs, predicted from the input's size alone, so that a
// caller (or a test) can tell a run that stays within its budget from one that leaks or
// balloons. The tessellator itself needs a bounded amount whatever the depth; what grows is
// what is held for the whole run: the input as read, the control mesh and the quad mesh.
// The coefficients are fitted to measured peaks (docs/RELIABILITY.md, "Memory").
#include <cstdint>

#include "io/polygon_soup.h"

namespace fdtess {

struct MemoryEstimateInput {
  std::uint64_t vertices = 0;
  std::uint64_t faces = 0;
  std::uint64_t corners = 0;            // face corners, summed over faces
  std::uint64_t whole_file_bytes = 0;   // an input read whole into memory (glTF); 0 for OBJ
  bool refined = false;                 // a non-quad face makes one global Catmull-Clark step
  bool uvs = false;                     // texture coordinates: the UV mesh is built too
  int threads = 1;
};

// The inputs of the estimate for a soup as read (whole_file_bytes is the caller's to set).
MemoryEstimateInput memory_estimate_input(const PolygonSoup& soup, int threads);

// The predicted peak resident set of `fdtess tessellate`, in bytes.
std::uint64_t predicted_peak_bytes(const MemoryEstimateInput& input);

}  // namespace fdtess
