// OpenSubdiv reference lattice: uniform refinement + limit masks (see osd_reference.h).
//
// Orientation of the normal: Vtr orders the edges and faces around a manifold vertex counter-
// clockwise with the face winding, edge 0 being the outgoing edge of face 0 and edge 1 its
// incoming one (Vtr::Level::orderVertexFacesAndEdges; a boundary vertex starts at its leading
// boundary edge). Sdc's Catmark tangent masks then give tan1 along edge 0 and tan2 along edge 1
// (smooth and corner rules) or tan1 along the leading crease edge and tan2 pointing into the
// surface (crease rule), so cross(tan1, tan2) points to the side from which the faces are
// counter-clockwise. The lattice u and v run along a (sub-)face's edges in its winding order,
// so this normal agrees with cross(dS/du, dS/dv).
//
// Why no du/dv: Limit()'s tangents are not the lattice's parametric derivatives. Their
// directions follow each vertex's first edges, and their scale depends on the rule (12x the
// derivative per level-r edge at a smooth regular vertex, 1x along a boundary, arbitrary at
// an extraordinary vertex, where the face parameterisation is singular).
#include "osd_reference.h"

#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>

namespace fdtess::testing {
namespace {

namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;
using Far::Index;

// A primvar for Far's interpolation templates.
struct Point {
  Vec3d p;
  void Clear() { p = {0, 0, 0}; }
  void AddWithWeight(const Point& src, double w) {
    p[0] += w * src.p[0];
    p[1] += w * src.p[1];
    p[2] += w * src.p[2];
  }
};

// A texture coordinate for Far's face-varying interpolation.
struct Uv {
  Vec2d uv;
  void Clear() { uv = {0, 0}; }
  void AddWithWeight(const Uv& src, double w) {
    uv[0] += w * src.uv[0];
    uv[1] += w * src.uv[1];
  }
};

// LimitFaceVarying's destination. Its crease rule for a value off the vertex's topology (a UV
// boundary inside the mesh) weighs with float constants, 1.0f/6.0f and 2.0f/3.0f, even in
// PrimvarRefinerReal<double>: they sum to 1 + 3e-8, shifting a UV of 1 by 3e-8. They are put
// back to the exact weights here. Sdc's own masks are computed in double and never equal those
// float values.
struct UvLimit {
  Vec2d uv;
  void Clear() { uv = {0, 0}; }
  void AddWithWeight(const Uv& src, double w) {
    if (w == static_cast<double>(1.0f / 6.0f)) w = 1.0 / 6.0;
    if (w == static_cast<double>(2.0f / 3.0f)) w = 2.0 / 3.0;
    uv[0] += w * src.uv[0];
    uv[1] += w * src.uv[1];
  }
};

// Lattice coordinates of the corners of a face's (u, v) frame, in corner order.
constexpr int kCornerU[4] = {0, 1, 1, 0};
constexpr int kCornerV[4] = {0, 0, 1, 1};

void check(bool ok, const char* what) {
  if (!ok) throw std::logic_error(std::string("OsdReference: ") + what);
}

bool uses_uvs(const PolygonSoup& soup, const OsdReference::Options& options) {
  return options.uv != UvMode::kNone && !soup.uvs.empty();
}

Sdc::Options::FVarLinearInterpolation fvar_interpolation(UvMode mode) {
  switch (mode) {
    case UvMode::kNone:
    case UvMode::kLinear: return Sdc::Options::FVAR_LINEAR_ALL;
    case UvMode::kBoundaries: return Sdc::Options::FVAR_LINEAR_BOUNDARIES;
    case UvMode::kCornersOnly: return Sdc::Options::FVAR_LINEAR_CORNERS_ONLY;
    case UvMode::kCornersPlus1: return Sdc::Options::FVAR_LINEAR_CORNERS_PLUS1;
    case UvMode::kCornersPlus2: return Sdc::Options::FVAR_LINEAR_CORNERS_PLUS2;
    case UvMode::kSmooth: return Sdc::Options::FVAR_LINEAR_NONE;
  }
  return Sdc::Options::FVAR_LINEAR_ALL;
}

std::unique_ptr<Far::TopologyRefiner> make_refiner(const PolygonSoup& soup,
                                                   const OsdReference::Options& options) {
  Far::TopologyDescriptor desc;
  std::vector<int> sizes(soup.faces());
  for (std::size_t f = 0; f < soup.faces(); ++f) sizes[f] = static_cast<int>(soup.face_size(f));
  std::vector<Index> indices(soup.face_vertices.begin(), soup.face_vertices.end());
  desc.numVertices = static_cast<int>(soup.positions.size());
  desc.numFaces = static_cast<int>(soup.faces());
  desc.numVertsPerFace = sizes.data();
  desc.vertIndicesPerFace = indices.data();

  Sdc::Options sdc;
  sdc.SetVtxBoundaryInterpolation(options.boundary == BoundaryMode::kEdgeOnly
                                      ? Sdc::Options::VTX_BOUNDARY_EDGE_ONLY
                                      : Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);

  // Kept alive until Create() has copied them.
  std::vector<Index> crease_pairs, corner_vertices;
  std::vector<float> crease_weights, corner_weights;
  if (options.with_creases) {
    for (const CreaseTag& c : soup.creases) {
      crease_pairs.push_back(static_cast<Index>(c.v0));
      crease_pairs.push_back(static_cast<Index>(c.v1));
      crease_weights.push_back(c.sharpness);
    }
    for (const CornerTag& c : soup.corners) {
      corner_vertices.push_back(static_cast<Index>(c.vertex));
      corner_weights.push_back(c.sharpness);
    }
    desc.numCreases = static_cast<int>(crease_weights.size());
    desc.creaseVertexIndexPairs = crease_pairs.data();
    desc.creaseWeights = crease_weights.data();
    desc.numCorners = static_cast<int>(corner_weights.size());
    desc.cornerVertexIndices = corner_vertices.data();
    desc.cornerWeights = corner_weights.data();
    if (soup.crease_method == "chaikin") sdc.SetCreasingMethod(Sdc::Options::CREASE_CHAIKIN);
  }

  // Channel 0: the texture coordinates, one value index per face corner.
  std::vector<Index> uv_indices;
  Far::TopologyDescriptor::FVarChannel uv_channel;
  if (uses_uvs(soup, options)) {
    uv_indices.assign(soup.corner_uv.begin(), soup.corner_uv.end());
    uv_channel.numValues = static_cast<int>(soup.uvs.size());
    uv_channel.valueIndices = uv_indices.data();
    desc.numFVarChannels = 1;
    desc.fvarChannels = &uv_channel;
    sdc.SetFVarLinearInterpolation(fvar_interpolation(options.uv));
  }

  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  std::unique_ptr<Far::TopologyRefiner> refiner(
      Factory::Create(desc, Factory::Options(Sdc::SCHEME_CATMARK, sdc)));
  if (!refiner) throw std::runtime_error("OsdReference: OpenSubdiv rejected the topology");
  if (options.depth > 0) {
    Far::TopologyRefiner::UniformOptions uniform(options.depth);
    uniform.fullTopologyInLastLevel = true;  // Limit() needs the last level's vertex rings
    refiner->RefineUniform(uniform);
  }
  return refiner;
}

Vec3d cross(const Vec3d& a, const Vec3d& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

Vec3d unit_or_zero(const Vec3d& a) {
  const double len = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  return len > 0 ? Vec3d{a[0] / len, a[1] / len, a[2] / len} : Vec3d{0, 0, 0};
}

// The 1-ring of a smooth boundary vertex: the vertex, its edge neighbours e[0..k] from the
// leading to the trailing boundary edge, and the far corners f[0..k-1] of its k quads (quad i
// lies between edges i and i+1).
struct BoundaryRing {
  Vec3d v;
  std::vector<Vec3d> e, f;
};

// One Catmull-Clark step of the ring with OpenSubdiv's rules for a boundary vertex whose
// interior edges are smooth: the crease rule at the vertex, midpoints on the boundary edges,
// the smooth rule on the interior edges.
void subdivide(BoundaryRing& r) {
  const std::size_t k = r.f.size();
  std::vector<Vec3d> face(k), edge(k + 1);
  for (std::size_t i = 0; i < k; ++i)
    for (int c = 0; c < 3; ++c)
      face[i][c] = 0.25 * (r.v[c] + r.e[i][c] + r.e[i + 1][c] + r.f[i][c]);
  for (int c = 0; c < 3; ++c) {
    edge[0][c] = 0.5 * (r.v[c] + r.e[0][c]);
    edge[k][c] = 0.5 * (r.v[c] + r.e[k][c]);
    for (std::size_t i = 1; i < k; ++i)
      edge[i][c] = 0.25 * (r.v[c] + r.e[i][c] + face[i - 1][c] + face[i][c]);
    r.v[c] = 0.75 * r.v[c] + 0.125 * (r.e[0][c] + r.e[k][c]);
  }
  r.e.swap(edge);
  r.f.swap(face);
}

// Ring subdivisions for the boundary normal: the direction error shrinks by ~0.4 per step for
// every number of faces (measured for 2 to 16), so 48 steps take any start below rounding.
constexpr int kBoundaryRingSteps = 48;

// The unit normal at a smooth boundary vertex with three or more faces. There Sdc's crease
// tangent mask (Biermann et al.'s formula) is not an eigenvector of the boundary rules
// OpenSubdiv applies, so Limit()'s normal depends on the level it is taken at (off by ~7e-3
// at level 1 in the self-tests, the error shrinking ~0.4x per level). Instead the ring is
// subdivided about its limit point `limit` until the cross-boundary tangent is its dominant
// eigencomponent; tan1 along the leading edge and tan2 into the surface keep Limit()'s
// orientation.
Vec3d boundary_normal(BoundaryRing r, const Vec3d& limit) {
  const std::size_t k = r.f.size();
  // The limit point is a fixed point of subdivision: work relative to it, and rescale each
  // step so that the shrinking ring stays far from underflow.
  auto transform = [&r](const Vec3d& origin, double scale) {
    auto apply = [&](Vec3d& p) {
      for (int c = 0; c < 3; ++c) p[c] = scale * (p[c] - origin[c]);
    };
    apply(r.v);
    for (Vec3d& p : r.e) apply(p);
    for (Vec3d& p : r.f) apply(p);
  };
  transform(limit, 1);
  for (int step = 0; step < kBoundaryRingSteps; ++step) {
    subdivide(r);
    double size = 0;
    for (const Vec3d& p : r.e)
      size = std::max({size, std::abs(p[0]), std::abs(p[1]), std::abs(p[2])});
    if (size == 0) return {0, 0, 0};
    transform({0, 0, 0}, 1 / size);
  }
  Vec3d tan1, tan2{0, 0, 0};
  for (int c = 0; c < 3; ++c) tan1[c] = r.e[0][c] - r.e[k][c];
  for (std::size_t i = 1; i < k; ++i) {
    const double w = std::sin(std::numbers::pi * static_cast<double>(i) / static_cast<double>(k));
    for (int c = 0; c < 3; ++c) tan2[c] += w * (r.e[i][c] - r.v[c]);
  }
  return unit_or_zero(cross(tan1, tan2));
}

// The vertex's boundary ring at `level`, if it is a boundary vertex of three or more quads
// with smooth interior edges and no vertex sharpness: the case boundary_normal() serves.
bool gather_boundary_ring(const Far::TopologyLevel& level, Index v, const Point* points,
                          BoundaryRing& ring) {
  Far::ConstIndexArray ve = level.GetVertexEdges(v), vf = level.GetVertexFaces(v);
  const int k = vf.size();
  if (k < 3 || ve.size() != k + 1 || level.IsVertexNonManifold(v) ||
      level.GetVertexRule(v) != Sdc::Crease::RULE_CREASE || level.GetVertexSharpness(v) != 0)
    return false;
  for (int i = 1; i < k; ++i)
    if (level.GetEdgeSharpness(ve[i]) != 0) return false;
  Far::ConstLocalIndexArray corner = level.GetVertexFaceLocalIndices(v);
  auto point = [&](Index p) { return points[p].p; };
  ring.v = point(v);
  ring.e.clear();
  ring.f.clear();
  for (int i = 0; i <= k; ++i) {
    Far::ConstIndexArray ev = level.GetEdgeVertices(ve[i]);
    ring.e.push_back(point(ev[0] == v ? ev[1] : ev[0]));
  }
  for (int i = 0; i < k; ++i) {
    Far::ConstIndexArray fv = level.GetFaceVertices(vf[i]);
    Far::ConstIndexArray fe = level.GetFaceEdges(vf[i]);
    if (fv.size() != 4) return false;
    check(fe[corner[i]] == ve[i] && fe[(corner[i] + 3) % 4] == ve[i + 1],
          "vertex ring is not ordered with the face winding");
    ring.f.push_back(point(fv[(corner[i] + 2) % 4]));
  }
  return true;
}

// Limit positions and oriented unit normals of the vertices of the refiner's last level.
struct LastLevelLimit {
  std::vector<Point> position, normal;
  std::vector<std::uint8_t> sharp = {};  // LimitSample::sharp
};

LastLevelLimit limit_of_last_level(const Far::TopologyRefiner& refiner, const PolygonSoup& soup) {
  std::vector<Point> src(soup.positions.size());
  for (std::size_t v = 0; v < src.size(); ++v) src[v].p = soup.positions[v];

  Far::PrimvarRefinerReal<double> primvar(refiner);
  for (int level = 1; level <= refiner.GetMaxLevel(); ++level) {
    std::vector<Point> dst(refiner.GetLevel(level).GetNumVertices());
    Point* out = dst.data();
    primvar.Interpolate(level, src.data(), out);
    src.swap(dst);
  }
  LastLevelLimit limit{std::vector<Point>(src.size()), std::vector<Point>(src.size())};
  std::vector<Point> tan2(src.size());
  Point* pos_out = limit.position.data();
  Point* tan1_out = limit.normal.data();  // turned into the normal below
  Point* tan2_out = tan2.data();
  primvar.Limit(src.data(), pos_out, tan1_out, tan2_out);

  const Far::TopologyLevel& last = refiner.GetLevel(refiner.GetMaxLevel());
  BoundaryRing ring;
  limit.sharp.assign(src.size(), 0);
  for (std::size_t v = 0; v < src.size(); ++v) {
    const auto vi = static_cast<Index>(v);
    const Sdc::Crease::Rule rule = last.GetVertexRule(vi);
    const bool boundary = last.IsVertexBoundary(vi);
    limit.sharp[v] = (rule == Sdc::Crease::RULE_CREASE && !boundary) ||
                     (rule == Sdc::Crease::RULE_CORNER && !(boundary && last.GetVertexFaces(vi).size() == 1));
    Vec3d& normal = limit.normal[v].p;
    if (gather_boundary_ring(last, static_cast<Index>(v), src.data(), ring))
      normal = boundary_normal(ring, limit.position[v].p);
    else
      normal = unit_or_zero(cross(normal, tan2[v].p));
  }
  return limit;
}

// Limit texture coordinates of the face-varying values of the refiner's last level.
std::vector<Vec2d> limit_uv_of_last_level(const Far::TopologyRefiner& refiner,
                                          const PolygonSoup& soup) {
  std::vector<Uv> src(soup.uvs.size());
  for (std::size_t v = 0; v < src.size(); ++v) src[v].uv = soup.uvs[v];
  Far::PrimvarRefinerReal<double> primvar(refiner);
  for (int level = 1; level <= refiner.GetMaxLevel(); ++level) {
    std::vector<Uv> dst(refiner.GetLevel(level).GetNumFVarValues());
    Uv* out = dst.data();
    primvar.InterpolateFaceVarying(level, src.data(), out);
    src.swap(dst);
  }
  std::vector<UvLimit> limit(src.size());
  UvLimit* out = limit.data();
  primvar.LimitFaceVarying(src.data(), out);
  std::vector<Vec2d> uv(limit.size());
  for (std::size_t v = 0; v < uv.size(); ++v) uv[v] = limit[v].uv;
  return uv;
}

// Writes the level-r vertex (and face-varying value, if `out_uv` is given) of every lattice
// point of one (sub-)face by descending the refinement hierarchy: a quad at level l covering
// size x size lattice cells is split into its four child faces, each covering one quadrant,
// until a face covers one cell.
class LatticeFiller {
 public:
  LatticeFiller(const Far::TopologyRefiner& refiner, std::int32_t* out, std::int32_t* out_uv,
                int stride)
      : refiner_(refiner), out_(out), out_uv_(out_uv), stride_(stride) {}

  // `corner[q]` is the position, in face `face`'s vertex list at `level`, of the vertex at
  // corner q of our (u, v) frame. The face covers lattice cells [i0, i0+size) x [j0, j0+size).
  void fill(int level, Index face, const int corner[4], int i0, int j0, int size) {
    const Far::TopologyLevel& parent = refiner_.GetLevel(level);
    Far::ConstIndexArray fv = parent.GetFaceVertices(face);
    check(fv.size() == 4, "lattice face is not a quad");
    if (size == 1) {
      for (int q = 0; q < 4; ++q) {
        // Neighbouring faces share lattice points: they must agree on the vertex.
        std::int32_t& slot = out_[(j0 + kCornerV[q]) * stride_ + i0 + kCornerU[q]];
        check(slot < 0 || slot == fv[corner[q]], "lattice point reached as two vertices");
        slot = fv[corner[q]];
        if (!out_uv_) continue;
        // Inside one (sub-)face the UVs are continuous: one value per lattice point.
        const Index value = parent.GetFaceFVarValues(face)[corner[q]];
        std::int32_t& uv_slot = out_uv_[(j0 + kCornerV[q]) * stride_ + i0 + kCornerU[q]];
        check(uv_slot < 0 || uv_slot == value, "lattice point reached as two UV values");
        uv_slot = value;
      }
      return;
    }
    Far::ConstIndexArray fe = parent.GetFaceEdges(face);
    Far::ConstIndexArray children = parent.GetFaceChildFaces(face);
    // Child vertices at our frame's corners, mid-edges (q to q+1) and centre.
    Index at_corner[4], at_mid[4];
    for (int q = 0; q < 4; ++q) {
      at_corner[q] = parent.GetVertexChildVertex(fv[corner[q]]);
      at_mid[q] = parent.GetEdgeChildVertex(fe[edge_between(corner[q], corner[(q + 1) % 4])]);
    }
    const Index centre = parent.GetFaceChildVertex(face);
    const int half = size / 2;
    for (int q = 0; q < 4; ++q) {
      // The quadrant at corner q: its own frame corner q is our corner q, the others are the
      // two mid-edges next to it and the centre.
      Index want[4];
      want[q] = at_corner[q];
      want[(q + 1) % 4] = at_mid[q];
      want[(q + 2) % 4] = centre;
      want[(q + 3) % 4] = at_mid[(q + 3) % 4];
      Index child = children[corner[q]];
      int sub[4];
      locate(level + 1, child, want, sub);
      fill(level + 1, child, sub, i0 + kCornerU[q] * half, j0 + kCornerV[q] * half, half);
    }
  }

  // Finds the vertices `want` (frame corners 0..3) in `face`'s vertex list at `level`,
  // checking that the face has the frame's orientation.
  void locate(int level, Index face, const Index want[4], int sub[4]) const {
    Far::ConstIndexArray fv = refiner_.GetLevel(level).GetFaceVertices(face);
    check(fv.size() == 4, "child face is not a quad");
    for (int q = 0; q < 4; ++q) {
      sub[q] = static_cast<int>(std::find(fv.begin(), fv.end(), want[q]) - fv.begin());
      check(sub[q] < 4, "child face does not hold the expected vertex");
    }
    for (int q = 0; q < 4; ++q)
      check(sub[(q + 1) % 4] == (sub[q] + 1) % 4, "child face is not oriented like its parent");
  }

 private:
  // Face edge k runs from the face's vertex k to vertex k+1.
  static int edge_between(int a, int b) {
    if (b == (a + 1) % 4) return a;
    check(a == (b + 1) % 4, "frame corners are not adjacent");
    return b;
  }

  const Far::TopologyRefiner& refiner_;
  std::int32_t* out_;
  std::int32_t* out_uv_;  // null without texture coordinates
  int stride_;
};

}  // namespace

OsdReference::OsdReference(const PolygonSoup& soup, const Options& options) {
  if (options.depth < 0 || options.depth > kMaxDepth)
    throw std::invalid_argument("OsdReference: depth out of range");
  if (soup.positions.empty() || soup.faces() == 0)
    throw std::invalid_argument("OsdReference: empty mesh");
  for (std::uint32_t v : soup.face_vertices)
    if (v >= soup.positions.size()) throw std::invalid_argument("OsdReference: bad vertex index");
  const bool with_uvs = uses_uvs(soup, options);
  if (with_uvs) {
    if (soup.corner_uv.size() != soup.face_vertices.size())
      throw std::invalid_argument("OsdReference: corner_uv does not have one entry per corner");
    for (std::uint32_t t : soup.corner_uv)
      if (t >= soup.uvs.size()) throw std::invalid_argument("OsdReference: bad uv index");
  }

  bbox_ = {soup.positions[0], soup.positions[0]};
  for (const Vec3d& p : soup.positions)
    for (int c = 0; c < 3; ++c) {
      bbox_.first[c] = std::min(bbox_.first[c], p[c]);
      bbox_.second[c] = std::max(bbox_.second[c], p[c]);
    }

  depth_ = options.depth;
  block_offset_.assign(soup.faces() + 1, 0);
  for (std::size_t f = 0; f < soup.faces(); ++f) {
    all_quads_ = all_quads_ && soup.face_size(f) == 4;
    block_offset_[f + 1] = block_offset_[f] + static_cast<int>(soup.face_size(f));
  }
  if (all_quads_) {
    for (std::size_t f = 0; f <= soup.faces(); ++f) block_offset_[f] = static_cast<int>(f);
  } else if (depth_ < 1) {
    throw std::invalid_argument("OsdReference: a mesh with non-quad faces needs depth >= 1");
  }
  n_ = 1 << (all_quads_ ? depth_ : depth_ - 1);

  std::unique_ptr<Far::TopologyRefiner> refiner = make_refiner(soup, options);
  level_vertices_ = refiner->GetLevel(depth_).GetNumVertices();
  level_uv_values_ = with_uvs ? refiner->GetLevel(depth_).GetNumFVarValues() : 0;

  const int stride = n_ + 1;
  const std::size_t block_size = static_cast<std::size_t>(stride) * stride;
  vertex_.assign(block_size * block_offset_.back(), -1);
  if (with_uvs) uv_value_.assign(vertex_.size(), -1);
  auto filler = [&](int block) {
    const std::size_t offset = block_size * static_cast<std::size_t>(block);
    return LatticeFiller(*refiner, vertex_.data() + offset,
                         with_uvs ? uv_value_.data() + offset : nullptr, stride);
  };
  const Far::TopologyLevel& base = refiner->GetLevel(0);
  for (int f = 0; f < faces(); ++f) {
    if (all_quads_) {
      const int corner[4] = {0, 1, 2, 3};
      filler(f).fill(0, f, corner, 0, 0, n_);
      continue;
    }
    Far::ConstIndexArray fv = base.GetFaceVertices(f);
    Far::ConstIndexArray fe = base.GetFaceEdges(f);
    Far::ConstIndexArray children = base.GetFaceChildFaces(f);
    const int size = fv.size();
    for (int k = 0; k < size; ++k) {
      const Index want[4] = {base.GetVertexChildVertex(fv[k]), base.GetEdgeChildVertex(fe[k]),
                             base.GetFaceChildVertex(f),
                             base.GetEdgeChildVertex(fe[(k + size - 1) % size])};
      LatticeFiller sub_filler = filler(block_offset_[f] + k);
      int sub[4];
      sub_filler.locate(1, children[k], want, sub);
      sub_filler.fill(1, children[k], sub, 0, 0, n_);
    }
  }

  const LastLevelLimit limit = limit_of_last_level(*refiner, soup);
  const std::vector<Vec2d> limit_uv =
      with_uvs ? limit_uv_of_last_level(*refiner, soup) : std::vector<Vec2d>();
  refiner.reset();  // the hierarchy is most of the memory: drop it before the samples exist
  samples_.resize(vertex_.size());
  for (std::size_t s = 0; s < vertex_.size(); ++s) {
    check(vertex_[s] >= 0, "lattice point left unfilled");
    samples_[s] = {limit.position[vertex_[s]].p, limit.normal[vertex_[s]].p, limit.sharp[vertex_[s]] != 0};
    if (!with_uvs) continue;
    check(uv_value_[s] >= 0, "lattice point left without a UV value");
    samples_[s].uv = limit_uv[uv_value_[s]];
  }
}

std::span<const LimitSample> OsdReference::samples(int face, int subface) const {
  const std::size_t block_size = static_cast<std::size_t>(n_ + 1) * (n_ + 1);
  return {samples_.data() + index(face, subface, 0, 0), block_size};
}

std::size_t OsdReference::index(int face, int subface, int i, int j) const {
  assert(face >= 0 && face < faces());
  assert(all_quads_ ? subface == -1 : (subface >= 0 && subface < subfaces(face)));
  assert(i >= 0 && i <= n_ && j >= 0 && j <= n_);
  const std::size_t block =
      static_cast<std::size_t>(block_offset_[face] + (all_quads_ ? 0 : subface));
  const std::size_t stride = static_cast<std::size_t>(n_) + 1;
  return block * stride * stride + static_cast<std::size_t>(j) * stride +
         static_cast<std::size_t>(i);
}

}  // namespace fdtess::testing
