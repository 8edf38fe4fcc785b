// Inputs built to break a tessellator: huge faces and valences, coordinates at the edges of the
// number range, files that point outside their folder or past their own end, and requests for
// more output than anyone wants. Each must end in a clear error or a correct result, never a
// crash, a hang, a runaway allocation or a file outside the input's folder being read.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <streambuf>
#include <string>
#include <vector>

#include "io/gltf_reader.h"
#include "io/obj_reader.h"
#include "io/read_input.h"
#include "mesh/control_mesh.h"
#include "osd_reference.h"
#include "out/mesh_writer.h"
#include "file_test_support.h"
#include "tess_test_support.h"
#include "util/error.h"

namespace fdtess {
namespace {

namespace fs = std::filesystem;
using testing::CollectingSink;
using testing::OsdReference;
using testing::TempDir;

template <class Run>
std::string error_of(Run&& run) {
  try {
    run();
  } catch (const InputError& e) {
    return e.what();
  } catch (const UsageError& e) {
    return std::string("usage: ") + e.what();
  }
  return "no error";
}

ControlMesh mesh_from_obj(const std::string& text, const std::string& name = "hostile.obj") {
  std::istringstream in(text);
  return build_control_mesh(read_obj(in, name));
}

// A disc of n corners on the unit circle, as one face or as a fan of n triangles around an
// apex (whose valence is n).
std::string ring_obj(int n, bool fan) {
  std::ostringstream s;
  s.precision(17);
  if (fan) s << "v 0 0 1\n";
  for (int k = 0; k < n; ++k)
    s << "v " << std::cos(2 * M_PI * k / n) << " " << std::sin(2 * M_PI * k / n) << " 0\n";
  if (!fan) {
    s << "f";
    for (int k = 1; k <= n; ++k) s << " " << k;
    s << "\n";
  } else {
    for (int k = 0; k < n; ++k) s << "f 1 " << k + 2 << " " << (k + 1) % n + 2 << "\n";
  }
  return s.str();
}

// The bundled cube with every coordinate multiplied by `scale`.
std::string scaled_cube(double scale) {
  std::istringstream in(testing::slurp(testing::source_path("data/cube.obj")));
  std::ostringstream out;
  out.precision(17);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("v ", 0) == 0) {
      std::istringstream v(line.substr(2));
      double x, y, z;
      v >> x >> y >> z;
      out << "v " << x * scale << " " << y * scale << " " << z * scale << "\n";
    } else {
      out << line << "\n";
    }
  }
  return out.str();
}

CollectingSink tessellate(const ControlMesh& control, int depth) {
  TessellationOptions options;
  options.depth = depth;
  const Tessellator tessellator(control, options);
  CollectingSink sink;
  tessellator.run(sink);
  return sink;
}

TEST(HostileInput, AFaceOf10000VerticesIsRefusedNamingItsLine) {
  const ControlMesh control = mesh_from_obj(ring_obj(10000, false));
  const std::string error = error_of([&] { Tessellator(control, TessellationOptions{}); });
  EXPECT_NE(error.find("hostile.obj:line 10001"), std::string::npos) << error;
  EXPECT_NE(error.find("10000 corners"), std::string::npos) << error;
}

TEST(HostileInput, AVertexOfValence1000MatchesOpenSubdiv) {
  const ControlMesh control = mesh_from_obj(ring_obj(1000, true));
  constexpr int kDepth = 2;
  TessellationOptions options;
  options.depth = kDepth;
  const Tessellator tessellator(control, options);
  CollectingSink sink;
  tessellator.run(sink);
  const OsdReference reference(control.soup, kDepth, BoundaryMode::kEdgeAndCorner);
  const QuadMesh& q = tessellator.quad_mesh();
  double worst = 0;
  for (const auto& [key, ours] : sink.all()) {
    const auto [face, i, j] = key;
    const auto& theirs =
        reference.at(static_cast<int>(q.base_face[face]), static_cast<int>(q.sub_face[face]), i, j);
    const Vec3r d = ours.position - to_vec3(theirs.position);
    worst = std::max(worst, std::sqrt(dot(d, d)));
  }
  EXPECT_EQ(sink.all().size(), std::size_t{3000} * 9);
  EXPECT_LT(worst, 1e-12) << "the cone's bounding box diagonal is about 2.4";
}

