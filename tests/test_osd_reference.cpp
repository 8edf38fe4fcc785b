// Self-tests of the OpenSubdiv reference: the Far orderings it relies on, the lattice
// labelling, the limit positions and normals against closed-form values, and the texture
// coordinates (face-varying values) per (sub-)face.
#include <gtest/gtest.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "io/obj_reader.h"
#include "osd_reference.h"
#include "tess/forward_difference.h"

namespace fdtess::testing {
namespace {

namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;

// ---- small vector helpers ----

Vec3d operator+(const Vec3d& a, const Vec3d& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec3d operator-(const Vec3d& a, const Vec3d& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3d operator*(double s, const Vec3d& a) { return {s * a[0], s * a[1], s * a[2]}; }
double dot(const Vec3d& a, const Vec3d& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3d cross(const Vec3d& a, const Vec3d& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double norm(const Vec3d& a) { return std::sqrt(dot(a, a)); }
double distance(const Vec3d& a, const Vec3d& b) { return norm(a - b); }
double diagonal(const OsdReference& ref) {
  auto [lo, hi] = ref.bounding_box();
  return distance(lo, hi);
}

// ---- inline meshes ----

void add_face(PolygonSoup& soup, std::vector<std::uint32_t> corners) {
  soup.face_vertices.insert(soup.face_vertices.end(), corners.begin(), corners.end());
  soup.face_offsets.push_back(static_cast<std::uint32_t>(soup.face_vertices.size()));
}

// A grid of nx x ny quads over (nx+1) x (ny+1) points, point (a, b) at index a + (nx+1)*b,
// faces counter-clockwise seen from +z (clockwise if `flip`).
PolygonSoup grid(int nx, int ny, bool flip, double (*height)(int, int)) {
  PolygonSoup soup;
  for (int b = 0; b <= ny; ++b)
    for (int a = 0; a <= nx; ++a)
      // In-plane jitter keeps the test away from the symmetric special case.
      soup.positions.push_back(
          {a + 0.1 * std::sin(3.0 * a + b), b + 0.1 * std::cos(a - 2.0 * b), height(a, b)});
  auto p = [&](int a, int b) { return static_cast<std::uint32_t>(a + (nx + 1) * b); };
  for (int b = 0; b < ny; ++b)
    for (int a = 0; a < nx; ++a) {
      if (flip)
        add_face(soup, {p(a, b), p(a, b + 1), p(a + 1, b + 1), p(a + 1, b)});
      else
        add_face(soup, {p(a, b), p(a + 1, b), p(a + 1, b + 1), p(a, b + 1)});
    }
  return soup;
}
double flat(int, int) { return 0; }
double bumpy(int a, int b) {
  return 0.3 * std::sin(1.7 * a) + 0.2 * std::cos(2.3 * b) + 0.05 * a * b;
}

// The unit cube, faces counter-clockwise seen from outside; every vertex has valence 3.
PolygonSoup cube() {
  PolygonSoup soup;
  for (int v = 0; v < 8; ++v)
    soup.positions.push_back({double(v & 1), double((v >> 1) & 1), double(v >> 2)});
  add_face(soup, {0, 2, 3, 1});  // z = 0
  add_face(soup, {4, 5, 7, 6});  // z = 1
  add_face(soup, {0, 1, 5, 4});  // y = 0
  add_face(soup, {2, 6, 7, 3});  // y = 1
  add_face(soup, {0, 4, 6, 2});  // x = 0
  add_face(soup, {1, 3, 7, 5});  // x = 1
  return soup;
}

// A square pyramid: one quad (the base) and four triangles, closed, outward winding.
PolygonSoup pyramid() {
  PolygonSoup soup;
  soup.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}, {0.1, -0.2, 1.5}};
  add_face(soup, {0, 3, 2, 1});
  add_face(soup, {0, 1, 4});
  add_face(soup, {1, 2, 4});
  add_face(soup, {2, 3, 4});
  add_face(soup, {3, 0, 4});
  return soup;
}

// An open fan of five triangles around a centre vertex plus one quad on its rim: boundary
// vertices of several valences and non-quads, counter-clockwise seen from +z.
PolygonSoup fan() {
  PolygonSoup soup;
  soup.positions.push_back({0, 0, 0.2});
  for (int k = 0; k < 5; ++k) {
    double a = 2 * std::numbers::pi * k / 5;
    soup.positions.push_back({std::cos(a), std::sin(a), 0.1 * k});
  }
  for (std::uint32_t k = 0; k < 5; ++k) add_face(soup, {0, 1 + k, 1 + (k + 1) % 5});
  soup.positions.push_back({1.8, 0.3, 0.0});
  soup.positions.push_back({1.5, 1.6, 0.1});
  add_face(soup, {1, 6, 7, 2});
  return soup;
}

// A boundary vertex with four quads (an extraordinary boundary vertex) in an all-quad mesh:
// a half disc of quads around vertex 0, counter-clockwise seen from +z.
PolygonSoup half_disc() {
  PolygonSoup soup;
  soup.positions.push_back({0, 0, 0});
  for (int k = 0; k <= 8; ++k) {
    double a = std::numbers::pi * k / 8;
    soup.positions.push_back(
        {(1 + 0.2 * (k % 2)) * std::cos(a), std::sin(a), 0.04 * k + 0.2 * (k % 2)});
  }
  for (std::uint32_t i = 0; i < 4; ++i) add_face(soup, {0, 1 + 2 * i, 2 + 2 * i, 3 + 2 * i});
  return soup;
}

// Two pentagonal pyramids glued at their rims: interior vertices of valence 5 and 4.
PolygonSoup bipyramid() {
  PolygonSoup soup;
  for (int k = 0; k < 5; ++k) {
    double a = 2 * std::numbers::pi * k / 5;
    soup.positions.push_back({std::cos(a), (1 + 0.1 * k) * std::sin(a), 0.05 * k});
  }
  soup.positions.push_back({0, 0, 1.2});
  soup.positions.push_back({0.1, 0, -0.9});
  for (std::uint32_t k = 0; k < 5; ++k) {
    add_face(soup, {k, (k + 1) % 5, 5});
    add_face(soup, {(k + 1) % 5, k, 6});
  }
  return soup;
}

constexpr double kTorusMajor = 2.0, kTorusMinor = 0.7;

// A torus of nu x nv quads around the z axis, outward winding, all vertices regular
// (the topology of OpenSubdiv's catmark_torus with nu = 8, nv = 4).
PolygonSoup torus(int nu, int nv) {
  PolygonSoup soup;
  for (int b = 0; b < nv; ++b)
    for (int a = 0; a < nu; ++a) {
      double ta = 2 * std::numbers::pi * a / nu, tb = 2 * std::numbers::pi * b / nv;
      double rho = kTorusMajor + kTorusMinor * std::cos(tb);
      soup.positions.push_back(
          {rho * std::cos(ta), rho * std::sin(ta), kTorusMinor * std::sin(tb)});
    }
  auto p = [&](int a, int b) { return static_cast<std::uint32_t>(a % nu + nu * (b % nv)); };
  for (int b = 0; b < nv; ++b)
    for (int a = 0; a < nu; ++a)
      add_face(soup, {p(a, b), p(a + 1, b), p(a + 1, b + 1), p(a, b + 1)});
  return soup;
}

std::vector<std::uint32_t> face_of(const PolygonSoup& soup, std::size_t f) {
  return {soup.face_vertices.begin() + soup.face_offsets[f],
          soup.face_vertices.begin() + soup.face_offsets[f + 1]};
}

// ---- Far orderings the reference relies on ----

// Far's uniform refinement of `soup` to `depth`, smooth, with the full last level.
std::unique_ptr<Far::TopologyRefiner> refine(const PolygonSoup& soup, int depth) {
  std::vector<int> sizes;
  for (std::size_t f = 0; f < soup.faces(); ++f)
    sizes.push_back(static_cast<int>(soup.face_size(f)));
  std::vector<Far::Index> indices(soup.face_vertices.begin(), soup.face_vertices.end());
  Far::TopologyDescriptor desc;
  desc.numVertices = static_cast<int>(soup.positions.size());
  desc.numFaces = static_cast<int>(soup.faces());
  desc.numVertsPerFace = sizes.data();
  desc.vertIndicesPerFace = indices.data();
  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  std::unique_ptr<Far::TopologyRefiner> refiner(
      Factory::Create(desc, Factory::Options(Sdc::SCHEME_CATMARK, Sdc::Options())));
  Far::TopologyRefiner::UniformOptions uniform(depth);
  uniform.fullTopologyInLastLevel = true;
  refiner->RefineUniform(uniform);
  return refiner;
}

// Child face c of a quad lists its vertices rotated so that the parent's frame carries over:
// vertex c is the child of parent vertex c, then the children of edge c, of the face and of
// edge c-1. Child face k of a non-quad starts at the child of vertex k instead.
TEST(OsdReference, FarChildFaceVertexOrder) {
  for (const PolygonSoup& soup : {pyramid(), fan()}) {
    auto refiner = refine(soup, 1);
    const Far::TopologyLevel& base = refiner->GetLevel(0);
    const Far::TopologyLevel& child = refiner->GetLevel(1);
    for (int f = 0; f < base.GetNumFaces(); ++f) {
      Far::ConstIndexArray fv = base.GetFaceVertices(f), fe = base.GetFaceEdges(f);
      Far::ConstIndexArray children = base.GetFaceChildFaces(f);
      const int n = fv.size();
      ASSERT_EQ(children.size(), n);
      for (int c = 0; c < n; ++c) {
        // Face edge c joins face vertices c and c+1.
        Far::ConstIndexArray ev = base.GetEdgeVertices(fe[c]);
        EXPECT_EQ(std::set<int>(ev.begin(), ev.end()), (std::set<int>{fv[c], fv[(c + 1) % n]}));
        Far::ConstIndexArray cv = child.GetFaceVertices(children[c]);
        ASSERT_EQ(cv.size(), 4);
        const int r = n == 4 ? c : 0;
        EXPECT_EQ(cv[r], base.GetVertexChildVertex(fv[c])) << "face " << f << " child " << c;
        EXPECT_EQ(cv[(r + 1) % 4], base.GetEdgeChildVertex(fe[c]));
        EXPECT_EQ(cv[(r + 2) % 4], base.GetFaceChildVertex(f));
        EXPECT_EQ(cv[(r + 3) % 4], base.GetEdgeChildVertex(fe[(c + n - 1) % n]));
      }
    }
  }
}

// The normal's orientation rests on this: around a vertex, edge 0 is the outgoing edge of
// face 0 and edge 1 its incoming edge (interior), or edge 0 is the leading boundary edge.
TEST(OsdReference, FarVertexEdgesRunWithTheFaceWinding) {
  for (const PolygonSoup& soup : {pyramid(), fan(), half_disc(), grid(3, 2, false, bumpy)}) {
    auto refiner = refine(soup, 1);
    for (int level = 0; level <= 1; ++level) {
      const Far::TopologyLevel& l = refiner->GetLevel(level);
      for (int v = 0; v < l.GetNumVertices(); ++v) {
        Far::ConstIndexArray vf = l.GetVertexFaces(v), ve = l.GetVertexEdges(v);
        ASSERT_GE(ve.size(), 2);
        // Face i lies between edges i and i+1 (edge 0 again after the last face inside).
        for (int i = 0; i < vf.size(); ++i) {
          const int corner = l.GetVertexFaceLocalIndices(v)[i];
          Far::ConstIndexArray fe = l.GetFaceEdges(vf[i]);
          EXPECT_EQ(ve[i], fe[corner]) << "level " << level << " vertex " << v;
          EXPECT_EQ(ve[(i + 1) % ve.size()], fe[(corner + fe.size() - 1) % fe.size()]);
        }
      }
    }
  }
}

// ---- limit values against closed forms ----


// The centre face of a 3x3 grid is a regular patch: its limit is the bicubic B-spline of the
// 16 points, whatever the boundary rule. Tolerance: a few roundings per refinement level,
// far below 1e-12 of the mesh size.
TEST(OsdReference, RegularPatchIsTheBicubicBSpline) {
  const PolygonSoup soup = grid(3, 3, false, bumpy);
  for (BoundaryMode mode : {BoundaryMode::kEdgeOnly, BoundaryMode::kEdgeAndCorner})
    for (int depth : {2, 4}) {
      OsdReference ref(soup, depth, mode);
      ASSERT_TRUE(ref.all_quads());
      const int n = ref.lattice_size();
      ASSERT_EQ(n, 1 << depth);
      const double tol = 1e-12 * diagonal(ref);
      for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
          double bu[4], du[4], bv[4], dv[4];
          bspline_basis(double(i) / n, bu, du);
          bspline_basis(double(j) / n, bv, dv);
          Vec3d s{}, su{}, sv{};
          for (int b = 0; b < 4; ++b)
            for (int a = 0; a < 4; ++a) {
              const Vec3d& p = soup.positions[a + 4 * b];
              s = s + (bu[a] * bv[b]) * p;
              su = su + (du[a] * bv[b]) * p;
              sv = sv + (bu[a] * dv[b]) * p;
            }
          const Vec3d expected_normal = (1 / norm(cross(su, sv))) * cross(su, sv);
          const LimitSample& got = ref.at(4, -1, i, j);
          EXPECT_LT(distance(got.position, s), tol)
              << "depth " << depth << " (" << i << "," << j << ")";
          EXPECT_LT(distance(got.normal, expected_normal), 1e-10) << "(" << i << "," << j << ")";
        }
    }
}

// A flat grid's normal is exactly +-z on every face, boundaries and corners included.
TEST(OsdReference, FlatGridNormalFollowsWinding) {
  for (bool flip : {false, true})
    for (BoundaryMode mode : {BoundaryMode::kEdgeOnly, BoundaryMode::kEdgeAndCorner}) {
      OsdReference ref(grid(3, 2, flip, flat), 3, mode);
      const Vec3d up = {0, 0, flip ? -1.0 : 1.0};
      for (int f = 0; f < ref.faces(); ++f)
        for (const LimitSample& s : ref.samples(f, -1)) {
          EXPECT_EQ(s.position[2], 0);
          EXPECT_LT(distance(s.normal, up), 1e-15) << "face " << f;
        }
    }
}

// Catmark's smooth limit mask at a vertex of valence n whose faces are all quads:
// (n^2 v + 4 sum(edge neighbours) + sum(opposite face corners)) / (n (n + 5)).
Vec3d quad_vertex_limit(const PolygonSoup& soup, std::uint32_t v) {
  std::set<std::uint32_t> edges, opposite;
  for (std::size_t f = 0; f < soup.faces(); ++f) {
    auto fv = face_of(soup, f);
    for (int c = 0; c < 4; ++c)
      if (fv[c] == v) {
        edges.insert(fv[(c + 1) % 4]);
        edges.insert(fv[(c + 3) % 4]);
        opposite.insert(fv[(c + 2) % 4]);
      }
  }
  const double n = static_cast<double>(edges.size());
  Vec3d sum = (n * n) * soup.positions[v];
  for (std::uint32_t e : edges) sum = sum + 4.0 * soup.positions[e];
  for (std::uint32_t o : opposite) sum = sum + soup.positions[o];
  return (1 / (n * (n + 5))) * sum;
}

TEST(OsdReference, QuadCornersAreVertexLimits) {
  const int corner_i[4] = {0, 1, 1, 0}, corner_j[4] = {0, 0, 1, 1};
  for (const PolygonSoup& soup : {cube(), torus(8, 4)})
    for (int depth : {0, 1, 3}) {
      OsdReference ref(soup, depth, BoundaryMode::kEdgeAndCorner);
      const int n = ref.lattice_size();
      const double tol = 1e-12 * diagonal(ref);
      for (int f = 0; f < ref.faces(); ++f) {
        auto fv = face_of(soup, f);
        for (int c = 0; c < 4; ++c) {
          const Vec3d& got = ref.at(f, -1, corner_i[c] * n, corner_j[c] * n).position;
          EXPECT_LT(distance(got, quad_vertex_limit(soup, fv[c])), tol)
              << "depth " << depth << " face " << f << " corner " << c;
        }
      }
    }
}

// One Catmull-Clark step on a closed mesh by the textbook rules, then the limit mask at the
// children of base vertices and at face centres (which, after one step, have only quads).
struct FirstStepLimits {
  std::vector<Vec3d> vertex;  // limit of base vertex v's child
  std::vector<Vec3d> centre;  // limit of face f's centre
};

FirstStepLimits first_step_limits(const PolygonSoup& soup) {
  const std::size_t nv = soup.positions.size(), nf = soup.faces();
  std::vector<Vec3d> face_point(nf);
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::size_t>> edge_faces;
  for (std::size_t f = 0; f < nf; ++f) {
    auto fv = face_of(soup, f);
    Vec3d c{};
    for (std::size_t k = 0; k < fv.size(); ++k) {
      c = c + soup.positions[fv[k]];
      auto a = fv[k], b = fv[(k + 1) % fv.size()];
      edge_faces[{std::min(a, b), std::max(a, b)}].push_back(f);
    }
    face_point[f] = (1.0 / fv.size()) * c;
  }
  auto edge_point = [&](std::uint32_t a, std::uint32_t b) {
    const auto& fs = edge_faces.at({std::min(a, b), std::max(a, b)});
    return 0.25 * (soup.positions[a] + soup.positions[b] + face_point[fs[0]] + face_point[fs[1]]);
  };
  // Vertex rings: incident faces and edge neighbours.
  std::vector<std::set<std::size_t>> faces_at(nv);
  std::vector<std::set<std::uint32_t>> neighbours(nv);
  for (auto& [e, fs] : edge_faces) {
    neighbours[e.first].insert(e.second);
    neighbours[e.second].insert(e.first);
    for (std::size_t f : fs) faces_at[e.first].insert(f), faces_at[e.second].insert(f);
  }
  std::vector<Vec3d> vertex_point(nv);
  FirstStepLimits out{std::vector<Vec3d>(nv), std::vector<Vec3d>(nf)};
  for (std::uint32_t v = 0; v < nv; ++v) {
    const double n = static_cast<double>(neighbours[v].size());
    Vec3d q{}, r{}, e_sum{}, f_sum{};
    for (std::size_t f : faces_at[v]) q = q + face_point[f], f_sum = f_sum + face_point[f];
    for (std::uint32_t w : neighbours[v]) {
      r = r + 0.5 * (soup.positions[v] + soup.positions[w]);
      e_sum = e_sum + edge_point(v, w);
    }
    vertex_point[v] = (1 / n) * ((1 / n) * q + (2 / n) * r + (n - 3) * soup.positions[v]);
    out.vertex[v] = (1 / (n * (n + 5))) * ((n * n) * vertex_point[v] + 4.0 * e_sum + f_sum);
  }
  for (std::size_t f = 0; f < nf; ++f) {
    auto fv = face_of(soup, f);
    const double m = static_cast<double>(fv.size());
    Vec3d sum = (m * m) * face_point[f];
    for (std::size_t k = 0; k < fv.size(); ++k)
      sum = sum + 4.0 * edge_point(fv[k], fv[(k + 1) % fv.size()]) + vertex_point[fv[k]];
    out.centre[f] = (1 / (m * (m + 5))) * sum;
  }
  return out;
}

TEST(OsdReference, NonQuadSubfaceCorners) {
  const PolygonSoup soup = pyramid();
  const FirstStepLimits expected = first_step_limits(soup);
  for (int depth : {1, 3}) {
    OsdReference ref(soup, depth, BoundaryMode::kEdgeAndCorner);
    ASSERT_FALSE(ref.all_quads());
    const int n = ref.lattice_size();
    ASSERT_EQ(n, 1 << (depth - 1));
    const double tol = 1e-12 * diagonal(ref);
    for (int f = 0; f < ref.faces(); ++f) {
      auto fv = face_of(soup, f);
      const int size = static_cast<int>(fv.size());
      ASSERT_EQ(ref.subfaces(f), size);
      for (int k = 0; k < size; ++k) {
        EXPECT_LT(distance(ref.at(f, k, 0, 0).position, expected.vertex[fv[k]]), tol)
            << "depth " << depth << " face " << f << " sub-face " << k;
        EXPECT_LT(distance(ref.at(f, k, n, n).position, expected.centre[f]), tol);
        // The centre is one vertex; the child of edge k is (1,0) of sub-face k and (0,1) of k+1.
        EXPECT_EQ(ref.vertex(f, k, n, n), ref.vertex(f, 0, n, n));
        EXPECT_EQ(ref.vertex(f, k, n, 0), ref.vertex(f, (k + 1) % size, 0, n));
      }
    }
  }
}

// OpenSubdiv's own limit normal at base vertex v, from Limit() at `depth`.
Vec3d raw_limit_normal(const PolygonSoup& soup, std::uint32_t v, int depth) {
  std::unique_ptr<Far::TopologyRefiner> refiner = refine(soup, depth);
  struct P {
    Vec3d p;
    void Clear() { p = {0, 0, 0}; }
    void AddWithWeight(const P& s, double w) { p = p + w * s.p; }
  };
  std::vector<P> src;
  for (const Vec3d& x : soup.positions) src.push_back({x});
  Far::PrimvarRefinerReal<double> primvar(*refiner);
  Far::Index child = static_cast<Far::Index>(v);
  for (int level = 1; level <= depth; ++level) {
    std::vector<P> dst(refiner->GetLevel(level).GetNumVertices());
    P* out = dst.data();
    primvar.Interpolate(level, src.data(), out);
    src.swap(dst);
    child = refiner->GetLevel(level - 1).GetVertexChildVertex(child);
  }
  std::vector<P> pos(src.size()), tan1(src.size()), tan2(src.size());
  P *pos_out = pos.data(), *tan1_out = tan1.data(), *tan2_out = tan2.data();
  primvar.Limit(src.data(), pos_out, tan1_out, tan2_out);
  const Vec3d n = cross(tan1[child].p, tan2[child].p);
  return (1 / norm(n)) * n;
}

// At a boundary vertex of three or more faces, Limit()'s normal changes with the depth,
// converging geometrically (ratio ~0.4 per level) to the true one; Aitken's extrapolation of
// depths 5, 6, 7 lands on the reference's normal, which is the same at every depth.
TEST(OsdReference, IrregularBoundaryNormalIsTheLimitOfLimitNormals) {
  struct Case {
    PolygonSoup soup;
    std::uint32_t vertex;
    int face, subface;  // a (sub-)face with that vertex at its (0,0)
  };
  for (const Case& c : {Case{fan(), 1, 0, 1}, Case{half_disc(), 0, 1, -1}}) {
    const Vec3d n5 = raw_limit_normal(c.soup, c.vertex, 5),
                n6 = raw_limit_normal(c.soup, c.vertex, 6),
                n7 = raw_limit_normal(c.soup, c.vertex, 7);
    Vec3d extrapolated;
    for (int i = 0; i < 3; ++i) {
      const double d1 = n6[i] - n5[i], d2 = n7[i] - n6[i];
      extrapolated[i] = n7[i] - d2 * d2 / (d2 - d1);
    }
    OsdReference ref(c.soup, 2, BoundaryMode::kEdgeOnly);
    const Vec3d& normal = ref.at(c.face, c.subface, 0, 0).normal;
    // Even at depth 7 the raw normal is off by more than 1e-5; Aitken's residual (from the
    // next-smaller eigenvalue) is ~2e-7 for these meshes.
    EXPECT_GT(distance(n7, normal), 1e-5);
    EXPECT_LT(distance(normal, extrapolated), 1e-6);
  }
}

// ---- lattice labelling ----

// The lattice point at parameter t (0..m) along edge e of face f, from vertex e to e+1.
struct Label {
  int subface, i, j;
};
Label edge_label(const OsdReference& ref, int f, int e, int t) {
  const int n = ref.lattice_size();
  if (ref.all_quads()) {
    const int ci[4] = {0, n, n, 0}, cj[4] = {0, 0, n, n};
    const int a = e, b = (e + 1) % 4;
    return {-1, ci[a] + (ci[b] - ci[a]) / n * t, cj[a] + (cj[b] - cj[a]) / n * t};
  }
  if (t <= n) return {e, t, 0};                      // first half: sub-face e's u axis
  return {(e + 1) % ref.subfaces(f), 0, 2 * n - t};  // second half: down sub-face e+1's v axis
}

// Samples on an edge between two faces are the same level-r vertex seen from either face.
void expect_shared_edges_agree(const PolygonSoup& soup, const OsdReference& ref) {
  const int m = ref.all_quads() ? ref.lattice_size() : 2 * ref.lattice_size();
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::pair<int, int>> directed;  // -> (f, e)
  for (int f = 0; f < ref.faces(); ++f) {
    auto fv = face_of(soup, f);
    for (std::size_t e = 0; e < fv.size(); ++e)
      directed[{fv[e], fv[(e + 1) % fv.size()]}] = {f, static_cast<int>(e)};
  }
  int shared = 0;
  for (auto& [edge, fe] : directed) {
    auto twin = directed.find({edge.second, edge.first});
    if (twin == directed.end()) continue;
    ++shared;
    for (int t = 0; t <= m; ++t) {
      Label a = edge_label(ref, fe.first, fe.second, t);
      Label b = edge_label(ref, twin->second.first, twin->second.second, m - t);
      ASSERT_EQ(ref.vertex(fe.first, a.subface, a.i, a.j),
                ref.vertex(twin->second.first, b.subface, b.i, b.j));
      EXPECT_EQ(ref.at(fe.first, a.subface, a.i, a.j).position,
                ref.at(twin->second.first, b.subface, b.i, b.j).position);
    }
  }
  EXPECT_GT(shared, 0);
}

TEST(OsdReference, SharedEdgesAreTheSameVertex) {
  for (const PolygonSoup& soup : {torus(8, 4), pyramid(), fan(), grid(3, 2, false, bumpy)})
    for (int depth : {1, 3})
      expect_shared_edges_agree(soup, OsdReference(soup, depth, BoundaryMode::kEdgeAndCorner));
}

// Lattice point (i, j) at depth r is the limit point (4i, 4j) at depth r+2, computed along
// different refinement paths: equal to rounding. This holds for the normal only where the
// tangents are eigenvectors of subdivision: the smooth Catmark masks are, and at boundary
// vertices of three or more faces the reference computes the normal that way itself.
void expect_coarse_inside_fine(const PolygonSoup& soup, BoundaryMode mode) {
  OsdReference coarse(soup, 2, mode);
  OsdReference fine(soup, 4, mode);
  const int n = coarse.lattice_size();
  ASSERT_EQ(fine.lattice_size(), 4 * n);
  const double tol = 1e-12 * diagonal(coarse);
  for (int f = 0; f < coarse.faces(); ++f)
    for (int k = coarse.all_quads() ? -1 : 0; k < std::max(coarse.subfaces(f), 0); ++k)
      for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
          const LimitSample& a = coarse.at(f, k, i, j);
          const LimitSample& b = fine.at(f, k, 4 * i, 4 * j);
          EXPECT_LT(distance(a.position, b.position), tol);
          EXPECT_LT(distance(a.normal, b.normal), 1e-12)
              << "face " << f << " sub-face " << k << " (" << i << "," << j << ")";
        }
}

TEST(OsdReference, CoarseLatticeIsInsideTheFineOne) {
  for (const PolygonSoup& soup : {torus(8, 4), pyramid(), fan(), half_disc(), bipyramid()})
    expect_coarse_inside_fine(soup, BoundaryMode::kEdgeOnly);
}

TEST(OsdReference, SamplesAreRowMajor) {
  OsdReference ref(pyramid(), 3, BoundaryMode::kEdgeAndCorner);
  const int n = ref.lattice_size();
  std::span<const LimitSample> block = ref.samples(2, 1);
  ASSERT_EQ(block.size(), std::size_t(n + 1) * (n + 1));
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) EXPECT_EQ(&block[j * (n + 1) + i], &ref.at(2, 1, i, j));
}

// ---- normal orientation ----

// Every lattice cell's own normal (cross of its diagonals, along u then v) agrees with the
// limit normal at its four corners.
void expect_normals_follow_lattice(const OsdReference& ref) {
  const int n = ref.lattice_size();
  for (int f = 0; f < ref.faces(); ++f)
    for (int k = ref.all_quads() ? -1 : 0; k < std::max(ref.subfaces(f), 0); ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const Vec3d cell =
              cross(ref.at(f, k, i + 1, j + 1).position - ref.at(f, k, i, j).position,
                    ref.at(f, k, i, j + 1).position - ref.at(f, k, i + 1, j).position);
          for (int c = 0; c < 4; ++c)
            EXPECT_GT(dot(ref.at(f, k, i + (c == 1 || c == 2), j + (c >= 2)).normal, cell), 0)
                << "face " << f << " sub-face " << k << " cell (" << i << "," << j << ")";
        }
}

TEST(OsdReference, NormalsAgreeWithLatticeWinding) {
  for (BoundaryMode mode : {BoundaryMode::kEdgeOnly, BoundaryMode::kEdgeAndCorner}) {
    for (const PolygonSoup& soup : {torus(8, 4), cube(), pyramid(), fan(), half_disc(), bipyramid(),
                                    grid(3, 2, false, bumpy), grid(2, 3, true, bumpy)})
      expect_normals_follow_lattice(OsdReference(soup, 3, mode));
  }
}

TEST(OsdReference, ClosedMeshNormalsPointOutward) {
  for (const PolygonSoup& soup : {cube(), pyramid(), bipyramid()}) {
    Vec3d centroid{};
    for (const Vec3d& p : soup.positions) centroid = centroid + p;
    centroid = (1.0 / soup.positions.size()) * centroid;
    OsdReference ref(soup, 4, BoundaryMode::kEdgeAndCorner);
    for (int f = 0; f < ref.faces(); ++f)
      for (int k = ref.all_quads() ? -1 : 0; k < std::max(ref.subfaces(f), 0); ++k)
        for (const LimitSample& s : ref.samples(f, k)) {
          EXPECT_GT(dot(s.normal, s.position - centroid), 0);
          EXPECT_NEAR(norm(s.normal), 1, 1e-14);
        }
  }
  // The torus: outward is away from the core circle.
  OsdReference ref(torus(8, 4), 4, BoundaryMode::kEdgeAndCorner);
  for (int f = 0; f < ref.faces(); ++f)
    for (const LimitSample& s : ref.samples(f, -1)) {
      const double rho = std::hypot(s.position[0], s.position[1]);
      const Vec3d core = {kTorusMajor * s.position[0] / rho, kTorusMajor * s.position[1] / rho, 0};
      EXPECT_GT(dot(s.normal, s.position - core), 0);
    }
}

// ---- options ----

TEST(OsdReference, InfinitelySharpCreasesPinTheCubeCorners) {
  PolygonSoup soup = cube();
  for (std::size_t f = 0; f < soup.faces(); ++f) {
    auto fv = face_of(soup, f);
    for (int c = 0; c < 4; ++c) soup.creases.push_back({fv[c], fv[(c + 1) % 4], 10.0f});
  }
  OsdReference smooth(soup, 2, BoundaryMode::kEdgeAndCorner);
  OsdReference sharp(soup, OsdReference::Options{2, BoundaryMode::kEdgeAndCorner, true});
  const int n = sharp.lattice_size();
  for (int f = 0; f < sharp.faces(); ++f) {
    const Vec3d& corner = soup.positions[face_of(soup, f)[0]];
    EXPECT_LT(distance(sharp.at(f, -1, 0, 0).position, corner), 1e-14);
    EXPECT_GT(distance(smooth.at(f, -1, 0, 0).position, corner), 0.1);
    // Along a sharp edge the limit is the straight edge itself.
    const Vec3d midpoint = 0.5 * (corner + soup.positions[face_of(soup, f)[1]]);
    EXPECT_LT(distance(sharp.at(f, -1, n / 2, 0).position, midpoint), 1e-14);
  }
}

TEST(OsdReference, RejectsBadDepths) {
  EXPECT_THROW(OsdReference(pyramid(), 0, BoundaryMode::kEdgeOnly), std::invalid_argument);
  EXPECT_THROW(OsdReference(cube(), -1, BoundaryMode::kEdgeOnly), std::invalid_argument);
  EXPECT_THROW(OsdReference(cube(), OsdReference::kMaxDepth + 1, BoundaryMode::kEdgeOnly),
               std::invalid_argument);
}

// ---- OpenSubdiv's regression shapes ----

// Just enough OBJ for the shapes: `v x y z` and `f a[/..] b[/..] ...` lines.
PolygonSoup read_obj(const std::string& path) {
  PolygonSoup soup;
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string tag, corner;
    fields >> tag;
    if (tag == "v") {
      Vec3d p;
      fields >> p[0] >> p[1] >> p[2];
      soup.positions.push_back(p);
    } else if (tag == "f") {
      std::vector<std::uint32_t> corners;
      while (fields >> corner) corners.push_back(std::stoul(corner) - 1);
      add_face(soup, corners);
    }
  }
  return soup;
}

