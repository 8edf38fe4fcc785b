// The tessellator against OpenSubdiv: every sample's position and normal compared with Far's
// exact limit (uniform refinement to the depth + limit masks) at the same (face, u, v).
//
// Tolerances, and why they hold:
// - positions within 1e-6 of the bounding-box diagonal: both sides evaluate the exact limit in
//   double; forward differencing drifts by ~steps * 2^-52 (forward_difference.h);
// - normals within 1e-4 rad away from extraordinary corners: both are exact tangent planes;
// - normals within 1e-2 rad at extraordinary corners: both use the same limit tangent masks,
//   applied to level-r rings that the two sides compute in different orders.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "osd_reference.h"
#include "tess_test_support.h"

namespace fdtess::testing {
namespace {

struct Case {
  const char* mesh;
  BoundaryMode mode;
};

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  std::string s = info.param.mesh;
  s = s.substr(s.find_last_of('/') + 1);
  s = s.substr(0, s.find('.'));
  s += info.param.mode == BoundaryMode::kEdgeOnly ? "_EdgeOnly" : "_EdgeAndCorner";
  return s;
}

// atan2 keeps small angles accurate where acos of a dot product would stop near 2e-8.
double angle_between(const Vec3r& a, const Vec3r& b) {
  const Vec3r c = cross(a, b);
  return std::atan2(std::sqrt(dot(c, c)), dot(a, b));
}

struct Errors {
  double position = 0, normal = 0, normal_at_ev = 0;
  std::size_t samples = 0, undefined_normals = 0;
};

Errors compare(const ControlMesh& control, int depth, BoundaryMode mode) {
  TessellationOptions options;
  options.depth = depth;
  options.boundary = mode;
  options.creases = false;  // the smooth surface: the reference gets no crease tags either
  const Tessellator tess(control, options);
  CollectingSink sink;
  tess.run(sink);
  EXPECT_EQ(sink.order_errors, 0) << "the sink contract (rows in order, spans covering them) was broken";

  const OsdReference ref(control.soup, depth, mode);
  EXPECT_EQ(ref.lattice_size(), tess.lattice_size());
  const auto [lo, hi] = ref.bounding_box();
  const double diag = std::sqrt(dot(to_vec3(hi) - to_vec3(lo), to_vec3(hi) - to_vec3(lo)));

  Errors e;
  const QuadMesh& q = tess.quad_mesh();
  const int n = tess.lattice_size();
  for (const auto& [key, ours] : sink.all()) {
    const auto [face, i, j] = key;
    const int sub = q.refined ? static_cast<int>(q.sub_face[face]) : -1;
    const LimitSample& theirs = ref.at(static_cast<int>(q.base_face[face]), sub, i, j);
    const Vec3r d = ours.position - to_vec3(theirs.position);
    e.position = std::max(e.position, std::sqrt(dot(d, d)) / diag);
    ++e.samples;
    const Vec3r their_normal = to_vec3(theirs.normal);
    if (dot(their_normal, their_normal) == 0.0) {
      ++e.undefined_normals;
      continue;
    }
    double angle = angle_between(ours.normal, their_normal);
    const int corner = corner_of(i, j, n);
    const CornerKind kind = corner >= 0 ? corner_kind(q, FaceIndex(face), corner, mode) : CornerKind{};
    // OpenSubdiv orients an interior valence-2 normal by whichever face its ring starts at;
    // ours takes the face being tessellated. Compare the lines, not their signs.
    if (kind.interior_valence2) angle = std::min(angle, M_PI - angle);
    if (kind.extraordinary)
      e.normal_at_ev = std::max(e.normal_at_ev, angle);
    else
      e.normal = std::max(e.normal, angle);
  }
  return e;
}

class TessellatorVsOpenSubdiv : public ::testing::TestWithParam<Case> {};

TEST_P(TessellatorVsOpenSubdiv, MatchesLimitPositionsAndNormalsAtEveryDepth) {
  const ControlMesh control = load_mesh(GetParam().mesh);
  const bool quads = all_quads(control);
  for (int depth : {1, 2, 4, 6, 8}) {
    // Far's uniform refinement holds every level-r vertex: keep the reference within ~1.2M
    // vertices so the suite runs in minutes. Each skipped depth is printed.
    const double faces_at_depth =
        static_cast<double>(quads ? control.soup.faces() : control.soup.face_vertices.size()) *
        std::pow(4.0, quads ? depth : depth - 1);
    if (faces_at_depth > 1.2e6) {
      std::cout << "  depth " << depth << ": skipped, reference would refine " << faces_at_depth << " faces\n";
      continue;
    }
    SCOPED_TRACE("depth " + std::to_string(depth));
    const Errors e = compare(control, depth, GetParam().mode);
    std::cout << "  depth " << depth << ": " << e.samples << " samples, max position error "
              << e.position << " x diagonal, normal " << e.normal << " rad, at EVs " << e.normal_at_ev
              << " rad, undefined reference normals " << e.undefined_normals << "\n";
    EXPECT_LE(e.position, 1e-6);
    EXPECT_LE(e.normal, 1e-4);
    EXPECT_LE(e.normal_at_ev, 1e-2);
    EXPECT_GT(e.samples, 0u);
  }
}

constexpr BoundaryMode kEO = BoundaryMode::kEdgeOnly;
constexpr BoundaryMode kEC = BoundaryMode::kEdgeAndCorner;

INSTANTIATE_TEST_SUITE_P(
    BundledAndOpenSubdivShapes, TessellatorVsOpenSubdiv,
    ::testing::Values(
        Case{"data/cube.obj", kEC}, Case{"data/torus_4x4.obj", kEC}, Case{"data/tri_ngon.obj", kEC},
        Case{"data/open_grid.obj", kEC}, Case{"data/open_grid.obj", kEO}, Case{"data/spot.obj", kEC},
        Case{"tests/data/osd/catmark_cube.obj", kEC}, Case{"tests/data/osd/catmark_toroidal_tet.obj", kEC},
        Case{"tests/data/osd/catmark_pyramid.obj", kEC}, Case{"tests/data/osd/catmark_torus.obj", kEC},
        Case{"tests/data/osd/catmark_nonquads.obj", kEC}, Case{"tests/data/osd/catmark_nonquads.obj", kEO},
        Case{"tests/data/osd/catmark_pole64.obj", kEC}, Case{"tests/data/osd/catmark_val2_interior.obj", kEC},
        Case{"tests/data/osd/catmark_edgecorner.obj", kEC}, Case{"tests/data/osd/catmark_edgeonly.obj", kEO},
        Case{"tests/data/osd/catmark_edgeonly.obj", kEC}, Case{"tests/data/osd/catmark_flap.obj", kEO},
        Case{"tests/data/osd/catmark_flap.obj", kEC}, Case{"tests/data/osd/catmark_gregory_test0.obj", kEO},
        Case{"tests/data/osd/catmark_dart_edgecorner.obj", kEC}, Case{"tests/data/osd/catmark_xord_interior.obj", kEC},
        Case{"tests/data/osd/catmark_smoothtris0.obj", kEC}, Case{"tests/data/osd/catmark_helmet.obj", kEC},
        Case{"tests/data/osd/catmark_quadstrips.obj", kEO}, Case{"tests/data/osd/catmark_quadstrips.obj", kEC},
        Case{"tests/data/osd/catmark_tent.obj", kEC}, Case{"tests/data/osd/catmark_fvar_bound0.obj", kEO}),
    case_name);

}  // namespace
}  // namespace fdtess::testing