// The limit surface commutes with scaling, so the tessellation of s * cube must be s times
// the unit cube's, with the same normals: no overflow in the masks at 1e38, no underflow of
// the tangents' cross product at 1e-38.
void expect_scales_exactly(double scale) {
  const CollectingSink unit = tessellate(mesh_from_obj(scaled_cube(1.0)), 4);
  const CollectingSink scaled = tessellate(mesh_from_obj(scaled_cube(scale)), 4);
  ASSERT_EQ(unit.all().size(), scaled.all().size());
  double position = 0, normal = 0;
  for (const auto& [key, u] : unit.all()) {
    const testing::CollectedSample& s = scaled.all().at(key);
    const double sp[3] = {s.position.x, s.position.y, s.position.z};
    const double sn[3] = {s.normal.x, s.normal.y, s.normal.z};
    const double up[3] = {u.position.x, u.position.y, u.position.z};
    const double un[3] = {u.normal.x, u.normal.y, u.normal.z};
    for (int a = 0; a < 3; ++a) {
      ASSERT_TRUE(std::isfinite(sp[a]) && std::isfinite(sn[a]));
      position = std::max(position, std::abs(sp[a] / scale - up[a]));
      normal = std::max(normal, std::abs(sn[a] - un[a]));
    }
  }
  EXPECT_LT(position, 1e-13);
  EXPECT_LT(normal, 1e-13);
}

TEST(HostileInput, CoordinatesOf1e38TessellateAsTheScaledUnitCube) { expect_scales_exactly(1e38); }

TEST(HostileInput, CoordinatesOf1e38WriteFiniteFloats) {
  TempDir dir;
  const ControlMesh control = mesh_from_obj(scaled_cube(1e38));
  TessellationOptions options;
  options.depth = 3;
  const Tessellator tessellator(control, options);
  WriteOptions write;
  write.path = (dir / "huge.obj").string();
  write.format = OutputFormat::kObj;
  write_tessellation(tessellator, write);
  const std::string text = testing::slurp(dir / "huge.obj");
  EXPECT_EQ(text.find("inf"), std::string::npos);
  EXPECT_EQ(text.find("nan"), std::string::npos);
}

TEST(HostileInput, CoordinatesOf1e_38TessellateAsTheScaledUnitCube) { expect_scales_exactly(1e-38); }

TEST(HostileInput, ACoordinateBeyondFloat32IsRefusedWithItsLineAndColumn) {
  const std::string error = error_of(
      [] { mesh_from_obj("v 0 0 0\nv 1 0 0\nv 0 1e300 0\nf 1 2 3\n"); });
  EXPECT_NE(error.find("hostile.obj:line 3"), std::string::npos) << error;
  EXPECT_NE(error.find("column 5"), std::string::npos) << error;
  EXPECT_NE(error.find("float32"), std::string::npos) << error;
}

// Serves "v 0.5 1.5 -2.5\n" `lines` times without ever holding the text.
class RepeatedLines : public std::streambuf {
 public:
  RepeatedLines(std::string line, std::size_t lines) : line_(std::move(line)), left_(lines) {
    for (int k = 0; k < 4096; ++k) block_ += line_;
  }

 protected:
  int_type underflow() override {
    if (left_ == 0) return traits_type::eof();
    const std::size_t lines = std::min<std::size_t>(left_, 4096);
    left_ -= lines;
    setg(block_.data(), block_.data(), block_.data() + lines * line_.size());
    return traits_type::to_int_type(*gptr());
  }

 private:
  std::string line_, block_;
  std::size_t left_;
};

TEST(HostileInput, TenMillionVerticesAndNoFacesIsNoFaces) {
  RepeatedLines lines("v 0.5 1.5 -2.5\n", 10'000'000);
  std::istream in(&lines);
  const std::string error = error_of([&] { read_obj(in, "many.obj"); });
  EXPECT_NE(error.find("many.obj: no faces"), std::string::npos) << error;
  EXPECT_NE(error.find("10000000 vertices"), std::string::npos) << error;
}

