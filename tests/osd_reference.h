#pragma once
// The reference surface our tests compare against: OpenSubdiv's exact Catmull-Clark limit
// at the sample lattice of each face, labelled the way the tessellator labels its samples.
//
// How it is exact: Far refines the whole mesh uniformly to the depth r, PrimvarRefiner
// interpolates the control points level by level, and PrimvarRefiner::Limit() applies the
// limit masks (Sdc::Scheme<SCHEME_CATMARK>) at every level-r vertex. Every lattice point is a
// level-r vertex, so it gets the true limit position, extraordinary or not. (Bfr and the
// adaptive patch tables approximate the surface near extraordinary vertices unless their
// isolation level reaches the depth.) The normal is cross(tan1, tan2) of Limit()'s tangents,
// whose masks are exact eigenvectors except at a smooth boundary vertex of three or more
// faces: there Limit()'s normal depends on the level it is taken at, so the reference
// subdivides that vertex's ring further instead (osd_reference.cpp, boundary_normal()).
// Not corrected (OpenSubdiv's own values are kept): crease vertices other than plain
// boundaries when with_creases is on, and interior vertices of valence 2, which Sdc treats
// as corners.
//
// Lattice labels, for a depth r (lattice_size() N):
//   - all-quad base mesh: sample (i, j) of base face f, sub-face -1, is at (u, v) = (i/N, j/N)
//     with N = 2^r, corner 0 of the face at (0,0), corner 1 at (1,0), corner 2 at (1,1),
//     corner 3 at (0,1), corners in the face's vertex order.
//   - otherwise the mesh is first subdivided once; base face f of size n has sub-faces
//     k = 0..n-1, sub-face k being Far's level-1 child face k of f, with the child of vertex
//     k at (0,0), the child of edge k (vertex k to k+1) at (1,0), the face centre at (1,1)
//     and the child of edge k-1 at (0,1). Sample (i, j) is at (i/N, j/N), N = 2^(r-1).
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "io/polygon_soup.h"

namespace fdtess::testing {

struct LimitSample {
  Vec3d position;  // the limit position
  // The unit limit normal, oriented with the face winding: for a face whose corners run
  // counter-clockwise seen from outside, it points outside, i.e. it agrees in sign with
  // cross(dS/du, dS/dv) for the (sub-)face's u and v. It is (0,0,0) where the two limit
  // tangents are parallel (an interior vertex of valence 2 can do that).
  Vec3d normal;
  // True where the level-r vertex is an interior Crease or a Corner (other than a boundary
  // corner of one face): the surface has a normal per side or per face there, and `normal` is
  // Sdc's, that of one of them.
  bool sharp = false;
  // No du/dv: Limit()'s tangents are not the lattice's parametric derivatives (see
  // osd_reference.cpp).
};

class OsdReference {
 public:
  // Deepest refinement accepted: each level multiplies the vertex count by 4, and level 10
  // of a 32-face mesh already holds ~34M vertices.
  static constexpr int kMaxDepth = 10;

  struct Options {
    int depth = 0;  // r; at least 1 when the mesh has a non-quad face
    BoundaryMode boundary = BoundaryMode::kEdgeAndCorner;
    // Feed soup.creases, soup.corners and soup.crease_method to OpenSubdiv. Off: every edge
    // and vertex is smooth (boundaries still follow `boundary`).
    bool with_creases = false;
  };

  // Refines `soup` and evaluates every lattice sample. Throws std::invalid_argument for a
  // depth out of range, std::runtime_error when OpenSubdiv rejects the topology.
  OsdReference(const PolygonSoup& soup, const Options& options);
  OsdReference(const PolygonSoup& soup, int depth, BoundaryMode boundary)
      : OsdReference(soup, Options{depth, boundary, false}) {}

  bool all_quads() const { return all_quads_; }
  int depth() const { return depth_; }
  int faces() const { return static_cast<int>(block_offset_.size()) - 1; }
  // Sub-faces of base face f: 0 for an all-quad mesh (use sub-face -1), else f's size.
  int subfaces(int face) const {
    return all_quads_ ? 0 : block_offset_[face + 1] - block_offset_[face];
  }
  // N: samples per side minus one, 2^r for an all-quad mesh and 2^(r-1) otherwise.
  int lattice_size() const { return n_; }

  // Sample (i, j), 0 <= i, j <= N, of sub-face `subface` of base face `face`
  // (subface -1 for an all-quad mesh).
  const LimitSample& at(int face, int subface, int i, int j) const {
    return samples_[index(face, subface, i, j)];
  }
  // All (N+1)^2 samples of one (sub-)face, row-major in j: sample (i, j) is element
  // j*(N+1) + i.
  std::span<const LimitSample> samples(int face, int subface) const;
  // The Far level-r vertex that sample (i, j) is: equal indices mean the same limit point.
  int vertex(int face, int subface, int i, int j) const {
    return vertex_[index(face, subface, i, j)];
  }
  // Number of level-r vertices (the range of vertex()).
  int vertices() const { return level_vertices_; }

  // The axis-aligned bounding box of the base control points: (min, max).
  std::pair<Vec3d, Vec3d> bounding_box() const { return bbox_; }

 private:
  std::size_t index(int face, int subface, int i, int j) const;

  bool all_quads_ = true;
  int depth_ = 0;
  int n_ = 1;
  int level_vertices_ = 0;
  // Lattice block b holds one (sub-)face; base face f owns blocks
  // [block_offset_[f], block_offset_[f+1]).
  std::vector<int> block_offset_;
  std::vector<LimitSample> samples_;
  std::vector<std::int32_t> vertex_;
  std::pair<Vec3d, Vec3d> bbox_{};
};

}  // namespace fdtess::testing
