#pragma once
// Where the tessellator's samples go, as they are produced. The tessellator knows nothing of
// output formats and a sink nothing of how samples were computed (STYLE.md habit 3).
#include <cstdint>

#include "util/vec3.h"

namespace fdtess {

// A run of consecutive samples of one lattice row of one face of the quad mesh: lattice points
// (first .. first+count-1, row). A face's lattice has (size+1)^2 points, i along the face's
// edge from corner 0 to corner 1, j from corner 0 to corner 3. Samples on the face's border are
// included; which face writes a shared sample is the writer's choice. With texture
// coordinates, a sample on a UV seam has one value per side: faces then share samples as
// Tessellator::welding_mesh() says, and the sides of a seam carry identical positions.
struct SampleSpan {
  std::uint32_t face = 0;
  int row = 0;
  int first = 0;
  int count = 0;
  const Vec3r* positions = nullptr;
  const Vec3r* normals = nullptr;  // unit; null when normals were not requested
  const Vec2r* uvs = nullptr;      // texture coordinates; null when the run has none
  // The producer's promise that every normal came from a positive, finite length, so that
  // none is zero (float_vertex then has no zero normal to replace, and need not look).
  bool unit_normals = false;
};

// The lattice position of parameter t (0..n) along edge k of a face, in that face's frame:
// edge k runs from corner k to corner k+1.
inline void edge_point(int k, int t, int n, int& i, int& j) {
  switch (k) {
    case 0: i = t, j = 0; break;
    case 1: i = n, j = t; break;
    case 2: i = n - t, j = n; break;
    default: i = 0, j = n - t; break;
  }
}

class SampleSink {
 public:
  virtual ~SampleSink() = default;
  // Called once per face before its rows; size = quads per side of the face lattice.
  virtual void begin_face(std::uint32_t /*face*/, int /*size*/) {}
  // Rows come in order j = 0..size; within a row, spans come in increasing i and cover it.
  virtual void samples(const SampleSpan& span) = 0;
  virtual void end_face(std::uint32_t /*face*/) {}
};

}  // namespace fdtess
