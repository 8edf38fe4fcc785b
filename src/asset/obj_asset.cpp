#include "asset/obj_asset.h"

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "io/soup_split.h"
#include "util/percent_coding.h"

namespace fdtess {
namespace {

using Json = nlohmann::ordered_json;

constexpr int kFloat = 5126;  // accessor componentType FLOAT

Json material_json(const SoupMaterial& m, int texture) {
  Json pbr = Json::object();
  const double alpha = m.dissolve.value_or(1.0);
  if (m.diffuse || alpha != 1.0) {
    const auto kd = m.diffuse.value_or(std::array<double, 3>{1, 1, 1});
    pbr["baseColorFactor"] = {kd[0], kd[1], kd[2], alpha};
  }
  if (texture >= 0) pbr["baseColorTexture"] = {{"index", texture}};
  pbr["metallicFactor"] = 0.0;
  Json j = {{"name", m.name}, {"pbrMetallicRoughness", pbr}};
  if (alpha < 1.0) j["alphaMode"] = "BLEND";
  return j;
}

// The image's path relative to the OBJ's folder when it lies below it (so that --copy-images
// keeps that path beside the output), else as it is.
std::string image_path(const std::string& map, const std::filesystem::path& folder) {
  namespace fs = std::filesystem;
  const fs::path absolute = fs::absolute(map).lexically_normal();
  const fs::path relative = absolute.lexically_relative(fs::absolute(folder).lexically_normal());
  if (relative.empty() || *relative.begin() == "..") return map;
  return relative.generic_string();
}

}  // namespace

GltfDocument obj_asset_document(const PolygonSoup& soup) {
  GltfDocument doc;
  doc.name = soup.source;
  const std::filesystem::path folder =
      soup.source == "-" ? std::filesystem::path(".") : std::filesystem::path(soup.source).parent_path();
  doc.base_dir = soup.source == "-" ? "" : folder.string();
  doc.primitive_soups = split_by_material(soup);

  Json json = {{"asset", {{"version", "2.0"}}}, {"scene", 0}};
  Json materials = Json::array(), textures = Json::array(), images = Json::array();
  for (const SoupMaterial& m : soup.materials) {
    int texture = -1;
    if (m.diffuse_map) {
      texture = static_cast<int>(textures.size());
      textures.push_back({{"source", static_cast<int>(images.size())}});
      const std::filesystem::path image = image_path(*m.diffuse_map, folder.empty() ? "." : folder);
      images.push_back({{"uri", percent_encode_path(image.generic_string())}});
    }
    materials.push_back(material_json(m, texture));
  }
  // One placeholder accessor per primitive: it names the primitive's POSITION, so that no two
  // primitives look like the same data, and is dropped from the output with the rest of the
  // tessellated primitives' input accessors.
  Json accessors = Json::array(), primitives = Json::array();
  tinygltf::Mesh mesh;
  for (std::size_t k = 0; k < doc.primitive_soups.size(); ++k) {
    const PolygonSoup& part = doc.primitive_soups[k];
    accessors.push_back({{"componentType", kFloat}, {"count", 1}, {"type", "VEC3"}});
    Json prim = {{"attributes", {{"POSITION", static_cast<int>(k)}}}};
    const std::uint32_t material = part.face_material.empty() ? kNoMaterial : part.face_material[0];
    if (material != kNoMaterial) prim["material"] = material;
    primitives.push_back(prim);
    tinygltf::Primitive p;
    p.attributes["POSITION"] = static_cast<int>(k);
    p.material = material == kNoMaterial ? -1 : static_cast<int>(material);
    p.mode = TINYGLTF_MODE_TRIANGLES;
    mesh.primitives.push_back(p);
  }
  const std::string stem = soup.source == "-" ? "mesh" : std::filesystem::path(soup.source).stem().string();
  json["scenes"] = Json::array({{{"nodes", {0}}}});
  json["nodes"] = Json::array({{{"name", stem}, {"mesh", 0}}});
  json["meshes"] = Json::array({{{"name", stem}, {"primitives", primitives}}});
  json["accessors"] = accessors;
  if (!materials.empty()) json["materials"] = materials;
  if (!textures.empty()) {
    json["textures"] = textures;
    json["images"] = images;
  }
  doc.json = json.dump();
  mesh.name = stem;
  doc.model.meshes.push_back(mesh);
  doc.model.accessors.resize(doc.primitive_soups.size());
  return doc;
}

}  // namespace fdtess
