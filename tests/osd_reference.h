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
// Texture coordinates (Options::uv other than kNone, on a soup with uvs) are one face-varying
// channel: PrimvarRefiner::InterpolateFaceVarying level by level, then LimitFaceVarying at
// level r, under Sdc's FVarLinearInterpolation for the mode (subd/uv_mode.h). Where a value's
// face-varying topology matches its vertex's, LimitFaceVarying applies the vertex's limit mask;
// elsewhere the value is a corner (kept as interpolated, which includes a value still
// semi-sharp at level r: its limit then depends on r, as a semi-sharp vertex's position does)
// or a crease (1/6, 2/3, 1/6 along the UV boundary). Corrected: that crease rule's weights
// are float constants in OpenSubdiv, which sum to 1 + 3e-8; the reference applies the exact
// ones (osd_reference.cpp, UvLimit).
// A lattice point on a UV seam is one vertex but two face-varying values, one per side:
// uv_value() is per (sub-)face.
//
// Lattice labels, for a depth r (lattice_size() N):
//   - all-quad base mesh: sample (i, j) of base face f, sub-face -1, is at (u, v) = (i/N, j/N)
//     with N = 2^r, corner 0 of the face at (0,0), corner 1 at (1,0), corner 2 at (1,1),
//     corner 3 at (0,1), corners in the face's vertex order.
//   - otherwise the mesh is first subdivided once; base face f of size n has sub-faces
//     k = 0..n-1, sub-face k being Far's level-1 child face k of f, with the child of vertex
//     k at (0,0), the child of edge k (vertex k to k+1) at (1,0), the face centre at (1,1)
//     and the child of edge k-1 at (0,1). Sample (i, j) is at (i/N, j/N), N = 2^(r-1).
#include <cassert>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "io/polygon_soup.h"
#include "subd/uv_mode.h"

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
  // The limit texture coordinate of the face-varying value the sample is in its (sub-)face;
  // (0,0) when the reference has no texture coordinates.
  Vec2d uv{};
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
    // How texture coordinates are subdivided; kNone, or a soup without uvs, leaves them out.
    UvMode uv = UvMode::kNone;
  };

  // Refines `soup` and evaluates every lattice sample. Throws std::invalid_argument for a
  // depth out of range or texture-coordinate indices that do not fit the soup,
  // std::runtime_error when OpenSubdiv rejects the topology.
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

  // Whether the samples carry texture coordinates (Options::uv set and the soup has uvs).
  bool has_uvs() const { return !uv_value_.empty(); }
  // The level-r face-varying value that sample (i, j) is in this (sub-)face: equal indices
  // mean the same limit UV. Across a UV seam the faces on either side have different values
  // at the same vertex(). Requires has_uvs().
  int uv_value(int face, int subface, int i, int j) const {
    assert(has_uvs());
    return uv_value_[index(face, subface, i, j)];
  }
  // Number of level-r face-varying values (the range of uv_value()); 0 without uvs.
  int uv_values() const { return level_uv_values_; }

  // The axis-aligned bounding box of the base control points: (min, max).
  std::pair<Vec3d, Vec3d> bounding_box() const { return bbox_; }

 private:
  std::size_t index(int face, int subface, int i, int j) const;

  bool all_quads_ = true;
  int depth_ = 0;
  int n_ = 1;
  int level_vertices_ = 0;
  int level_uv_values_ = 0;
  // Lattice block b holds one (sub-)face; base face f owns blocks
  // [block_offset_[f], block_offset_[f+1]).
  std::vector<int> block_offset_;
  std::vector<LimitSample> samples_;
  std::vector<std::int32_t> vertex_;
  std::vector<std::int32_t> uv_value_;  // per sample, like vertex_; empty without uvs
  std::pair<Vec3d, Vec3d> bbox_{};
};

}  // namespace fdtess::testing
