#include "asset/asset_plan.h"

#include <algorithm>

namespace fdtess {
namespace {

bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

// Why an attribute keeps its primitive from being tessellated, or "" when it does not.
std::string blocking_attribute(const std::string& name) {
  if (starts_with(name, "JOINTS_") || starts_with(name, "WEIGHTS_")) return "skinned";
  if (starts_with(name, "COLOR_")) return "vertex colours";
  if (starts_with(name, "TEXCOORD_") && name != "TEXCOORD_0") return "a second texture coordinate set";
  if (starts_with(name, "_")) return "an application attribute";
  return "";
}

bool is_triangle_mode(int mode) {
  return mode == TINYGLTF_MODE_TRIANGLES || mode == TINYGLTF_MODE_TRIANGLE_STRIP ||
         mode == TINYGLTF_MODE_TRIANGLE_FAN;
}

std::string where(const std::string& file, std::size_t m, std::size_t p) {
  return (file.empty() ? std::string("<stdin>") : file) + ":mesh " + std::to_string(m) +
         " primitive " + std::to_string(p);
}

// The fate of one primitive, and the warning that goes with it ("" for none).
PrimitiveFate decide(const tinygltf::Primitive& primitive, const std::string& place,
                     std::vector<std::string>& warnings) {
  // Unknown modes are tessellated, so that the reader reports them as the error they are.
  if (!is_triangle_mode(primitive.mode) && primitive.mode >= TINYGLTF_MODE_POINTS &&
      primitive.mode < TINYGLTF_MODE_TRIANGLES) {
    return PrimitiveFate::kCopy;
  }
  std::vector<std::string> blocking;
  for (const auto& [name, accessor] : primitive.attributes) {
    if (!blocking_attribute(name).empty()) blocking.push_back(name + " (" + blocking_attribute(name) + ")");
  }
  if (!primitive.targets.empty()) blocking.push_back("morph targets");
  if (!blocking.empty()) {
    std::string list = blocking[0];
    for (std::size_t k = 1; k < blocking.size(); ++k) list += ", " + blocking[k];
    warnings.push_back(place + ": copied untessellated: " + list + " cannot be subdivided");
    return PrimitiveFate::kCopy;
  }
  if (primitive.attributes.count("TANGENT") != 0) {
    warnings.push_back(place + ": TANGENT dropped: it does not fit the subdivided surface (viewers "
                               "compute tangents for a primitive without them)");
  }
  return PrimitiveFate::kTessellate;
}

// Two primitives read the same data: same mode, attribute accessors and indices (Draco
// primitives, whose data is in the extension, are never taken for the same).
bool same_data(const tinygltf::Primitive& a, const tinygltf::Primitive& b) {
  const auto draco = [](const tinygltf::Primitive& p) { return p.extensions.count("KHR_draco_mesh_compression") != 0; };
  return !draco(a) && !draco(b) && a.mode == b.mode && a.indices == b.indices && a.attributes == b.attributes;
}

// Points each tessellated primitive at the first earlier one with the same data.
void find_shared(const tinygltf::Model& model, std::vector<PrimitivePlan>& plans) {
  const auto primitive = [&model](const PrimitivePlan& p) -> const tinygltf::Primitive& {
    return model.meshes[p.mesh].primitives[p.primitive];
  };
  for (std::size_t k = 0; k < plans.size(); ++k) {
    if (plans[k].fate != PrimitiveFate::kTessellate) continue;
    for (std::size_t e = 0; e < k; ++e)
      if (plans[e].tessellated_here() && same_data(primitive(plans[e]), primitive(plans[k]))) {
        plans[k].same_as = e;
        break;
      }
  }
}

}  // namespace

std::size_t AssetPlan::tessellated() const {
  return static_cast<std::size_t>(std::count_if(primitives.begin(), primitives.end(),
                                                [](const PrimitivePlan& p) { return p.tessellated_here(); }));
}

AssetPlan plan_asset(const tinygltf::Model& model, const std::string& file) {
  AssetPlan plan;
  for (std::size_t m = 0; m < model.meshes.size(); ++m) {
    for (std::size_t p = 0; p < model.meshes[m].primitives.size(); ++p) {
      const PrimitiveFate fate = decide(model.meshes[m].primitives[p], where(file, m, p), plan.warnings);
      plan.primitives.push_back({m, p, fate});
    }
  }
  find_shared(model, plan.primitives);
  return plan;
}

}  // namespace fdtess