TEST(OsdReference, OpenSubdivShapesAreConsistent) {
  for (const char* name : {"catmark_nonquads", "catmark_torus", "catmark_edgecorner",
                           "catmark_xord_interior", "catmark_helmet"}) {
    SCOPED_TRACE(name);
    const PolygonSoup soup =
        read_obj(std::string(FDTESS_SOURCE_DIR) + "/tests/data/osd/" + name + ".obj");
    ASSERT_GT(soup.faces(), 0u);
    for (BoundaryMode mode : {BoundaryMode::kEdgeOnly, BoundaryMode::kEdgeAndCorner}) {
      const OsdReference ref(soup, 3, mode);
      expect_shared_edges_agree(soup, ref);
      expect_normals_follow_lattice(ref);
      expect_coarse_inside_fine(soup, mode);
    }
  }
}

// ---- texture coordinates ----

Vec2d operator+(const Vec2d& a, const Vec2d& b) { return {a[0] + b[0], a[1] + b[1]}; }
Vec2d operator*(double s, const Vec2d& a) { return {s * a[0], s * a[1]}; }
double distance(const Vec2d& a, const Vec2d& b) { return std::hypot(a[0] - b[0], a[1] - b[1]); }

// No seams: every corner of a vertex uses one value, the (x, y) of its position.
PolygonSoup with_vertex_uvs(PolygonSoup soup) {
  for (const Vec3d& p : soup.positions) soup.uvs.push_back({p[0], p[1]});
  soup.corner_uv = soup.face_vertices;
  return soup;
}

