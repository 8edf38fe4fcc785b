#pragma once
// The readers' common output: a polygon soup, plain data, with where each item came from so
// that later stages can name the place of a problem. See DESIGN.md's data flow.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "io/face_origins.h"

namespace fdtess {

using Vec3d = std::array<double, 3>;
using Vec2d = std::array<double, 2>;

// OpenSubdiv's shape-format tags (`t name nint/nfloat/nstring ints floats strings`).
struct CreaseTag {  // `t crease`: an edge between two vertices, with sharpness
  std::uint32_t v0 = 0, v1 = 0;
  float sharpness = 0;
};
struct CornerTag {  // `t corner`: a vertex with sharpness
  std::uint32_t vertex = 0;
  float sharpness = 0;
};

// Boundary interpolation as OpenSubdiv names it (Sdc::Options::VtxBoundaryInterpolation).
enum class BoundaryMode { kEdgeOnly, kEdgeAndCorner };

// A material of an OBJ's `mtllib` files: only what a glTF metallic-roughness material can carry
// without guessing. Each field is empty when the .mtl file does not give it.
struct SoupMaterial {
  std::string name;                               // as `newmtl` names it
  std::optional<std::array<double, 3>> diffuse;   // Kd
  std::optional<double> dissolve;                 // d (or 1 - Tr)
  std::optional<std::string> diffuse_map;  // map_Kd's file name, resolved relative to the .mtl's
                                           // folder (options like -s/-o skipped)
};

// face_material's entry for a face that has no material.
inline constexpr std::uint32_t kNoMaterial = 0xFFFFFFFF;

struct PolygonSoup {
  std::string source;  // the file name as the user gave it ("-" for standard input)

  std::vector<Vec3d> positions;
  // Faces as vertex-index lists into `positions`, stored flat: face f has the corners
  // face_vertices[face_offsets[f] .. face_offsets[f+1]). face_offsets has faces()+1 entries.
  std::vector<std::uint32_t> face_vertices;
  std::vector<std::uint32_t> face_offsets{0};

  // Optional texture coordinates, per face corner: corner c uses uvs[corner_uv[c]].
  // Empty when the input has none. OBJ's convention: v runs up the image (the glTF reader
  // stores 1 - v, and the glTF writer flips it back). Corners of one vertex that use the same
  // entry are joined in UV space; different entries make a seam.
  std::vector<Vec2d> uvs;
  std::vector<std::uint32_t> corner_uv;

  std::vector<CreaseTag> creases;
  std::vector<CornerTag> corners;
  std::vector<std::uint32_t> holes;  // `t hole`: face indices
  std::optional<BoundaryMode> boundary_tag;  // `t interpolateboundary`, if the file says
  std::optional<std::string> crease_method;  // `t creasemethod`, if the file says

  // Materials from the OBJ's mtllib files, in order of first `newmtl` (a name defined again
  // keeps its first definition).
  std::vector<SoupMaterial> materials;
  // Empty when the OBJ has no usemtl; else one per face: an index into `materials`, or
  // kNoMaterial (faces before any usemtl, or after a usemtl naming a material no mtl file
  // defines, which is also a warning).
  std::vector<std::uint32_t> face_material;

  // Where each face came from, for messages: "line N" for OBJ, or "mesh M primitive P" for
  // glTF. One entry per face.
  FaceOrigins face_origin;
  // Things the reader accepted but did not use, one line each, for the CLI to print as
  // warnings (e.g. glTF POINTS primitives skipped, an OBJ tag fdtess does not implement).
  std::vector<std::string> warnings;
  // The glTF node transforms are kept for a later stage, never applied silently here.
  std::size_t faces() const { return face_offsets.size() - 1; }
  std::size_t face_size(std::size_t f) const { return face_offsets[f + 1] - face_offsets[f]; }
};

}  // namespace fdtess
