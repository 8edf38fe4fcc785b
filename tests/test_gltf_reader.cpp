// The glTF reader's contract: every triangle primitive of every mesh in one welded soup, UVs
// per corner, Draco decoded, and a one-line error naming the file and place for bad input.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "io/gltf_reader.h"
#include "util/error.h"

namespace {

using fdtess::GltfContainer;
using fdtess::GltfSource;
using fdtess::InputError;
using fdtess::PolygonSoup;
using fdtess::read_gltf;
using fdtess::read_gltf_file;
using nlohmann::json;

#define EXPECT_CONTAINS(haystack, needle) EXPECT_PRED_FORMAT2(::testing::IsSubstring, needle, haystack)

std::string data_file(const std::string& name) {
  return std::string(FDTESS_SOURCE_DIR) + "/tests/data/io/gltf/" + name;
}

std::vector<std::uint8_t> file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

PolygonSoup glb(const std::vector<std::uint8_t>& bytes) {
  return read_gltf(bytes, GltfSource{"test.glb", "", GltfContainer::kBinary});
}

PolygonSoup gltf_text(const std::string& text) {
  const std::vector<std::uint8_t> bytes(text.begin(), text.end());
  return read_gltf(bytes, GltfSource{"test.gltf", "", GltfContainer::kJson});
}

template <class Read>
std::string error_of(Read&& read) {
  try {
    read();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string base64(const std::vector<std::uint8_t>& bytes) {
  static const char* kDigits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t n = (std::uint32_t{bytes[i]} << 16) |
                            (i + 1 < bytes.size() ? std::uint32_t{bytes[i + 1]} << 8 : 0) |
                            (i + 2 < bytes.size() ? std::uint32_t{bytes[i + 2]} : 0);
    out += kDigits[(n >> 18) & 63];
    out += kDigits[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? kDigits[(n >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kDigits[n & 63] : '=';
  }
  return out;
}

// A glTF with one data: URI buffer, built from plain arrays, for layouts no sample file has.
// Tests edit `doc` directly to make it malformed.
struct GltfBuilder {
  json doc = {{"asset", {{"version", "2.0"}}}, {"accessors", json::array()},
              {"bufferViews", json::array()}, {"meshes", json::array()}};
  std::vector<std::uint8_t> bin;

  template <class T>
  int accessor(const std::vector<T>& values, int component_type, const char* type, int per_element) {
    while (bin.size() % 4 != 0) bin.push_back(0);
    const std::size_t offset = bin.size();
    bin.resize(offset + values.size() * sizeof(T));
    std::memcpy(bin.data() + offset, values.data(), values.size() * sizeof(T));
    doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", values.size() * sizeof(T)}});
    doc["accessors"].push_back({{"bufferView", doc["bufferViews"].size() - 1}, {"componentType", component_type},
                                {"count", values.size() / static_cast<std::size_t>(per_element)}, {"type", type}});
    return static_cast<int>(doc["accessors"].size() - 1);
  }
  int positions(const std::vector<float>& xyz) { return accessor(xyz, 5126, "VEC3", 3); }
  int texcoords(const std::vector<float>& uv) { return accessor(uv, 5126, "VEC2", 2); }
  int indices(const std::vector<std::uint16_t>& i) { return accessor(i, 5123, "SCALAR", 1); }

  json& primitive(std::size_t mesh, int position, int mode = 4, int indices = -1) {
    while (doc["meshes"].size() <= mesh) doc["meshes"].push_back({{"primitives", json::array()}});
    json p = {{"attributes", {{"POSITION", position}}}, {"mode", mode}};
    if (indices >= 0) p["indices"] = indices;
    doc["meshes"][mesh]["primitives"].push_back(p);
    return doc["meshes"][mesh]["primitives"].back();
  }
  std::string text() const {
    json out = doc;
    if (bin.empty()) return out.dump();
    out["buffers"] = {{{"byteLength", bin.size()},
                       {"uri", "data:application/octet-stream;base64," + base64(bin)}}};
    return out.dump();
  }
};

std::vector<std::uint32_t> face(const PolygonSoup& soup, std::size_t f) {
  return {soup.face_vertices.begin() + soup.face_offsets[f],
          soup.face_vertices.begin() + soup.face_offsets[f + 1]};
}

// The soup's faces as position triples, to compare soups whose vertex numbering may differ.
std::multiset<std::vector<fdtess::Vec3d>> face_positions(const PolygonSoup& soup) {
  std::multiset<std::vector<fdtess::Vec3d>> faces;
  for (std::size_t f = 0; f < soup.faces(); ++f) {
    std::vector<fdtess::Vec3d> corners;
    for (std::uint32_t v : face(soup, f)) corners.push_back(soup.positions[v]);
    std::rotate(corners.begin(), std::min_element(corners.begin(), corners.end()), corners.end());
    faces.insert(corners);
  }
  return faces;
}

// A unit square as two triangles, its four vertices given twice (split as glTF exporters split
// vertices at a seam).
const std::vector<float> kSplitSquare = {0, 0, 0, 1, 0, 0, 1, 1, 0,  // triangle 1
                                         0, 0, 0, 1, 1, 0, 0, 1, 0};  // triangle 2

// --- Sample files -------------------------------------------------------------------------

TEST(GltfReader, BoxGlbWeldsTo8VerticesAnd12Triangles) {
  const PolygonSoup soup = read_gltf_file(data_file("Box.glb"), GltfContainer::kBinary);
  EXPECT_EQ(soup.positions.size(), 8u);  // 24 in the file, split at the normal seams
  ASSERT_EQ(soup.faces(), 12u);
  for (std::size_t f = 0; f < soup.faces(); ++f) EXPECT_EQ(soup.face_size(f), 3u);
  EXPECT_EQ(soup.face_origin.texts(), std::vector<std::string>(12, "mesh 0 primitive 0"));
  for (const fdtess::Vec3d& p : soup.positions) {
    for (double c : p) EXPECT_EQ(std::abs(c), 0.5);  // mesh-local: the node matrix is not applied
  }
  EXPECT_TRUE(soup.uvs.empty());
  EXPECT_TRUE(soup.corner_uv.empty());
  EXPECT_EQ(soup.source, data_file("Box.glb"));
}

TEST(GltfReader, DracoBoxDecodesToTheSameWeldedMesh) {
  const PolygonSoup plain = read_gltf_file(data_file("Box.glb"), GltfContainer::kBinary);
  const PolygonSoup draco = read_gltf_file(data_file("Box_Draco.glb"), GltfContainer::kBinary);
  EXPECT_EQ(draco.positions.size(), 8u);
  EXPECT_EQ(draco.faces(), 12u);
  EXPECT_EQ(face_positions(draco), face_positions(plain));
}

TEST(GltfReader, SeparateGltfWithBinLoads) {
  const PolygonSoup soup = read_gltf_file(data_file("Box_separate/Box.gltf"), GltfContainer::kJson);
  EXPECT_EQ(soup.positions.size(), 8u);
  EXPECT_EQ(soup.faces(), 12u);
  EXPECT_EQ(face_positions(soup),
            face_positions(read_gltf_file(data_file("Box.glb"), GltfContainer::kBinary)));
}

TEST(GltfReader, BoxTexturedKeepsItsTexcoordsPerCorner) {
  const PolygonSoup soup = read_gltf_file(data_file("BoxTextured.glb"), GltfContainer::kBinary);
  EXPECT_EQ(soup.positions.size(), 8u);
  ASSERT_EQ(soup.faces(), 12u);
  ASSERT_EQ(soup.corner_uv.size(), 36u);
  // The 24 glTF vertices are 21 distinct (position, uv) pairs: at 3 vertices two faces that
  // the file splits for their normals share the uv too, so no UV seam is made there.
  std::set<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (std::size_t c = 0; c < 36; ++c) pairs.insert({soup.face_vertices[c], soup.corner_uv[c]});
  EXPECT_EQ(pairs.size(), 21u);
  EXPECT_EQ(soup.uvs.size(), 21u);
  for (const fdtess::Vec2d& uv : soup.uvs) {
    EXPECT_TRUE(uv[0] >= 0 && uv[0] <= 6 && uv[1] >= 0 && uv[1] <= 1);
  }
}

TEST(GltfReader, ADataUriGltfReadsAsTheSameBox) {
  const PolygonSoup embedded =
      read_gltf_file(data_file("BoxTextured_embedded.gltf"), GltfContainer::kJson);
  const PolygonSoup binary = read_gltf_file(data_file("BoxTextured.glb"), GltfContainer::kBinary);
  EXPECT_EQ(embedded.positions, binary.positions);
  EXPECT_EQ(embedded.face_vertices, binary.face_vertices);
  EXPECT_EQ(embedded.uvs, binary.uvs);
  EXPECT_EQ(embedded.corner_uv, binary.corner_uv);
}

TEST(GltfReader, EveryTrianglePrimitiveModeAndIndexTypeGivesItsTriangles) {
  // glTF-Asset-Generator's Mesh_PrimitiveMode: each is a square of 4 vertices, 2 triangles.
  for (const char* name : {"04", "05", "11", "12", "13", "14", "15"}) {
    SCOPED_TRACE(name);
    const PolygonSoup soup = read_gltf_file(
        data_file(std::string("primitive_modes/Mesh_PrimitiveMode_") + name + ".gltf"),
        GltfContainer::kJson);
    EXPECT_EQ(soup.positions.size(), 4u);
    EXPECT_EQ(soup.faces(), 2u);
  }
}

// --- Topology and attributes --------------------------------------------------------------

TEST(GltfReader, StripsAndFansFollowTheSpecTriangleOrder) {
  GltfBuilder b;
  const int p = b.positions({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 2, 0});
  b.primitive(0, p, 5);  // TRIANGLE_STRIP
  b.primitive(1, p, 6);  // TRIANGLE_FAN
  const PolygonSoup soup = gltf_text(b.text());
  ASSERT_EQ(soup.faces(), 6u);
  // Strip: (0 1 2), (1 3 2), (2 3 4); fan: (1 2 0), (2 3 0), (3 4 0).
  EXPECT_EQ(face(soup, 0), (std::vector<std::uint32_t>{0, 1, 2}));
  EXPECT_EQ(face(soup, 1), (std::vector<std::uint32_t>{1, 3, 2}));
  EXPECT_EQ(face(soup, 2), (std::vector<std::uint32_t>{2, 3, 4}));
  EXPECT_EQ(face(soup, 3), (std::vector<std::uint32_t>{1, 2, 0}));
  EXPECT_EQ(face(soup, 5), (std::vector<std::uint32_t>{3, 4, 0}));
  EXPECT_EQ(soup.face_origin[3], "mesh 1 primitive 0");
}

TEST(GltfReader, StripJoinsThatRepeatAnIndexAreNotFaces) {
  GltfBuilder b;
  const int p = b.positions({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 2, 0, 1, 2, 0});
  // Two strips (0 1 2) and (3 4 5) joined by repeating 2 and 3.
  b.primitive(0, p, 5, b.indices({0, 1, 2, 2, 3, 3, 4, 5}));
  const PolygonSoup soup = gltf_text(b.text());
  ASSERT_EQ(soup.faces(), 2u);
  EXPECT_EQ(face(soup, 0), (std::vector<std::uint32_t>{0, 1, 2}));
}

TEST(GltfReader, AllPrimitivesOfAllMeshesGoIntoOneSoupWeldedByPosition) {
  GltfBuilder b;
  b.primitive(0, b.positions({0, 0, 0, 1, 0, 0, 1, 1, 0}));
  b.primitive(0, b.positions({0, 0, 0, 1, 1, 0, 0, 1, 0}));
  b.primitive(1, b.positions({1, 0, 0, 2, 0, 0, 1, 1, 0}));
  const PolygonSoup soup = gltf_text(b.text());
  EXPECT_EQ(soup.positions.size(), 5u);
  ASSERT_EQ(soup.faces(), 3u);
  EXPECT_EQ(face(soup, 1), (std::vector<std::uint32_t>{0, 2, 3}));
  EXPECT_EQ(face(soup, 2), (std::vector<std::uint32_t>{1, 4, 2}));
  EXPECT_EQ(soup.face_origin.texts(),
            (std::vector<std::string>{"mesh 0 primitive 0", "mesh 0 primitive 1", "mesh 1 primitive 0"}));
}

TEST(GltfReader, NegativeZeroWeldsWithZero) {
  GltfBuilder b;
  b.primitive(0, b.positions({0, 0, 0, 1, 0, 0, 1, 1, 0, -0.0f, -0.0f, 0, 1, 1, 0, 0, 1, 0}));
  EXPECT_EQ(gltf_text(b.text()).positions.size(), 4u);
}

TEST(GltfReader, KeepsEachCornersTexcoord) {
  GltfBuilder b;
  json& p = b.primitive(0, b.positions(kSplitSquare));
  // The second triangle's copy of vertex (0,0,0) has another uv: a seam there, none elsewhere.
  p["attributes"]["TEXCOORD_0"] = b.texcoords({0, 0, 1, 0, 1, 1, 0.5f, 0, 1, 1, 0, 1});
  const PolygonSoup soup = gltf_text(b.text());
  ASSERT_EQ(soup.corner_uv.size(), 6u);
  // As 1 - v: the soup's v runs up the image, glTF's down.
  const std::vector<fdtess::Vec2d> expected = {{0, 1}, {1, 1}, {1, 0}, {0.5, 1}, {1, 0}, {0, 0}};
  for (std::size_t c = 0; c < 6; ++c) EXPECT_EQ(soup.uvs[soup.corner_uv[c]], expected[c]) << c;
  EXPECT_EQ(soup.uvs.size(), 5u);                    // (1,1) at vertex 2 is shared
  EXPECT_EQ(soup.corner_uv[2], soup.corner_uv[4]);   // no seam at vertex 2
  EXPECT_NE(soup.corner_uv[0], soup.corner_uv[3]);   // a seam at vertex 0
}

TEST(GltfReader, NormalizedIntegerTexcoordsMapToTheUnitInterval) {
  GltfBuilder b;
  json& p = b.primitive(0, b.positions({0, 0, 0, 1, 0, 0, 0, 1, 0}));
  // uint8 VEC2 elements padded to a 4-byte stride, as vertex attributes must be.
  p["attributes"]["TEXCOORD_0"] =
      b.accessor(std::vector<std::uint8_t>{0, 0, 0, 0, 255, 0, 0, 0, 0, 51, 0, 0}, 5121, "VEC2", 4);
  b.doc["accessors"].back()["normalized"] = true;
  b.doc["bufferViews"].back()["byteStride"] = 4;
  const PolygonSoup soup = gltf_text(b.text());
  ASSERT_EQ(soup.uvs.size(), 3u);
  EXPECT_EQ(soup.uvs[soup.corner_uv[1]], (fdtess::Vec2d{1, 1}));
  EXPECT_EQ(soup.uvs[soup.corner_uv[2]], (fdtess::Vec2d{0, 1 - 51.0 / 255}));
}

TEST(GltfReader, StoresOneMinusVExactlySoThatFlippingBackGivesTheFloat) {
  GltfBuilder b;
  json& p = b.primitive(0, b.positions({0, 0, 0, 1, 0, 0, 0, 1, 0}));
  const std::vector<float> v = {0.1f, 0.7f, 3.0e-5f};
  p["attributes"]["TEXCOORD_0"] = b.texcoords({0.25f, v[0], 0.5f, v[1], 0.75f, v[2]});
  const PolygonSoup soup = gltf_text(b.text());
  ASSERT_EQ(soup.corner_uv.size(), 3u);
  for (std::size_t c = 0; c < 3; ++c) {
    const fdtess::Vec2d& uv = soup.uvs[soup.corner_uv[c]];
    EXPECT_EQ(uv[1], 1.0 - double(v[c])) << c;
    EXPECT_EQ(float(1.0 - uv[1]), v[c]) << c;
    EXPECT_EQ(1.0 - uv[1], double(v[c])) << c << ": exact in double";
  }
}

TEST(GltfReader, SparseAccessorsReplaceTheListedElements) {
  GltfBuilder b;
  const int p = b.positions({0, 0, 0, 1, 0, 0, 9, 9, 9});
  const int idx = b.indices({2, 0});  // padding index: sparse indices need no pairs
  const int val = b.positions({0, 1, 0});
  b.primitive(0, p);
  b.doc["accessors"][p]["sparse"] = {
      {"count", 1},
      {"indices", {{"bufferView", b.doc["accessors"][idx]["bufferView"]}, {"componentType", 5123}}},
      {"values", {{"bufferView", b.doc["accessors"][val]["bufferView"]}}}};
  const PolygonSoup soup = gltf_text(b.text());
  EXPECT_EQ(soup.positions[2], (fdtess::Vec3d{0, 1, 0}));
}

TEST(GltfReader, NodeTransformsAreNotApplied) {
  GltfBuilder b;
  b.primitive(0, b.positions({0, 0, 0, 1, 0, 0, 0, 1, 0}));
  b.doc["nodes"] = {{{"mesh", 0}, {"translation", {10, 0, 0}}}};
  b.doc["scenes"] = {{{"nodes", {0}}}};
  EXPECT_EQ(gltf_text(b.text()).positions[1], (fdtess::Vec3d{1, 0, 0}));
}

TEST(GltfReader, PointAndLinePrimitivesAreSkippedWithAWarning) {
  GltfBuilder b;
  const int p = b.positions({0, 0, 0, 1, 0, 0, 0, 1, 0});
  b.primitive(0, p, 0);  // POINTS
  b.primitive(0, p, 1);  // LINES
  b.primitive(0, p, 4);
  const PolygonSoup soup = gltf_text(b.text());
  EXPECT_EQ(soup.faces(), 1u);
  EXPECT_EQ(soup.face_origin[0], "mesh 0 primitive 2");
  ASSERT_EQ(soup.warnings.size(), 1u);
  EXPECT_CONTAINS(soup.warnings[0],
                  "test.gltf: skipped 2 primitive(s) without triangles: mesh 0 primitive 0 (POINTS), "
                  "mesh 0 primitive 1 (LINES)");
}

TEST(GltfReader, TexcoordsOnOnlySomePrimitivesAreDroppedWithAWarning) {
  GltfBuilder b;
  json& textured = b.primitive(0, b.positions({0, 0, 0, 1, 0, 0, 0, 1, 0}));
  textured["attributes"]["TEXCOORD_0"] = b.texcoords({0, 0, 1, 0, 0, 1});
  b.primitive(1, b.positions({1, 0, 0, 1, 1, 0, 0, 1, 0}));
  const PolygonSoup soup = gltf_text(b.text());
  EXPECT_EQ(soup.faces(), 2u);
  EXPECT_TRUE(soup.uvs.empty());
  EXPECT_TRUE(soup.corner_uv.empty());
  ASSERT_EQ(soup.warnings.size(), 1u);
  EXPECT_CONTAINS(soup.warnings[0], "TEXCOORD_0 ignored: mesh 1 primitive 0 has none");
}

TEST(GltfReader, ReadsFromAStreamAsStandardInputIsRead) {
  std::ifstream file(data_file("Box.glb"), std::ios::binary);
  const PolygonSoup soup = read_gltf(file, GltfSource{"-", "", GltfContainer::kBinary});
  EXPECT_EQ(soup.source, "-");
  EXPECT_EQ(soup.positions.size(), 8u);
  std::istringstream empty;
  EXPECT_EQ(error_of([&] { read_gltf(empty, GltfSource{"-", "", GltfContainer::kBinary}); }),
            "<stdin>: not a GLB file: shorter than a GLB header");
}

// --- Bad input ----------------------------------------------------------------------------

TEST(GltfErrors, AGlbWithTheWrongMagicIsNotAGlb) {
  std::vector<std::uint8_t> bytes = file_bytes(data_file("Box.glb"));
  bytes[0] = 'G';
  EXPECT_EQ(error_of([&] { glb(bytes); }), "test.glb: not a GLB file: it does not start with 'glTF'");
}

TEST(GltfErrors, ATruncatedGlbSaysSo) {
  std::vector<std::uint8_t> bytes = file_bytes(data_file("Box.glb"));
  ASSERT_EQ(bytes.size(), 1664u);
  bytes.resize(1000);
  EXPECT_EQ(error_of([&] { glb(bytes); }),
            "test.glb: truncated: the GLB header says 1664 bytes, the file has 1000");
  bytes.resize(7);
  EXPECT_CONTAINS(error_of([&] { glb(bytes); }), "test.glb: not a GLB file");
}

TEST(GltfErrors, AChunkLengthPastTheEndIsAnError) {
  std::vector<std::uint8_t> bytes = file_bytes(data_file("Box.glb"));
  const std::uint32_t json_length = 988, too_long = 5000;
  std::memcpy(bytes.data() + 12, &too_long, 4);
  EXPECT_EQ(error_of([&] { glb(bytes); }),
            "test.glb:GLB chunk 0 at byte 12: chunk length 5000 runs past the end of the GLB (1644 bytes left)");
  std::memcpy(bytes.data() + 12, &json_length, 4);
  std::memcpy(bytes.data() + 20 + json_length, &too_long, 4);  // the BIN chunk
  EXPECT_CONTAINS(error_of([&] { glb(bytes); }), "test.glb:GLB chunk 1 at byte 1008: chunk length 5000");
}

TEST(GltfErrors, AMissingBufferFileNamesTheFile) {
  const std::string message = error_of(
      [] { read_gltf_file(data_file("bad/MissingBin_BoxTextured.gltf"), GltfContainer::kJson); });
  EXPECT_CONTAINS(message, data_file("bad/MissingBin_BoxTextured.gltf") + ": cannot read glTF: ");
  EXPECT_CONTAINS(message, "BoxTextured0.bin");
  EXPECT_EQ(message.find('\n'), std::string::npos);
}

TEST(GltfErrors, InvalidJsonIsOneLine) {
  const std::string message = error_of([] { gltf_text("{ \"asset\": { \"version\": \"2.0\" },\n oops }"); });
  EXPECT_CONTAINS(message, "test.gltf: cannot read glTF: ");
  EXPECT_CONTAINS(message, "parse error");
  EXPECT_EQ(message.find('\n'), std::string::npos);
}

TEST(GltfErrors, AnAccessorPastTheEndOfItsBufferViewNamesThePrimitive) {
  GltfBuilder b;
  b.primitive(0, b.positions({0, 0, 0, 1, 0, 0, 0, 1, 0}));
  b.doc["accessors"][0]["count"] = 4;
  EXPECT_CONTAINS(error_of([&] { gltf_text(b.text()); }),
                  "test.gltf:mesh 0 primitive 0: POSITION accessor 0 (4 elements of 12 bytes, stride 12, "
                  "offset 0) runs past the end of bufferView 0 (36 bytes)");
  b.doc["accessors"][0]["count"] = 3;
  b.doc["bufferViews"][0]["byteLength"] = 400;
  EXPECT_CONTAINS(error_of([&] { gltf_text(b.text()); }),
                  "test.gltf:mesh 0 primitive 0: POSITION accessor 0: bufferView 0 (400 bytes at "
                  "offset 0) runs past the end of buffer 0 (36 bytes)");
  b.doc["bufferViews"][0]["byteLength"] = 36;
  b.doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 7;
  EXPECT_CONTAINS(error_of([&] { gltf_text(b.text()); }),
                  "test.gltf:mesh 0 primitive 0: POSITION accessor 7 does not exist");
}

TEST(GltfErrors, AnIndexPastTheVerticesNamesThePrimitive) {
  EXPECT_CONTAINS(error_of([] { read_gltf_file(data_file("bad/IndexOutOfRange.gltf"), GltfContainer::kJson); }),
                  "IndexOutOfRange.gltf:mesh 0 primitive 0: triangle 0 uses vertex 255, past the 24 vertices");
  EXPECT_CONTAINS(error_of([] { read_gltf_file(data_file("bad/AllIndicesOutOfRange.gltf"), GltfContainer::kJson); }),
                  "AllIndicesOutOfRange.gltf:mesh 0 primitive 0: triangle 0 uses vertex 65535");
}

TEST(GltfErrors, PositionsMustBeFinite) {
  EXPECT_CONTAINS(error_of([] { read_gltf_file(data_file("bad/BoxWithInfinites.glb"), GltfContainer::kBinary); }),
                  "BoxWithInfinites.glb:mesh 0 primitive 0: POSITION 0 is not finite");
}

TEST(GltfErrors, ATriangleWithTwoCornersAtOnePositionIsDegenerate) {
  GltfBuilder b;
  b.primitive(0, b.positions({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 0, 0, 1, 1, 0, 1, 1, 0}));
  EXPECT_CONTAINS(error_of([&] { gltf_text(b.text()); }),
                  "test.gltf:mesh 0 primitive 0: triangle 1 has two corners at the same position");
}

TEST(GltfErrors, NoTrianglePrimitivesMeansNoFaces) {
  EXPECT_CONTAINS(error_of([] { read_gltf_file(data_file("primitive_modes/Mesh_PrimitiveMode_00.gltf"), GltfContainer::kJson); }),
                  "Mesh_PrimitiveMode_00.gltf: no faces: only points and lines");
  GltfBuilder empty;
  EXPECT_EQ(error_of([&] { gltf_text(empty.text()); }), "test.gltf: no faces: no triangle primitives");
}

TEST(GltfErrors, MalformedPrimitivesNameThePrimitive) {
  GltfBuilder b;
  const int p = b.positions({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0});
  b.primitive(0, p);
  EXPECT_CONTAINS(error_of([&] { gltf_text(b.text()); }),
                  "test.gltf:mesh 0 primitive 0: a TRIANGLES primitive has 4 vertices, not a multiple of 3");
  b.doc["meshes"][0]["primitives"][0]["attributes"] = {{"NORMAL", p}};
  EXPECT_CONTAINS(error_of([&] { gltf_text(b.text()); }),
                  "test.gltf:mesh 0 primitive 0: the primitive has no POSITION attribute");
  b.doc["meshes"][0]["primitives"][0]["attributes"] = {{"POSITION", p}};
  b.doc["meshes"][0]["primitives"][0]["mode"] = 9;
  EXPECT_CONTAINS(error_of([&] { gltf_text(b.text()); }), "test.gltf:mesh 0 primitive 0: unknown primitive mode 9");
  b.doc["meshes"][0]["primitives"][0]["mode"] = 4;
  b.doc["accessors"][0]["type"] = "VEC2";
  EXPECT_CONTAINS(error_of([&] { gltf_text(b.text()); }),
                  "test.gltf:mesh 0 primitive 0: POSITION accessor 0 has 2 components per element, expected 3");
}

TEST(GltfErrors, UndecodableRequiredExtensionsAreErrors) {
  GltfBuilder b;
  b.primitive(0, b.positions({0, 0, 0, 1, 0, 0, 0, 1, 0}));
  b.doc["extensionsRequired"] = {"EXT_meshopt_compression"};
  EXPECT_EQ(error_of([&] { gltf_text(b.text()); }),
            "test.gltf: requires extension EXT_meshopt_compression, which is not supported");
}

TEST(GltfErrors, CorruptDracoDataIsAnError) {
  std::vector<std::uint8_t> bytes = file_bytes(data_file("Box_Draco.glb"));
  const std::uint32_t json_length = 2208;
  ASSERT_EQ(std::memcmp(&bytes[12], &json_length, 4), 0);
  // Overwrite the Draco bitstream (the BIN chunk) with noise.
  for (std::size_t i = 20 + json_length + 8; i < bytes.size(); ++i) bytes[i] = static_cast<std::uint8_t>(i * 7);
  EXPECT_CONTAINS(error_of([&] { glb(bytes); }), "test.glb:mesh 0 primitive 0: Draco decoding failed");
}

TEST(GltfErrors, AFileThatCannotBeOpenedSaysWhy) {
  EXPECT_EQ(error_of([] { read_gltf_file(data_file("none.glb"), GltfContainer::kBinary); }),
            data_file("none.glb") + ": cannot open: No such file or directory");
}

}  // namespace
