#pragma once
// Converting a glTF asset into the same asset with its surfaces subdivided: same scenes, nodes
// (names, transforms, hierarchy), cameras, materials, textures, samplers, images, skins and
// animations, every triangle primitive tessellated as a control mesh of its own
// (asset_plan.h says which primitives are copied instead, and which attributes go), the output
// a .glb or a .gltf with one .bin beside it.
//
// Streaming: each tessellated primitive is written into the buffer after the other, its sizes
// known from its topology before any evaluation, so memory holds the control meshes (O(input))
// and never the tessellated geometry. The POSITION bounds are patched into fixed-width fields
// at the end of a seekable GLB, found by a first evaluation pass for a pipe, and known before
// the JSON of a .gltf is written. The output appears only when complete (out/output_file.h).
#include <cstdint>
#include <functional>
#include <string>

#include "io/gltf_document.h"
#include "out/mesh_writer.h"
#include "tess/tessellator.h"

namespace fdtess {

struct AssetOptions {
  // For every tessellated primitive (its boundary rule included: glTF has no tag for one).
  TessellationOptions tessellation;
  // path, format (kGlb or kGltf), cancelled, progress, max_output_bytes; draco is not used.
  WriteOptions write;
  bool copy_images = false;  // --copy-images (asset/image_files.h)
  // Receives each warning, one line naming the file and the place, before any tessellation.
  std::function<void(const std::string&)> warn;
};

struct AssetResult {
  WriteResult written;           // vertices and triangles of the tessellated primitives
  std::size_t tessellated = 0;   // primitives tessellated
  std::size_t copied = 0;        // primitives copied unchanged
  std::uint64_t input_faces = 0; // faces of the tessellated primitives' control meshes
  std::size_t irregular = 0, regular = 0;  // their patches
};

// Converts `document`. Throws InputError (naming the file and "mesh M primitive P" or the
// object at fault), UsageError (a depth out of range, an output past max_output_bytes or the
// GLB's 4 GiB, a .gltf to standard output), OutputError, Interrupted; the output is then
// untouched.
AssetResult convert_asset(const GltfDocument& document, const AssetOptions& options);

}  // namespace fdtess
