#pragma once
// Which primitives of a glTF asset are tessellated and which are copied unchanged, and why.
//
// A triangle primitive (TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN) is tessellated: it is a control
// mesh of its own, and gets new POSITION, NORMAL (the exact limit normals), TEXCOORD_0 (subdivided
// as face-varying data, when it has one) and indices. Per attribute:
// - NORMAL is replaced by the limit normals; TANGENT is dropped with a warning (it belonged to the
//   old surface, and glTF viewers compute MikkTSpace tangents when a primitive has none).
// - JOINTS_n/WEIGHTS_n (skinning), morph targets, COLOR_n, TEXCOORD_1 and up, and attributes of
//   an application ("_NAME") have no subdivision here: the primitive is copied untessellated,
//   with a warning naming the attribute. A skin moves every vertex by its own joints, and
//   subdividing the weights as if they were positions would give weights that no longer sum to
//   one and joints that do not exist.
// - POINTS and LINES primitives have no surface: copied unchanged, without a warning.
// Meshes keep their index, so a mesh that several nodes instance is tessellated once; and a
// primitive with the very accessors (attributes, indices) and mode of an earlier one, in the
// same mesh or another, shares that one's output instead of being tessellated again.
#include <cstddef>
#include <string>
#include <vector>

#include "io/tinygltf_config.h"

namespace fdtess {

enum class PrimitiveFate { kTessellate, kCopy };

struct PrimitivePlan {
  std::size_t mesh = 0, primitive = 0;
  PrimitiveFate fate = PrimitiveFate::kTessellate;
  // For a tessellated primitive: the index in AssetPlan::primitives of the earlier primitive
  // whose output it shares, or kNone when it is tessellated itself.
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  std::size_t same_as = kNone;
  bool tessellated_here() const { return fate == PrimitiveFate::kTessellate && same_as == kNone; }
};

struct AssetPlan {
  std::vector<PrimitivePlan> primitives;  // every primitive of every mesh, in mesh order
  std::vector<std::string> warnings;      // one line each, naming the file and the primitive
  std::size_t tessellated() const;  // primitives tessellated themselves (tessellated_here)
};

// The plan for `model`; `file` names the input in warnings ("" for standard input).
AssetPlan plan_asset(const tinygltf::Model& model, const std::string& file);

}  // namespace fdtess
