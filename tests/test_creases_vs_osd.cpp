// Creases and corners against OpenSubdiv: every sample's position and normal compared with
// Far's limit at the same (face, u, v), the crease and corner tags fed to Far (with_creases).
//
// The reference is refined to max(depth, decay) levels, `decay` being the levels after which
// every semi-sharp edge and vertex of the shape has decayed to smooth: Far's Limit() at a level
// where sharpness is left treats it as infinite, while fdtess subdivides such a neighbourhood
// on until it has decayed (limit_masks.h), so the two agree only once the reference has gone as
// deep. A depth-r sample (i, j) is the reference's sample (i, j) * 2^(R - r).
//
// Tolerances, and why they hold:
// - positions within 1e-6 of the bounding-box diagonal: both sides evaluate the exact limit in
//   double (sharpness in float on both sides, as Sdc has it);
// - normals within 1e-4 rad at samples that are neither extraordinary corners nor on a sharp
//   feature: both are exact tangent planes; 1e-2 rad at extraordinary corners, as in
//   test_tessellator_vs_osd.cpp;
// - on an interior crease or at a corner the surface has a normal per side (per face at a
//   corner) and Far's is one of them, so ours is compared with the tangent plane of the face
//   itself, from second-order one-sided differences of the reference's own samples along the
//   face's lattice lines of a level-6 (or deeper) reference: their error is O(h^2) for its
//   spacing h = 2^-6, within 1e-2 rad. At an extraordinary corner the face's parameterisation
//   is not smooth and the differences converge only like h^(2/3) or so (catmark_cube_corner4:
//   1.9e-2 rad at h = 2^-6, 7.4e-3 at 2^-8, towards our value): within 5e-2 rad there.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>

#include "osd_reference.h"
#include "tess_test_support.h"