// A UV island per face: every corner has a value of its own, scattered so that no two
// faces agree along an edge.
PolygonSoup with_face_uvs(PolygonSoup soup) {
  for (std::size_t c = 0; c < soup.face_vertices.size(); ++c) {
    soup.corner_uv.push_back(static_cast<std::uint32_t>(c));
    soup.uvs.push_back({0.5 + 0.4 * std::sin(1.3 * c), 0.5 + 0.4 * std::cos(2.1 * c + 0.5)});
  }
  return soup;
}

PolygonSoup read_osd_shape(const std::string& name) {
  return read_obj_file(std::string(FDTESS_SOURCE_DIR) + "/tests/data/osd/" + name + ".obj");
}

OsdReference::Options uv_options(int depth, BoundaryMode boundary, UvMode uv,
                                 bool with_creases = false) {
  OsdReference::Options options{depth, boundary, with_creases};
  options.uv = uv;
  return options;
}

constexpr UvMode kUvModes[] = {UvMode::kLinear,       UvMode::kBoundaries,   UvMode::kCornersOnly,
                               UvMode::kCornersPlus1, UvMode::kCornersPlus2, UvMode::kSmooth};

// The texture coordinates of the corners of (sub-)face k of face f in kLinear mode, in the
// lattice's corner order: for a quad mesh the face's own corners, otherwise the corner uv,
// the midpoint of edge k, the centroid and the midpoint of edge k-1.
std::array<Vec2d, 4> linear_frame(const PolygonSoup& soup, std::size_t f, int k) {
  const std::size_t first = soup.face_offsets[f], n = soup.face_size(f);
  auto uv = [&](std::size_t c) { return soup.uvs[soup.corner_uv[first + c % n]]; };
  if (k < 0) return {uv(0), uv(1), uv(2), uv(3)};
  Vec2d centroid{};
  for (std::size_t c = 0; c < n; ++c) centroid = centroid + (1.0 / n) * uv(c);
  const std::size_t c = static_cast<std::size_t>(k);
  return {uv(c), 0.5 * (uv(c) + uv(c + 1)), centroid, 0.5 * (uv(c + n - 1) + uv(c))};
}

