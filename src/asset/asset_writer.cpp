// convert_asset (asset_conversion.h): plan, build each tessellated primitive's control mesh,
// lay out the output document, then stream the buffer: copied views, then one primitive after
// the other through the same vertex and index passes as the single-mesh writers
// (out/vertex_stream.h).
#include "asset/asset_conversion.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <memory>
#include <vector>

#include "asset/asset_document.h"
#include "asset/asset_plan.h"
#include "asset/image_files.h"
#include "fdtess/version.h"
#include "mesh/control_mesh.h"
#include "out/binary_stream.h"
#include "out/gltf_writer.h"
#include "out/glb_format.h"
#include "out/lattice_numbering.h"
#include "out/output_file.h"
#include "out/vertex_stream.h"
#include "util/error.h"

namespace fdtess {
namespace {

std::uint64_t pad4(std::uint64_t n) { return (n + 3) & ~std::uint64_t{3}; }
std::string message_name(const std::string& name) { return name == "-" ? "" : name; }

struct Primitive {
  std::unique_ptr<Tessellator> tessellator;
  TessellatedPart part;
  std::unique_ptr<LatticeNumbering> numbering() const {
    return std::make_unique<LatticeNumbering>(tessellator->welding_mesh(), tessellator->lattice_size());
  }
};

// Each tessellated primitive as a control mesh of its own; only its quad mesh is kept.
std::vector<Primitive> build_primitives(const GltfDocument& doc, const AssetPlan& plan,
                                        const AssetOptions& options, AssetResult& result) {
  std::vector<Primitive> out;
  for (const PrimitivePlan& pp : plan.primitives) {
    if (!pp.tessellated_here()) continue;
    PolygonSoup soup = doc.primitive_soups.empty() ? read_gltf_primitive(doc, pp.mesh, pp.primitive)
                                                   : doc.primitive_soups.at(pp.primitive);
    if (options.warn)
      for (const std::string& w : soup.warnings) options.warn(w);
    result.input_faces += soup.faces();
    ControlMesh control = build_control_mesh(std::move(soup));
    Primitive p;
    p.tessellator = std::make_unique<Tessellator>(control, options.tessellation, ControlMeshUse::kTake);
    const auto numbering = p.numbering();
    p.part.vertices = numbering->vertex_count();
    p.part.indices = 3 * numbering->triangle_count();
    p.part.uvs = p.tessellator->has_uvs();
    if (p.part.vertices > glb::kMaxUint32Vertices)
      throw UsageError(message_name(doc.name) + ":mesh " + std::to_string(pp.mesh) + " primitive " +
                       std::to_string(pp.primitive) + ": " + std::to_string(p.part.vertices) +
                       " vertices are more than glTF's 32-bit indices can name: use a lower depth");
    p.part.index_bytes = p.part.vertices <= glb::kMaxUint16Vertices ? 2 : 4;
    const Tessellator::PatchCounts patches = p.tessellator->patch_counts();
    result.regular += patches.regular;
    result.irregular += patches.irregular;
    result.written.vertices += p.part.vertices;
    result.written.triangles += numbering->triangle_count();
    out.push_back(std::move(p));
  }
  return out;
}

void pad_to(OutputFile& out, std::uint64_t at) {
  static const char kZeros[4] = {};
  if (out.size() > at || at - out.size() > 3) throw std::logic_error("asset buffer layout broken");
  out.write(kZeros, at - out.size());
}

// The bytes of an input buffer view, checked against its buffer.
std::span<const std::uint8_t> view_bytes(const GltfDocument& doc, std::size_t v) {
  const tinygltf::BufferView& view = doc.model.bufferViews[v];
  const std::string place = "bufferView " + std::to_string(v);
  if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= doc.model.buffers.size())
    throw InputError(message_name(doc.name), place, "buffer " + std::to_string(view.buffer) + " does not exist");
  const std::vector<unsigned char>& data = doc.model.buffers[static_cast<std::size_t>(view.buffer)].data;
  if (view.byteOffset > data.size() || view.byteLength > data.size() - view.byteOffset)
    throw InputError(message_name(doc.name), place, "runs past the end of buffer " + std::to_string(view.buffer));
  return {data.data() + view.byteOffset, view.byteLength};
}

// Skin weights summing to within this of one are left as they are (float rounding of weights
// that are normalised); the glTF-Validator's own tolerance is wider.
constexpr double kWeightSumTolerance = 1e-6;

// The float WEIGHTS_n accessors of each skinned primitive, grouped by primitive: the sets whose
// sum over a vertex glTF requires to be one (3.7.3.3).
std::vector<std::vector<int>> float_weight_sets(const tinygltf::Model& model) {
  std::vector<std::vector<int>> sets;
  for (const tinygltf::Mesh& mesh : model.meshes)
    for (const tinygltf::Primitive& p : mesh.primitives) {
      std::vector<int> set;
      for (const auto& [name, accessor] : p.attributes) {
        if (name.rfind("WEIGHTS_", 0) != 0 || accessor < 0 || static_cast<std::size_t>(accessor) >= model.accessors.size()) continue;
        const tinygltf::Accessor& a = model.accessors[static_cast<std::size_t>(accessor)];
        if (a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT && a.type == TINYGLTF_TYPE_VEC4 && a.bufferView >= 0 && !a.sparse.isSparse)
          set.push_back(accessor);
      }
      if (!set.empty()) sets.push_back(set);
    }
  return sets;
}

// A copied view's bytes, with the float skin weights it holds normalised: a skinned primitive
// is copied untessellated, but weights that do not sum to one (an exporter's rounding, or
// worse) are invalid glTF, and viewers normalise them anyway. Weights summing to zero stay.
std::vector<std::uint8_t> with_normalised_weights(const tinygltf::Model& model, std::size_t view,
                                                  std::span<const std::uint8_t> bytes,
                                                  const std::vector<std::vector<int>>& sets) {
  std::vector<std::uint8_t> out(bytes.begin(), bytes.end());
  if constexpr (std::endian::native != std::endian::little) return out;  // floats read in place
  const std::size_t stride = model.bufferViews[view].byteStride ? model.bufferViews[view].byteStride : 16;
  for (const std::vector<int>& set : sets) {
    const tinygltf::Accessor& first = model.accessors[static_cast<std::size_t>(set[0])];
    bool here = true;
    for (int a : set) {
      const tinygltf::Accessor& acc = model.accessors[static_cast<std::size_t>(a)];
      here = here && static_cast<std::size_t>(acc.bufferView) == view && acc.count == first.count &&
             acc.byteOffset + (acc.count ? (acc.count - 1) * stride + 16 : 0) <= out.size();
    }
    if (!here) continue;  // sets spread over several views are left as they are
    for (std::size_t k = 0; k < first.count; ++k) {
      double sum = 0;
      float w[4];
      for (int a : set) {
        std::memcpy(w, out.data() + model.accessors[static_cast<std::size_t>(a)].byteOffset + k * stride, 16);
        for (float x : w) sum += x;
      }
      // Sums within float rounding of one are left alone, so well-formed data keeps its bytes.
      if (!(sum > 0) || std::abs(sum - 1.0) <= kWeightSumTolerance) continue;
      for (int a : set) {
        std::uint8_t* at = out.data() + model.accessors[static_cast<std::size_t>(a)].byteOffset + k * stride;
        std::memcpy(w, at, 16);
        for (float& x : w) x = static_cast<float>(x / sum);
        std::memcpy(at, w, 16);
      }
    }
  }
  return out;
}

// The copied float skin weights are normalised as they are written (with_normalised_weights),
// so the min and max their accessors declare (optional for them) may no longer hold: dropped.
void drop_weight_bounds(Json& document) {
  if (!document.contains("meshes") || !document.contains("accessors")) return;
  Json& accessors = document["accessors"];
  for (const Json& mesh : document["meshes"]) {
    if (!mesh.contains("primitives")) continue;
    for (const Json& p : mesh["primitives"]) {
      if (!p.contains("attributes")) continue;
      for (const auto& [name, index] : p["attributes"].items()) {
        if (name.rfind("WEIGHTS_", 0) != 0 || !index.is_number_integer()) continue;
        const long long i = index.get<long long>();
        if (i < 0 || static_cast<std::size_t>(i) >= accessors.size()) continue;
        Json& a = accessors[static_cast<std::size_t>(i)];
        if (a.value("componentType", 0) != TINYGLTF_COMPONENT_TYPE_FLOAT) continue;
        a.erase("min");
        a.erase("max");
      }
    }
  }
}

// The whole output buffer, starting at the current end of `out`. Returns the bounds of each part.
std::vector<Bounds> write_buffer(OutputFile& out, const GltfDocument& doc, const AssetDocument& d,
                                 const std::vector<Primitive>& primitives,
                                 const std::function<bool()>& cancelled) {
  const std::uint64_t start = out.size();
  const std::vector<std::vector<int>> weight_sets = float_weight_sets(doc.model);
  for (const CopiedView& c : d.copied) {
    pad_to(out, start + c.offset);
    const std::span<const std::uint8_t> bytes = view_bytes(doc, c.input_view);
    const bool weights = std::any_of(weight_sets.begin(), weight_sets.end(), [&](const std::vector<int>& set) {
      return static_cast<std::size_t>(doc.model.accessors[static_cast<std::size_t>(set[0])].bufferView) == c.input_view;
    });
    if (!weights) {
      out.write(bytes.data(), bytes.size());
      continue;
    }
    const std::vector<std::uint8_t> normalised = with_normalised_weights(doc.model, c.input_view, bytes, weight_sets);
    out.write(normalised.data(), normalised.size());
  }
  std::vector<Bounds> bounds;
  for (std::size_t k = 0; k < primitives.size(); ++k) {
    pad_to(out, start + d.part_offsets[k]);
    const auto numbering = primitives[k].numbering();
    FileStream stream(out);
    BinaryVertexWriter vertices(&stream, primitives[k].part.uvs);
    run_vertex_pass(*primitives[k].tessellator, *numbering, vertices, cancelled);
    write_triangle_indices(*numbering, primitives[k].part.index_bytes, stream, cancelled,
                           primitives[k].tessellator->threads());
    bounds.push_back(vertices.bounds);
  }
  pad_to(out, start + d.buffer_bytes);
  return bounds;
}

std::vector<Bounds> bounds_pass(const std::vector<Primitive>& primitives,
                                const std::function<bool()>& cancelled) {
  std::vector<Bounds> bounds;
  for (const Primitive& p : primitives) {
    BinaryVertexWriter only_bounds(nullptr, p.part.uvs);
    run_vertex_pass(*p.tessellator, *p.numbering(), only_bounds, cancelled);
    bounds.push_back(only_bounds.bounds);
  }
  return bounds;
}

// Faces the vertex passes visit, and those the index passes visit.
std::pair<std::uint64_t, std::uint64_t> pass_faces(const std::vector<Primitive>& primitives) {
  std::uint64_t vertex = 0, index = 0;
  for (const Primitive& p : primitives) {
    const auto numbering = p.numbering();
    vertex += vertex_pass_faces(*numbering);
    index += numbering->range().size();
  }
  return {vertex, index};
}

void write_words(OutputFile& out, std::initializer_list<std::uint32_t> words) {
  for (std::uint32_t w : words) {
    unsigned char b[4];
    store_le32(b, w);
    out.write(b, 4);
  }
}

void check_size(std::uint64_t predicted, const AssetOptions& options) {
  const std::string name = OutputFile::name_of(options.write.path);
  if (predicted > options.write.max_output_bytes)
    throw UsageError(name + ": the output would be " + std::to_string(predicted) +
                     " bytes (predicted from the topology), over the limit of " +
                     std::to_string(options.write.max_output_bytes) +
                     " bytes: use a lower depth, or raise --max-output-bytes");
  if (options.write.format == OutputFormat::kGlb && predicted > kMaxGlbBytes)
    throw UsageError(name + ": the GLB would be " + std::to_string(predicted) +
                     " bytes, past the format's 4 GiB limit: write .gltf (any size) or use a "
                     "lower depth");
}

void patch_bounds(OutputFile& out, std::uint64_t json_at, const std::vector<std::size_t>& bounds_at,
                  const std::vector<Bounds>& bounds) {
  for (std::size_t k = 0; k < bounds.size(); ++k) {
    const std::string max = bounds_array_text(bounds[k].max), min = bounds_array_text(bounds[k].min);
    out.patch(json_at + bounds_at[2 * k], max.data(), max.size());
    out.patch(json_at + bounds_at[2 * k + 1], min.data(), min.size());
  }
}

bool same_bounds(const std::vector<Bounds>& a, const std::vector<Bounds>& b) {
  for (std::size_t k = 0; k < a.size(); ++k)
    if (a[k].min != b[k].min || a[k].max != b[k].max) return false;
  return a.size() == b.size();
}

struct Job {
  const GltfDocument& doc;
  AssetDocument& document;
  const std::vector<Primitive>& primitives;
  const AssetOptions& options;
  const ImagePlan& images;
};

WriteResult write_glb(const Job& job) {
  std::vector<std::size_t> bounds_at;
  std::string json = document_text(job.document, nullptr, bounds_at);
  const std::uint64_t json_chunk = pad4(json.size()), bin = job.document.buffer_bytes;
  const std::uint64_t total =
      glb::kHeaderBytes + glb::kChunkHeaderBytes + json_chunk + (bin ? glb::kChunkHeaderBytes + bin : 0);
  check_size(total, job.options);
  OutputFile out(job.options.write.path);
  WriteResult result;
  result.bounds_pass = !out.seekable();
  const auto [vertex_faces, index_faces] = pass_faces(job.primitives);
  WorkMeter meter(job.options.write, (result.bounds_pass ? 2 : 1) * vertex_faces + index_faces);
  const std::function<bool()>& cancelled = meter.options().cancelled;
  std::vector<Bounds> first;
  if (result.bounds_pass) {
    first = bounds_pass(job.primitives, cancelled);
    json = document_text(job.document, &first, bounds_at);
  }
  json.resize(json_chunk, ' ');
  write_words(out, {glb::kMagic, glb::kVersion, static_cast<std::uint32_t>(total),
                    static_cast<std::uint32_t>(json_chunk), glb::kChunkJson});
  out.write(json);
  if (bin) write_words(out, {static_cast<std::uint32_t>(bin), glb::kChunkBin});
  const std::vector<Bounds> bounds = write_buffer(out, job.doc, job.document, job.primitives, cancelled);
  meter.finish();
  if (out.size() != total) throw std::logic_error("GLB size differs from its layout");
  if (!result.bounds_pass)
    patch_bounds(out, glb::kHeaderBytes + glb::kChunkHeaderBytes, bounds_at, bounds);
  else if (!same_bounds(bounds, first))
    throw std::logic_error("the two evaluation passes disagree on the bounds");
  copy_images(job.images, message_name(job.doc.name));
  out.commit();
  result.bytes = total;
  result.buffers = bin ? 1 : 0;
  return result;
}

// The JSON, and the buffer in NAME.bin beside it, written first so that the bounds are known.
WriteResult write_gltf(const Job& job) {
  const std::string& path = job.options.write.path;
  const std::uint64_t bin = job.document.buffer_bytes;
  const GltfBinName name = gltf_bin_name(path, 0);
  if (bin) job.document.json["buffers"][0]["uri"] = name.uri;
  std::vector<std::size_t> bounds_at;
  check_size(document_text(job.document, nullptr, bounds_at).size() + 1 + bin, job.options);
  OutputFile out(path);
  if (!out.seekable())
    throw UsageError(out.name() + ": a .gltf asset needs its .bin beside it: write a file, or .glb");
  const auto [vertex_faces, index_faces] = pass_faces(job.primitives);
  WorkMeter meter(job.options.write, vertex_faces + index_faces);
  std::unique_ptr<OutputFile> bin_out;
  std::vector<Bounds> bounds;
  if (bin) {
    bin_out = std::make_unique<OutputFile>(name.path);
    bounds = write_buffer(*bin_out, job.doc, job.document, job.primitives, meter.options().cancelled);
  }
  meter.finish();
  out.write(document_text(job.document, &bounds, bounds_at) + "\n");
  WriteResult result;
  result.bytes = out.size() + (bin_out ? bin_out->size() : 0);
  result.buffers = bin ? 1 : 0;
  copy_images(job.images, message_name(job.doc.name));
  if (bin_out) bin_out->commit();
  out.commit();
  return result;
}

}  // namespace