// A GLB whose JSON chunk claims more bytes than the file has.
TEST(HostileInput, AGlbChunkLengthPastTheEndIsRefusedNamingTheChunk) {
  const std::string json = R"({"asset":{"version":"2.0"}})";
  std::vector<std::uint8_t> glb(20 + json.size());
  const std::uint32_t header[5] = {0x46546C67, 2, static_cast<std::uint32_t>(glb.size()),
                                   0x7FFFFFF0, 0x4E4F534A};
  std::memcpy(glb.data(), header, sizeof header);
  std::memcpy(glb.data() + 20, json.data(), json.size());
  const std::string error = error_of(
      [&] { read_gltf(glb, GltfSource{"bad.glb", "", GltfContainer::kBinary}); });
  EXPECT_NE(error.find("bad.glb:GLB chunk 0 at byte 12"), std::string::npos) << error;
  EXPECT_NE(error.find("runs past the end"), std::string::npos) << error;
}

// A one-triangle glTF whose buffer is `uri`, and the 36-byte buffer it needs.
std::string triangle_gltf(const std::string& uri) {
  return R"({"asset":{"version":"2.0"},"buffers":[{"uri":")" + uri +
         R"(","byteLength":36}],"bufferViews":[{"buffer":0,"byteLength":36}],)"
         R"("accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3",)"
         R"("min":[0,0,0],"max":[1,1,0]}],"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}]})";
}

