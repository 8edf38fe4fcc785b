#pragma once
// Shared helpers of the tessellator tests: load a bundled mesh, collect a tessellation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include <CGAL/boost/graph/iterator.h>

#include "io/obj_reader.h"
#include "mesh/control_mesh.h"
#include "subd/quad_mesh.h"
#include "tess/gather.h"
#include "tess/tessellator.h"

namespace fdtess::testing {

inline std::string source_path(const std::string& relative) {
  return std::string(FDTESS_SOURCE_DIR) + "/" + relative;
}

inline ControlMesh load_mesh(const std::string& relative) {
  return build_control_mesh(read_obj_file(source_path(relative)));
}

// What corner `k` of quad-mesh face `f` is, for the comparisons with OpenSubdiv: extraordinary
// where the surface is not a B-spline there (smooth rules only; creases are the caller's).
struct CornerKind {
  bool extraordinary = false;
  bool interior_valence2 = false;  // the limit normal's sign is undefined there
};

// The faces of a mesh that the regular fast path (gather_interior_regular) does not take.
inline std::vector<std::uint32_t> irregular_faces(const QuadMesh& quads) {
  NeighbourhoodGatherer gatherer(quads);
  ControlGrid grid;
  std::vector<std::uint32_t> faces;
  for (std::uint32_t f = 0; f < quads.mesh.num_faces(); ++f)
    if (!gatherer.gather_interior_regular(FaceIndex(f), grid)) faces.push_back(f);
  return faces;
}

inline CornerKind corner_kind(const QuadMesh& q, FaceIndex f, int k, BoundaryMode mode) {
  const SurfaceMesh& m = q.mesh;
  HalfedgeIndex h = q.first_halfedge[f];
  for (int s = 0; s < k; ++s) h = m.next(h);
  const VertexIndex v = m.source(h);
  int faces = 0;
  bool boundary = false;
  for (HalfedgeIndex g : CGAL::halfedges_around_target(m.halfedge(v), m)) {
    if (m.is_border(g)) boundary = true;
    else ++faces;
  }
  if (!boundary) return {faces != 4, faces == 2};
  return {!(faces == 2 || (faces == 1 && mode == BoundaryMode::kEdgeAndCorner)), false};
}

// Which corner of an N x N lattice (i, j) is, or -1.
inline int corner_of(int i, int j, int n) {
  if (i == 0 && j == 0) return 0;
  if (i == n && j == 0) return 1;
  if (i == n && j == n) return 2;
  if (i == 0 && j == n) return 3;
  return -1;
}

// Levels until the last semi-sharp value has decayed: sharpness falls by at least 1 per level
// under both methods, so ceil of the largest finite value.
inline int decay_levels(const PolygonSoup& soup) {
  float most = 0;
  for (const CreaseTag& c : soup.creases)
    if (c.sharpness < 10.0f) most = std::max(most, c.sharpness);
  for (const CornerTag& c : soup.corners)
    if (c.sharpness < 10.0f) most = std::max(most, c.sharpness);
  return static_cast<int>(std::ceil(most));
}

// The six face-varying modes that OpenSubdiv has, as a test parameter, and their test names.
inline auto all_fvar_modes() {
  return ::testing::Values(UvMode::kLinear, UvMode::kBoundaries, UvMode::kCornersOnly, UvMode::kCornersPlus1,
                           UvMode::kCornersPlus2, UvMode::kSmooth);
}
inline std::string uv_mode_test_name(const ::testing::TestParamInfo<UvMode>& info) {
  std::string name = uv_mode_name(info.param);
  for (char& c : name)
    if (c == '-') c = '_';
  return name;
}

struct CollectedSample {
  Vec3r position, normal;
  Vec2r uv;
  bool has_uv = false;
};

// Keeps every sample, keyed by (face, i, j), and checks the sink contract on the way.
class CollectingSink : public SampleSink {
 public:
  void begin_face(std::uint32_t face, int size) override {
    face_ = face;
    size_ = size;
    next_row_ = 0;
    next_i_ = 0;
  }
  void samples(const SampleSpan& s) override {
    if (s.face != face_) order_errors++;
    if (s.row != next_row_) {
      if (s.row == next_row_ + 1 && next_i_ == size_ + 1) {
        ++next_row_;
        next_i_ = 0;
      } else {
        order_errors++;
      }
    }
    if (s.first != next_i_) order_errors++;
    next_i_ = s.first + s.count;
    next_row_ = s.row;
    for (int k = 0; k < s.count; ++k) {
      CollectedSample c{s.positions[k], s.normals ? s.normals[k] : Vec3r{}, s.uvs ? s.uvs[k] : Vec2r{},
                        s.uvs != nullptr};
      samples_[{s.face, s.first + k, s.row}] = c;
    }
  }
  void end_face(std::uint32_t) override {
    if (next_row_ != size_ || next_i_ != size_ + 1) order_errors++;
  }

  const std::map<std::tuple<std::uint32_t, int, int>, CollectedSample>& all() const { return samples_; }
  int order_errors = 0;

 private:
  std::uint32_t face_ = 0;
  int size_ = 0, next_row_ = 0, next_i_ = 0;
  std::map<std::tuple<std::uint32_t, int, int>, CollectedSample> samples_;
};

}  // namespace fdtess::testing