AssetResult convert_asset(const GltfDocument& doc, const AssetOptions& options) {
  const std::string file = message_name(doc.name);
  const AssetPlan plan = plan_asset(doc.model, file);
  if (options.warn) {
    for (const std::string& w : doc.warnings) options.warn(w);
    for (const std::string& w : plan.warnings) options.warn(w);
  }
  AssetResult result;
  const std::vector<Primitive> primitives = build_primitives(doc, plan, options, result);
  result.tessellated = primitives.size();
  for (const PrimitivePlan& pp : plan.primitives) result.copied += pp.fate == PrimitiveFate::kCopy;

  const Json input = Json::parse(doc.json, nullptr, false);
  if (input.is_discarded() || !input.is_object()) throw InputError(file, "", "the glTF JSON does not parse");
  const ImagePlan images =
      plan_images(input, ImageOptions{doc.base_dir, options.write.path, options.copy_images, file});
  std::vector<TessellatedPart> parts;
  for (const Primitive& p : primitives) parts.push_back(p.part);
  AssetDocument document = build_asset_document(
      DocumentInput{input, doc.model, plan, parts, images.uris, file, std::string("fdtess ") + kVersion});

  drop_weight_bounds(document.json);
  const Job job{doc, document, primitives, options, images};
  WriteResult written;
  if (options.write.format == OutputFormat::kGlb)
    written = write_glb(job);
  else if (options.write.format == OutputFormat::kGltf)
    written = write_gltf(job);
  else
    throw UsageError("an asset is converted to glb or gltf");
  written.vertices = result.written.vertices;
  written.triangles = result.written.triangles;
  result.written = written;
  return result;
}

}  // namespace fdtess
