// Texture coordinates against OpenSubdiv: every sample's UV compared with Far's face-varying
// limit (PrimvarRefiner::InterpolateFaceVarying, then LimitFaceVarying) at the same
// (face, u, v), in every face-varying mode, for every bundled OpenSubdiv shape that has UVs,
// with its crease and corner tags, at depths 1..6. Positions are compared too: texture
// coordinates must not change them.
//
// As in test_creases_vs_osd.cpp, the reference is refined to max(depth, decay) levels, so that
// semi-sharp values have decayed on both sides; a depth-r sample (i, j) is the reference's
// sample (i, j) * 2^(R - r).
//
// Tolerances: UVs within 1e-6 (absolute: the shapes' UVs span about the unit square) and
// positions within 1e-6 of the bounding-box diagonal; both sides evaluate exact limits in
// double.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "osd_reference.h"
#include "tess_test_support.h"

namespace fdtess::testing {
namespace {

// The bundled shapes with texture coordinates that fdtess builds (non-manifold ones, which it
// refuses by design, are left out, and named).
std::vector<std::string> textured_shapes() {
  std::vector<std::string> out;
  for (const auto& entry : std::filesystem::directory_iterator(source_path("tests/data/osd"))) {
    if (entry.path().extension() != ".obj") continue;
    const PolygonSoup soup = read_obj_file(entry.path().string());
    if (soup.corner_uv.empty()) continue;
    if (!analyse_soup_topology(soup).manifold()) {
      std::cout << "  not compared (non-manifold): " << entry.path().filename().string() << "\n";
      continue;
    }
    out.push_back(entry.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Sdc puts an interior vertex of valence 2 at its level-r position, which depends on r (see
// test_creases_vs_osd.cpp): such a shape is compared only where the reference is refined to the
// depth itself.
bool has_interior_valence2(const ControlMesh& control) {
  const SurfaceMesh& m = control.mesh;
  for (VertexIndex v : m.vertices())
    if (!m.is_isolated(v) && !m.is_border(v) && m.degree(v) == 2) return true;
  return false;
}

struct Errors {
  double uv = 0, position = 0;
  std::size_t samples = 0;
};

Errors compare(const ControlMesh& control, const OsdReference& ref, UvMode mode, int depth) {
  const BoundaryMode boundary = control.soup.boundary_tag.value_or(BoundaryMode::kEdgeAndCorner);
  TessellationOptions to;
  to.depth = depth;
  to.boundary = boundary;
  to.uv = mode;
  const Tessellator tess(control, to);
  EXPECT_TRUE(tess.has_uvs());
  // Compares each span as it comes: nothing is kept.
  struct ComparingSink : SampleSink {
    const QuadMesh* q;
    const OsdReference* ref;
    int scale;
    double diagonal;
    Errors e;
    void samples(const SampleSpan& s) override {
      const int base = static_cast<int>(q->base_face[s.face]);
      const int sub = q->refined ? static_cast<int>(q->sub_face[s.face]) : -1;
      for (int k = 0; k < s.count; ++k) {
        const LimitSample& theirs = ref->at(base, sub, (s.first + k) * scale, s.row * scale);
        const Vec2r uv = s.uvs ? s.uvs[k] : Vec2r{1e300, 1e300};
        e.uv = std::max({e.uv, std::abs(uv.x - theirs.uv[0]), std::abs(uv.y - theirs.uv[1])});
        const Vec3r d = s.positions[k] - to_vec3(theirs.position);
        e.position = std::max(e.position, std::sqrt(dot(d, d)) / diagonal);
        ++e.samples;
      }
    }
  } sink;
  const auto [lo, hi] = ref.bounding_box();
  sink.q = &tess.quad_mesh();
  sink.ref = &ref;
  sink.scale = ref.lattice_size() / tess.lattice_size();
  sink.diagonal = std::hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
  tess.run(sink);
  const Errors e = sink.e;
  return e;
}

// Depths 1-6. The sanitizer build runs the same comparisons to depth 3 only: it checks memory
// safety, and at its speed depth 6 in six modes would take minutes.
#if defined(__SANITIZE_ADDRESS__)
constexpr int kLastDepth = 3;
#else
constexpr int kLastDepth = 6;
#endif

class UvsVsOsd : public ::testing::TestWithParam<UvMode> {};

TEST_P(UvsVsOsd, EveryTexturedShapeAtDepthsOneToSix) {
  const std::vector<std::string> shapes = textured_shapes();
  ASSERT_GE(shapes.size(), 10u);
  for (const std::string& path : shapes) {
    const ControlMesh control = build_control_mesh(read_obj_file(path));
    Errors worst;
    const int decay = decay_levels(control.soup);
    OsdReference::Options ro;
    ro.boundary = control.soup.boundary_tag.value_or(BoundaryMode::kEdgeAndCorner);
    ro.with_creases = true;
    ro.uv = GetParam();
    const bool level_dependent = has_interior_valence2(control);
    // One reference serves every depth (a depth-r sample (i, j) is its sample (i, j) * 2^(R-r)),
    // except where Sdc's answer depends on the level: then one per depth, at that depth.
    std::unique_ptr<OsdReference> ref;
    if (!level_dependent) {
      ro.depth = std::max(kLastDepth, decay);
      ref = std::make_unique<OsdReference>(control.soup, ro);
    }
    for (int depth = level_dependent ? std::max(1, decay) : 1; depth <= kLastDepth; ++depth) {
      if (level_dependent) {
        ro.depth = depth;
        ref = std::make_unique<OsdReference>(control.soup, ro);
      }
      const Errors e = compare(control, *ref, GetParam(), depth);
      EXPECT_LE(e.uv, 1e-6) << path << " depth " << depth;
      EXPECT_LE(e.position, 1e-6) << path << " depth " << depth;
      worst.uv = std::max(worst.uv, e.uv);
      worst.position = std::max(worst.position, e.position);
      worst.samples += e.samples;
    }
    std::cout << "  " << uv_mode_name(GetParam()) << " " << std::filesystem::path(path).filename().string()
              << ": " << worst.samples << " samples, uv " << worst.uv << ", position " << worst.position << "\n";
  }
}

INSTANTIATE_TEST_SUITE_P(AllModes, UvsVsOsd, all_fvar_modes(), uv_mode_test_name);

}  // namespace
}  // namespace fdtess::testing
