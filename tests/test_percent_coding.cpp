// RFC 3986 percent-encoding of glTF URIs (util/percent_coding.h).
#include <gtest/gtest.h>

#include "util/percent_coding.h"

namespace fdtess {
namespace {

TEST(PercentCoding, DecodesEachEscapeToItsByte) {
  EXPECT_EQ(percent_decode("a%20b%2fc%2Fd"), "a b/c/d");
  EXPECT_EQ(percent_decode("%41%42"), "AB");
  EXPECT_EQ(percent_decode("plain.png"), "plain.png");
  EXPECT_EQ(percent_decode(""), "");
  EXPECT_EQ(percent_decode("%00"), std::string(1, '\0'));
}

TEST(PercentCoding, StrictDecodingRefusesAMalformedEscape) {
  EXPECT_FALSE(percent_decode("a%2"));
  EXPECT_FALSE(percent_decode("%"));
  EXPECT_FALSE(percent_decode("%g0"));
  EXPECT_FALSE(percent_decode("100%.png"));
}

TEST(PercentCoding, LenientDecodingKeepsAMalformedEscapeAsItIs) {
  EXPECT_EQ(percent_decode_leniently("100%.png"), "100%.png");
  EXPECT_EQ(percent_decode_leniently("a%2"), "a%2");
  EXPECT_EQ(percent_decode_leniently("%g0%41"), "%g0A");
  EXPECT_EQ(percent_decode_leniently("..%2f..%2fetc"), "../../etc");
}

TEST(PercentCoding, EncodesAPathSoThatDecodingGivesItBack) {
  EXPECT_EQ(percent_encode_path("tex/a b#1.png"), "tex/a%20b%231.png");
  EXPECT_EQ(percent_encode_path("~_-.AZaz09/"), "~_-.AZaz09/");
  EXPECT_EQ(percent_encode_path("\xC3\xA9"), "%C3%A9");
  const std::string path = "sub dir/\xE2\x82\xAC 100%.png";
  EXPECT_EQ(percent_decode(percent_encode_path(path)), path);
}

TEST(PercentCoding, EncodesASegmentWithItsSlashesEscaped) {
  EXPECT_EQ(percent_encode_segment("a/b c.bin"), "a%2Fb%20c.bin");
  EXPECT_EQ(percent_encode_segment("scene-1.bin"), "scene-1.bin");
  EXPECT_EQ(percent_decode(percent_encode_segment("x/y%z")), "x/y%z");
}

}  // namespace
}  // namespace fdtess