// FVAR_LINEAR_ALL subdivides the UVs bilinearly: inside each (sub-)face the limit UV is the
// bilinear interpolation of its frame at (i/N, j/N). Tolerance: rounding of a few weights of
// at most 1 per level, on UVs of size ~1.
TEST(OsdReference, LinearUvsAreBilinearInEachFace) {
  for (const PolygonSoup& mesh : {grid(3, 2, false, bumpy), torus(8, 4), pyramid(), fan()})
    for (const PolygonSoup& soup : {with_vertex_uvs(mesh), with_face_uvs(mesh)})
      for (int depth : {1, 3}) {
        OsdReference ref(soup, uv_options(depth, BoundaryMode::kEdgeOnly, UvMode::kLinear));
        ASSERT_TRUE(ref.has_uvs());
        const int n = ref.lattice_size();
        for (int f = 0; f < ref.faces(); ++f)
          for (int k = ref.all_quads() ? -1 : 0; k < std::max(ref.subfaces(f), 0); ++k) {
            const std::array<Vec2d, 4> c = linear_frame(soup, f, k);
            for (int j = 0; j <= n; ++j)
              for (int i = 0; i <= n; ++i) {
                const double u = double(i) / n, v = double(j) / n;
                const Vec2d expected = ((1 - u) * (1 - v)) * c[0] + (u * (1 - v)) * c[1] +
                                       (u * v) * c[2] + ((1 - u) * v) * c[3];
                EXPECT_LT(distance(ref.at(f, k, i, j).uv, expected), 1e-14)
                    << "depth " << depth << " face " << f << " sub-face " << k << " (" << i
                    << "," << j << ")";
              }
          }
      }
}

