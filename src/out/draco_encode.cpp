#include "out/draco_encode.h"

#include <draco/compression/decode.h>
#include <draco/compression/expert_encode.h>
#include <draco/mesh/mesh.h>

#include <algorithm>
#include <string>

#include "util/error.h"

namespace fdtess {
namespace {

int add_float_attribute(draco::Mesh& mesh, draco::GeometryAttribute::Type type, int components,
                        int expected_id) {
  draco::GeometryAttribute a;
  a.Init(type, nullptr, static_cast<std::int8_t>(components), draco::DT_FLOAT32, false,
         sizeof(float) * components, 0);
  const int id = mesh.AddAttribute(a, true, mesh.num_points());
  if (id != expected_id || mesh.attribute(id)->unique_id() != static_cast<std::uint32_t>(expected_id))
    throw std::logic_error("Draco attribute ids differ from the ones the JSON names");
  return id;
}

// The chunk as a Draco mesh: one attribute value per point (identity mapping), as welded.
void fill_mesh(const ChunkMesh& chunk, draco::Mesh& mesh) {
  mesh.set_num_points(static_cast<std::uint32_t>(chunk.vertices.size()));
  const int position = add_float_attribute(mesh, draco::GeometryAttribute::POSITION, 3, kDracoPositionId);
  const int normal = add_float_attribute(mesh, draco::GeometryAttribute::NORMAL, 3, kDracoNormalId);
  draco::PointAttribute* p = mesh.attribute(position);
  draco::PointAttribute* n = mesh.attribute(normal);
  draco::PointAttribute* uv =
      chunk.uvs ? mesh.attribute(add_float_attribute(mesh, draco::GeometryAttribute::TEX_COORD, 2,
                                                     kDracoTexcoordId))
                : nullptr;
  for (std::size_t k = 0; k < chunk.vertices.size(); ++k) {
    const draco::AttributeValueIndex at(static_cast<std::uint32_t>(k));
    p->SetAttributeValue(at, chunk.vertices[k].position);
    n->SetAttributeValue(at, chunk.vertices[k].normal);
    if (uv) uv->SetAttributeValue(at, chunk.vertices[k].uv);
  }
  const std::size_t faces = chunk.indices.size() / 3;
  mesh.SetNumFaces(faces);
  for (std::size_t t = 0; t < faces; ++t) {
    const std::uint32_t* c = &chunk.indices[3 * t];
    mesh.SetFace(draco::FaceIndex(static_cast<std::uint32_t>(t)),
                 {draco::PointIndex(c[0]), draco::PointIndex(c[1]), draco::PointIndex(c[2])});
  }
}

[[noreturn]] void fail(const std::string& what, const draco::Status& status) {
  throw OutputError("Draco " + what + ": " + status.error_msg_string());
}

// Decodes what was encoded: its counts, and the bounds of the positions a reader gets.
void decode_back(EncodedChunk& out) {
  draco::DecoderBuffer buffer;
  buffer.Init(out.bytes.data(), out.bytes.size());
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  if (!decoded.ok()) fail("decoder, on a chunk just encoded", decoded.status());
  const draco::Mesh& mesh = *decoded.value();
  out.vertices = mesh.num_points();
  out.triangles = mesh.num_faces();
  const draco::PointAttribute* p = mesh.GetAttributeByUniqueId(kDracoPositionId);
  if (!p) throw OutputError("Draco: a chunk decodes without its positions");
  out.bounds = Bounds{};
  for (draco::PointIndex i(0); i < mesh.num_points(); ++i) {
    float v[3];
    p->GetMappedValue(i, v);
    for (int a = 0; a < 3; ++a) {
      out.bounds.min[a] = std::min(out.bounds.min[a], v[a]);
      out.bounds.max[a] = std::max(out.bounds.max[a], v[a]);
    }
  }
}

}  // namespace

DracoGrid draco_grid(const Bounds& surface) {
  DracoGrid g;
  float range = 0;
  for (int a = 0; a < 3; ++a) {
    g.origin[a] = surface.min[a];
    range = std::max(range, surface.max[a] - surface.min[a]);
  }
  g.range = range > 0 ? range : 1;
  float uv_range = 0;
  for (int a = 0; a < 2; ++a) {
    // Without texture coordinates the bounds are empty (min > max): the grid is unused.
    g.uv_origin[a] = surface.uv_min[a] <= surface.uv_max[a] ? surface.uv_min[a] : 0;
    uv_range = std::max(uv_range, surface.uv_max[a] - surface.uv_min[a]);
  }
  g.uv_range = uv_range > 0 ? uv_range : 1;
  return g;
}

void encode_chunk(const ChunkMesh& chunk, const DracoGrid& grid, const DracoOptions& options,
                  EncodedChunk& out) {
  draco::Mesh mesh;
  fill_mesh(chunk, mesh);
  draco::ExpertEncoder encoder(mesh);
  encoder.SetAttributeExplicitQuantization(kDracoPositionId, options.position_bits, 3,
                                           grid.origin.data(), grid.range);
  encoder.SetAttributeQuantization(kDracoNormalId, options.normal_bits);
  if (chunk.uvs)
    encoder.SetAttributeExplicitQuantization(kDracoTexcoordId, options.uv_bits, 2,
                                             grid.uv_origin.data(), grid.uv_range);
  const int speed = kMaxDracoLevel - options.level;
  encoder.SetSpeedOptions(speed, speed);
  encoder.SetEncodingMethod(draco::MESH_EDGEBREAKER_ENCODING);
  draco::EncoderBuffer buffer;
  const draco::Status status = encoder.EncodeToBuffer(&buffer);
  if (!status.ok()) fail("encoder", status);
  out.bytes.assign(buffer.data(), buffer.data() + buffer.size());
  decode_back(out);
  if (out.vertices < chunk.vertices.size() || 3 * out.triangles != chunk.indices.size())
    throw OutputError("Draco: a chunk of " + std::to_string(chunk.vertices.size()) +
                      " vertices decodes to " + std::to_string(out.vertices));
}

}  // namespace fdtess
