// read_input's contract: the reader is chosen by a forced format, else the extension, else the
// first bytes; "-" is standard input; a file that cannot be opened says why.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <optional>
#include <sstream>
#include <string>
#include <utility>

#include "io/read_input.h"
#include "util/error.h"

namespace {

namespace fs = std::filesystem;
using fdtess::InputError;
using fdtess::InputFormat;
using fdtess::PolygonSoup;
using fdtess::read_input;

#define EXPECT_CONTAINS(haystack, needle) EXPECT_PRED_FORMAT2(::testing::IsSubstring, needle, haystack)

std::string data_file(const std::string& name) {
  return std::string(FDTESS_SOURCE_DIR) + "/tests/data/io/" + name;
}

std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

const std::string kCube = file_text(data_file("obj/draco_cube_quads.obj"));

// A fresh directory for one test's files, removed afterwards.
class ReadInputFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("fdtess_read_input_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& bytes) const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
  }
  fs::path dir_;
};

// Replaces standard input with `bytes` for the lifetime of the object.
class StdinFrom {
 public:
  explicit StdinFrom(std::string bytes) : buf_(std::move(bytes)), old_(std::cin.rdbuf(&buf_)) {}
  ~StdinFrom() {
    std::cin.rdbuf(old_);
    std::cin.clear();
  }

 private:
  std::stringbuf buf_;
  std::streambuf* old_;
};

std::string error_of(const std::string& path, std::optional<InputFormat> forced = std::nullopt) {
  try {
    read_input(path, forced);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ReadInput, ParsesTheFormatNamesOfTheCommandLine) {
  EXPECT_EQ(fdtess::parse_input_format("obj"), InputFormat::kObj);
  EXPECT_EQ(fdtess::parse_input_format("glTF"), InputFormat::kGltf);
  EXPECT_EQ(fdtess::parse_input_format("GLB"), InputFormat::kGlb);
  try {
    fdtess::parse_input_format("ply");
    ADD_FAILURE() << "no error";
  } catch (const fdtess::UsageError& e) {
    EXPECT_EQ(std::string(e.what()), "unknown input format 'ply': expected obj, gltf or glb");
  }
}

TEST_F(ReadInputFiles, PicksTheReaderFromTheExtensionInAnyCase) {
  EXPECT_EQ(read_input(data_file("gltf/Box.glb"), std::nullopt).positions.size(), 8u);
  EXPECT_EQ(read_input(write("BOX.GLB", file_text(data_file("gltf/Box.glb"))), std::nullopt).faces(), 12u);
  const PolygonSoup text = read_input(
      write("box.GlTf", file_text(data_file("gltf/BoxTextured_embedded.gltf"))), std::nullopt);
  EXPECT_EQ(text.corner_uv.size(), 36u);
  const PolygonSoup obj = read_input(write("CUBE.OBJ", kCube), std::nullopt);
  EXPECT_EQ(obj.faces(), 6u);
  EXPECT_EQ(obj.face_origin[0], "line 22");
}

TEST_F(ReadInputFiles, SniffsTheFormatWhenTheExtensionSaysNothing) {
  EXPECT_EQ(read_input(write("box.bin", file_text(data_file("gltf/Box.glb"))), std::nullopt).faces(), 12u);
  const std::string json = " \r\n\t" + file_text(data_file("gltf/BoxTextured_embedded.gltf"));
  EXPECT_EQ(read_input(write("box", json), std::nullopt).corner_uv.size(), 36u);
  EXPECT_EQ(read_input(write("cube.txt", kCube), std::nullopt).faces(), 6u);
}

TEST_F(ReadInputFiles, AForcedFormatOverridesTheExtension) {
  const std::string misnamed = write("cube.glb", kCube);
  EXPECT_EQ(read_input(misnamed, InputFormat::kObj).faces(), 6u);
  EXPECT_EQ(error_of(misnamed), misnamed + ": not a GLB file: it does not start with 'glTF'");
  const std::string obj = write("cube.obj", kCube);
  EXPECT_EQ(error_of(obj, InputFormat::kGlb), obj + ": not a GLB file: it does not start with 'glTF'");
}

TEST(ReadInput, ReadsObjFromStandardInputAsAStream) {
  // Longer than the bytes looked at to tell the formats apart, so the reader sees both those
  // bytes and the rest.
  std::string text = "# cube\n";
  while (text.size() < 10000) text += "# padding to make the input long\n";
  const std::size_t padding_lines = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
  text += kCube;
  StdinFrom in(text);
  const PolygonSoup soup = read_input("-", std::nullopt);
  EXPECT_EQ(soup.source, "-");
  EXPECT_EQ(soup.positions.size(), 8u);
  EXPECT_EQ(soup.faces(), 6u);
  EXPECT_EQ(soup.face_origin[0], "line " + std::to_string(padding_lines + 22));
}

TEST(ReadInput, ErrorsFromStandardInputNameItAndTheLine) {
  StdinFrom in("v 0 0 0\nv 1 0 0\nf 1 2 3\n");
  EXPECT_EQ(error_of("-"), "<stdin>:line 3: vertex index 3 is past the 2 vertices of the file");
}

TEST(ReadInput, ReadsGlbAndGltfFromStandardInput) {
  {
    StdinFrom in(file_text(data_file("gltf/Box.glb")));
    EXPECT_EQ(read_input("-", std::nullopt).positions.size(), 8u);
  }
  {
    StdinFrom in(file_text(data_file("gltf/BoxTextured_embedded.gltf")));
    EXPECT_EQ(read_input("-", std::nullopt).corner_uv.size(), 36u);
  }
  {
    StdinFrom in(file_text(data_file("gltf/Box.glb")));
    EXPECT_EQ(read_input("-", InputFormat::kGlb).faces(), 12u);
  }
  {
    StdinFrom in(kCube);
    EXPECT_EQ(error_of("-", InputFormat::kGlb), "<stdin>: not a GLB file: it does not start with 'glTF'");
  }
}

TEST_F(ReadInputFiles, AFileThatCannotBeOpenedSaysWhy) {
  for (const char* name : {"none.obj", "none.gltf", "none.glb", "none"}) {
    const std::string path = (dir_ / name).string();
    EXPECT_EQ(error_of(path), path + ": cannot open: No such file or directory");
  }
  const std::string dir = dir_.string();
  EXPECT_EQ(error_of(dir), dir + ": cannot open: Is a directory");
  EXPECT_EQ(error_of(dir, InputFormat::kGlb), dir + ": cannot open: Is a directory");
  fs::create_directory(dir_ / "folder.obj");
  EXPECT_EQ(error_of((dir_ / "folder.obj").string()),
            (dir_ / "folder.obj").string() + ": cannot open: Is a directory");
}

}  // namespace