// Without seams FVAR_LINEAR_NONE gives the UVs the vertex rules, boundary rule included:
// with uv = (x, y) of the control points, the limit UV is the (x, y) of the limit position.
// Tolerance as for positions, 1e-12 of the mesh size.
TEST(OsdReference, SmoothUvsWithoutSeamsFollowTheVertexRules) {
  for (const PolygonSoup& mesh : {grid(3, 2, false, bumpy), fan(), half_disc(), pyramid(),
                                  bipyramid()})
    for (BoundaryMode mode : {BoundaryMode::kEdgeOnly, BoundaryMode::kEdgeAndCorner}) {
      OsdReference ref(with_vertex_uvs(mesh), uv_options(3, mode, UvMode::kSmooth));
      ASSERT_EQ(ref.uv_values(), ref.vertices());
      const double tol = 1e-12 * diagonal(ref);
      for (int f = 0; f < ref.faces(); ++f)
        for (int k = ref.all_quads() ? -1 : 0; k < std::max(ref.subfaces(f), 0); ++k)
          for (const LimitSample& s : ref.samples(f, k))
            EXPECT_LT(distance(s.uv, Vec2d{s.position[0], s.position[1]}), tol)
                << "face " << f << " sub-face " << k;
    }
}

// Along an edge between two faces both see the same vertices; they see the same UV values
// only where their corner_uv entries agree at the edge's ends (both ends: the whole edge;
// one end: that end alone). Returns the number of seam edges.
int expect_uv_seams_split_values(const PolygonSoup& soup, const OsdReference& ref) {
  const int m = ref.all_quads() ? ref.lattice_size() : 2 * ref.lattice_size();
  struct Side {
    int face, edge;
    std::uint32_t uv0, uv1;  // corner_uv at the edge's first and second vertex
  };
  std::map<std::pair<std::uint32_t, std::uint32_t>, Side> directed;
  for (int f = 0; f < ref.faces(); ++f) {
    const std::size_t first = soup.face_offsets[f], n = soup.face_size(f);
    for (std::size_t e = 0; e < n; ++e)
      directed[{soup.face_vertices[first + e], soup.face_vertices[first + (e + 1) % n]}] = {
          f, static_cast<int>(e), soup.corner_uv[first + e], soup.corner_uv[first + (e + 1) % n]};
  }
  int seams = 0;
  for (auto& [edge, a] : directed) {
    auto twin = directed.find({edge.second, edge.first});
    if (twin == directed.end()) continue;
    const Side& b = twin->second;
    const bool same_start = a.uv0 == b.uv1, same_end = a.uv1 == b.uv0;
    seams += !(same_start && same_end);
    for (int t = 0; t <= m; ++t) {
      const Label la = edge_label(ref, a.face, a.edge, t);
      const Label lb = edge_label(ref, b.face, b.edge, m - t);
      const bool shared = (same_start && same_end) || (t == 0 && same_start) ||
                          (t == m && same_end);
      EXPECT_EQ(ref.vertex(a.face, la.subface, la.i, la.j),
                ref.vertex(b.face, lb.subface, lb.i, lb.j));
      const int va = ref.uv_value(a.face, la.subface, la.i, la.j);
      const int vb = ref.uv_value(b.face, lb.subface, lb.i, lb.j);
      EXPECT_EQ(va == vb, shared) << "faces " << a.face << " and " << b.face << " t " << t;
      if (va == vb) {
        EXPECT_EQ(ref.at(a.face, la.subface, la.i, la.j).uv,
                  ref.at(b.face, lb.subface, lb.i, lb.j).uv);
      }
    }
  }
  return seams;
}

