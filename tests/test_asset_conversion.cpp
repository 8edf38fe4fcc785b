// Asset conversion as a user runs it: `fdtess tessellate asset.glb -o out.glb` gives the same
// asset with its surfaces subdivided. Both files are parsed with tinygltf and compared object by
// object: the scene graph, meshes and primitives, materials, textures, images, samplers,
// cameras, skins and animations keep their counts, names and references; triangle primitives get
// the vertex count the topology predicts; copied primitives keep their bytes; and the Khronos
// glTF-Validator finds no error the input does not have.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cstring>
#include <map>

#include "io/gltf_document.h"
#include "io/tinygltf_config.h"
#include "mesh/control_mesh.h"
#include "out/lattice_numbering.h"
#include "tess/tessellator.h"
#include "tess_test_support.h"
#include "test_cli_support.h"

namespace fdtess::testing {
namespace {

bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                const unsigned char*, int, void*) {
  return true;
}

// An input as fdtess reads it (tinygltf alone cannot read Draco-compressed primitives).
tinygltf::Model parse_input(const std::string& path) {
  const bool binary = std::filesystem::path(path).extension() == ".glb";
  return load_gltf_document(path, binary ? GltfContainer::kBinary : GltfContainer::kJson).model;
}

// An output, by tinygltf alone.
tinygltf::Model parse(const std::filesystem::path& path) {
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&skip_image, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  const bool binary = path.extension() == ".glb";
  const bool ok = binary ? loader.LoadBinaryFromFile(&model, &err, &warn, path.string())
                         : loader.LoadASCIIFromFile(&model, &err, &warn, path.string());
  EXPECT_TRUE(ok) << path << ": " << err;
  return model;
}

// The elements of an accessor, tightly packed (strides removed).
std::string accessor_bytes(const tinygltf::Model& m, int index) {
  const tinygltf::Accessor& a = m.accessors.at(static_cast<std::size_t>(index));
  if (a.bufferView < 0) return "";
  const tinygltf::BufferView& v = m.bufferViews.at(static_cast<std::size_t>(a.bufferView));
  const std::size_t element = static_cast<std::size_t>(tinygltf::GetComponentSizeInBytes(a.componentType) *
                                                       tinygltf::GetNumComponentsInType(a.type));
  const std::size_t stride = v.byteStride ? v.byteStride : element;
  const auto& data = m.buffers.at(static_cast<std::size_t>(v.buffer)).data;
  std::string out;
  for (std::size_t k = 0; k < a.count; ++k)
    out.append(reinterpret_cast<const char*>(data.data() + v.byteOffset + a.byteOffset + k * stride), element);
  return out;
}

std::string view_bytes(const tinygltf::Model& m, int index) {
  const tinygltf::BufferView& v = m.bufferViews.at(static_cast<std::size_t>(index));
  const auto& data = m.buffers.at(static_cast<std::size_t>(v.buffer)).data;
  return std::string(reinterpret_cast<const char*>(data.data() + v.byteOffset), v.byteLength);
}

bool is_surface(int mode) { return mode >= TINYGLTF_MODE_TRIANGLES; }
bool copied_untessellated(const tinygltf::Primitive& p) {
  if (!is_surface(p.mode) || !p.targets.empty()) return true;
  for (const auto& [name, accessor] : p.attributes)
    if (name.rfind("JOINTS_", 0) == 0 || name.rfind("WEIGHTS_", 0) == 0 || name.rfind("COLOR_", 0) == 0 ||
        (name.rfind("TEXCOORD_", 0) == 0 && name != "TEXCOORD_0"))
      return true;
  return false;
}

// Everything but the geometry is the same: names, counts, references and transforms.
void expect_same_asset(const tinygltf::Model& in, const tinygltf::Model& out) {
  EXPECT_EQ(out.defaultScene, in.defaultScene);
  ASSERT_EQ(out.scenes.size(), in.scenes.size());
  for (std::size_t s = 0; s < in.scenes.size(); ++s) {
    EXPECT_EQ(out.scenes[s].name, in.scenes[s].name);
    EXPECT_EQ(out.scenes[s].nodes, in.scenes[s].nodes);
  }
  ASSERT_EQ(out.nodes.size(), in.nodes.size());
  for (std::size_t n = 0; n < in.nodes.size(); ++n) {
    const tinygltf::Node &a = in.nodes[n], &b = out.nodes[n];
    EXPECT_EQ(b.name, a.name);
    EXPECT_EQ(b.mesh, a.mesh) << "node " << n;
    EXPECT_EQ(b.skin, a.skin);
    EXPECT_EQ(b.camera, a.camera);
    EXPECT_EQ(b.children, a.children);
    EXPECT_EQ(b.matrix, a.matrix);
    EXPECT_EQ(b.translation, a.translation);
    EXPECT_EQ(b.rotation, a.rotation);
    EXPECT_EQ(b.scale, a.scale);
  }
  ASSERT_EQ(out.meshes.size(), in.meshes.size());
  for (std::size_t m = 0; m < in.meshes.size(); ++m) {
    EXPECT_EQ(out.meshes[m].name, in.meshes[m].name);
    ASSERT_EQ(out.meshes[m].primitives.size(), in.meshes[m].primitives.size());
    for (std::size_t p = 0; p < in.meshes[m].primitives.size(); ++p) {
      const tinygltf::Primitive &a = in.meshes[m].primitives[p], &b = out.meshes[m].primitives[p];
      EXPECT_EQ(b.material, a.material) << "mesh " << m << " primitive " << p;
      EXPECT_EQ(b.mode, copied_untessellated(a) ? a.mode : TINYGLTF_MODE_TRIANGLES);
    }
  }
  ASSERT_EQ(out.materials.size(), in.materials.size());
  for (std::size_t k = 0; k < in.materials.size(); ++k) {
    EXPECT_EQ(out.materials[k].name, in.materials[k].name);
    EXPECT_EQ(out.materials[k].pbrMetallicRoughness.baseColorTexture.index,
              in.materials[k].pbrMetallicRoughness.baseColorTexture.index);
    EXPECT_EQ(out.materials[k].pbrMetallicRoughness.baseColorFactor,
              in.materials[k].pbrMetallicRoughness.baseColorFactor);
    EXPECT_EQ(out.materials[k].extensions.size(), in.materials[k].extensions.size());
  }
  ASSERT_EQ(out.textures.size(), in.textures.size());
  for (std::size_t k = 0; k < in.textures.size(); ++k) {
    EXPECT_EQ(out.textures[k].name, in.textures[k].name);
    EXPECT_EQ(out.textures[k].source, in.textures[k].source);
    EXPECT_EQ(out.textures[k].sampler, in.textures[k].sampler);
  }
  ASSERT_EQ(out.images.size(), in.images.size());
  for (std::size_t k = 0; k < in.images.size(); ++k) {
    EXPECT_EQ(out.images[k].name, in.images[k].name);
    EXPECT_EQ(out.images[k].mimeType, in.images[k].mimeType);
  }
  ASSERT_EQ(out.samplers.size(), in.samplers.size());
  for (std::size_t k = 0; k < in.samplers.size(); ++k) {
    EXPECT_EQ(out.samplers[k].magFilter, in.samplers[k].magFilter);
    EXPECT_EQ(out.samplers[k].minFilter, in.samplers[k].minFilter);
  }
  ASSERT_EQ(out.cameras.size(), in.cameras.size());
  for (std::size_t k = 0; k < in.cameras.size(); ++k) EXPECT_EQ(out.cameras[k].name, in.cameras[k].name);
  ASSERT_EQ(out.skins.size(), in.skins.size());
  for (std::size_t k = 0; k < in.skins.size(); ++k) EXPECT_EQ(out.skins[k].joints, in.skins[k].joints);
  ASSERT_EQ(out.animations.size(), in.animations.size());
  for (std::size_t k = 0; k < in.animations.size(); ++k) {
    EXPECT_EQ(out.animations[k].name, in.animations[k].name);
    EXPECT_EQ(out.animations[k].channels.size(), in.animations[k].channels.size());
  }
}

// Copied primitives, skins and animations keep the bytes of every accessor they use, but for
// float skin weights, which are normalised (AssetConversion.SkinWeightsAreNormalisedSoTheAssetValidates).
void expect_copied_bytes(const tinygltf::Model& in, const tinygltf::Model& out) {
  for (std::size_t m = 0; m < in.meshes.size(); ++m)
    for (std::size_t p = 0; p < in.meshes[m].primitives.size(); ++p) {
      const tinygltf::Primitive &a = in.meshes[m].primitives[p], &b = out.meshes[m].primitives[p];
      if (!copied_untessellated(a)) continue;
      ASSERT_EQ(b.attributes.size(), a.attributes.size());
      for (const auto& [name, accessor] : a.attributes) {
        if (name.rfind("WEIGHTS_", 0) == 0) continue;
        EXPECT_EQ(accessor_bytes(out, b.attributes.at(name)), accessor_bytes(in, accessor)) << name;
      }
      if (a.indices >= 0) {
        EXPECT_EQ(accessor_bytes(out, b.indices), accessor_bytes(in, a.indices));
      }
    }
  for (std::size_t s = 0; s < in.skins.size(); ++s)
    EXPECT_EQ(accessor_bytes(out, out.skins[s].inverseBindMatrices), accessor_bytes(in, in.skins[s].inverseBindMatrices));
  for (std::size_t k = 0; k < in.animations.size(); ++k)
    for (std::size_t s = 0; s < in.animations[k].samplers.size(); ++s) {
      EXPECT_EQ(accessor_bytes(out, out.animations[k].samplers[s].input), accessor_bytes(in, in.animations[k].samplers[s].input));
      EXPECT_EQ(accessor_bytes(out, out.animations[k].samplers[s].output), accessor_bytes(in, in.animations[k].samplers[s].output));
    }
  for (std::size_t k = 0; k < in.images.size(); ++k)
    if (in.images[k].bufferView >= 0) {
      EXPECT_EQ(view_bytes(out, out.images[k].bufferView), view_bytes(in, in.images[k].bufferView));
    }
}

// The vertex count fdtess predicts for one primitive tessellated alone.
std::uint64_t predicted_vertices(const std::string& path, std::size_t mesh, std::size_t primitive, int depth) {
  const bool binary = std::filesystem::path(path).extension() == ".glb";
  const GltfDocument doc = load_gltf_document(path, binary ? GltfContainer::kBinary : GltfContainer::kJson);
  const ControlMesh control = build_control_mesh(read_gltf_primitive(doc, mesh, primitive));
  TessellationOptions options;
  options.depth = depth;
  const Tessellator tessellator(control, options);
  return LatticeNumbering(tessellator.welding_mesh(), tessellator.lattice_size()).vertex_count();
}

class AssetConversion : public CliTest {
 protected:
  // The validator's errors, as "CODE" lines, sorted.
  std::vector<std::string> validator_errors(const std::string& path) const {
    const CliRun v = sh("node " + source_word("tests/validator/validate.js") + " " + shell_word(path));
    EXPECT_NE(v.out.find("errors "), std::string::npos) << v.out << v.err;
    std::vector<std::string> codes;
    for (const std::string& line : lines_of(v.out))
      if (line.rfind("error ", 0) == 0) codes.push_back(line.substr(6, line.find(' ', 6) - 6));
    std::sort(codes.begin(), codes.end());
    return codes;
  }
  CliRun convert(const std::string& input, const std::string& output, const std::string& options = "") const {
    return fdtess("tessellate " + source_word(input) + " -o " + shell_word(output) + " " + options);
  }
};

struct AssetCase {
  const char* path;
  int depth;
};

std::ostream& operator<<(std::ostream& os, const AssetCase& c) { return os << c.path << " -d " << c.depth; }

class EveryAsset : public AssetConversion, public ::testing::WithParamInterface<AssetCase> {};

TEST_P(EveryAsset, KeepsItsObjectsAndTessellatesEveryTrianglePrimitive) {
  const std::string input = GetParam().path;
  const std::string source = std::string(FDTESS_SOURCE_DIR) + "/" + input;
  const tinygltf::Model in = parse_input(source);
  for (const char* name : {"out.glb", "out.gltf"}) {
    const CliRun r = convert(input, name, "-q -d " + std::to_string(GetParam().depth));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(validator_errors(file(name).string()).empty()) << name;
    const tinygltf::Model out = parse(file(name));
    expect_same_asset(in, out);
    expect_copied_bytes(in, out);
    for (std::size_t m = 0; m < in.meshes.size(); ++m)
      for (std::size_t p = 0; p < in.meshes[m].primitives.size(); ++p) {
        const tinygltf::Primitive& b = out.meshes[m].primitives[p];
        if (copied_untessellated(in.meshes[m].primitives[p])) continue;
        EXPECT_EQ(out.accessors.at(static_cast<std::size_t>(b.attributes.at("POSITION"))).count,
                  predicted_vertices(source, m, p, GetParam().depth))
            << name << " mesh " << m << " primitive " << p;
        EXPECT_EQ(b.attributes.count("TEXCOORD_0"), in.meshes[m].primitives[p].attributes.count("TEXCOORD_0"));
        EXPECT_EQ(b.attributes.count("TANGENT"), 0u);
      }
    for (const std::string& ext : out.extensionsRequired) EXPECT_NE(ext, "KHR_draco_mesh_compression");
  }
}

INSTANTIATE_TEST_SUITE_P(
    Assets, EveryAsset,
    ::testing::Values(AssetCase{"tests/data/io/gltf/Box.glb", 2}, AssetCase{"tests/data/io/gltf/BoxTextured.glb", 2},
                      AssetCase{"tests/data/io/gltf/BoxTextured_embedded.gltf", 1},
                      AssetCase{"tests/data/io/gltf/Box_Draco.glb", 2},
                      AssetCase{"tests/data/io/gltf/Box_separate/Box.gltf", 1},
                      AssetCase{"tests/data/io/gltf/primitive_modes/Mesh_PrimitiveMode_00.gltf", 1},
                      AssetCase{"tests/data/io/gltf/primitive_modes/Mesh_PrimitiveMode_04.gltf", 2},
                      AssetCase{"tests/data/io/gltf/primitive_modes/Mesh_PrimitiveMode_05.gltf", 2},
                      AssetCase{"tests/data/io/gltf/primitive_modes/Mesh_PrimitiveMode_11.gltf", 1},
                      AssetCase{"tests/data/io/gltf/primitive_modes/Mesh_PrimitiveMode_12.gltf", 1},
                      AssetCase{"tests/data/io/gltf/primitive_modes/Mesh_PrimitiveMode_13.gltf", 1},
                      AssetCase{"tests/data/io/gltf/primitive_modes/Mesh_PrimitiveMode_14.gltf", 1},
                      AssetCase{"tests/data/io/gltf/primitive_modes/Mesh_PrimitiveMode_15.gltf", 2},
                      AssetCase{"tests/data/asset/scene.gltf", 2},
                      AssetCase{"tests/data/asset/CesiumMan.glb", 1}));

// The float weights of vertex k of a VEC4 accessor.
std::array<float, 4> weights_of(const tinygltf::Model& m, int accessor, std::size_t k) {
  const std::string bytes = accessor_bytes(m, accessor);
  std::array<float, 4> w{};
  std::memcpy(w.data(), bytes.data() + 16 * k, 16);
  return w;
}

TEST_F(AssetConversion, SkinWeightsAreNormalisedSoTheAssetValidates) {
  // CesiumMan's WEIGHTS_0 do not sum to one (the validator's ACCESSOR_WEIGHTS_NON_NORMALIZED);
  // the copy divides each vertex's weights by their sum, as viewers do, and keeps the joints.
  const std::string source = source_path("tests/data/asset/CesiumMan.glb");
  const std::vector<std::string> errors = validator_errors(source);
  ASSERT_FALSE(errors.empty());
  for (const std::string& code : errors) EXPECT_EQ(code, "ACCESSOR_WEIGHTS_NON_NORMALIZED");
  ASSERT_EQ(convert("tests/data/asset/CesiumMan.glb", "man.glb", "-d 1 -q").exit_code, 0);
  EXPECT_TRUE(validator_errors(file("man.glb").string()).empty());
  const tinygltf::Model in = parse_input(source), out = parse(file("man.glb"));
  const tinygltf::Primitive &a = in.meshes[0].primitives[0], &b = out.meshes[0].primitives[0];
  EXPECT_EQ(accessor_bytes(out, b.attributes.at("JOINTS_0")), accessor_bytes(in, a.attributes.at("JOINTS_0")));
  const std::size_t count = in.accessors[static_cast<std::size_t>(a.attributes.at("WEIGHTS_0"))].count;
  std::size_t changed = 0;
  for (std::size_t k = 0; k < count; ++k) {
    const auto w_in = weights_of(in, a.attributes.at("WEIGHTS_0"), k), w_out = weights_of(out, b.attributes.at("WEIGHTS_0"), k);
    const double sum_in = double(w_in[0]) + w_in[1] + w_in[2] + w_in[3];
    const double sum_out = double(w_out[0]) + w_out[1] + w_out[2] + w_out[3];
    EXPECT_NEAR(sum_out, 1.0, 1e-6) << "vertex " << k;
    // Sums within 1e-6 of one are kept as they are (kWeightSumTolerance), so within 1e-6 too.
    for (int j = 0; j < 4; ++j) EXPECT_NEAR(w_out[j], w_in[j] / sum_in, 2e-6) << "vertex " << k;
    changed += w_in != w_out;
  }
  EXPECT_GT(changed, 0u);
  for (const char* clean : {"tests/data/asset/scene.gltf", "tests/data/io/gltf/BoxTextured.glb"}) {
    ASSERT_EQ(convert(clean, "clean.glb", "-d 2 -q").exit_code, 0);
    EXPECT_TRUE(validator_errors(file("clean.glb").string()).empty()) << clean;
  }
}

TEST_F(AssetConversion, AMeshInstancedByTwoNodesOrAPrimitiveOfSharedAccessorsIsTessellatedOnce) {
  ASSERT_EQ(convert("tests/data/asset/scene.gltf", "out.glb", "-d 2 -q").exit_code, 0);
  const tinygltf::Model out = parse(file("out.glb"));
  EXPECT_EQ(out.nodes[1].mesh, 0);
  EXPECT_EQ(out.nodes[2].mesh, 0);
  // Mesh 0's two primitives, mesh 4's (sharing the plane's) and the three copied ones.
  std::size_t positions = 0;
  for (const tinygltf::Mesh& mesh : out.meshes)
    for (const tinygltf::Primitive& p : mesh.primitives) positions += p.attributes.count("POSITION");
  EXPECT_EQ(positions, 6u);
  const std::uint64_t a = predicted_vertices(source_path("tests/data/asset/scene.gltf"), 0, 0, 2);
  const std::uint64_t b = predicted_vertices(source_path("tests/data/asset/scene.gltf"), 0, 1, 2);
  EXPECT_EQ(out.accessors[static_cast<std::size_t>(out.meshes[0].primitives[0].attributes.at("POSITION"))].count, a);
  EXPECT_EQ(out.accessors[static_cast<std::size_t>(out.meshes[0].primitives[1].attributes.at("POSITION"))].count, b);
  // A primitive that reads the very accessors of another shares its output, whatever its material.
  EXPECT_EQ(out.meshes[4].primitives[0].attributes, out.meshes[0].primitives[1].attributes);
  EXPECT_EQ(out.meshes[4].primitives[0].indices, out.meshes[0].primitives[1].indices);
  EXPECT_EQ(out.meshes[4].primitives[0].material, 2);
  EXPECT_EQ(out.meshes[0].primitives[1].material, 1);
  // Once per primitive, not per node: the 10 accessors the copied objects use (lines 2, skinned
  // triangle 3, coloured triangle 2, skin 1, animation 2), then POSITION, NORMAL, indices and
  // TEXCOORD_0 of the cube and POSITION, NORMAL and indices of the plane.
  EXPECT_EQ(out.accessors.size(), 10u + 4 + 3);
}

TEST_F(AssetConversion, WarningsNameTheFileAndThePrimitive) {
  const CliRun r = convert("tests/data/asset/scene.gltf", "out.glb", "-d 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string scene = std::string(FDTESS_SOURCE_DIR) + "/tests/data/asset/scene.gltf";
  EXPECT_EQ(lines_of(r.err), (std::vector<std::string>{
                                 "fdtess: warning: " + scene + ":mesh 0 primitive 1: TANGENT dropped: it does "
                                 "not fit the subdivided surface (viewers compute tangents for a primitive "
                                 "without them)",
                                 "fdtess: warning: " + scene + ":mesh 2 primitive 0: copied untessellated: "
                                 "JOINTS_0 (skinned), WEIGHTS_0 (skinned) cannot be subdivided",
                                 "fdtess: warning: " + scene + ":mesh 3 primitive 0: copied untessellated: "
                                 "COLOR_0 (vertex colours) cannot be subdivided",
                                 "fdtess: warning: " + scene + ":mesh 4 primitive 0: TANGENT dropped: it does "
                                 "not fit the subdivided surface (viewers compute tangents for a primitive "
                                 "without them)"}));
  const CliRun box = convert("tests/data/io/gltf/BoxTextured.glb", "box.glb", "-d 1");
  EXPECT_EQ(box.err, "");
}

TEST_F(AssetConversion, TheVertexCountIsWhatInfoPredicts) {
  for (const char* asset : {"tests/data/io/gltf/Box.glb", "tests/data/io/gltf/BoxTextured.glb"}) {
    const CliRun info = fdtess("info --json -d 3 " + source_word(asset));
    ASSERT_EQ(info.exit_code, 0) << info.err;
    ASSERT_EQ(convert(asset, "out.glb", "-d 3").exit_code, 0);
    const tinygltf::Model out = parse(file("out.glb"));
    EXPECT_EQ(out.accessors[static_cast<std::size_t>(out.meshes[0].primitives[0].attributes.at("POSITION"))].count,
              nlohmann::json::parse(info.out)["output_vertices"].get<std::uint64_t>())
        << asset;
  }
}

TEST_F(AssetConversion, AFailedRunLeavesAnExistingOutputUntouched) {
  std::ofstream(file("out.glb")) << "precious";
  const CliRun bad = convert("tests/data/io/gltf/bad/IndexOutOfRange.gltf", "out.glb");
  EXPECT_EQ(bad.exit_code, 1);
  ASSERT_EQ(lines_of(bad.err).size(), 1u) << bad.err;
  EXPECT_NE(bad.err.find("IndexOutOfRange.gltf:mesh 0 primitive 0: "), std::string::npos) << bad.err;
  const CliRun depth = convert("tests/data/asset/scene.gltf", "out.glb", "-d 0");  // triangles need a step
  EXPECT_EQ(depth.exit_code, 2) << depth.err;
  const CliRun limit = convert("tests/data/asset/scene.gltf", "out.glb", "-d 6 --max-output-bytes 10KB");
  EXPECT_EQ(limit.exit_code, 2) << limit.err;
  EXPECT_EQ(slurp(file("out.glb")), "precious");
  EXPECT_EQ(files_under("."), std::vector<std::string>{"out.glb"});
}

TEST_F(AssetConversion, ExternalImagesAreFoundFromTheOutputOrCopiedBesideIt) {
  copy_source("tests/data/asset/scene.gltf", "in/scene.gltf");
  copy_source("tests/data/asset/scene.bin", "in/scene.bin");
  copy_source("tests/data/asset/textures/checker.png", "in/textures/checker.png");
  std::filesystem::create_directories(file("out/a"));
  std::filesystem::create_directories(file("out/b"));
  ASSERT_EQ(fdtess("tessellate in/scene.gltf -o out/a/scene.glb -d 1 -q").exit_code, 0);
  EXPECT_EQ(parse(file("out/a/scene.glb")).images[0].uri, "../../in/textures/checker.png");
  EXPECT_EQ(files_under("out"), std::vector<std::string>{"a/scene.glb"});
  ASSERT_EQ(fdtess("tessellate in/scene.gltf -o out/b/scene.gltf -d 1 -q --copy-images").exit_code, 0);
  EXPECT_EQ(parse(file("out/b/scene.gltf")).images[0].uri, "textures/checker.png");
  EXPECT_EQ(files_under("out/b"), (std::vector<std::string>{"scene.bin", "scene.gltf", "textures/checker.png"}));
  EXPECT_EQ(slurp(file("out/b/textures/checker.png")), slurp(file("in/textures/checker.png")));
  EXPECT_TRUE(validator_errors(file("out/b/scene.gltf").string()).empty());
}

TEST_F(AssetConversion, AMissingImageToCopyOrAGltfOnStandardOutputIsAnError) {
  copy_source("tests/data/asset/scene.gltf", "in/scene.gltf");
  copy_source("tests/data/asset/scene.bin", "in/scene.bin");
  std::filesystem::create_directories(file("out"));
  const CliRun missing = fdtess("tessellate in/scene.gltf -o out/scene.glb -d 1 -q --copy-images");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_EQ(lines_of(missing.err),
            std::vector<std::string>{"fdtess: in/scene.gltf:image 0: 'textures/checker.png' cannot be copied: "
                                     "it is not a readable file"});
  EXPECT_EQ(files_under("out"), std::vector<std::string>{});
  const CliRun piped = fdtess("tessellate in/scene.gltf -o - --format gltf -d 1 -q > out/x.gltf");
  EXPECT_EQ(piped.exit_code, 2);
  EXPECT_NE(piped.err.find("a .gltf asset needs its .bin beside it"), std::string::npos) << piped.err;
}

TEST_F(AssetConversion, DataUriImagesStayAndBufferViewImagesAreCopiedIntoTheBuffer) {
  ASSERT_EQ(convert("tests/data/io/gltf/BoxTextured_embedded.gltf", "e.gltf", "-d 1").exit_code, 0);
  const nlohmann::json e = nlohmann::json::parse(slurp(file("e.gltf")));
  EXPECT_EQ(e["images"][0]["uri"], nlohmann::json::parse(slurp(source_path("tests/data/io/gltf/BoxTextured_embedded.gltf")))["images"][0]["uri"]);
  ASSERT_EQ(convert("tests/data/io/gltf/BoxTextured.glb", "b.glb", "-d 1").exit_code, 0);
  const tinygltf::Model in = parse_input(source_path("tests/data/io/gltf/BoxTextured.glb")), out = parse(file("b.glb"));
  ASSERT_GE(out.images[0].bufferView, 0);
  EXPECT_EQ(view_bytes(out, out.images[0].bufferView), view_bytes(in, in.images[0].bufferView));
  EXPECT_EQ(out.images[0].mimeType, "image/png");
}

TEST_F(AssetConversion, APipeGetsTheSameBytesAsAFile) {
  ASSERT_EQ(convert("tests/data/asset/scene.gltf", "file.glb", "-d 3 -q").exit_code, 0);
  ASSERT_EQ(fdtess("tessellate " + source_word("tests/data/asset/scene.gltf") + " -o - -d 3 -q -j 2 | cat > pipe.glb").exit_code, 0);
  // The image URI is relative to the output's folder, and for standard output that is this one.
  const tinygltf::Model file_model = parse(file("file.glb")), pipe_model = parse(file("pipe.glb"));
  EXPECT_EQ(pipe_model.images[0].uri, file_model.images[0].uri);
  EXPECT_TRUE(slurp(file("file.glb")) == slurp(file("pipe.glb")));
}

TEST_F(AssetConversion, MemoryDoesNotGrowWithTheTessellatedGeometry) {
  // At depth 8 the tessellated primitives take 38 MB in the output; memory must not hold them.
  auto peak = [this](int depth) {
    const CliRun r = convert("tests/data/asset/scene.gltf", "out.glb", "-q --stats -d " + std::to_string(depth));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return nlohmann::json::parse(lines_of(r.err).back())["peak_rss_bytes"].get<std::uint64_t>();
  };
  const std::uint64_t low = peak(3), high = peak(8);
  EXPECT_GT(std::filesystem::file_size(file("out.glb")), 35'000'000u);
  EXPECT_LT(high, low + 12'000'000u) << "depth 3: " << low << " bytes, depth 8: " << high;
}

TEST_F(AssetConversion, BatchConvertsEachAssetAsAnAsset) {
  copy_source("tests/data/asset/scene.gltf", "in/scene.gltf");
  copy_source("tests/data/asset/scene.bin", "in/scene.bin");
  copy_source("tests/data/asset/textures/checker.png", "in/textures/checker.png");
  copy_source("tests/data/io/gltf/BoxTextured.glb", "in/box/BoxTextured.glb");
  const CliRun r = fdtess("batch in --out-dir smooth -d 2 -q -j 2 --copy-images");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(files_under("smooth"),
            (std::vector<std::string>{"box/BoxTextured.glb", "scene.glb", "textures/checker.png"}));
  for (const char* name : {"box/BoxTextured.glb", "scene.glb"}) {
    EXPECT_TRUE(validator_errors(file("smooth/" + std::string(name)).string()).empty()) << name;
  }
  expect_same_asset(parse_input(file("in/scene.gltf").string()), parse(file("smooth/scene.glb")));
  expect_same_asset(parse_input(file("in/box/BoxTextured.glb").string()), parse(file("smooth/box/BoxTextured.glb")));
}

TEST_F(AssetConversion, SingleMeshAndDracoStillMergeEveryPrimitive) {
  ASSERT_EQ(convert("tests/data/asset/scene.gltf", "one.glb", "-d 1 -q --single-mesh").exit_code, 0);
  const tinygltf::Model one = parse(file("one.glb"));
  EXPECT_EQ(one.meshes.size(), 1u);
  EXPECT_EQ(one.nodes.size(), 1u);
  const CliRun draco = convert("tests/data/io/gltf/BoxTextured.glb", "d.glb", "-d 1 --draco");
  ASSERT_EQ(draco.exit_code, 0);
  EXPECT_NE(draco.err.find("with --draco the output is one merged mesh"), std::string::npos) << draco.err;
}

}  // namespace
}  // namespace fdtess::testing
