// Faces of at most two quads a side, sampled from the B-spline basis instead of forward
// differenced (tess/small_patch.h): the same surface as the forward differences to rounding,
// the same bits whichever way the samples leave (as rows, or as a plan's points when texture
// coordinates go with them), and a zero normal where the tangents give none.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <set>
#include <span>
#include <vector>

#include "tess/small_patch.h"
#include "tess/whole_patch_emitter.h"
#include "tess_test_support.h"

namespace fdtess::testing {
namespace {

bool same_bits(const Vec3r& a, const Vec3r& b) { return std::memcmp(&a, &b, sizeof a) == 0; }
double length(const Vec3r& v) { return std::sqrt(dot(v, v)); }
double distance(const Vec3r& a, const Vec3r& b) { return length(a - b); }

FacePlan whole_patch_plan(int size, const ControlGrid& grid) {
  FacePlan plan;
  plan.size = size;
  plan.patches.push_back({0, 0, size, grid});
  return plan;
}

// Control points as a patch far from the origin has them: a large offset, a bumpy shape.
ControlGrid random_grid(std::mt19937& rng) {
  std::uniform_real_distribution<double> bump(-10.0, 10.0);
  ControlGrid grid;
  for (int b = 0; b < 4; ++b)
    for (int a = 0; a < 4; ++a) grid[4 * b + a] = {1e3 + 10.0 * a + bump(rng), -2e3 + 10.0 * b + bump(rng), bump(rng)};
  return grid;
}

// Every row of a whole-face patch, as WholePatchEmitter gives them to its output.
struct Rows {
  explicit Rows(int size) : n(size + 1), positions(n * n), normals(n * n) {}
  void row(int j, const Vec3r* p, const Vec3r* normal, bool) {
    for (int i = 0; i < n; ++i) {
      positions[j * n + i] = p[i];
      normals[j * n + i] = normal[i];
    }
  }
  int n;
  std::vector<Vec3r> positions, normals;
};

TEST(SmallPatch, SamplesAWholeFaceWhereItsForwardDifferencesDoToRounding) {
  std::mt19937 rng(21);
  for (const int size : {1, 2})
    for (int trial = 0; trial < 50; ++trial) {
      const FacePlan plan = whole_patch_plan(size, random_grid(rng));
      Rows fd(size);
      FourRowBuffers buffers;
      WholePatchEmitter(true, buffers).emit(plan.patches[0], 0, size + 1, fd);
      const int n = size + 1;
      std::vector<Vec3r> positions(n * n + kRowKernelSlack), normals(n * n + kRowKernelSlack);
      sample_whole_patch_rows(plan.patches[0], positions.data(), normals.data());
      for (int k = 0; k < n * n; ++k) {
        // Control points of magnitude ~2e3, whose rounding is 2.3e-13: a few roundings.
        EXPECT_LT(distance(positions[k], fd.positions[k]), 2e-12) << "size " << size << ", sample " << k;
        EXPECT_LT(distance(normals[k], fd.normals[k]), 1e-12) << "size " << size << ", sample " << k;
        EXPECT_NEAR(length(normals[k]), 1.0, 1e-15);
      }
    }
}

TEST(SmallPatch, GivesTheSameBitsAsRowsAndAsAPlansPoints) {
  std::mt19937 rng(5);
  for (const int size : {1, 2}) {
    FacePlan plan = whole_patch_plan(size, random_grid(rng));
    const PlacedPatch patch = plan.patches[0];
    ASSERT_TRUE(samples_whole_patch(plan));
    const int n = size + 1;
    std::vector<Vec3r> positions(n * n + kRowKernelSlack), normals(n * n + kRowKernelSlack);
    sample_whole_patch_rows(patch, positions.data(), normals.data());
    sample_whole_patch(plan);
    ASSERT_TRUE(is_point_lattice(plan)) << "the points replace the patch, in row order";
    for (int k = 0; k < n * n; ++k) {
      const LimitSample& s = plan.points[k].sample;
      EXPECT_TRUE(same_bits(s.position, positions[k])) << "size " << size << ", sample " << k;
      EXPECT_TRUE(same_bits(s.normal, normals[k])) << "size " << size << ", sample " << k;
      EXPECT_TRUE(same_bits(s.normal, normalized(cross(s.along, s.across)))) << "the normal is the tangents'";
    }
    std::vector<Vec3r> positions_only(n * n + kRowKernelSlack);
    sample_whole_patch_rows(patch, positions_only.data(), nullptr);
    for (int k = 0; k < n * n; ++k) EXPECT_TRUE(same_bits(positions_only[k], positions[k])) << "without normals";
  }
}

TEST(SmallPatch, EvaluatesASubPatchsRowsFromAnyPointOnAtAnyStride) {
  // Sizes 1 and 2: the whole-face sampler's bits. Size 4: the forward differences' samples to
  // rounding. Every size: only the points asked for are written (and the slack after a row's
  // last), and without normals the same positions.
  std::mt19937 rng(13);
  for (const int size : {1, 2, 4}) {
    const ControlGrid grid = random_grid(rng);
    const int n = size + 1, stride = n + 3;
    Rows fd(size);
    FourRowBuffers buffers;
    WholePatchEmitter(true, buffers).emit({0, 0, size, grid}, 0, n, fd);
    std::vector<Vec3r> whole(n * n + kRowKernelSlack), whole_normals(n * n + kRowKernelSlack);
    if (size <= kMaxSampledPatchSize) sample_whole_patch_rows({0, 0, size, grid}, whole.data(), whole_normals.data());
    for (int first = 0; first < n; ++first)
      for (int last = first; last < n; ++last) {
        int skip[kMaxEvaluatedPatchSize + 1];
        for (int j = 0; j < n; ++j) skip[j] = (j * 3 + first) % (n + 1);  // n: the whole row skipped
        const Vec3r unwritten{-1, -2, -3};
        std::vector<Vec3r> positions(n * stride, unwritten), normals(n * stride, unwritten), alone(n * stride, unwritten);
        sample_patch_rows(grid.data(), size, first, last, skip, positions.data(), normals.data(), stride);
        sample_patch_rows(grid.data(), size, first, last, skip, alone.data(), nullptr, stride);
        for (int j = 0; j < n; ++j)
          for (int i = 0; i < stride; ++i) {
            const int k = j * stride + i;
            const bool asked = j >= first && j <= last && i >= skip[j] && i < n;
            const bool slack = j >= first && j <= last && skip[j] < n && i == n;  // kRowKernelSlack
            if (slack) continue;
            if (!asked) {
              EXPECT_TRUE(same_bits(positions[k], unwritten) && same_bits(normals[k], unwritten))
                  << "size " << size << ": point " << i << " of row " << j << " was not asked for";
              continue;
            }
            EXPECT_TRUE(same_bits(alone[k], positions[k])) << "without normals";
            if (size <= kMaxSampledPatchSize) {
              EXPECT_TRUE(same_bits(positions[k], whole[j * n + i])) << "size " << size;
              EXPECT_TRUE(same_bits(normals[k], whole_normals[j * n + i])) << "size " << size;
            }
            EXPECT_LT(distance(positions[k], fd.positions[j * n + i]), 2e-12) << "size " << size;
            EXPECT_LT(distance(normals[k], fd.normals[j * n + i]), 1e-12) << "size " << size;
          }
      }
  }
}

TEST(SmallPatch, GivesAZeroNormalWhereTheTangentsGiveNone) {
  ControlGrid point, line;
  for (int s = 0; s < 16; ++s) {
    point[s] = {3.0, -1.0, 2.0};
    line[s] = {double(s % 4) + 4.0 * (s / 4), 0.0, 0.0};  // every point on the x axis
  }
  for (const ControlGrid& grid : {point, line}) {
    const FacePlan plan = whole_patch_plan(2, grid);
    Vec3r positions[9 + kRowKernelSlack], normals[9 + kRowKernelSlack];
    sample_whole_patch_rows(plan.patches[0], positions, normals);
    for (const Vec3r& normal : std::span(normals, 9)) {
      EXPECT_EQ(normal.x, 0.0);
      EXPECT_EQ(normal.y, 0.0);
      EXPECT_EQ(normal.z, 0.0);
    }
  }
}

TEST(SmallPatch, SamplesOnlyWholeFacesOfAtMostTwoQuadsASide) {
  EXPECT_TRUE(samples_whole_patch(whole_patch_plan(1, ControlGrid{})));
  EXPECT_TRUE(samples_whole_patch(whole_patch_plan(2, ControlGrid{})));
  EXPECT_FALSE(samples_whole_patch(whole_patch_plan(4, ControlGrid{}))) << "forward differenced";
  FacePlan quarter = whole_patch_plan(2, ControlGrid{});
  quarter.patches[0].size = 1;
  EXPECT_FALSE(samples_whole_patch(quarter)) << "a sub-patch";
  FacePlan masked = whole_patch_plan(2, ControlGrid{});
  masked.points.push_back({2, 2, LimitSample{}});
  EXPECT_FALSE(samples_whole_patch(masked)) << "a mask point";
}

TEST(PointLattice, IsEveryLatticePointOnceInRowOrder) {
  FacePlan plan = whole_patch_plan(2, ControlGrid{});
  EXPECT_FALSE(is_point_lattice(plan)) << "a patch";
  sample_whole_patch(plan);
  ASSERT_TRUE(is_point_lattice(plan));
  FacePlan swapped = plan;
  std::swap(swapped.points[3], swapped.points[4]);
  EXPECT_FALSE(is_point_lattice(swapped)) << "out of row order";
  FacePlan missing = plan;
  missing.points.pop_back();
  EXPECT_FALSE(is_point_lattice(missing)) << "a point missing";
  FacePlan repeated = plan;
  repeated.points[8] = repeated.points[7];
  EXPECT_FALSE(is_point_lattice(repeated)) << "a point twice, one missing";
  FacePlan extra = plan;
  extra.patches.push_back({0, 0, 1, ControlGrid{}});
  EXPECT_FALSE(is_point_lattice(extra)) << "a patch besides the points";
}

// The rows sample a small face themselves; with texture coordinates the face goes through
// FaceEmitter as points. Either way a sample's position and normal must be the same bits, or
// the same surface would move by a rounding with the --uv option. Samples on a face's border
// are left out: with texture coordinates, those on a UV seam take the position of the face
// that owns them (SampleSpan), which rounds differently.
TEST(SmallPatch, FacesGiveTheSameSamplesWithAndWithoutTextureCoordinates) {
  struct Case {
    const char* mesh;
    int depth;  // face depth 1 (one less on a mesh with non-quads): every regular face is sampled
  };
  for (const Case& c : {Case{"data/spot.obj", 2}, Case{"tests/data/mesh/catmark_xord_interior.obj", 1},
                        Case{"tests/data/mesh/catmark_nonquads.obj", 2},
                        Case{"tests/data/mesh/catmark_torus.obj", 1}}) {
    SCOPED_TRACE(std::string(c.mesh) + " at depth " + std::to_string(c.depth));
    const ControlMesh control = load_mesh(c.mesh);
    TessellationOptions plain, textured;
    plain.depth = textured.depth = c.depth;
    plain.uv = UvMode::kNone;
    textured.uv = UvMode::kBoundaries;
    const Tessellator without(control, plain), with(control, textured);
    ASSERT_FALSE(without.has_uvs());
    ASSERT_TRUE(with.has_uvs());
    CollectingSink a, b;
    without.run(a);
    with.run(b);
    ASSERT_EQ(a.all().size(), b.all().size());
    const int n = without.lattice_size();
    int differing = 0, compared = 0;
    for (const auto& [key, sample] : a.all()) {
      const auto [face, i, j] = key;
      if (i == 0 || j == 0 || i == n || j == n) continue;
      ++compared;
      const CollectedSample& other = b.all().at(key);
      differing += !same_bits(sample.position, other.position) || !same_bits(sample.normal, other.normal);
    }
    EXPECT_EQ(compared, static_cast<int>(without.faces()) * (n - 1) * (n - 1));
    EXPECT_EQ(differing, 0) << "of " << compared << " samples";
  }
}

}  // namespace
}  // namespace fdtess::testing