TEST(OsdReference, UvSeamsSplitValuesNotVertices) {
  for (const char* name : {"catmark_fvar_bound0", "catmark_fvar_bound2"}) {
    SCOPED_TRACE(name);
    const PolygonSoup soup = read_osd_shape(name);
    for (UvMode uv : kUvModes) {
      SCOPED_TRACE(uv_mode_name(uv));
      OsdReference ref(soup, uv_options(3, BoundaryMode::kEdgeOnly, uv));
      // The shapes' seam runs along the row y = 0.5 (four edges), vt 11-15 below and 16-20
      // above; catmark_fvar_bound0 also splits the boundary vertex at (0.5, 1).
      EXPECT_GE(expect_uv_seams_split_values(soup, ref), 4);
      EXPECT_GT(ref.uv_values(), ref.vertices());
      // Faces 4 and 8 meet at the seam's start (vertex 10, (0, 0.4) below, (0, 0.6) above).
      const int n = ref.lattice_size();
      EXPECT_EQ(ref.vertex(4, -1, 0, n), ref.vertex(8, -1, 0, 0));
      EXPECT_GT(distance(ref.at(4, -1, 0, n).uv, ref.at(8, -1, 0, 0).uv), 0.1);
    }
  }
  for (const PolygonSoup& mesh : {pyramid(), fan(), grid(3, 2, true, bumpy)}) {
    OsdReference joined(with_vertex_uvs(mesh), uv_options(2, BoundaryMode::kEdgeOnly,
                                                          UvMode::kBoundaries));
    EXPECT_EQ(expect_uv_seams_split_values(with_vertex_uvs(mesh), joined), 0);
    OsdReference islands(with_face_uvs(mesh), uv_options(2, BoundaryMode::kEdgeOnly,
                                                         UvMode::kBoundaries));
    EXPECT_GT(expect_uv_seams_split_values(with_face_uvs(mesh), islands), 0);
  }
}

