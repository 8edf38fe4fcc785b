// repeated_value (util/repeated_value.h): a face's corners must be distinct vertices, checked
// pair by pair for short faces and by sorting for long ones; both ways find every repeat.
#include <gtest/gtest.h>

#include <numeric>
#include <vector>

#include "util/repeated_value.h"

namespace fdtess::testing {
namespace {

TEST(RepeatedValue, FindsNoneInDistinctValues) {
  EXPECT_FALSE(repeated_value({}));
  for (const std::size_t size : {std::size_t{1}, std::size_t{4}, kPairwiseRepeatCheck, kPairwiseRepeatCheck + 1,
                                 std::size_t{100}}) {
    std::vector<std::uint32_t> values(size);
    std::iota(values.rbegin(), values.rend(), 7u);
    EXPECT_FALSE(repeated_value(values)) << size << " values";
  }
}

TEST(RepeatedValue, GivesTheFirstValueThatOccursAgainInAShortList) {
  const std::vector<std::uint32_t> quad = {5, 9, 5, 2};
  EXPECT_EQ(repeated_value(quad), 5u);
  const std::vector<std::uint32_t> two_repeats = {8, 3, 1, 3, 8};
  EXPECT_EQ(repeated_value(two_repeats), 8u) << "8 comes first";
  const std::vector<std::uint32_t> neighbours = {4, 6, 6};
  EXPECT_EQ(repeated_value(neighbours), 6u);
}

TEST(RepeatedValue, GivesTheSmallestRepeatedValueInALongList) {
  std::vector<std::uint32_t> values(kPairwiseRepeatCheck + 20);
  std::iota(values.begin(), values.end(), 100u);
  values.back() = 130;   // 130 twice
  values.front() = 120;  // 120 twice: the smallest repeat
  EXPECT_EQ(repeated_value(values), 120u);
}

}  // namespace
}  // namespace fdtess::testing
