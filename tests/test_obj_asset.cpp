// An OBJ with materials converted as a user runs it: `fdtess tessellate model.obj -o out.glb`
// gives one node and one mesh whose primitives are the material groups, each with its
// material (Kd as baseColorFactor, map_Kd as baseColorTexture) and the vertex count of its
// group tessellated alone; the Khronos glTF-Validator finds no error.
#include <gtest/gtest.h>

#include <fstream>

#include "io/obj_reader.h"
#include "io/soup_split.h"
#include "io/tinygltf_config.h"
#include "mesh/control_mesh.h"
#include "out/lattice_numbering.h"
#include "tess/tessellator.h"
#include "test_cli_support.h"

namespace fdtess::testing {
namespace {

bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}

tinygltf::Model parse(const std::filesystem::path& path) {
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&skip_image, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  const bool ok = path.extension() == ".glb" ? loader.LoadBinaryFromFile(&model, &err, &warn, path.string())
                                             : loader.LoadASCIIFromFile(&model, &err, &warn, path.string());
  EXPECT_TRUE(ok) << path << ": " << err;
  return model;
}

// A cube of six quads with a texture coordinate per corner: the first face before any usemtl,
// two faces "red", three faces "painted" (a texture).
constexpr const char* kCubeObj = R"(mtllib cube.mtl
v -1 -1 -1
v 1 -1 -1
v 1 1 -1
v -1 1 -1
v -1 -1 1
v 1 -1 1
v 1 1 1
v -1 1 1
vt 0 0
vt 1 0
vt 1 1
vt 0 1
f 1/1 4/4 3/3 2/2
usemtl red
f 5/1 6/2 7/3 8/4
f 1/1 2/2 6/3 5/4
usemtl painted
f 2/1 3/2 7/3 6/4
f 3/1 4/2 8/3 7/4
f 4/1 1/2 5/3 8/4
)";
constexpr const char* kCubeMtl = R"(newmtl red
Kd 0.8 0.1 0.1
newmtl painted
Kd 1 1 1
d 0.5
map_Kd textures/checker.png
)";

class ObjAsset : public CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    std::ofstream(file("cube.obj")) << kCubeObj;
    std::ofstream(file("cube.mtl")) << kCubeMtl;
    copy_source("tests/data/asset/textures/checker.png", "textures/checker.png");
  }
  int validator_errors(const std::string& path) const {
    const CliRun v = sh("node " + source_word("tests/validator/validate.js") + " " + shell_word(path));
    const std::size_t at = v.out.find("errors ");
    EXPECT_NE(at, std::string::npos) << v.out << v.err;
    return at == std::string::npos ? -1 : std::stoi(v.out.substr(at + 7));
  }
  // Each material group's vertex count, tessellated alone.
  std::vector<std::uint64_t> predicted_vertices(int depth) const {
    std::vector<std::uint64_t> counts;
    for (PolygonSoup& part : split_by_material(read_obj_file(file("cube.obj").string()))) {
      const ControlMesh control = build_control_mesh(std::move(part));
      TessellationOptions options;
      options.depth = depth;
      const Tessellator tessellator(control, options);
      counts.push_back(LatticeNumbering(tessellator.welding_mesh(), tessellator.lattice_size()).vertex_count());
    }
    return counts;
  }
};

TEST_F(ObjAsset, MaterialGroupsBecomePrimitivesWithTheirMaterials) {
  for (const char* name : {"out.glb", "out.gltf"}) {
    const CliRun r = fdtess("tessellate " + shell_word(file("cube.obj").string()) + " -o " +
                            shell_word(file(name).string()) + " -d 2 -q");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(validator_errors(file(name).string()), 0) << name;
    const tinygltf::Model out = parse(file(name));
    ASSERT_EQ(out.nodes.size(), 1u);
    EXPECT_EQ(out.nodes[0].name, "cube");
    ASSERT_EQ(out.meshes.size(), 1u);
    const auto& prims = out.meshes[0].primitives;
    ASSERT_EQ(prims.size(), 3u) << "the faces before usemtl, red, painted";
    EXPECT_EQ(prims[0].material, -1) << "no usemtl yet: glTF's default material";
    ASSERT_EQ(out.materials.size(), 2u);
    EXPECT_EQ(out.materials[prims[1].material].name, "red");
    EXPECT_EQ(out.materials[prims[2].material].name, "painted");
    const auto& red = out.materials[prims[1].material].pbrMetallicRoughness;
    EXPECT_EQ(red.baseColorFactor, (std::vector<double>{0.8, 0.1, 0.1, 1.0}));
    EXPECT_EQ(red.baseColorTexture.index, -1);
    const auto& painted = out.materials[prims[2].material];
    EXPECT_EQ(painted.pbrMetallicRoughness.baseColorFactor, (std::vector<double>{1, 1, 1, 0.5}));
    EXPECT_EQ(painted.alphaMode, "BLEND");
    ASSERT_GE(painted.pbrMetallicRoughness.baseColorTexture.index, 0);
    const auto& texture = out.textures[painted.pbrMetallicRoughness.baseColorTexture.index];
    EXPECT_EQ(out.images.at(texture.source).uri, "textures/checker.png");
    const std::vector<std::uint64_t> predicted = predicted_vertices(2);
    ASSERT_EQ(predicted.size(), prims.size());
    for (std::size_t k = 0; k < prims.size(); ++k) {
      EXPECT_EQ(out.accessors[prims[k].attributes.at("POSITION")].count, predicted[k]) << "primitive " << k;
      EXPECT_EQ(prims[k].attributes.count("NORMAL"), 1u);
      EXPECT_EQ(prims[k].attributes.count("TEXCOORD_0"), 1u);
    }
  }
}

TEST_F(ObjAsset, TheImageIsFoundFromTheOutputOrCopiedBesideIt) {
  std::filesystem::create_directories(file("out"));
  ASSERT_EQ(fdtess("tessellate " + shell_word(file("cube.obj").string()) + " -o " +
                   shell_word(file("out/a.glb").string()) + " -d 1 -q").exit_code, 0);
  const tinygltf::Model referenced = parse(file("out/a.glb"));
  EXPECT_EQ(referenced.images.at(0).uri, "../textures/checker.png");
  ASSERT_EQ(fdtess("tessellate " + shell_word(file("cube.obj").string()) + " -o " +
                   shell_word(file("out/b.glb").string()) + " -d 1 -q --copy-images").exit_code, 0);
  EXPECT_EQ(parse(file("out/b.glb")).images.at(0).uri, "textures/checker.png");
  EXPECT_TRUE(std::filesystem::is_regular_file(file("out/textures/checker.png")));
}

TEST_F(ObjAsset, SingleMeshMergesTheGroupsWithoutMaterials) {
  ASSERT_EQ(fdtess("tessellate " + shell_word(file("cube.obj").string()) + " -o " +
                   shell_word(file("one.glb").string()) + " -d 2 -q --single-mesh").exit_code, 0);
  const tinygltf::Model out = parse(file("one.glb"));
  ASSERT_EQ(out.meshes.size(), 1u);
  EXPECT_EQ(out.meshes[0].primitives.size(), 1u);
  EXPECT_TRUE(out.materials.empty());
}

}  // namespace
}  // namespace fdtess::testing