// The largest distance of the UVs along face f's edge e from the straight line between the
// edge's corner UVs, at the lattice's parameter (uniform along the edge).
double edge_uv_deviation(const PolygonSoup& soup, const OsdReference& ref, int f, int e) {
  const int m = ref.all_quads() ? ref.lattice_size() : 2 * ref.lattice_size();
  const std::size_t first = soup.face_offsets[f], n = soup.face_size(f);
  const Vec2d& a = soup.uvs[soup.corner_uv[first + e]];
  const Vec2d& b = soup.uvs[soup.corner_uv[first + (e + 1) % n]];
  double deviation = 0;
  for (int t = 0; t <= m; ++t) {
    const Label l = edge_label(ref, f, e, t);
    const double s = double(t) / m;
    deviation = std::max(deviation, distance(ref.at(f, l.subface, l.i, l.j).uv,
                                             (1 - s) * a + s * b));
  }
  return deviation;
}

// FVAR_LINEAR_BOUNDARIES keeps every UV boundary edge (mesh boundary or seam) the straight
// segment between its end values, parameterised uniformly; FVAR_LINEAR_NONE bends the
// shapes' seams, whose values are not collinear. Tolerance: a few roundings of ~1e-16.
TEST(OsdReference, BoundaryUvEdgesStayStraight) {
  for (const PolygonSoup& soup : {read_osd_shape("catmark_fvar_bound0"),
                                  with_face_uvs(pyramid()), with_vertex_uvs(fan())}) {
    OsdReference ref(soup, uv_options(3, BoundaryMode::kEdgeAndCorner, UvMode::kBoundaries));
    OsdReference smooth(soup, uv_options(3, BoundaryMode::kEdgeAndCorner, UvMode::kSmooth));
    // A UV boundary edge has no twin with the same two corner_uv entries.
    std::set<std::pair<std::uint32_t, std::uint32_t>> uv_edges;
    for (std::size_t f = 0; f < soup.faces(); ++f)
      for (std::size_t e = 0, n = soup.face_size(f); e < n; ++e)
        uv_edges.insert({soup.corner_uv[soup.face_offsets[f] + e],
                         soup.corner_uv[soup.face_offsets[f] + (e + 1) % n]});
    int boundary_edges = 0;
    double smooth_deviation = 0;
    for (int f = 0; f < ref.faces(); ++f)
      for (int e = 0, n = static_cast<int>(soup.face_size(f)); e < n; ++e) {
        const std::uint32_t a = soup.corner_uv[soup.face_offsets[f] + e];
        const std::uint32_t b = soup.corner_uv[soup.face_offsets[f] + (e + 1) % n];
        if (uv_edges.count({b, a})) continue;
        ++boundary_edges;
        EXPECT_LT(edge_uv_deviation(soup, ref, f, e), 1e-14) << "face " << f << " edge " << e;
        smooth_deviation = std::max(smooth_deviation, edge_uv_deviation(soup, smooth, f, e));
      }
    EXPECT_GT(boundary_edges, 3);
    EXPECT_GT(smooth_deviation, 1e-3);
  }
}

