// The MTL reader and the OBJ reader's materials: what is read from a material library, how
// usemtl maps faces to materials, and the warnings and errors for missing or bad files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "file_test_support.h"
#include "io/mtl_reader.h"
#include "io/obj_reader.h"
#include "util/error.h"

namespace {

using fdtess::InputError;
using fdtess::kNoMaterial;
using fdtess::MtlLibrary;
using fdtess::PolygonSoup;
using fdtess::read_mtl;
using fdtess::read_obj;
using fdtess::read_obj_file;
using fdtess::testing::TempDir;

void write(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

MtlLibrary mtl(const std::string& text, const std::string& path = "lib/box.mtl") {
  std::istringstream in(text);
  return read_mtl(in, path);
}

std::string mtl_error(const std::string& text) {
  try {
    mtl(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Two quads and a triangle; the materials are set by the text before each face.
std::string three_faces(const std::string& before0, const std::string& before1,
                        const std::string& before2) {
  return "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\n" + before0 + "f 1 2 3 4\n" +
         before1 + "f 2 5 6 3\n" + before2 + "f 1 2 3\n";
}

TEST(MtlReader, ReadsDiffuseDissolveAndDiffuseMap) {
  const MtlLibrary lib = mtl(
      "# exported\r\n"
      "newmtl red\r\n"
      "Ka 0.1 0.1 0.1\r\n"
      "Kd 1 0 0.5\r\n"
      "d 0.25\r\n"
      "illum 2\r\n"
      "map_Kd -s 2 2 1 -o 0.5 -clamp on checker.png\r\n"
      "\r\n"
      "newmtl grey glass\n"
      "Kd 0.5   # one value: r = g = b\n"
      "Tr 0.75\n"
      "map_Kd textures\\my tex.png\n"
      "newmtl plain\n"
      "Ns 10\n");
  ASSERT_EQ(lib.materials.size(), 3u);
  EXPECT_TRUE(lib.warnings.empty());
  const auto& red = lib.materials[0];
  EXPECT_EQ(red.name, "red");
  EXPECT_EQ(red.diffuse, (std::array<double, 3>{1, 0, 0.5}));
  EXPECT_EQ(red.dissolve, 0.25);
  EXPECT_EQ(red.diffuse_map, "lib/checker.png");
  const auto& glass = lib.materials[1];
  EXPECT_EQ(glass.name, "grey glass");
  EXPECT_EQ(glass.diffuse, (std::array<double, 3>{0.5, 0.5, 0.5}));
  EXPECT_EQ(glass.dissolve, 0.25);  // 1 - Tr
  EXPECT_EQ(glass.diffuse_map, "lib/textures/my tex.png");
  const auto& plain = lib.materials[2];
  EXPECT_EQ(plain.name, "plain");
  EXPECT_FALSE(plain.diffuse || plain.dissolve || plain.diffuse_map);
}

TEST(MtlReader, DissolveWinsOverTransparencyAndAbsoluteMapsAreKept) {
  const MtlLibrary lib = mtl("newmtl a\nd -halo 0.5\nTr 0.9\nmap_Kd /textures/a.png\n"
                             "newmtl b\nTr 0.9\nd 1\n", "box.mtl");
  ASSERT_EQ(lib.materials.size(), 2u);
  EXPECT_EQ(lib.materials[0].dissolve, 0.5);
  EXPECT_EQ(lib.materials[0].diffuse_map, "/textures/a.png");
  EXPECT_EQ(lib.materials[1].dissolve, 1.0);
}

TEST(MtlReader, RepeatedNameKeepsTheFirstDefinitionWithAWarning) {
  const MtlLibrary lib = mtl("Kd 1 1 1\nnewmtl a\nKd 1 0 0\nnewmtl a\nKd 0 1 0\n");
  ASSERT_EQ(lib.materials.size(), 1u);
  EXPECT_EQ(lib.materials[0].diffuse, (std::array<double, 3>{1, 0, 0}));
  ASSERT_EQ(lib.warnings.size(), 2u);
  EXPECT_EQ(lib.warnings[0], "lib/box.mtl:line 1: 'Kd' before any newmtl is ignored");
  EXPECT_EQ(lib.warnings[1],
            "lib/box.mtl:line 4: material 'a' is defined again; the first definition is kept");
}

TEST(MtlReader, MalformedNumbersNameTheFileAndLine) {
  EXPECT_EQ(mtl_error("newmtl a\n\nKd 1 x 0\n"),
            "lib/box.mtl:line 3: column 6: 'x' is not a finite number");
  EXPECT_EQ(mtl_error("newmtl a\nKd 1 0\n"), "lib/box.mtl:line 2: Kd needs 1 or 3 numbers (r g b), found 2");
  EXPECT_EQ(mtl_error("newmtl a\nd nan\n"), "lib/box.mtl:line 2: column 3: 'nan' is not a finite number");
  EXPECT_EQ(mtl_error("newmtl a\nTr\n"), "lib/box.mtl:line 2: Tr needs a number");
  EXPECT_EQ(mtl_error("newmtl\n"), "lib/box.mtl:line 1: newmtl needs a material name");
  EXPECT_EQ(mtl_error("newmtl a\nmap_Kd -s 1 1\n"), "lib/box.mtl:line 2: map_Kd needs a file name");
  EXPECT_EQ(mtl_error("newmtl a\nmap_Kd -clamp\n"), "lib/box.mtl:line 2: map_Kd -clamp needs a value");
}

TEST(ObjMaterials, UsemtlMapsFacesToTheMaterialsOfTheMtllibFiles) {
  TempDir dir;
  write(dir / "mats/a.mtl", "newmtl red\nKd 1 0 0\nmap_Kd red.png\nnewmtl green\nKd 0 1 0\n");
  write(dir / "b.mtl", "newmtl blue\nKd 0 0 1\nnewmtl red\nKd 0.5 0 0\n");
  write(dir / "box.obj", "mtllib mats/a.mtl b.mtl\n" +
                             three_faces("", "usemtl blue\n", "usemtl red\n"));
  const PolygonSoup soup = read_obj_file((dir / "box.obj").string());
  ASSERT_EQ(soup.materials.size(), 3u);
  EXPECT_EQ(soup.materials[0].name, "red");
  EXPECT_EQ(soup.materials[0].diffuse, (std::array<double, 3>{1, 0, 0}));  // a.mtl's, the first
  EXPECT_EQ(soup.materials[0].diffuse_map, (dir / "mats/red.png").string());
  EXPECT_EQ(soup.materials[1].name, "green");
  EXPECT_EQ(soup.materials[2].name, "blue");
  EXPECT_EQ(soup.face_material, (std::vector<std::uint32_t>{kNoMaterial, 2, 0}));
  ASSERT_EQ(soup.warnings.size(), 1u);
  EXPECT_EQ(soup.warnings[0], (dir / "box.obj").string() + ":line 1: material 'red' of " +
                                  (dir / "b.mtl").string() +
                                  " is defined by an earlier mtllib too; the first definition is kept");
}

TEST(ObjMaterials, NoUsemtlLeavesFaceMaterialEmpty) {
  TempDir dir;
  write(dir / "a.mtl", "newmtl red\nKd 1 0 0\n");
  write(dir / "box.obj", "mtllib a.mtl\n" + three_faces("", "", ""));
  const PolygonSoup soup = read_obj_file((dir / "box.obj").string());
  EXPECT_EQ(soup.materials.size(), 1u);
  EXPECT_TRUE(soup.face_material.empty());
  EXPECT_TRUE(soup.warnings.empty());
}

TEST(ObjMaterials, MissingMtlFileAndUnknownMaterialAreWarnings) {
  TempDir dir;
  write(dir / "box.obj", "mtllib missing.mtl\n" +
                             three_faces("usemtl red\n", "usemtl\n", "usemtl red\n"));
  const PolygonSoup soup = read_obj_file((dir / "box.obj").string());
  EXPECT_TRUE(soup.materials.empty());
  EXPECT_EQ(soup.face_material, (std::vector<std::uint32_t>{kNoMaterial, kNoMaterial, kNoMaterial}));
  const std::string obj = (dir / "box.obj").string();
  ASSERT_EQ(soup.warnings.size(), 2u);
  EXPECT_EQ(soup.warnings[0], obj + ":line 1: mtllib " + (dir / "missing.mtl").string() +
                                  ": cannot open (No such file or directory); its materials are missing");
  EXPECT_EQ(soup.warnings[1], obj + ":line 8: usemtl 'red': no mtllib file defines this "
                                    "material; its faces have none");
}

TEST(ObjMaterials, MtllibNamedLaterStillDefinesEarlierUsemtl) {
  TempDir dir;
  write(dir / "my materials.mtl", "newmtl red\nKd 1 0 0\n");
  write(dir / "box.obj", three_faces("usemtl red\n", "", "") + "mtllib my materials.mtl\n");
  const PolygonSoup soup = read_obj_file((dir / "box.obj").string());
  ASSERT_EQ(soup.materials.size(), 1u);
  EXPECT_EQ(soup.face_material, (std::vector<std::uint32_t>{0, 0, 0}));
  EXPECT_TRUE(soup.warnings.empty());
}

TEST(ObjMaterials, BadMtlIsAnInputErrorNamingTheMtlFileAndLine) {
  TempDir dir;
  write(dir / "a.mtl", "newmtl red\nKd 1 0 0,5\n");
  write(dir / "box.obj", "mtllib a.mtl\n" + three_faces("usemtl red\n", "", ""));
  try {
    read_obj_file((dir / "box.obj").string());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              (dir / "a.mtl").string() + ":line 2: column 8: '0,5' is not a finite number");
  }
}

TEST(ObjMaterials, MtllibOutsideTheObjFolderIsReadOnlyWhenAllowed) {
  TempDir dir;
  write(dir / "a.mtl", "newmtl red\nKd 1 0 0\n");
  write(dir / "sub/box.obj", "mtllib ../a.mtl\n" + three_faces("usemtl red\n", "", ""));
  const std::string obj = (dir / "sub/box.obj").string();
  const PolygonSoup refused = read_obj_file(obj);
  EXPECT_TRUE(refused.materials.empty());
  ASSERT_EQ(refused.warnings.size(), 2u);
  EXPECT_EQ(refused.warnings[0], obj + ":line 1: mtllib " + (dir / "sub/../a.mtl").string() +
                                     " is outside the OBJ's folder; not read "
                                     "(--allow-external-paths allows it)");
  const PolygonSoup allowed = read_obj_file(obj, fdtess::ObjOptions{true});
  ASSERT_EQ(allowed.materials.size(), 1u);
  EXPECT_EQ(allowed.face_material, (std::vector<std::uint32_t>{0, 0, 0}));
  EXPECT_TRUE(allowed.warnings.empty());
}

TEST(ObjMaterials, MtllibThatIsNotARegularFileIsNotRead) {
  TempDir dir;
  std::filesystem::create_directories(dir / "a.mtl");
  write(dir / "box.obj", "mtllib a.mtl\n" + three_faces("", "", ""));
  const PolygonSoup soup = read_obj_file((dir / "box.obj").string());
  ASSERT_EQ(soup.warnings.size(), 1u);
  EXPECT_EQ(soup.warnings[0], (dir / "box.obj").string() + ":line 1: mtllib " +
                                  (dir / "a.mtl").string() + " is not a regular file; not read");
}

TEST(ObjMaterials, StandardInputResolvesMtllibFromTheCurrentFolder) {
  TempDir dir;
  write(dir / "a.mtl", "newmtl red\nKd 1 0 0\n");
  const auto previous = std::filesystem::current_path();
  std::filesystem::current_path(dir.path());
  std::istringstream in("mtllib a.mtl\n" + three_faces("usemtl red\n", "", ""));
  const PolygonSoup soup = read_obj(in, "-");
  std::filesystem::current_path(previous);
  ASSERT_EQ(soup.materials.size(), 1u);
  EXPECT_EQ(soup.face_material, (std::vector<std::uint32_t>{0, 0, 0}));
}

}  // namespace
