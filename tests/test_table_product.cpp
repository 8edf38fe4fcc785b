// The product of a tabulated plan (tess/table_product.h): every version gives each row's plain
// sum, term by term in the order of the points, to the bit, whatever the blocks' spans of
// points, including an odd last block and spans that differ from block to block.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "tess/table_product.h"

namespace fdtess::testing {
namespace {

// Weights in table_product's layout, each block nonzero on a span of its own.
struct RandomTable {
  int points = 0, blocks = 0;
  std::vector<double> weights;
  std::vector<std::uint16_t> first_point, last_point;

  RandomTable(int point_count, int block_count, std::mt19937& rng) : points(point_count), blocks(block_count) {
    std::uniform_real_distribution<double> weight(-1.0, 1.0);
    std::uniform_int_distribution<int> point(0, points - 1);
    weights.assign(static_cast<std::size_t>(blocks) * points * 8, 0.0);
    for (int b = 0; b < blocks; ++b) {
      int first = point(rng), last = point(rng) + 1;
      if (first >= last) std::swap(first, last);
      first_point.push_back(static_cast<std::uint16_t>(first));
      last_point.push_back(static_cast<std::uint16_t>(last));
      for (int p = first; p < last; ++p)
        for (int l = 0; l < 8; ++l)
          weights[(static_cast<std::size_t>(b) * points + p) * 8 + l] = l == p % 8 ? 0.0 : weight(rng);
    }
  }
  TableWeights view() const { return {weights.data(), first_point.data(), last_point.data(), blocks, points}; }

  // Row r's sum, term by term over its block's span.
  Vec3r plain_sum(int r, const double* x, const double* y, const double* z) const {
    const int b = r / 8, l = r % 8;
    Vec3r sum;
    for (int p = first_point[b]; p < last_point[b]; ++p) {
      const double w = weights[(static_cast<std::size_t>(b) * points + p) * 8 + l];
      sum.x += w * x[p];
      sum.y += w * y[p];
      sum.z += w * z[p];
    }
    return sum;
  }
};

bool same_bits(const Vec3r& a, const Vec3r& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_plain_sums(TableProductVersion version) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coordinate(-1e3, 1e3);
  for (int points : {1, 12, 37, 64})
    for (int blocks : {1, 2, 5, 20}) {
      SCOPED_TRACE(::testing::Message() << points << " points, " << blocks << " blocks");
      const RandomTable table(points, blocks, rng);
      std::vector<double> x(points), y(points), z(points);
      for (int p = 0; p < points; ++p) {
        x[p] = coordinate(rng);
        y[p] = p % 5 == 0 ? -x[p] : coordinate(rng);
        z[p] = p % 7 == 0 ? 0.0 : coordinate(rng);
      }
      std::vector<Vec3r> out(8 * static_cast<std::size_t>(blocks));
      table_product(version, table.view(), x.data(), y.data(), z.data(), out.data());
      for (int r = 0; r < 8 * blocks; ++r)
        EXPECT_TRUE(same_bits(out[r], table.plain_sum(r, x.data(), y.data(), z.data()))) << "row " << r;
    }
}

TEST(TableProduct, OneBlockAtATimeGivesEachRowsPlainSum) {
  ASSERT_TRUE(runs_here(TableProductVersion::kBlocks)) << "the portable version runs everywhere";
  expect_plain_sums(TableProductVersion::kBlocks);
}

TEST(TableProduct, TwoBlocksAtATimeGiveEachRowsPlainSumToo) {
  if (!runs_here(TableProductVersion::kPairsOfBlocks)) GTEST_SKIP() << "this processor has no AVX-512";
  expect_plain_sums(TableProductVersion::kPairsOfBlocks);
}

}  // namespace
}  // namespace fdtess::testing