namespace fdtess::testing {
namespace {

// An m x n torus of quads. Small ones wrap onto themselves: a face's 4x4 control grid then
// repeats vertices, which the regular-patch gatherer must notice.
PolygonSoup torus(int m, int n) {
  PolygonSoup s;
  s.source = "torus";
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < n; ++j) {
      const double a = 2 * M_PI * i / m, b = 2 * M_PI * j / n;
      s.positions.push_back({(2 + 0.7 * std::cos(b)) * std::cos(a), (2 + 0.7 * std::cos(b)) * std::sin(a), 0.7 * std::sin(b)});
    }
  auto at = [&](int i, int j) { return static_cast<std::uint32_t>(((i + m) % m) * n + (j + n) % n); };
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < n; ++j) {
      for (auto v : {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)}) s.face_vertices.push_back(v);
      s.face_offsets.push_back(static_cast<std::uint32_t>(s.face_vertices.size()));
      s.face_origin.add_place("face");
    }
  return s;
}

TEST(TessellatorVsOpenSubdivGenerated, SmallToriThatWrapOntoThemselves) {
  for (auto [m, n] : {std::pair{3, 3}, std::pair{3, 4}, std::pair{3, 7}, std::pair{5, 3}}) {
    SCOPED_TRACE("torus " + std::to_string(m) + "x" + std::to_string(n));
    const ControlMesh control = build_control_mesh(torus(m, n));
    for (int depth : {1, 3, 5}) {
      const Errors e = compare(control, depth, BoundaryMode::kEdgeAndCorner);
      EXPECT_LE(e.position, 1e-6);
      EXPECT_LE(e.normal, 1e-4);
    }
  }
}

}  // namespace
}  // namespace fdtess::testing
