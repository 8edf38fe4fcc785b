// FaceOrigins (io/face_origins.h): each face's origin reads back as the text a message names,
// whether it was given as a line, as a whole place, or copied from another soup's face.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "io/face_origins.h"

namespace fdtess::testing {
namespace {

TEST(FaceOrigins, LinesReadBackAsLineLabels) {
  FaceOrigins origins;
  for (std::uint64_t line : {7u, 8u, 12u, 9u}) origins.add_line(line);
  EXPECT_EQ(origins.size(), 4u);
  EXPECT_EQ(origins.texts(), (std::vector<std::string>{"line 7", "line 8", "line 12", "line 9"}));
}

TEST(FaceOrigins, PlacesReadBackWhole) {
  FaceOrigins origins;
  origins.add_place("mesh 0 primitive 0");
  origins.add_place("mesh 0 primitive 0");
  origins.add_place("mesh 2 primitive 1");
  origins.add_place("mesh 0 primitive 0");
  EXPECT_EQ(origins.texts(), (std::vector<std::string>{"mesh 0 primitive 0", "mesh 0 primitive 0",
                                                       "mesh 2 primitive 1", "mesh 0 primitive 0"}));
}

TEST(FaceOrigins, LinesAndPlacesMix) {
  FaceOrigins origins;
  origins.add_line(3);
  origins.add_place("line");  // a place that happens to read like the line prefix
  origins.add_line(4);
  origins.add_place("face");
  origins.add_line(5);
  EXPECT_EQ(origins.texts(), (std::vector<std::string>{"line 3", "line", "line 4", "face", "line 5"}));
}

TEST(FaceOrigins, CopiesKeepTheTextInAnyOrder) {
  FaceOrigins from;
  from.add_line(10);
  from.add_place("mesh 1 primitive 0");
  from.add_line(11);
  from.add_line(4000000000u);
  FaceOrigins to;
  for (std::size_t f : {3u, 1u, 1u, 0u, 2u}) to.add_copy(from, f);
  EXPECT_EQ(to.texts(), (std::vector<std::string>{"line 4000000000", "mesh 1 primitive 0",
                                                  "mesh 1 primitive 0", "line 10", "line 11"}));
}

TEST(FaceOrigins, LinesPastThirtyTwoBitsKeepTheirNumber) {
  FaceOrigins origins;
  origins.add_line(0xFFFFFFFEu);
  origins.add_line(0xFFFFFFFFu);
  origins.add_line(std::uint64_t{1} << 40);
  EXPECT_EQ(origins.texts(), (std::vector<std::string>{"line 4294967294", "line 4294967295",
                                                       "line 1099511627776"}));
}

TEST(FaceOrigins, OnlyFacesGivenAnOriginHaveOne) {
  FaceOrigins origins;
  EXPECT_FALSE(origins.has(0));
  origins.add_line(1);
  EXPECT_TRUE(origins.has(0));
  EXPECT_FALSE(origins.has(1));
  EXPECT_THROW(origins[1], std::out_of_range);
  FaceOrigins other;
  EXPECT_THROW(other.add_copy(origins, 1), std::out_of_range);
}

}  // namespace
}  // namespace fdtess::testing