namespace fdtess::testing {
namespace {

struct Case {
  const char* mesh;
  int min_depth = 1, max_depth = 6;
  bool chaikin = false;  // override the file's creasemethod with chaikin, on both sides
};

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  std::string s = info.param.mesh;
  s = s.substr(s.find_last_of('/') + 1);
  return s.substr(0, s.find('.')) + (info.param.chaikin ? "_Chaikin" : "");
}

double angle_between(const Vec3r& a, const Vec3r& b) {
  const Vec3r c = cross(a, b);
  return std::atan2(std::sqrt(dot(c, c)), dot(a, b));
}

struct Errors {
  double position = 0, normal = 0, normal_at_ev = 0, normal_on_sharp = 0, normal_on_sharp_ev = 0;
  std::size_t samples = 0, sharp_samples = 0;
};

// The tangent plane of the (sub-)face at reference sample (i, j), from its own lattice lines.
Vec3r face_normal(const OsdReference& ref, int face, int sub, int i, int j) {
  const int n = ref.lattice_size();
  auto p = [&](int a, int b) { return to_vec3(ref.at(face, sub, a, b).position); };
  auto derivative = [&](bool along_u) {
    const int s = along_u ? (i + 2 <= n ? 1 : -1) : (j + 2 <= n ? 1 : -1);
    auto at = [&](int t) { return along_u ? p(i + s * t, j) : p(i, j + s * t); };
    return static_cast<double>(s) * (-3.0 * at(0) + 4.0 * at(1) - 1.0 * at(2));
  };
  return normalized(cross(derivative(true), derivative(false)));
}

// `fine`: a reference at a level of its own (kFineLevel or deeper), for the differences.
Errors compare(const ControlMesh& control, const OsdReference& ref, const OsdReference& fine, int depth,
               BoundaryMode mode) {
  TessellationOptions options;
  options.depth = depth;
  options.boundary = mode;
  const Tessellator tess(control, options);
  CollectingSink sink;
  tess.run(sink);
  EXPECT_EQ(sink.order_errors, 0);

  const int n = tess.lattice_size();
  const int scale = ref.lattice_size() / n;
  EXPECT_EQ(scale * n, ref.lattice_size());
  const auto [lo, hi] = ref.bounding_box();
  const double diag = std::sqrt(dot(to_vec3(hi) - to_vec3(lo), to_vec3(hi) - to_vec3(lo)));
  const QuadMesh& q = tess.quad_mesh();
  Errors e;
  for (const auto& [key, ours] : sink.all()) {
    const auto [face, i, j] = key;
    const int base = static_cast<int>(q.base_face[face]);
    const int sub = q.refined ? static_cast<int>(q.sub_face[face]) : -1;
    const LimitSample& theirs = ref.at(base, sub, i * scale, j * scale);
    const Vec3r d = ours.position - to_vec3(theirs.position);
    e.position = std::max(e.position, std::sqrt(dot(d, d)) / diag);
    ++e.samples;
    const int corner = corner_of(i, j, n);
    const CornerKind kind = corner >= 0 ? corner_kind(q, FaceIndex(face), corner, mode) : CornerKind{};
    if (theirs.sharp) {
      ++e.sharp_samples;
      const int fine_scale = fine.lattice_size() / n;
      const Vec3r fd = face_normal(fine, base, sub, i * fine_scale, j * fine_scale);
      double& worst = kind.extraordinary ? e.normal_on_sharp_ev : e.normal_on_sharp;
      worst = std::max(worst, angle_between(ours.normal, fd));
      continue;
    }
    const Vec3r their_normal = to_vec3(theirs.normal);
    if (dot(their_normal, their_normal) == 0.0) continue;
    double angle = angle_between(ours.normal, their_normal);
    // Far orients an interior valence-2 normal by whichever face its ring starts at; ours
    // takes the face being tessellated. Compare the lines, not their signs.
    if (kind.interior_valence2) angle = std::min(angle, M_PI - angle);
    double& worst = kind.extraordinary ? e.normal_at_ev : e.normal;
    worst = std::max(worst, angle);
  }
  return e;
}

// The level of the reference whose samples give the tangent planes on sharp features.
constexpr int kFineLevel = 6;

void check_all_depths(ControlMesh control, const Case& c) {
  if (c.chaikin) control.soup.crease_method = "chaikin";
  const BoundaryMode mode = control.soup.boundary_tag.value_or(BoundaryMode::kEdgeAndCorner);
  OsdReference::Options options;
  options.boundary = mode;
  options.with_creases = true;
  options.depth = std::max(kFineLevel, decay_levels(control.soup));
  const OsdReference fine(control.soup, options);
  std::unique_ptr<OsdReference> ref;
  for (int depth = c.min_depth; depth <= c.max_depth; ++depth) {
    SCOPED_TRACE("depth " + std::to_string(depth));
    const int level = std::max(depth, decay_levels(control.soup));
    if (level != fine.depth() && (!ref || ref->depth() != level)) {
      options.depth = level;
      ref = std::make_unique<OsdReference>(control.soup, options);
    }
    const Errors e = compare(control, level == fine.depth() ? fine : *ref, fine, depth, mode);
    std::cout << "  depth " << depth << " (reference level " << level << "): " << e.samples << " samples, position " << e.position
              << " x diagonal, normal " << e.normal << " rad, at EVs " << e.normal_at_ev
              << " rad, on sharp features " << e.normal_on_sharp << " rad, at sharp EVs "
              << e.normal_on_sharp_ev << " rad (" << e.sharp_samples << " samples)\n";
    EXPECT_LE(e.position, 1e-6);
    EXPECT_LE(e.normal, 1e-4);
    EXPECT_LE(e.normal_at_ev, 1e-2);
    EXPECT_LE(e.normal_on_sharp, 1e-2);
    EXPECT_LE(e.normal_on_sharp_ev, 5e-2);
    EXPECT_GT(e.samples, 0u);
  }
}

class CreasesVsOpenSubdiv : public ::testing::TestWithParam<Case> {};

TEST_P(CreasesVsOpenSubdiv, MatchesLimitPositionsAndNormals) {
  check_all_depths(load_mesh(GetParam().mesh), GetParam());
}

// The shapes' semi-sharp creases have one value along each crease, where Chaikin's rule decays
// as the uniform one does; here the pyramid's base loop gets 0.5, 1.5, 2.5 and 3.5, so that its
// first global step (the pyramid has triangles) and the splitter average them.
TEST(CreasesVsOpenSubdivGenerated, ChaikinAveragesAVaryingCreaseAfterTheFirstStep) {
  for (bool chaikin : {false, true}) {
    SCOPED_TRACE(chaikin ? "chaikin" : "uniform");
    ControlMesh control = load_mesh("tests/data/osd/catmark_pyramid_creases1.obj");
    ASSERT_EQ(control.soup.creases.size(), 4u);
    for (std::size_t i = 0; i < 4; ++i) control.soup.creases[i].sharpness = 0.5f + static_cast<float>(i);
    check_all_depths(std::move(control), Case{"pyramid", 1, 6, chaikin});
  }
}

INSTANTIATE_TEST_SUITE_P(
    OpenSubdivCreaseShapes, CreasesVsOpenSubdiv,
    ::testing::Values(Case{"tests/data/osd/catmark_cube_creases0.obj"},
                      Case{"tests/data/osd/catmark_cube_creases1.obj"},
                      Case{"tests/data/osd/catmark_cube_creases2.obj"},
                      Case{"tests/data/osd/catmark_cube_corner0.obj"},
                      Case{"tests/data/osd/catmark_cube_corner4.obj"},
                      Case{"tests/data/osd/catmark_pyramid_creases0.obj"},
                      Case{"tests/data/osd/catmark_pyramid_creases1.obj"},
                      Case{"tests/data/osd/catmark_tent_creases0.obj"},
                      Case{"tests/data/osd/catmark_tent_creases1.obj"},
                      Case{"tests/data/osd/catmark_torus_creases0.obj"},
                      Case{"tests/data/osd/catmark_single_crease.obj"},
                      Case{"tests/data/osd/catmark_edgecorner.obj"},
                      Case{"tests/data/osd/catmark_chaikin0.obj"},
                      Case{"tests/data/osd/catmark_chaikin1.obj"},
                      Case{"tests/data/osd/catmark_chaikin2.obj"},
                      Case{"tests/data/osd/catmark_dart_edgecorner.obj"},
                      Case{"tests/data/osd/catmark_edgeonly.obj"},
                      Case{"tests/data/osd/catmark_helmet.obj"},
                      // Sdc puts an interior valence-2 vertex at its level-r position, which
                      // depends on r: compared only where the reference level is the depth.
                      Case{"tests/data/osd/catmark_val2_interior.obj", 5, 6}),
    case_name);

// Where sharpness is left at the depth, Far's Limit() takes it as infinite and so misses the
// limit surface; fdtess decays it first. The tent's crease of sharpness 2 at depth 1: the
// level-1 reference is off by more than 1e-3 of the diagonal, the level-2 one matches.
TEST(CreasesVsOpenSubdivGenerated, LeftoverSharpnessDecaysInsteadOfStayingInfinite) {
  const ControlMesh control = load_mesh("tests/data/osd/catmark_tent_creases0.obj");
  const BoundaryMode mode = control.soup.boundary_tag.value_or(BoundaryMode::kEdgeAndCorner);
  auto reference = [&](int level) {
    OsdReference::Options options;
    options.depth = level;
    options.boundary = mode;
    options.with_creases = true;
    return OsdReference(control.soup, options);
  };
  const OsdReference fine = reference(kFineLevel);
  const Errors at_depth = compare(control, reference(1), fine, 1, mode);
  const Errors decayed = compare(control, reference(2), fine, 1, mode);
  std::cout << "  depth 1 against Far at level 1: " << at_depth.position << " x diagonal; at level 2: "
            << decayed.position << "\n";
  EXPECT_GT(at_depth.position, 1e-3);
  EXPECT_LE(decayed.position, 1e-6);
}

}  // namespace
}  // namespace fdtess::testing
