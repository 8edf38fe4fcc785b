#pragma once
// A glTF document kept whole, for conversions that keep the asset (src/asset/): the parsed
// model with its buffers loaded (images never decoded), the JSON text as the file holds it
// (so that objects fdtess does not model, extensions and extras among them, are copied exactly),
// and one primitive at a time as its own polygon soup.
#include <cstddef>
#include <string>
#include <vector>

#include "io/gltf_reader.h"
#include "io/polygon_soup.h"
#include "io/tinygltf_config.h"

namespace fdtess {

struct GltfDocument {
  std::string name;      // the input as the user named it ("-": standard input)
  std::string base_dir;  // where its relative URIs are found; "" is the current directory
  tinygltf::Model model;
  // The JSON chunk of a GLB, or the whole .gltf, unedited. Its arrays index as the model's do.
  std::string json;
  GltfContainer container = GltfContainer::kJson;
  std::vector<std::string> warnings;  // tinygltf's remarks, one line each
  // A document made from another format (an OBJ with materials, asset/obj_asset.h) has no
  // accessor data: mesh 0's primitive k is primitive_soups[k], used instead of
  // read_gltf_primitive. Empty for a document read from glTF.
  std::vector<PolygonSoup> primitive_soups;
};

// Loads `path` ("-": standard input, then relative URIs are found in the current directory).
// Throws InputError as read_gltf does for a malformed file; checks URIs and extensions as it
// does, but reads no primitive.
GltfDocument load_gltf_document(const std::string& path, GltfContainer container,
                                bool allow_external_paths = false);

// Primitive `primitive` of mesh `mesh` (both in range) as a soup of its own, exactly as read_gltf
// reads a primitive: triangulated, welded by exact position within the primitive, TEXCOORD_0
// per corner, Draco decoded. Throws InputError naming "mesh M primitive P" for a primitive
// without triangles or with bad data.
PolygonSoup read_gltf_primitive(const GltfDocument& document, std::size_t mesh,
                                std::size_t primitive);

}  // namespace fdtess