// Constant UVs split into one island per face: every value off its vertex's topology. The
// limit is the constant to rounding (a few 1e-16 per level) only with the exact crease
// weights: OpenSubdiv's float ones would give 1 + 3e-8 times it.
TEST(OsdReference, UvCreaseLimitUsesExactWeights) {
  PolygonSoup soup = with_face_uvs(grid(3, 2, false, bumpy));
  const Vec2d constant = {0.75, 1.0};
  std::fill(soup.uvs.begin(), soup.uvs.end(), constant);
  for (UvMode uv : {UvMode::kSmooth, UvMode::kCornersOnly}) {
    OsdReference ref(soup, uv_options(3, BoundaryMode::kEdgeOnly, uv));
    for (int f = 0; f < ref.faces(); ++f)
      for (const LimitSample& s : ref.samples(f, -1))
        EXPECT_LT(distance(s.uv, constant), 1e-14) << uv_mode_name(uv) << " face " << f;
  }
}

// Limit UVs do not depend on the depth they are taken at: sample (i, j) at depth r is sample
// (4i, 4j) at depth r+2. catmark_fvar_bound2's semi-sharp corners (sharpness up to 2.1) are
// gone by level 3.
TEST(OsdReference, CoarseUvsAreInsideTheFineOnes) {
  struct Case {
    PolygonSoup soup;
    bool with_creases;
    int depth;
  };
  for (const Case& c : {Case{read_osd_shape("catmark_fvar_bound0"), false, 2},
                        Case{read_osd_shape("catmark_fvar_bound2"), true, 3},
                        Case{with_face_uvs(pyramid()), false, 2},
                        Case{with_vertex_uvs(bipyramid()), false, 2}})
    for (UvMode uv : kUvModes) {
      SCOPED_TRACE(uv_mode_name(uv));
      const OsdReference coarse(c.soup, uv_options(c.depth, BoundaryMode::kEdgeOnly, uv,
                                                   c.with_creases));
      const OsdReference fine(c.soup, uv_options(c.depth + 2, BoundaryMode::kEdgeOnly, uv,
                                                 c.with_creases));
      const int n = coarse.lattice_size();
      for (int f = 0; f < coarse.faces(); ++f)
        for (int k = coarse.all_quads() ? -1 : 0; k < std::max(coarse.subfaces(f), 0); ++k)
          for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i)
              EXPECT_LT(distance(coarse.at(f, k, i, j).uv, fine.at(f, k, 4 * i, 4 * j).uv), 1e-12)
                  << "face " << f << " sub-face " << k << " (" << i << "," << j << ")";
    }
}

TEST(OsdReference, UvsNeedAModeAndData) {
  const PolygonSoup soup = with_vertex_uvs(cube());
  EXPECT_FALSE(OsdReference(soup, 1, BoundaryMode::kEdgeOnly).has_uvs());
  EXPECT_FALSE(OsdReference(cube(), uv_options(1, BoundaryMode::kEdgeOnly, UvMode::kLinear))
                   .has_uvs());
  const OsdReference ref(soup, uv_options(1, BoundaryMode::kEdgeOnly, UvMode::kLinear));
  EXPECT_TRUE(ref.has_uvs());
  EXPECT_EQ(ref.uv_values(), ref.vertices());
  PolygonSoup bad = soup;
  bad.corner_uv.pop_back();
  EXPECT_THROW(OsdReference(bad, uv_options(1, BoundaryMode::kEdgeOnly, UvMode::kLinear)),
               std::invalid_argument);
  bad = soup;
  bad.corner_uv[3] = static_cast<std::uint32_t>(bad.uvs.size());
  EXPECT_THROW(OsdReference(bad, uv_options(1, BoundaryMode::kEdgeOnly, UvMode::kLinear)),
               std::invalid_argument);
}

}  // namespace
}  // namespace fdtess::testing
