#pragma once
// The output document of an asset conversion: the input's JSON with everything that is not
// geometry copied as it is (scenes, nodes and their transforms, cameras, materials, textures,
// samplers, images, skins, animations, extensions and extras), and its buffers, buffer views and
// accessors rebuilt for one output buffer:
//
//   [buffer views the copied objects use, byte for byte, each at a 4-byte boundary]
//   [tessellated primitive 0: vertices (POSITION, NORMAL[, TEXCOORD_0] interleaved), indices]
//   [tessellated primitive 1: ...] ...
//
// Copied: the accessors of copied primitives (asset_plan.h), of skins (inverseBindMatrices), of
// animation samplers and of EXT_mesh_gpu_instancing nodes, with the buffer views they and their
// sparse storage use, and the buffer views of images and of copied Draco primitives. Accessors
// and views used only by tessellated primitives are left out. Every index into accessors and
// bufferViews is renumbered; an index out of range is an InputError.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "asset/asset_plan.h"
#include "out/vertex_stream.h"

namespace fdtess {

using Json = nlohmann::ordered_json;

// One tessellated primitive's data, its size known from the topology alone.
struct TessellatedPart {
  std::uint64_t vertices = 0, indices = 0;
  int index_bytes = 2;  // uint16 while every index is below 65535, else uint32
  bool uvs = false;
  std::uint64_t vertex_view_bytes() const { return vertex_bytes(uvs) * vertices; }
  std::uint64_t index_view_bytes() const { return indices * static_cast<std::uint64_t>(index_bytes); }
};

// An input buffer view whose bytes are copied to `offset` of the output buffer.
struct CopiedView {
  std::size_t input_view = 0;
  std::uint64_t offset = 0, bytes = 0;
};

struct AssetDocument {
  Json json;                         // with placeholders for the POSITION bounds of each part
  std::vector<CopiedView> copied;    // in buffer order
  std::vector<std::uint64_t> part_offsets;  // where each part's vertices start; its indices follow
  std::uint64_t buffer_bytes = 0;           // the output buffer, padded to 4 bytes
};

struct DocumentInput {
  const Json& json;                // the input document
  const tinygltf::Model& model;    // the same document as parsed (buffer view sizes)
  const AssetPlan& plan;
  const std::vector<TessellatedPart>& parts;  // one per tessellated primitive, in plan order
  // Per image: its new URI, or nothing to keep the one it has (asset/image_files.h).
  const std::vector<std::optional<std::string>>& image_uris;
  std::string file;  // names the input in messages
  std::string generator;  // asset.generator of the output
};

AssetDocument build_asset_document(const DocumentInput& input);

// The document as JSON text. The POSITION min and max of part k are fixed-width arrays at
// bounds_at[2k] and bounds_at[2k+1]: `bounds[k]` when given, else zeros to patch later.
std::string document_text(const AssetDocument& document, const std::vector<Bounds>* bounds,
                          std::vector<std::size_t>& bounds_at);

// The fixed-width text of a bounds array, as document_text writes it.
std::string bounds_array_text(const std::array<float, 3>& v);

}  // namespace fdtess
