// The OBJ reader's contract: what it reads, what it ignores, and the one-line error it gives
// for each kind of bad input, naming the file and the line.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <streambuf>
#include <string>
#include <utility>
#include <vector>

#include "io/obj_reader.h"
#include "io/obj_text.h"
#include "util/error.h"

namespace {

using fdtess::BoundaryMode;
using fdtess::InputError;
using fdtess::PolygonSoup;
using fdtess::read_obj;
using fdtess::read_obj_file;

std::string data_file(const std::string& name) {
  return std::string(FDTESS_SOURCE_DIR) + "/tests/data/io/obj/" + name;
}

PolygonSoup obj(const std::string& text) {
  std::istringstream in(text);
  return read_obj(in, "test.obj");
}

// The message of the InputError that reading `text` throws, or "" when it reads.
std::string obj_error(const std::string& text) {
  try {
    obj(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string file_error(const std::string& name) {
  try {
    read_obj_file(data_file(name));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::vector<std::uint32_t> face(const PolygonSoup& soup, std::size_t f) {
  return {soup.face_vertices.begin() + soup.face_offsets[f],
          soup.face_vertices.begin() + soup.face_offsets[f + 1]};
}

std::vector<std::uint32_t> face_uvs(const PolygonSoup& soup, std::size_t f) {
  return {soup.corner_uv.begin() + soup.face_offsets[f],
          soup.corner_uv.begin() + soup.face_offsets[f + 1]};
}

const std::string kTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
const std::string kSquare = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";

#define EXPECT_CONTAINS(haystack, needle) EXPECT_PRED_FORMAT2(::testing::IsSubstring, needle, haystack)

// --- What is read -------------------------------------------------------------------------

TEST(ObjReader, ReadsPositionsAndFacesOfAnySizeAsZeroBasedIndices) {
  const PolygonSoup soup = obj(
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv -1 0.5 0\n"
      "f 1 2 3\n"
      "f 1 3 4 5 2\n");
  ASSERT_EQ(soup.positions.size(), 5u);
  EXPECT_EQ(soup.positions[4], (fdtess::Vec3d{-1, 0.5, 0}));
  ASSERT_EQ(soup.faces(), 2u);
  EXPECT_EQ(face(soup, 0), (std::vector<std::uint32_t>{0, 1, 2}));
  EXPECT_EQ(face(soup, 1), (std::vector<std::uint32_t>{0, 2, 3, 4, 1}));
  EXPECT_EQ(soup.face_origin.texts(), (std::vector<std::string>{"line 6", "line 7"}));
  EXPECT_EQ(soup.source, "test.obj");
  EXPECT_TRUE(soup.uvs.empty());
  EXPECT_TRUE(soup.corner_uv.empty());
}

TEST(ObjReader, IgnoresTheWComponentAndVertexColours) {
  const PolygonSoup soup = obj("v 1 2 3 0.5\nv 4 5 6 0.1 0.2 0.3\nv 7 8 9\nf 1 2 3\n");
  EXPECT_EQ(soup.positions[0], (fdtess::Vec3d{1, 2, 3}));
  EXPECT_EQ(soup.positions[1], (fdtess::Vec3d{4, 5, 6}));
  const PolygonSoup cube = read_obj_file(data_file("assimp_cube_with_vertexcolors.obj"));
  EXPECT_EQ(cube.positions.size(), 8u);
  EXPECT_EQ(cube.faces(), 12u);
  EXPECT_EQ(cube.positions[7], (fdtess::Vec3d{1, 1, 1}));
}

TEST(ObjReader, KeepsTextureCoordinatesPerCorner) {
  const PolygonSoup soup = obj(kSquare +
                               "vt 0 0\nvt 1 0 0.5\nvt 1 1\nvt 0.25\n"
                               "f 1/1 2/2 3/3\n"
                               "f 1/1 3/3 4/4\n");
  ASSERT_EQ(soup.uvs.size(), 4u);
  EXPECT_EQ(soup.uvs[1], (fdtess::Vec2d{1, 0}));     // w is ignored
  EXPECT_EQ(soup.uvs[3], (fdtess::Vec2d{0.25, 0}));  // v defaults to 0
  EXPECT_EQ(face_uvs(soup, 0), (std::vector<std::uint32_t>{0, 1, 2}));
  EXPECT_EQ(face_uvs(soup, 1), (std::vector<std::uint32_t>{0, 2, 3}));
}

TEST(ObjReader, AcceptsEveryCornerForm) {
  const std::string head = kTriangle + "vt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\n";
  const PolygonSoup v = obj(head + "f 1 2 3\n");
  const PolygonSoup v_vt = obj(head + "f 1/3 2/2 3/1\n");
  const PolygonSoup v_vn = obj(head + "f 1//1 2//1 3//1\n");
  const PolygonSoup v_vt_vn = obj(head + "f 1/3/1 2/2/1 3/1/1\n");
  for (const PolygonSoup* soup : {&v, &v_vt, &v_vn, &v_vt_vn}) {
    EXPECT_EQ(face(*soup, 0), (std::vector<std::uint32_t>{0, 1, 2}));
  }
  EXPECT_TRUE(v.corner_uv.empty());
  EXPECT_TRUE(v_vn.corner_uv.empty());
  EXPECT_EQ(face_uvs(v_vt, 0), (std::vector<std::uint32_t>{2, 1, 0}));
  EXPECT_EQ(face_uvs(v_vt_vn, 0), (std::vector<std::uint32_t>{2, 1, 0}));
}

TEST(ObjReader, ResolvesNegativeIndicesAgainstTheElementsReadSoFar) {
  const PolygonSoup soup = obj(kTriangle + "vt 0 0\nvt 1 0\nvt 0 1\n" +
                               "f -3/-3 -2/-2 -1/-1\n" + kTriangle + "vt 0 0\n" +
                               "f -3/-1 -2/-2 -1/-3\n");
  EXPECT_EQ(face(soup, 0), (std::vector<std::uint32_t>{0, 1, 2}));
  EXPECT_EQ(face(soup, 1), (std::vector<std::uint32_t>{3, 4, 5}));
  EXPECT_EQ(face_uvs(soup, 1), (std::vector<std::uint32_t>{3, 2, 1}));
}

TEST(ObjReader, AcceptsPositiveIndicesToVerticesDefinedLater) {
  const PolygonSoup soup = obj("f 1 2 3\n" + kTriangle);
  EXPECT_EQ(soup.positions.size(), 3u);
  EXPECT_EQ(face(soup, 0), (std::vector<std::uint32_t>{0, 1, 2}));
}

TEST(ObjReader, IgnoresGroupsMaterialsSmoothingLinesAndPoints) {
  const PolygonSoup soup = obj("mtllib box.mtl\no box\ng side\ns 1\nusemtl red\n" + kSquare +
                               "l 1 2\np 3\ns off\nf 1 2 3 4\n");
  EXPECT_EQ(soup.faces(), 1u);
  const PolygonSoup mixed = read_obj_file(data_file("assimp_testmixed.obj"));
  EXPECT_EQ(mixed.faces(), 6u);
  EXPECT_EQ(mixed.face_origin[0], "line 25");
}

TEST(ObjReader, SkipsCommentsAndBlankLinesAndTrailingComments) {
  const PolygonSoup soup = obj("# a comment\n\n   \nv 0 0 0 # origin\nv 1 0 0\nv 0 1 0\n"
                               "f 1 2 3 # the face\n#f 1 2 3\n");
  EXPECT_EQ(soup.faces(), 1u);
  EXPECT_EQ(soup.face_origin[0], "line 7");
}

TEST(ObjReader, AcceptsCrlfCrTabsAndRunsOfSpaces) {
  const PolygonSoup crlf = obj("v\t0  0\t\t0  \r\nv 1 0 0\r\nv 0 1 0\r\nf  1\t2   3 \r\n");
  EXPECT_EQ(crlf.positions[0], (fdtess::Vec3d{0, 0, 0}));
  EXPECT_EQ(crlf.face_origin[0], "line 4");
  const PolygonSoup cr = obj("v 0 0 0\rv 1 0 0\rv 0 1 0\r\rf 1 2 3\r");
  EXPECT_EQ(cr.face_origin[0], "line 5");
  const PolygonSoup spaces = read_obj_file(data_file("assimp_multiple_spaces.obj"));
  EXPECT_EQ(spaces.positions.size(), 4u);
  EXPECT_EQ(spaces.faces(), 1u);
}

TEST(ObjReader, ReadsALastLineWithoutANewline) {
  EXPECT_EQ(obj(kTriangle + "f 1 2 3").faces(), 1u);
  EXPECT_EQ(read_obj_file(data_file("assimp_box_without_lineending.obj")).faces(), 6u);
}

TEST(ObjReader, JoinsALineEndingInABackslashWithTheNext) {
  const PolygonSoup soup = obj(kSquare + "f 1 2 \\\n 3\\\n4\n# not continued \\\nf 1 2 3\n");
  ASSERT_EQ(soup.faces(), 2u);
  EXPECT_EQ(face(soup, 0), (std::vector<std::uint32_t>{0, 1, 2, 3}));
  EXPECT_EQ(soup.face_origin.texts(), (std::vector<std::string>{"line 5", "line 9"}));
}

TEST(ObjReader, ReadsEveryDecimalNumberFormStrtodReads) {
  const PolygonSoup soup = obj("v 1. +1 1e2\nv 2.e1 1E2 -.5\nv +2.5e-1 -3E+1 0.000001\nf 1 2 3\n");
  EXPECT_EQ(soup.positions[0], (fdtess::Vec3d{1, 1, 100}));
  EXPECT_EQ(soup.positions[1], (fdtess::Vec3d{20, 100, -0.5}));
  EXPECT_EQ(soup.positions[2], (fdtess::Vec3d{0.25, -30, 1e-6}));
}

TEST(ObjReader, SkipsAUtf8ByteOrderMark) {
  EXPECT_EQ(obj("\xEF\xBB\xBF" + kTriangle + "f 1 2 3\n").positions.size(), 3u);
}

TEST(ObjReader, DropsTextureCoordinatesNoFaceUses) {
  const PolygonSoup soup = obj(kTriangle + "vt 0 0\nf 1 2 3\n");
  EXPECT_TRUE(soup.uvs.empty());
  EXPECT_TRUE(soup.corner_uv.empty());
}

TEST(ObjReader, StreamsFilesAndLinesLongerThanItsReadChunk) {
  // 20,000 corners make a face line of over 100 KB, longer than the 64 KiB read chunk.
  std::string text;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    text += "v ";
    text += std::to_string(i);
    text += i % 2 ? " 1 0\n" : " 0 0\n";
  }
  text += "f";
  for (int i = n; i >= 1; --i) {
    text += ' ';
    text += std::to_string(i);
  }
  text += "\nf 1 2 3\n";
  const PolygonSoup soup = obj(text);
  ASSERT_EQ(soup.faces(), 2u);
  EXPECT_EQ(soup.face_size(0), static_cast<std::size_t>(n));
  EXPECT_EQ(face(soup, 0).back(), 0u);
  EXPECT_EQ(soup.face_origin[1], "line " + std::to_string(n + 2));
}

TEST(ObjReader, ReadsRealWorldFiles) {
  const PolygonSoup quads = read_obj_file(data_file("draco_cube_quads.obj"));
  EXPECT_EQ(quads.positions.size(), 8u);
  EXPECT_EQ(quads.faces(), 6u);
  EXPECT_EQ(quads.uvs.size(), 4u);
  EXPECT_EQ(quads.corner_uv.size(), 24u);
  EXPECT_EQ(quads.source, data_file("draco_cube_quads.obj"));
  const PolygonSoup box = read_obj_file(data_file("assimp_box.obj"));
  EXPECT_EQ(box.faces(), 6u);
  const PolygonSoup extra = read_obj_file(data_file("draco_extra_vertex.obj"));
  EXPECT_EQ(extra.positions.size(), 10u);  // the unused 10th vertex stays
  EXPECT_EQ(extra.faces(), 3u);
}

// --- Plain lines -------------------------------------------------------------------------
// Most lines are read in place by a fast path that takes plain numbers only, and leaves any
// other line to the field-by-field reading: these are the places where the two must agree.

// A decimal of random length around the limits of the fast path's exact reading (19 digits, a
// mantissa of 2^53, powers of ten up to 22), within float32's range.
std::string random_decimal(std::mt19937_64& random) {
  auto digits = [&random](int count) {
    std::string s;
    for (int i = 0; i < count; ++i) s += static_cast<char>('0' + random() % 10);
    return s;
  };
  std::string s = random() % 3 == 0 ? "-" : random() % 5 == 0 ? "+" : "";
  const int whole = static_cast<int>(random() % 4);
  s += digits(whole) + "." + digits(static_cast<int>(random() % 24) + (whole == 0 ? 1 : 0));
  if (random() % 4 == 0) s += "e" + std::to_string(static_cast<int>(random() % 61) - 30);
  return s;
}

TEST(ObjPlainLines, CoordinatesAreTheDoublesParseNumberGivesBitForBit) {
  std::vector<std::string> numbers = {
      "9007199254740992", "9007199254740993", "9007199254740995", "1e22", "1e23", "1e-22", "1e-23",
      "1234567890123456789", "12345678901234567890", "0.1", "0.3", "-0", "-0.0", "+.5", "5.", "-.25",
      "0000000000000000001.5", "00000000000000000001.5", "123456789012345678e-30", "4.9e-324",
      "2.2250738585072014e-308", "3.4028234e38", "-3.4028234e38", "1E+005", "1e0001", "0.0000001e-7"};
  std::mt19937_64 random(2024);
  while (numbers.size() < 3000) numbers.push_back(random_decimal(random));
  std::string text;
  for (std::size_t i = 0; i < numbers.size(); i += 3) {
    text += "v " + numbers[i] + " " + numbers[i + 1] + " " + numbers[i + 2] + "\n";
  }
  const PolygonSoup soup = obj(text + "f 1 2 3\n");
  ASSERT_EQ(soup.positions.size(), numbers.size() / 3);
  for (std::size_t i = 0; i < numbers.size(); ++i) {
    const std::optional<double> expected = fdtess::parse_number(numbers[i]);
    ASSERT_TRUE(expected.has_value()) << numbers[i];
    EXPECT_EQ(std::bit_cast<std::uint64_t>(soup.positions[i / 3][i % 3]),
              std::bit_cast<std::uint64_t>(*expected))
        << numbers[i];
  }
}

TEST(ObjPlainLines, AlmostPlainNumbersAreStillErrors) {
  EXPECT_CONTAINS(obj_error("v 1 2 1e\n"), "test.obj:line 1: column 7: '1e' is not a number");
  EXPECT_CONTAINS(obj_error("v 1 2 1e+\n"), "column 7: '1e+' is not a number");
  EXPECT_CONTAINS(obj_error("v 1 2 .\n"), "column 7: '.' is not a number");
  EXPECT_CONTAINS(obj_error("v 1 2 --1\n"), "column 7: '--1' is not a number");
  EXPECT_CONTAINS(obj_error("v 1 2 1.5.3\n"), "column 7: '1.5.3' is not a number");
  EXPECT_CONTAINS(obj_error("v 1 2 3#c\n"), "column 7: '3#c' is not a number");
  EXPECT_CONTAINS(obj_error(kTriangle + "f 1 2 3#c\n"), "line 4: column 7: '3#c' is not a vertex index");
}

TEST(ObjPlainLines, IndicesMayCountBackOrHaveLeadingZeros) {
  const PolygonSoup soup = obj(kSquare + "f -4 -3 -2 -1\nf 0000000001 2 00000000003\n");
  EXPECT_EQ(face(soup, 0), (std::vector<std::uint32_t>{0, 1, 2, 3}));
  EXPECT_EQ(face(soup, 1), (std::vector<std::uint32_t>{0, 1, 2}));
  EXPECT_CONTAINS(obj_error(kSquare + "f 1 2 -0\n"),
                  "test.obj:line 5: column 7: vertex index 0 is invalid (OBJ indices start at 1)");
}

TEST(ObjPlainLines, CornersWithEmptyTrailingParts) {
  // "v/" and "v//" have no texture coordinate, "v/vt/" no normal.
  const PolygonSoup bare = obj(kTriangle + "f 1/ 2// 3\n");
  EXPECT_EQ(bare.face_vertices, (std::vector<std::uint32_t>{0, 1, 2}));
  EXPECT_TRUE(bare.corner_uv.empty());
  const PolygonSoup uvs = obj(kTriangle + "vt 0 0\nvt 1 0\nvt 0 1\nf 1/3/ 2/2/ 3/1/\n");
  EXPECT_EQ(face_uvs(uvs, 0), (std::vector<std::uint32_t>{2, 1, 0}));
}

TEST(ObjPlainLines, BlanksOtherThanTheSpaceSeparateFields) {
  const PolygonSoup soup = obj("v\t1\v2\f3\nv 1 0 0\t\nv 0 1 0 \t \nf\t1 2\t3\n");
  EXPECT_EQ(soup.positions[0], (fdtess::Vec3d{1, 2, 3}));
  EXPECT_EQ(soup.face_vertices, (std::vector<std::uint32_t>{0, 1, 2}));
}

TEST(ObjPlainLines, ACarriageReturnEndsTheLineEvenBetweenCorners) {
  // '\r' is a blank to the field-by-field reading, which never sees one inside a line.
  EXPECT_CONTAINS(obj_error(kSquare + "f 1 2\r3 4\n"),
                  "test.obj:line 5: a face needs at least 3 corners, this one has 2");
  const PolygonSoup soup = obj(kSquare + "f 1 2 3\rf 1 3 4\r\n");
  EXPECT_EQ(soup.face_origin.texts(), (std::vector<std::string>{"line 5", "line 6"}));
}

TEST(ObjPlainLines, FaceLabelsCountEveryLineAcrossEachNewDigit) {
  // Consecutive faces' labels are counted up in place: 9 to 10, 99 to 100, 999 to 1000, and
  // after a line that is not a face.
  std::string text = kTriangle;
  std::vector<std::string> labels;
  for (int line = 4; line <= 1200; ++line) {
    text += line % 7 == 0 ? "# not a face\n" : "f 1 2 3\n";
    if (line % 7 != 0) labels.push_back("line " + std::to_string(line));
  }
  EXPECT_EQ(obj(text).face_origin.texts(), labels);
}

TEST(ObjPlainLines, LinesAndLineEndsAcrossTheReadChunkAreReadWhole) {
  constexpr std::size_t kChunk = 65536;
  // A "\r\n" whose '\r' is the first chunk's last byte, so that its '\n' comes with the next.
  std::string crlf = "v 0 0 0\r\nv 1 0 0\r\nv 1 1 0\r\nv 0 1 0\r\n";
  crlf += "# " + std::string(kChunk - crlf.size() - 3, 'x') + "\r\n";
  ASSERT_EQ(crlf[kChunk - 1], '\r');
  for (int i = 0; i < 3000; ++i) crlf += "f 1 2 3 4\r\n";
  const PolygonSoup faces = obj(crlf);
  ASSERT_EQ(faces.faces(), 3000u);
  EXPECT_EQ(faces.face_origin[0], "line 6");
  EXPECT_EQ(faces.face_origin[faces.face_origin.size() - 1], "line 3005");
  // A vertex line that the first chunk ends in the middle of.
  std::string split = kSquare;
  split += "# " + std::string(kChunk - split.size() - 3 - 5, 'x') + "\n";
  split += "v 0.25 0.5 0.75\nf 1 2 5\n";
  ASSERT_EQ(split.substr(kChunk - 5, 5), "v 0.2");
  const PolygonSoup vertex = obj(split);
  EXPECT_EQ(vertex.positions[4], (fdtess::Vec3d{0.25, 0.5, 0.75}));
  EXPECT_EQ(vertex.face_origin.texts(), (std::vector<std::string>{"line 7"}));
}

// --- OpenSubdiv tags ----------------------------------------------------------------------

TEST(ObjTags, CreaseTakesVertexPairsWithOneSharpnessForAllOrOnePerPair) {
  const PolygonSoup soup = obj(kSquare + "f 1 2 3 4\n"
                               "t crease 4/1/0 0 1 1 2 3.0\n"
                               "t crease 4/2/0 2 3 3 0 1.5 2.5\n");
  ASSERT_EQ(soup.creases.size(), 4u);
  EXPECT_EQ(soup.creases[0].v0, 0u);
  EXPECT_EQ(soup.creases[0].v1, 1u);
  EXPECT_EQ(soup.creases[1].v0, 1u);
  EXPECT_EQ(soup.creases[1].v1, 2u);
  EXPECT_FLOAT_EQ(soup.creases[0].sharpness, 3.0f);
  EXPECT_FLOAT_EQ(soup.creases[1].sharpness, 3.0f);
  EXPECT_FLOAT_EQ(soup.creases[2].sharpness, 1.5f);
  EXPECT_FLOAT_EQ(soup.creases[3].sharpness, 2.5f);
  EXPECT_EQ(soup.creases[3].v1, 0u);
}

TEST(ObjTags, ReadsOpenSubdivCreaseShapes) {
  const PolygonSoup cube = read_obj_file(data_file("catmark_cube_creases0.obj"));
  ASSERT_EQ(cube.creases.size(), 2u);
  EXPECT_EQ(cube.creases[1].v0, 1u);
  EXPECT_EQ(cube.creases[1].v1, 3u);
  EXPECT_FLOAT_EQ(cube.creases[1].sharpness, 2.0f);
  EXPECT_EQ(cube.boundary_tag, BoundaryMode::kEdgeOnly);  // interpolateboundary 2
  EXPECT_EQ(cube.uvs.size(), 14u);
  const PolygonSoup chaikin = read_obj_file(data_file("catmark_chaikin1.obj"));
  EXPECT_EQ(chaikin.creases.size(), 28u);
  EXPECT_EQ(chaikin.crease_method, "chaikin");
  const PolygonSoup dart = read_obj_file(data_file("catmark_dart_edgecorner.obj"));
  EXPECT_EQ(dart.boundary_tag, BoundaryMode::kEdgeAndCorner);  // interpolateboundary 1
  EXPECT_EQ(dart.creases.size(), 2u);
}

TEST(ObjTags, CornerTakesVerticesAndSharpness) {
  const PolygonSoup soup = read_obj_file(data_file("catmark_edgeonly.obj"));
  ASSERT_EQ(soup.corners.size(), 6u);
  EXPECT_EQ(soup.corners[0].vertex, 16u);
  EXPECT_FLOAT_EQ(soup.corners[0].sharpness, 10.0f);
  EXPECT_EQ(soup.corners[5].vertex, 39u);
  EXPECT_FLOAT_EQ(soup.corners[5].sharpness, 2.0f);
  const PolygonSoup each = obj(kTriangle + "f 1 2 3\nt corner 2/2/0 0 2 0.5 4\n");
  ASSERT_EQ(each.corners.size(), 2u);
  EXPECT_FLOAT_EQ(each.corners[1].sharpness, 4.0f);
}

TEST(ObjTags, HoleTakesFaceIndices) {
  const PolygonSoup soup = read_obj_file(data_file("catmark_hole_test1.obj"));
  EXPECT_EQ(soup.holes, (std::vector<std::uint32_t>{1}));
}

TEST(ObjTags, InterpolateBoundaryZeroIsLeftUnsetWithAWarning) {
  const PolygonSoup soup = obj(kTriangle + "f 1 2 3\nt interpolateboundary 1/0/0 0\n");
  EXPECT_FALSE(soup.boundary_tag.has_value());
  ASSERT_EQ(soup.warnings.size(), 1u);
  EXPECT_CONTAINS(soup.warnings[0], "test.obj:line 5: t interpolateboundary 0");
}

TEST(ObjTags, CreaseMethodIsNormalOrChaikin) {
  EXPECT_EQ(obj(kTriangle + "f 1 2 3\nt creasemethod 0/0/1 normal\n").crease_method, "normal");
  EXPECT_CONTAINS(obj_error(kTriangle + "f 1 2 3\nt creasemethod 0/0/1 smooth\n"),
                  "test.obj:line 5: t creasemethod must be 'normal' or 'chaikin'");
}

TEST(ObjTags, NegativeSharpnessMeansSmoothAsInOpenSubdiv) {
  EXPECT_EQ(obj(kTriangle + "f 1 2 3\nt crease 2/1/0 0 1 -2\n").creases[0].sharpness, 0.0f);
}

TEST(ObjTags, OtherTagsAreIgnoredWithOneWarningPerName) {
  const PolygonSoup soup = obj(kTriangle + "f 1 2 3\nt vertexedit 1/2/0 0 1 2 x\n"
                               "t vertexedit 0/0/0\nt smoothtriangles 0/0/1 smooth\n");
  ASSERT_EQ(soup.warnings.size(), 2u);
  EXPECT_CONTAINS(soup.warnings[0], "line 5: tag 'vertexedit' is not supported");
  EXPECT_CONTAINS(soup.warnings[1], "line 7: tag 'smoothtriangles'");
}

TEST(ObjTags, MalformedTagsNameTheirLine) {
  const std::string mesh = kSquare + "f 1 2 3 4\n";  // tags start on line 6
  EXPECT_CONTAINS(obj_error(mesh + "t crease 2/1/0 0 1\n"),
                  "test.obj:line 6: t crease: the line ends after 2 of the 3 arguments");
  EXPECT_CONTAINS(obj_error(mesh + "t crease 3/1/0 0 1 2 1.0\n"), "line 6: t crease needs vertex pairs");
  EXPECT_CONTAINS(obj_error(mesh + "t crease 4/3/0 0 1 1 2 1 2 3\n"),
                  "line 6: t crease needs one sharpness for all its pairs or one per pair");
  EXPECT_CONTAINS(obj_error(mesh + "t crease 2/1/0 0 1 1.0 extra\n"),
                  "line 6: t crease: column 24: more arguments");
  EXPECT_CONTAINS(obj_error(mesh + "t crease 2/1/0 2 2 1.0\n"), "line 6: t crease: pair 1 joins vertex 2 to itself");
  EXPECT_CONTAINS(obj_error(mesh + "t crease 2/1/0 0 -1 1.0\n"), "line 6: tag vertex index -1 is negative");
  EXPECT_CONTAINS(obj_error(mesh + "t crease 2/1/0 0 x 1.0\n"), "line 6: t crease: column 18: 'x' is not an integer");
  EXPECT_CONTAINS(obj_error(mesh + "t crease 2/1/0 0 1 nan\n"), "line 6: t crease: column 20: 'nan' is not a finite number");
  EXPECT_CONTAINS(obj_error(mesh + "t crease 2-1-0 0 1 1.0\n"), "line 6: column 10: '2-1-0' is not a tag's argument counts");
  EXPECT_CONTAINS(obj_error(mesh + "t interpolateboundary 1/0/0 3\n"),
                  "line 6: t interpolateboundary must be 0, 1 or 2, not 3");
  EXPECT_CONTAINS(obj_error(mesh + "t hole 1/1/0 0 1.0\n"), "line 6: t hole takes face indices only");
  EXPECT_CONTAINS(obj_error(mesh + "t\n"), "line 6: 't' needs a tag name");
}

TEST(ObjTags, TagIndicesPastTheEndNameTheTagLine) {
  const std::string mesh = kSquare + "f 1 2 3 4\n";
  EXPECT_CONTAINS(obj_error(mesh + "t crease 2/1/0 3 4 1.0\n"),
                  "test.obj:line 6: tag vertex 4 is past the 4 vertices of the file (tag indices start at 0)");
  EXPECT_CONTAINS(obj_error(mesh + "t corner 1/1/0 9 1.0\n"), "line 6: tag vertex 9 is past the 4 vertices");
  EXPECT_CONTAINS(obj_error(mesh + "t hole 1/0/0 1\n"), "line 6: tag face 1 is past the 1 faces");
  // Tags may come before the elements they name.
  EXPECT_EQ(obj("t hole 1/0/0 0\n" + mesh).holes.size(), 1u);
}

// --- Bad input ----------------------------------------------------------------------------

TEST(ObjErrors, AnEmptyFileOrAFileWithoutFacesHasNoFaces) {
  EXPECT_EQ(obj_error(""), "test.obj: no faces: the file is empty");
  EXPECT_CONTAINS(obj_error(kTriangle + "l 1 2 3\n"), "test.obj: no faces");
  EXPECT_CONTAINS(file_error("assimp_point_cloud.obj"), "assimp_point_cloud.obj: no faces");
  EXPECT_CONTAINS(file_error("assimp_testline.obj"), "assimp_testline.obj: no faces");
}

TEST(ObjErrors, BinaryDataIsNotAnObjFile) {
  EXPECT_CONTAINS(obj_error(kTriangle + std::string("f 1 2\0 3\n", 9)),
                  "test.obj:line 4: NUL byte at column 6: not a text file");
  EXPECT_CONTAINS(obj_error(kTriangle + "f 1 2 3\x1b\n"),
                  "test.obj:line 4: control character 0x1b at column 8");
  EXPECT_CONTAINS(obj_error(kTriangle + "\x89PNG\n"), "test.obj:line 4: unknown statement");
}

TEST(ObjErrors, AControlByteIsFoundAtAnyColumn) {
  // Lines are checked eight bytes at a time: a control byte in the first word, a later one and
  // the tail must all be found, and named at their column.
  for (std::size_t column = 9; column <= 30; ++column) {
    for (const char bad : {'\x7f', '\x01', '\x1f'}) {
      std::string comment = "# " + std::string(40, 'x');
      comment[column - 9] = bad;
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02x", static_cast<unsigned char>(bad));
      EXPECT_CONTAINS(obj_error(kTriangle + "f 1 2 3 " + comment + "\n"),
                      "test.obj:line 4: control character " + std::string(hex) + " at column " +
                          std::to_string(column));
    }
  }
  // Blanks other than the space, and UTF-8 text, are not control bytes.
  EXPECT_EQ(obj(kTriangle + "f\t1\v2\f3\t# caf\xc3\xa9 \xe2\x80\x94 na\xc3\xafve \xff\n").faces(), 1u);
}

TEST(ObjErrors, IndicesReadAsIntegersWithOptionalSigns) {
  EXPECT_EQ(obj(kTriangle + "f +1 2 -1\n").face_vertices, (std::vector<std::uint32_t>{0, 1, 2}));
  EXPECT_CONTAINS(obj_error(kTriangle + "f 1 2 3x\n"), "column 7: '3x' is not a vertex index");
  EXPECT_CONTAINS(obj_error(kTriangle + "f 1 2 -\n"), "column 7: '-' is not a vertex index");
  EXPECT_CONTAINS(obj_error(kTriangle + "f 1 2 +-3\n"), "column 7: '+-3' is not a vertex index");
  // 18 digits and more, up to int64's limits and past them.
  EXPECT_CONTAINS(obj_error(kTriangle + "f 1 2 999999999999999999\n"),
                  "vertex index 999999999999999999 is too large");
  EXPECT_CONTAINS(obj_error(kTriangle + "f 1 2 9223372036854775807\n"),
                  "vertex index 9223372036854775807 is too large");
  EXPECT_CONTAINS(obj_error(kTriangle + "f 1 2 9223372036854775808\n"),
                  "'9223372036854775808' is not a vertex index");
  EXPECT_CONTAINS(obj_error(kTriangle + "f 1 2 -9223372036854775808\n"),
                  "relative vertex index -9223372036854775808 reaches before the first one");
  EXPECT_CONTAINS(obj_error(kTriangle + "f 1 2 -9223372036854775809\n"),
                  "'-9223372036854775809' is not a vertex index");
}

TEST(ObjErrors, TagCountsLargerThanALineAreRejected) {
  EXPECT_CONTAINS(obj_error(kTriangle + "f 1 2 3\nt crease 9223372036854775807/1/0 1 2 3\n"),
                  "test.obj:line 5: column 10: '9223372036854775807/1/0' declares more arguments than a line can hold");
}

// Endless bytes without a line end: a 64 MiB line limit stops reading them.
class EndlessJunk : public std::streambuf {
 protected:
  int_type underflow() override {
    setg(chunk_, chunk_, chunk_ + sizeof chunk_);
    return 'x';
  }

 private:
  char chunk_[4096] = {};
};

TEST(ObjErrors, AnEndlessLineIsRejectedWithoutReadingItAll) {
  EndlessJunk junk;
  std::istream in(&junk);
  std::string message;
  try {
    read_obj(in, "junk.obj");
  } catch (const InputError& e) {
    message = e.what();
  }
  EXPECT_CONTAINS(message, "junk.obj:line 1: line longer than 64 MiB");
}

TEST(ObjErrors, UnknownStatementsAndFreeFormGeometryAreErrors) {
  EXPECT_CONTAINS(obj_error(kTriangle + "vx 1 2 3\nf 1 2 3\n"), "test.obj:line 4: unknown statement 'vx'");
  EXPECT_CONTAINS(obj_error("cstype bspline\n"), "test.obj:line 1: free-form geometry ('cstype') is not supported");
}

TEST(ObjErrors, IndexZeroIsInvalid) {
  EXPECT_CONTAINS(obj_error(kTriangle + "f 0 1 2\n"),
                  "test.obj:line 4: column 3: vertex index 0 is invalid (OBJ indices start at 1)");
}

TEST(ObjErrors, AnIndexPastTheLastVertexNamesTheFaceLine) {
  // One past the end: the case CGAL's reader accepts.
  EXPECT_CONTAINS(obj_error(kTriangle + "f 1 2 4\nf 1 2 3\n"),
                  "test.obj:line 4: vertex index 4 is past the 3 vertices of the file");
  EXPECT_CONTAINS(obj_error(kTriangle + "f 1 2 3\nf 1 2 99999999999\n"),
                  "test.obj:line 5: column 7: vertex index 99999999999 is too large");
}

TEST(ObjErrors, ANegativeIndexBeforeTheFirstVertexIsInvalid) {
  EXPECT_CONTAINS(obj_error(kTriangle + "f -1 -2 -4\n"),
                  "test.obj:line 4: column 9: relative vertex index -4 reaches before the first one (3 read so far)");
}

TEST(ObjErrors, AFaceNeedsThreeCorners) {
  EXPECT_CONTAINS(obj_error(kTriangle + "f 1 2\n"),
                  "test.obj:line 4: a face needs at least 3 corners, this one has 2");
  EXPECT_CONTAINS(obj_error(kTriangle + "f\n"), "line 4: a face needs at least 3 corners, this one has 0");
}

TEST(ObjErrors, AFaceThatRepeatsAVertexIsDegenerate) {
  EXPECT_CONTAINS(obj_error(kTriangle + "f 1 1 3\n"),
                  "test.obj:line 4: the face uses vertex 1 more than once; a degenerate face");
  // Absolute and relative indices naming the same vertex.
  EXPECT_CONTAINS(obj_error(kTriangle + "f 1 2 -3\n"), "line 4: the face uses vertex 1 more than once");
  EXPECT_CONTAINS(file_error("draco_deg_faces.obj"), "draco_deg_faces.obj:line 13: the face uses vertex 1");
  EXPECT_CONTAINS(file_error("assimp_box_longline.obj"), "assimp_box_longline.obj:line 24: the face uses vertex");
  EXPECT_CONTAINS(file_error("assimp_concave_polygon.obj"), "the face uses vertex");
}

TEST(ObjErrors, CoordinatesMustBeFinite) {
  EXPECT_CONTAINS(file_error("draco_inf_nan.obj"),
                  "draco_inf_nan.obj:line 1: column 3: 'inf' is not a finite number");
  EXPECT_CONTAINS(obj_error("v 0 0 0\nv 0 -NaN 0\n"), "test.obj:line 2: column 5: '-NaN' is not a finite number");
  EXPECT_CONTAINS(obj_error(kTriangle + "vt 0 1e999\nf 1/1 2/1 3/1\n"),
                  "test.obj:line 4: column 6: '1e999' is not a finite number");
}

TEST(ObjErrors, ALineWithTooFewNumbersIsTruncated) {
  EXPECT_CONTAINS(obj_error("v 1 2\n"), "test.obj:line 1: 'v' needs at least 3 numbers, found 2");
  EXPECT_CONTAINS(obj_error(kTriangle + "vt\n"), "test.obj:line 4: 'vt' needs at least 1 numbers, found 0");
  EXPECT_CONTAINS(obj_error(kTriangle + "vn 0 1\n"), "test.obj:line 4: 'vn' needs at least 3 numbers, found 2");
}

TEST(ObjErrors, MalformedNumbersAreErrors) {
  EXPECT_CONTAINS(file_error("assimp_number_formats.obj"),
                  "assimp_number_formats.obj:line 11: column 14: '3.1+e2' is not a number");
  EXPECT_CONTAINS(obj_error("v 1 2 3x\n"), "test.obj:line 1: column 7: '3x' is not a number");
  EXPECT_CONTAINS(obj_error("v 1 2 0x10\n"), "line 1: column 7: '0x10' is not a number");
  EXPECT_CONTAINS(obj_error("v 1 2 3 abc\n"), "line 1: column 9: 'abc' is not a number");
  EXPECT_CONTAINS(obj_error("v 1,5 2 3\n"), "line 1: column 3: '1,5' is not a number");
}

TEST(ObjErrors, MalformedCornersAreErrors) {
  EXPECT_CONTAINS(obj_error(kTriangle + "f 1/1/1/1 2 3\n"),
                  "test.obj:line 4: column 3: '1/1/1/1' is not a face corner");
  EXPECT_CONTAINS(obj_error(kTriangle + "f a 2 3\n"), "line 4: column 3: 'a' is not a vertex index");
  EXPECT_CONTAINS(obj_error(kTriangle + "f /1 2 3\n"), "line 4: column 3: '' is not a vertex index");
}

TEST(ObjErrors, NormalIndicesMustNameExistingNormals) {
  EXPECT_CONTAINS(file_error("draco_test_wrong_attribute_mapping.obj"),
                  "draco_test_wrong_attribute_mapping.obj:line 4: the face uses normals but the file has no vn lines");
  EXPECT_CONTAINS(obj_error(kTriangle + "vn 0 0 1\nf 1//1 2//1 3//2\n"),
                  "test.obj:line 5: normal index 2 is past the 1 vn lines of the file");
}

TEST(ObjErrors, TextureIndicesMustNameExistingTextureCoordinates) {
  EXPECT_CONTAINS(obj_error(kTriangle + "f 1/1 2/2 3/3\n"),
                  "test.obj:line 4: the face uses texture coordinates but the file has no vt lines");
  EXPECT_CONTAINS(obj_error(kTriangle + "vt 0 0\nf 1/1 2/1 3/2\n"),
                  "test.obj:line 5: texture coordinate index 2 is past the 1 vt lines of the file");
}

TEST(ObjErrors, TextureCoordinatesMustBeOnAllFacesOrNone) {
  const std::string head = kSquare + "vt 0 0\nvt 1 0\nvt 1 1\n";  // faces start on line 8
  EXPECT_CONTAINS(obj_error(head + "f 1/1 2/2 3/3\nf 1 3 4\n"),
                  "test.obj:line 9: the face has no texture coordinates but the face on line 8 has them");
  EXPECT_CONTAINS(obj_error(head + "f 1 2 3\nf 1/1 3/2 4/3\n"),
                  "test.obj:line 9: the face has texture coordinates but the face on line 8 has none");
  EXPECT_CONTAINS(obj_error(head + "f 1/1 2 3/3\n"),
                  "test.obj:line 8: only some corners of the face have a texture coordinate");
}

TEST(ObjErrors, Utf16IsNotSupported) {
  EXPECT_CONTAINS(file_error("assimp_box_UTF16BE.obj"),
                  "assimp_box_UTF16BE.obj:line 1: the file is UTF-16 text, which is not supported");
  // Without a byte order mark, the NUL bytes give it away.
  EXPECT_CONTAINS(obj_error(std::string("v\0 \0", 4)), "line 1: NUL byte at column 2");
}

TEST(ObjErrors, AFileThatCannotBeOpenedSaysWhy) {
  try {
    read_obj_file(data_file("no_such_file.obj"));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), data_file("no_such_file.obj") + ": cannot open: No such file or directory");
  }
}

TEST(ObjErrors, EveryMessageIsOneLine) {
  for (const std::string& text : {std::string(""), kTriangle + "f 1 2 4\n", std::string("v 1 2\n"),
                                  kTriangle + "f 1 1 3\n"}) {
    const std::string message = obj_error(text);
    EXPECT_FALSE(message.empty());
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

}  // namespace
