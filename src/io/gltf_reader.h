#pragma once
// glTF 2.0 reader: .gltf (external or data: URI buffers) and .glb, parsed by tinygltf;
// primitives compressed with KHR_draco_mesh_compression are decoded with Draco.
//
// Every TRIANGLES, TRIANGLE_STRIP and TRIANGLE_FAN primitive of every mesh goes into one soup
// as triangles (indexed or not, any index type); POINTS and LINES primitives are skipped with
// a warning. glTF splits vertices at UV and normal seams, so vertices are welded by exact
// position (equal coordinates, -0 equal to +0) to recover the surface's topology, while each
// corner keeps its TEXCOORD_0 in uvs/corner_uv (one uvs entry per distinct value at a vertex,
// so a UV seam is where a vertex's corners use different entries), as 1 - v: the soup has v
// running up the image, as OBJ does, glTF down. Only vertices some
// triangle uses are kept.
// Node transforms are not applied: positions are mesh-local. Images are never decoded.
// face_origin is "mesh M primitive P".
#include <cstdint>
#include <istream>
#include <span>
#include <string>

#include "io/polygon_soup.h"

namespace fdtess {

enum class GltfContainer { kJson, kBinary };  // .gltf text, .glb binary

struct GltfSource {
  std::string name;      // names the input in messages and PolygonSoup::source ("-": stdin)
  std::string base_dir;  // where relative buffer URIs are found; "" is the current directory
  GltfContainer container = GltfContainer::kJson;  // data starting "glTF" is read as GLB anyway
  // Buffer and image URIs may name files outside base_dir (absolute paths, "../"); by default
  // such a file is refused (io/gltf_uri_check.h).
  bool allow_external_paths = false;
};

// Reads a whole glTF or GLB held in memory. Throws InputError naming the file and the place
// ("mesh 0 primitive 1", a GLB chunk, or tinygltf's message on one line) for malformed input,
// missing buffers, out-of-range accessors or indices, non-finite positions, degenerate
// triangles, and when no primitive has triangles ("no faces").
PolygonSoup read_gltf(std::span<const std::uint8_t> bytes, const GltfSource& source);

// Reads `in` to its end into memory (glTF needs random access), then as read_gltf above.
PolygonSoup read_gltf(std::istream& in, const GltfSource& source);

// Reads the file at `path`; its buffers are found relative to its directory.
// Throws InputError("cannot open: ...") if it cannot be read.
PolygonSoup read_gltf_file(const std::string& path, GltfContainer container,
                           bool allow_external_paths = false);

}  // namespace fdtess