void write_file(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

// TempDir/in/ holds the glTF; TempDir/outside.bin is a valid buffer outside its folder.
class ExternalPaths : public ::testing::Test {
 protected:
  ExternalPaths() {
    fs::create_directory(dir_ / "in");
    const float triangle[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    std::string bin(sizeof triangle, '\0');
    std::memcpy(bin.data(), triangle, sizeof triangle);
    write_file(dir_ / "outside.bin", bin);
    write_file(dir_ / "in" / "inside.bin", bin);
  }
  std::string read(const std::string& uri, bool allow) {
    const fs::path gltf = dir_ / "in" / "model.gltf";
    write_file(gltf, triangle_gltf(uri));
    return error_of([&] { read_input(gltf.string(), ReadOptions{std::nullopt, allow}); });
  }
  TempDir dir_;
};

TEST_F(ExternalPaths, ARelativeBufferInsideTheFolderIsRead) {
  EXPECT_EQ(read("inside.bin", false), "no error");
}

TEST_F(ExternalPaths, ParentFolderPathsAreRefusedUnlessAllowed) {
  const std::string error = read("../outside.bin", false);
  EXPECT_NE(error.find("model.gltf:buffer 0: URI '../outside.bin' is outside the input's folder"),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("--allow-external-paths"), std::string::npos) << error;
  EXPECT_EQ(read("../outside.bin", true), "no error");
  EXPECT_NE(read("../../../../../../etc/passwd", false).find("outside the input's folder"),
            std::string::npos);
}

TEST_F(ExternalPaths, AbsolutePathsAreRefusedUnlessAllowed) {
  const std::string absolute = (dir_ / "outside.bin").string();
  EXPECT_NE(read(absolute, false).find("is an absolute path"), std::string::npos);
  EXPECT_NE(read("/etc/passwd", false).find("is an absolute path"), std::string::npos);
  EXPECT_EQ(read(absolute, true), "no error");
}

TEST_F(ExternalPaths, PercentEscapesAndSymbolicLinksDoNotGetOut) {
  EXPECT_NE(read("%2E%2E/outside.bin", false).find("outside the input's folder"), std::string::npos);
  fs::create_symlink(dir_ / "outside.bin", dir_ / "in" / "link.bin");
  EXPECT_NE(read("link.bin", false).find("outside the input's folder"), std::string::npos);
  EXPECT_NE(read("file:///etc/passwd", false).find("is not a relative file path"), std::string::npos);
}

TEST_F(ExternalPaths, ImageUrisAreCheckedToo) {
  const fs::path gltf = dir_ / "in" / "model.gltf";
  std::string text = triangle_gltf("inside.bin");
  text.insert(text.size() - 1, R"(,"images":[{"uri":"../secret.png"}])");
  write_file(gltf, text);
  const std::string error = error_of([&] { read_input(gltf.string(), ReadOptions{}); });
  EXPECT_NE(error.find("image 0: URI '../secret.png' is outside"), std::string::npos) << error;
}

// Found by fuzz_gltf_reader: a URI naming a folder made tinygltf allocate the folder's "size",
// 2^63 bytes. A FIFO would block the read forever. Neither is a buffer.
TEST_F(ExternalPaths, ABufferThatIsAFolderOrAFifoIsNotRead) {
  fs::create_directory(dir_ / "in" / "folder.bin");
  ASSERT_EQ(::mkfifo((dir_ / "in" / "pipe.bin").c_str(), 0600), 0);
  for (const char* uri : {"folder.bin", "pipe.bin"}) {
    const std::string error = read(uri, false);
    EXPECT_EQ(error.rfind((dir_ / "in" / "model.gltf").string() + ": cannot read glTF: File not found", 0), 0u)
        << error;
  }
}

// tinygltf looks for a URI in the working directory when it is not beside the input; a glTF
// from elsewhere must not read the user's files that way.
TEST_F(ExternalPaths, ABufferMissingBesideTheInputIsNotLookedForInTheWorkingDirectory) {
  const fs::path previous = fs::current_path();
  fs::current_path(dir_.path());  // where outside.bin is
  const std::string error = read("outside.bin", false);
  fs::current_path(previous);
  EXPECT_NE(error.find("File not found : outside.bin"), std::string::npos) << error;
}

TEST(HostileInput, ADataUriThatIsNotBase64IsAnInputError) {
  for (const std::string uri : {"data:application/octet-stream;base64,@@@@not-base64@@@@",
                                "data:application/octet-stream,plain text"}) {
    const std::string text = triangle_gltf(uri);
    const std::vector<std::uint8_t> bytes(text.begin(), text.end());
    const std::string error = error_of(
        [&] { read_gltf(bytes, GltfSource{"data.gltf", "", GltfContainer::kJson}); });
    EXPECT_EQ(error.rfind("data.gltf: ", 0), 0u) << error;
  }
}

TEST(HostileInput, AnOutputOverTheLimitIsRefusedBeforeAnyWorkWithItsPredictedSize) {
  TempDir dir;
  const ControlMesh control = testing::load_mesh("data/cube.obj");
  TessellationOptions options;
  options.depth = 12;
  const Tessellator tessellator(control, options);
  WriteOptions write;
  write.path = (dir / "big.glb").string();
  write.max_output_bytes = std::uint64_t{1} << 30;
  const std::uint64_t predicted = predicted_output_bytes(tessellator, write);
  const std::string error = error_of([&] { write_tessellation(tessellator, write); });
  EXPECT_NE(error.find("the output would be " + std::to_string(predicted) + " bytes"),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("--max-output-bytes"), std::string::npos) << error;
  EXPECT_FALSE(fs::exists(dir / "big.glb"));
  EXPECT_TRUE(fs::is_empty(dir.path())) << "no temporary file either";
}

TEST(HostileInput, DracoOutputIsMeasuredByItsOwnBoundNotTheUncompressedSize) {
  TempDir dir;
  const ControlMesh control = testing::load_mesh("data/cube.obj");
  TessellationOptions options;
  options.depth = 7;
  const Tessellator tessellator(control, options);
  WriteOptions write;
  write.path = (dir / "cube.glb").string();
  write.max_output_bytes = 4'000'000;
  const std::uint64_t uncompressed = predicted_output_bytes(tessellator, write);
  EXPECT_GT(uncompressed, write.max_output_bytes);
  EXPECT_NE(error_of([&] { write_tessellation(tessellator, write); }).find("over the limit"),
            std::string::npos);
  write.draco = DracoOptions{};
  EXPECT_LT(predicted_output_bytes(tessellator, write), write.max_output_bytes);
  const WriteResult written = write_tessellation(tessellator, write);
  EXPECT_LE(written.bytes, predicted_output_bytes(tessellator, write)) << "the bound holds";
}

TEST(HostileInput, TheDefaultLimitRefusesOutputsOver16GiB) {
  const ControlMesh control = testing::load_mesh("data/spot.obj");
  TessellationOptions options;
  options.depth = 12;
  const Tessellator tessellator(control, options);
  WriteOptions write;
  write.path = "/dev/null";
  for (OutputFormat format : {OutputFormat::kGlb, OutputFormat::kObj, OutputFormat::kPly}) {
    write.format = format;
    EXPECT_GT(predicted_output_bytes(tessellator, write), kDefaultMaxOutputBytes);
    EXPECT_NE(error_of([&] { write_tessellation(tessellator, write); }).find("over the limit of 17179869184"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace fdtess
