// glTF 2.0 reader. The format is the Khronos glTF 2.0 specification: 3.6.2 accessors (strides,
// normalized integers, sparse storage), 3.7.2.1 primitive topologies (the triangle order of
// strips and fans), 4.4 the GLB container; and the KHR_draco_mesh_compression extension.
//
// Invariants of the result: positions are finite and pairwise distinct (welded by value),
// every triangle has three distinct vertices, and corner_uv is empty or has one entry per
// corner. tinygltf parses JSON and loads buffers; every index and range it leaves unchecked is
// checked here before use.
#include "io/gltf_reader.h"
#include "io/gltf_document.h"

#include "io/tinygltf_config.h"

#include <draco/compression/decode.h>
#include <draco/mesh/mesh.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <numeric>
#include <optional>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "io/gltf_file_access.h"
#include "io/gltf_uri_check.h"
#include "util/error.h"

namespace fdtess {
namespace {

static_assert(std::endian::native == std::endian::little,
              "glTF buffers are little-endian and are read in place");

// tinygltf takes sizes as unsigned int, and a GLB cannot exceed 4 GiB anyway.
constexpr std::size_t kMaxInputBytes = std::numeric_limits<unsigned int>::max();
// Indices and counts are stored as uint32.
constexpr std::size_t kMaxElements = std::numeric_limits<std::uint32_t>::max();
// An accessor without a bufferView is all zeros, so its count is not bounded by any data; a
// larger one is taken for a malformed file rather than allocated.
constexpr std::size_t kMaxZeroFilledElements = std::size_t{1} << 24;
// Required extensions that store vertex data in a way this reader does not decode.
constexpr std::string_view kUndecodableExtensions[] = {"EXT_meshopt_compression",
                                                       "KHR_meshopt_compression"};
constexpr std::uint32_t kGlbMagic = 0x46546C67;      // "glTF"
constexpr std::uint32_t kGlbJsonChunk = 0x4E4F534A;  // "JSON"
constexpr std::uint32_t kUnset = std::numeric_limits<std::uint32_t>::max();

// The name used for the input in messages: InputError prints "<stdin>" for an empty name.
std::string message_name(const std::string& source) { return source == "-" ? "" : source; }

// tinygltf's messages span lines; an InputError is one line.
std::string one_line(const std::string& text) {
  std::string out;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = std::min(text.find('\n', start), text.size());
    std::string_view part(text.data() + start, end - start);
    while (!part.empty() && std::isspace(static_cast<unsigned char>(part.back()))) part.remove_suffix(1);
    while (!part.empty() && std::isspace(static_cast<unsigned char>(part.front()))) part.remove_prefix(1);
    if (!part.empty()) out += (out.empty() ? "" : "; ") + std::string(part);
    start = end + 1;
  }
  return out;
}

template <class T>
T load(const std::uint8_t* p) {
  T value;
  std::memcpy(&value, p, sizeof value);
  return value;
}

// Checks the GLB header and chunk table, which tinygltf reports only as "Invalid glTF binary".
void check_glb(std::span<const std::uint8_t> b, const std::string& file) {
  if (b.size() < 12 || load<std::uint32_t>(b.data()) != kGlbMagic) {
    throw InputError(file, "", b.size() < 12 ? "not a GLB file: shorter than a GLB header"
                                             : "not a GLB file: it does not start with 'glTF'");
  }
  const auto version = load<std::uint32_t>(b.data() + 4);
  const std::size_t length = load<std::uint32_t>(b.data() + 8);
  if (version != 2) {
    throw InputError(file, "", "GLB version " + std::to_string(version) + " is not supported");
  }
  if (length > b.size()) {
    throw InputError(file, "", "truncated: the GLB header says " + std::to_string(length) +
                                   " bytes, the file has " + std::to_string(b.size()));
  }
  std::size_t at = 12, chunk = 0;
  for (; at < length; ++chunk) {
    const std::string place = "GLB chunk " + std::to_string(chunk) + " at byte " + std::to_string(at);
    if (length - at < 8) throw InputError(file, place, "truncated chunk header");
    const std::size_t chunk_length = load<std::uint32_t>(b.data() + at);
    if (chunk_length > length - at - 8) {
      throw InputError(file, place, "chunk length " + std::to_string(chunk_length) +
                                        " runs past the end of the GLB (" +
                                        std::to_string(length - at - 8) + " bytes left)");
    }
    if (chunk == 0 && load<std::uint32_t>(b.data() + at + 4) != kGlbJsonChunk) {
      throw InputError(file, place, "the first chunk is not JSON");
    }
    at += 8 + chunk_length;
  }
  if (chunk == 0) throw InputError(file, "", "the GLB has no JSON chunk");
}

// tinygltf 2.7 rejects a primitive whose indices accessor has no bufferView, which is how
// KHR_draco_mesh_compression primitives are written, unless tinygltf decodes Draco itself; and
// its decoder trusts the extension's indices. So "indices" is removed from Draco primitives
// before tinygltf parses the JSON (the triangles come from the Draco data). Returns the edited
// JSON, or nothing when there is nothing to edit (or the JSON is for tinygltf to reject).
std::optional<std::string> without_draco_indices(std::string_view text) {
  if (text.find("KHR_draco_mesh_compression") == text.npos) return std::nullopt;
  nlohmann::json doc = nlohmann::json::parse(text, nullptr, false);
  if (doc.is_discarded() || !doc.is_object() || !doc.contains("meshes") ||
      !doc["meshes"].is_array()) {
    return std::nullopt;
  }
  bool edited = false;
  for (nlohmann::json& mesh : doc["meshes"]) {
    if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
    for (nlohmann::json& p : mesh["primitives"]) {
      if (p.is_object() && p.contains("indices") && p.contains("extensions") &&
          p["extensions"].is_object() && p["extensions"].contains("KHR_draco_mesh_compression")) {
        p.erase("indices");
        edited = true;
      }
    }
  }
  if (!edited) return std::nullopt;
  return doc.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

// The GLB `b` (checked by check_glb) with its JSON chunk replaced by `json`.
std::vector<std::uint8_t> replace_glb_json(std::span<const std::uint8_t> b, std::string json) {
  json.resize((json.size() + 3) / 4 * 4, ' ');  // chunks are 4-byte aligned, JSON padded with spaces
  const std::size_t old_end = 20 + std::size_t{load<std::uint32_t>(b.data() + 12)};
  const std::size_t rest = load<std::uint32_t>(b.data() + 8) - old_end;
  std::vector<std::uint8_t> out(20 + json.size() + rest);
  const std::uint32_t header[5] = {kGlbMagic, 2, static_cast<std::uint32_t>(out.size()),
                                   static_cast<std::uint32_t>(json.size()), kGlbJsonChunk};
  std::memcpy(out.data(), header, sizeof header);
  std::memcpy(out.data() + 20, json.data(), json.size());
  std::memcpy(out.data() + 20 + json.size(), b.data() + old_end, rest);
  return out;
}

bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                const unsigned char*, int, void*) {
  return true;  // the tessellator never needs pixels
}

// Runs tinygltf on a GLB (binary) or JSON text; throws its error as one line.
tinygltf::Model run_tinygltf(std::span<const std::uint8_t> bytes, bool binary,
                             const GltfSource& source, std::vector<std::string>& warnings) {
  const std::string file = message_name(source.name);
  if (bytes.size() > kMaxInputBytes) throw InputError(file, "", "larger than 4 GiB");
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&skip_image, nullptr);
  GltfFileAccess access{source.base_dir, kMaxInputBytes};
  loader.SetFsCallbacks(confined_file_callbacks(access));
  tinygltf::Model model;
  std::string err, warn;
  bool ok = false;
  const auto size = static_cast<unsigned int>(bytes.size());
  try {
    ok = binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), size,
                                              source.base_dir)
                : loader.LoadASCIIFromString(&model, &err, &warn,
                                             reinterpret_cast<const char*>(bytes.data()), size,
                                             source.base_dir);
  } catch (const std::exception& e) {  // tinygltf throws on some malformed input
    ok = false;
    err = e.what();
  }
  if (!ok) {
    throw InputError(file, "", "cannot read glTF: " + (err.empty() ? "unknown error" : one_line(err)));
  }
  const std::string notes = one_line(err + "\n" + warn);
  if (!notes.empty()) warnings.push_back((file.empty() ? "<stdin>" : file) + ": " + notes);
  return model;
}

// The JSON as tinygltf must see it: URIs checked (or, where allowed, absolute paths made
// relative to the base folder, which tinygltf always prepends) and Draco indices removed.
// Nothing when it needs no edit.
std::optional<std::string> prepared_json(std::string_view json, const GltfSource& source) {
  std::optional<std::string> edited;
  if (!source.allow_external_paths)
    check_gltf_uris(json, source.base_dir, message_name(source.name));
  else
    edited = with_absolute_paths_relative(json, source.base_dir);
  if (auto without = without_draco_indices(edited ? std::string_view(*edited) : json))
    edited = std::move(without);
  return edited;
}

tinygltf::Model load_model(std::span<const std::uint8_t> bytes, const GltfSource& source,
                           std::vector<std::string>& warnings) {
  const bool binary = source.container == GltfContainer::kBinary ||
                      (bytes.size() >= 4 && load<std::uint32_t>(bytes.data()) == kGlbMagic);
  if (!binary) {
    const std::string_view json(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    const std::optional<std::string> edited = prepared_json(json, source);
    if (!edited) return run_tinygltf(bytes, false, source, warnings);
    return run_tinygltf(std::span(reinterpret_cast<const std::uint8_t*>(edited->data()), edited->size()),
                        false, source, warnings);
  }
  check_glb(bytes, message_name(source.name));
  const std::string_view json(reinterpret_cast<const char*>(bytes.data()) + 20,
                              load<std::uint32_t>(bytes.data() + 12));
  const std::optional<std::string> edited = prepared_json(json, source);
  if (!edited) return run_tinygltf(bytes, true, source, warnings);
  return run_tinygltf(replace_glb_json(bytes, *edited), true, source, warnings);
}

void check_extensions(const tinygltf::Model& model, const std::string& file) {
  for (const std::string& name : model.extensionsRequired) {
    if (std::find(std::begin(kUndecodableExtensions), std::end(kUndecodableExtensions), name) !=
        std::end(kUndecodableExtensions)) {
      throw InputError(file, "", "requires extension " + name + ", which is not supported");
    }
  }
}

// A component as a number: normalized integers map to [0, 1] or [-1, 1] (spec 3.11).
double component(const std::uint8_t* p, int type, bool normalized) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return load<float>(p);
    case TINYGLTF_COMPONENT_TYPE_DOUBLE: return load<double>(p);
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      const double v = load<std::int8_t>(p);
      return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
      const double v = load<std::uint8_t>(p);
      return normalized ? v / 255.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      const double v = load<std::int16_t>(p);
      return normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      const double v = load<std::uint16_t>(p);
      return normalized ? v / 65535.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_INT: return load<std::int32_t>(p);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return load<std::uint32_t>(p);
  }
  return 0;
}

bool is_index_type(int type) {
  return type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
         type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ||
         type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
}

// Reads accessors and buffer views with every index and range checked; errors name the
// primitive being read.
class AccessorReader {
 public:
  AccessorReader(const tinygltf::Model& model, const std::string& file, const std::string& place)
      : model_(model), file_(file), place_(place) {}

  [[noreturn]] void fail(const std::string& message) const {
    throw InputError(file_, place_, message);
  }
  // The elements of an accessor of the given TINYGLTF_TYPE_*, flattened.
  std::vector<double> floats(int index, int type, const std::string& what) const;
  std::vector<std::uint32_t> indices(int index) const;
  std::span<const std::uint8_t> view(int index, const std::string& what) const;

 private:
  const tinygltf::Accessor& accessor(int index, const std::string& what) const;
  std::vector<double> read(const tinygltf::Accessor& a, const std::string& name,
                           bool normalized) const;
  void apply_sparse(const tinygltf::Accessor& a, const std::string& name, bool normalized,
                    std::vector<double>& out) const;

  const tinygltf::Model& model_;
  const std::string& file_;
  const std::string& place_;
};

const tinygltf::Accessor& AccessorReader::accessor(int index, const std::string& what) const {
  if (index < 0 || static_cast<std::size_t>(index) >= model_.accessors.size()) {
    fail(what + " accessor " + std::to_string(index) + " does not exist");
  }
  return model_.accessors[static_cast<std::size_t>(index)];
}

std::span<const std::uint8_t> AccessorReader::view(int index, const std::string& what) const {
  if (index < 0 || static_cast<std::size_t>(index) >= model_.bufferViews.size()) {
    fail(what + ": bufferView " + std::to_string(index) + " does not exist");
  }
  const tinygltf::BufferView& v = model_.bufferViews[static_cast<std::size_t>(index)];
  if (v.buffer < 0 || static_cast<std::size_t>(v.buffer) >= model_.buffers.size()) {
    fail(what + ": buffer " + std::to_string(v.buffer) + " does not exist");
  }
  const std::vector<unsigned char>& data = model_.buffers[static_cast<std::size_t>(v.buffer)].data;
  if (v.byteOffset > data.size() || v.byteLength > data.size() - v.byteOffset) {
    fail(what + ": bufferView " + std::to_string(index) + " (" + std::to_string(v.byteLength) +
         " bytes at offset " + std::to_string(v.byteOffset) + ") runs past the end of buffer " +
         std::to_string(v.buffer) + " (" + std::to_string(data.size()) + " bytes)");
  }
  return {data.data() + v.byteOffset, v.byteLength};
}

std::vector<double> AccessorReader::floats(int index, int type, const std::string& what) const {
  const tinygltf::Accessor& a = accessor(index, what);
  const std::string name = what + " accessor " + std::to_string(index);
  if (a.type != type) {
    fail(name + " has " + std::to_string(tinygltf::GetNumComponentsInType(a.type)) +
         " components per element, expected " +
         std::to_string(tinygltf::GetNumComponentsInType(type)));
  }
  return read(a, name, a.normalized);
}

std::vector<std::uint32_t> AccessorReader::indices(int index) const {
  const tinygltf::Accessor& a = accessor(index, "indices");
  const std::string name = "indices accessor " + std::to_string(index);
  if (a.type != TINYGLTF_TYPE_SCALAR || !is_index_type(a.componentType)) {
    fail(name + " is not a scalar of unsigned integers");
  }
  const std::vector<double> values = read(a, name, false);
  return std::vector<std::uint32_t>(values.begin(), values.end());  // exact: all fit uint32
}

std::vector<double> AccessorReader::read(const tinygltf::Accessor& a, const std::string& name,
                                         bool normalized) const {
  const int component_size = tinygltf::GetComponentSizeInBytes(
      static_cast<std::uint32_t>(a.componentType));
  const int components = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type));
  if (component_size <= 0 || components <= 0) fail(name + " has an unknown type");
  if (a.count > kMaxElements || (a.bufferView < 0 && a.count > kMaxZeroFilledElements)) {
    fail(name + " has too many elements (" + std::to_string(a.count) + ")");
  }
  const auto element = static_cast<std::size_t>(component_size * components);
  // The range is checked before anything is allocated: the count comes from the file.
  const std::uint8_t* base = nullptr;
  std::size_t stride = element;
  if (a.bufferView >= 0 && a.count > 0) {
    const std::span<const std::uint8_t> bytes = view(a.bufferView, name);
    const int stride_field = model_.bufferViews[static_cast<std::size_t>(a.bufferView)].byteStride;
    if (stride_field > 0) stride = static_cast<std::size_t>(stride_field);
    if (stride_field < 0 || stride < element) fail(name + ": the bufferView's byteStride is too small");
    if (a.byteOffset > bytes.size() || (a.count - 1) * stride + element > bytes.size() - a.byteOffset) {
      fail(name + " (" + std::to_string(a.count) + " elements of " + std::to_string(element) +
           " bytes, stride " + std::to_string(stride) + ", offset " + std::to_string(a.byteOffset) +
           ") runs past the end of bufferView " + std::to_string(a.bufferView) + " (" +
           std::to_string(bytes.size()) + " bytes)");
    }
    base = bytes.data() + a.byteOffset;
  }
  const auto n = static_cast<std::size_t>(components);
  std::vector<double> out(a.count * n, 0.0);
  for (std::size_t i = 0; base != nullptr && i < a.count; ++i) {
    for (std::size_t c = 0; c < n; ++c) {
      out[i * n + c] = component(base + i * stride + c * static_cast<std::size_t>(component_size),
                                 a.componentType, normalized);
    }
  }
  apply_sparse(a, name, normalized, out);
  return out;
}

// Sparse storage (spec 3.6.2.3): listed elements replace those of the dense data.
void AccessorReader::apply_sparse(const tinygltf::Accessor& a, const std::string& name,
                                  bool normalized, std::vector<double>& out) const {
  const auto& sparse = a.sparse;
  if (!sparse.isSparse) return;
  const auto components = static_cast<std::size_t>(
      tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type)));
  const auto value_size = static_cast<std::size_t>(
      tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(a.componentType)));
  const int index_type = sparse.indices.componentType;
  if (sparse.count < 0 || static_cast<std::size_t>(sparse.count) > a.count ||
      !is_index_type(index_type) || sparse.indices.byteOffset < 0 || sparse.values.byteOffset < 0) {
    fail(name + " has malformed sparse storage");
  }
  const auto count = static_cast<std::size_t>(sparse.count);
  const auto index_size = static_cast<std::size_t>(
      tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(index_type)));
  std::span<const std::uint8_t> idx = view(sparse.indices.bufferView, name + " sparse indices");
  std::span<const std::uint8_t> val = view(sparse.values.bufferView, name + " sparse values");
  const auto idx_offset = static_cast<std::size_t>(sparse.indices.byteOffset);
  const auto val_offset = static_cast<std::size_t>(sparse.values.byteOffset);
  if (idx_offset > idx.size() || count * index_size > idx.size() - idx_offset ||
      val_offset > val.size() || count * components * value_size > val.size() - val_offset) {
    fail(name + ": sparse storage runs past the end of its bufferViews");
  }
  for (std::size_t k = 0; k < count; ++k) {
    const auto i = static_cast<std::size_t>(
        component(idx.data() + idx_offset + k * index_size, index_type, false));
    if (i >= a.count) fail(name + ": sparse index " + std::to_string(i) + " is past its count");
    for (std::size_t c = 0; c < components; ++c) {
      out[i * components + c] = component(val.data() + val_offset + (k * components + c) * value_size,
                                          a.componentType, normalized);
    }
  }
}

// One primitive's vertices and triangles, before welding.
struct PrimitiveData {
  std::vector<double> positions;         // x y z per vertex
  std::vector<double> uvs;               // u v per vertex, or empty
  std::vector<std::uint32_t> triangles;  // 3 vertex indices per triangle
};

// Triangles in glTF order (spec 3.7.2.1): strip triangle i is (v_i, v_{i+1+i%2}, v_{i+2-i%2}),
// fan triangle i is (v_{i+1}, v_{i+2}, v_0).
std::vector<std::uint32_t> triangulate(int mode, std::vector<std::uint32_t> v,
                                       const AccessorReader& r) {
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    if (v.size() % 3 != 0) {
      r.fail("a TRIANGLES primitive has " + std::to_string(v.size()) +
             " vertices, not a multiple of 3");
    }
    return v;
  }
  std::vector<std::uint32_t> out;
  const std::size_t n = v.size() < 3 ? 0 : v.size() - 2;
  out.reserve(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::array<std::uint32_t, 3> t =
        mode == TINYGLTF_MODE_TRIANGLE_STRIP
            ? std::array<std::uint32_t, 3>{v[i], v[i + 1 + i % 2], v[i + 2 - i % 2]}
            : std::array<std::uint32_t, 3>{v[i + 1], v[i + 2], v[0]};
    // Strips and fans are joined by zero-area triangles that repeat an index: no faces.
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
    out.insert(out.end(), t.begin(), t.end());
  }
  return out;
}

PrimitiveData read_plain_primitive(const tinygltf::Primitive& p, const AccessorReader& r) {
  const auto position = p.attributes.find("POSITION");
  if (position == p.attributes.end()) r.fail("the primitive has no POSITION attribute");
  PrimitiveData d;
  d.positions = r.floats(position->second, TINYGLTF_TYPE_VEC3, "POSITION");
  const std::size_t n = d.positions.size() / 3;
  if (const auto uv = p.attributes.find("TEXCOORD_0"); uv != p.attributes.end()) {
    d.uvs = r.floats(uv->second, TINYGLTF_TYPE_VEC2, "TEXCOORD_0");
    if (d.uvs.size() / 2 != n) {
      r.fail("TEXCOORD_0 has " + std::to_string(d.uvs.size() / 2) + " elements, POSITION " +
             std::to_string(n));
    }
  }
  std::vector<std::uint32_t> order;
  if (p.indices >= 0) {
    order = r.indices(p.indices);
  } else {
    order.resize(n);
    std::iota(order.begin(), order.end(), 0u);
  }
  d.triangles = triangulate(p.mode, std::move(order), r);
  return d;
}

// A decoded Draco attribute, named by the extension's attribute map, for every Draco point.
std::vector<double> draco_attribute(const draco::Mesh& mesh, const tinygltf::Value& attributes,
                                    const std::string& name, int components,
                                    const AccessorReader& r) {
  const tinygltf::Value& id = attributes.Get(name);
  const draco::PointAttribute* a =
      id.IsInt() && id.Get<int>() >= 0
          ? mesh.GetAttributeByUniqueId(static_cast<std::uint32_t>(id.Get<int>()))
          : nullptr;
  if (a == nullptr || a->num_components() != components) {
    r.fail("KHR_draco_mesh_compression: no " + std::to_string(components) +
           "-component Draco attribute for " + name);
  }
  std::vector<double> out;
  out.reserve(mesh.num_points() * static_cast<std::size_t>(components));
  float value[3] = {};
  for (draco::PointIndex i(0); i < mesh.num_points(); ++i) {
    if (!a->ConvertValue<float>(a->mapped_index(i), static_cast<std::int8_t>(components), value)) {
      r.fail("KHR_draco_mesh_compression: Draco attribute for " + name + " cannot be read");
    }
    out.insert(out.end(), value, value + components);
  }
  return out;
}

// Decodes a KHR_draco_mesh_compression primitive; its accessors describe the decoded data
// but hold none.
PrimitiveData read_draco_primitive(const tinygltf::Primitive& p, const tinygltf::Value& ext,
                                   const AccessorReader& r) {
  const tinygltf::Value& view_index = ext.Get("bufferView");
  const tinygltf::Value& attributes = ext.Get("attributes");
  if (!view_index.IsInt() || !attributes.IsObject()) {
    r.fail("KHR_draco_mesh_compression needs a bufferView and attributes");
  }
  const std::span<const std::uint8_t> bytes =
      r.view(view_index.Get<int>(), "KHR_draco_mesh_compression");
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  if (!decoded.ok()) r.fail("Draco decoding failed: " + decoded.status().error_msg_string());
  const std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();
  PrimitiveData d;
  d.positions = draco_attribute(*mesh, attributes, "POSITION", 3, r);
  if (p.attributes.count("TEXCOORD_0") != 0 && attributes.Has("TEXCOORD_0")) {
    d.uvs = draco_attribute(*mesh, attributes, "TEXCOORD_0", 2, r);
  }
  d.triangles.reserve(std::size_t{mesh->num_faces()} * 3);
  for (draco::FaceIndex f(0); f < mesh->num_faces(); ++f) {
    for (int k = 0; k < 3; ++k) d.triangles.push_back(mesh->face(f)[k].value());
  }
  return d;
}

// Hashes bit patterns with splitmix64's finalizer: doubles converted from float have 29 zero
// low bits, which a weaker mix would leave in the bucket index.
template <std::size_t N>
struct BitsHash {
  std::size_t operator()(const std::array<std::uint64_t, N>& key) const {
    std::uint64_t h = 0;
    for (std::uint64_t x : key) {
      x ^= h + 0x9E3779B97F4A7C15ull;
      x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
      x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
      h = x ^ (x >> 31);
    }
    return static_cast<std::size_t>(h);
  }
};

// Adds primitives to one soup, welding vertices of equal position, and texture coordinates of
// equal value at one vertex: glTF vertices split only for normals do not make a UV seam.
class SoupBuilder {
 public:
  explicit SoupBuilder(PolygonSoup& soup) : soup_(soup), file_(message_name(soup.source)) {}
  void add(const PrimitiveData& d, const std::string& place);
  void finish();

 private:
  std::uint32_t weld_position(const double* p, std::size_t vertex, const std::string& place);
  std::uint32_t weld_uv(std::uint32_t position, const double* uv, std::size_t vertex,
                        const std::string& place);

  PolygonSoup& soup_;
  std::string file_;
  std::unordered_map<std::array<std::uint64_t, 3>, std::uint32_t, BitsHash<3>> positions_;
  std::unordered_map<std::array<std::uint64_t, 3>, std::uint32_t, BitsHash<3>> uvs_;
  std::optional<std::string> with_uv_, without_uv_;  // the first primitive of each kind
};

std::uint32_t SoupBuilder::weld_position(const double* p, std::size_t vertex,
                                         const std::string& place) {
  if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) {
    throw InputError(file_, place, "POSITION " + std::to_string(vertex) + " is not finite (" +
                                       std::to_string(p[0]) + ", " + std::to_string(p[1]) + ", " +
                                       std::to_string(p[2]) + ")");
  }
  // Adding +0.0 turns -0.0 into +0.0, so that the two zeros weld.
  const Vec3d q{p[0] + 0.0, p[1] + 0.0, p[2] + 0.0};
  const std::array<std::uint64_t, 3> key{std::bit_cast<std::uint64_t>(q[0]),
                                         std::bit_cast<std::uint64_t>(q[1]),
                                         std::bit_cast<std::uint64_t>(q[2])};
  const auto [it, added] =
      positions_.try_emplace(key, static_cast<std::uint32_t>(soup_.positions.size()));
  if (added) {
    if (soup_.positions.size() >= kMaxElements) throw InputError(file_, place, "too many vertices");
    soup_.positions.push_back(q);
  }
  return it->second;
}

std::uint32_t SoupBuilder::weld_uv(std::uint32_t position, const double* uv, std::size_t vertex,
                                   const std::string& place) {
  if (!std::isfinite(uv[0]) || !std::isfinite(uv[1])) {
    throw InputError(file_, place, "TEXCOORD_0 " + std::to_string(vertex) + " is not finite");
  }
  // glTF's v runs down the image, the soup's (OBJ's) up: 1 - v, exact in double for a float v
  // of 0 or of magnitude 2^-29 to 2^52 (its 24 bits and the 1 then fit in 53), so the writer's
  // 1 - v gives the float back.
  const Vec2d q{uv[0] + 0.0, 1.0 - uv[1]};
  const std::array<std::uint64_t, 3> key{position, std::bit_cast<std::uint64_t>(q[0]),
                                         std::bit_cast<std::uint64_t>(q[1])};
  const auto [it, added] = uvs_.try_emplace(key, static_cast<std::uint32_t>(soup_.uvs.size()));
  if (added) soup_.uvs.push_back(q);
  return it->second;
}

void SoupBuilder::add(const PrimitiveData& d, const std::string& place) {
  const std::size_t n = d.positions.size() / 3;
  const bool has_uv = !d.uvs.empty();
  std::vector<std::uint32_t> vertex(n, kUnset), uv(has_uv ? n : 0, kUnset);
  for (std::size_t t = 0; t < d.triangles.size() / 3; ++t) {
    std::array<std::uint32_t, 3> corner{};
    for (std::size_t k = 0; k < 3; ++k) {
      const std::uint32_t v = d.triangles[3 * t + k];
      if (v >= n) {
        throw InputError(file_, place, "triangle " + std::to_string(t) + " uses vertex " +
                                           std::to_string(v) + ", past the " +
                                           std::to_string(n) + " vertices of POSITION");
      }
      if (vertex[v] == kUnset) {
        vertex[v] = weld_position(&d.positions[3 * v], v, place);
        if (has_uv) uv[v] = weld_uv(vertex[v], &d.uvs[2 * v], v, place);
      }
      corner[k] = vertex[v];
      if (has_uv) soup_.corner_uv.push_back(uv[v]);
    }
    if (corner[0] == corner[1] || corner[1] == corner[2] || corner[0] == corner[2]) {
      throw InputError(file_, place, "triangle " + std::to_string(t) +
                                         " has two corners at the same position; a degenerate"
                                         " face cannot be subdivided");
    }
    if (soup_.face_vertices.size() + 3 > kMaxElements) throw InputError(file_, place, "too many faces");
    soup_.face_vertices.insert(soup_.face_vertices.end(), corner.begin(), corner.end());
    soup_.face_offsets.push_back(static_cast<std::uint32_t>(soup_.face_vertices.size()));
    soup_.face_origin.add_place(place);
  }
  auto& first = has_uv ? with_uv_ : without_uv_;
  if (!first && !d.triangles.empty()) first = place;
}

// Texture coordinates on only some primitives cannot be per corner for every face: drop them.
void SoupBuilder::finish() {
  if (with_uv_ && without_uv_) {
    soup_.uvs.clear();
    soup_.corner_uv.clear();
    soup_.warnings.push_back((file_.empty() ? "<stdin>" : file_) + ": TEXCOORD_0 ignored: " +
                             *without_uv_ + " has none, " + *with_uv_ + " has them");
  }
}

// One triangle primitive's data, decoded; throws for an unknown mode.
PrimitiveData read_primitive_data(const tinygltf::Primitive& primitive, const AccessorReader& reader,
                                  const std::string& file, const std::string& place) {
  if (primitive.mode < TINYGLTF_MODE_TRIANGLES || primitive.mode > TINYGLTF_MODE_TRIANGLE_FAN) {
    throw InputError(file, place, "unknown primitive mode " + std::to_string(primitive.mode));
  }
  const auto draco = primitive.extensions.find("KHR_draco_mesh_compression");
  return draco != primitive.extensions.end()
             ? read_draco_primitive(primitive, draco->second, reader)
             : read_plain_primitive(primitive, reader);
}

const char* mode_name(int mode) {
  switch (mode) {
    case TINYGLTF_MODE_POINTS: return "POINTS";
    case TINYGLTF_MODE_LINE: return "LINES";
    case TINYGLTF_MODE_LINE_LOOP: return "LINE_LOOP";
    case TINYGLTF_MODE_LINE_STRIP: return "LINE_STRIP";
  }
  return nullptr;
}

}  // namespace

PolygonSoup read_gltf(std::span<const std::uint8_t> bytes, const GltfSource& source) {
  const std::string file = message_name(source.name);
  PolygonSoup soup;
  soup.source = source.name;
  const tinygltf::Model model = load_model(bytes, source, soup.warnings);
  check_extensions(model, file);
  SoupBuilder builder(soup);
  std::vector<std::string> skipped;
  for (std::size_t m = 0; m < model.meshes.size(); ++m) {
    const std::vector<tinygltf::Primitive>& primitives = model.meshes[m].primitives;
    for (std::size_t p = 0; p < primitives.size(); ++p) {
      const std::string place = "mesh " + std::to_string(m) + " primitive " + std::to_string(p);
      const tinygltf::Primitive& primitive = primitives[p];
      if (const char* name = mode_name(primitive.mode)) {
        skipped.push_back(place + " (" + name + ")");
        continue;
      }
      const AccessorReader reader(model, file, place);
      builder.add(read_primitive_data(primitive, reader, file, place), place);
    }
  }
  builder.finish();
  if (!skipped.empty()) {
    std::string list = skipped[0];
    for (std::size_t i = 1; i < std::min<std::size_t>(skipped.size(), 4); ++i) list += ", " + skipped[i];
    if (skipped.size() > 4) list += ", ...";
    soup.warnings.push_back((file.empty() ? "<stdin>" : file) + ": skipped " +
                            std::to_string(skipped.size()) +
                            " primitive(s) without triangles: " + list);
  }
  if (soup.faces() == 0) {
    throw InputError(file, "", skipped.empty() ? "no faces: no triangle primitives"
                                               : "no faces: only points and lines");
  }
  return soup;
}

namespace {

std::vector<std::uint8_t> read_all(std::istream& in, const GltfSource& source) {
  std::vector<std::uint8_t> bytes;
  constexpr std::size_t kChunk = std::size_t{1} << 20;
  while (in) {
    const std::size_t size = bytes.size();
    if (size > kMaxInputBytes) throw InputError(message_name(source.name), "", "larger than 4 GiB");
    bytes.resize(size + kChunk);
    in.read(reinterpret_cast<char*>(bytes.data() + size), static_cast<std::streamsize>(kChunk));
    bytes.resize(size + static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw InputError(message_name(source.name), "", "read error");
  return bytes;
}

// The file at `path` ("-": standard input) and where its relative URIs are found.
std::vector<std::uint8_t> read_source(const std::string& path, GltfSource& source) {
  if (path == "-") return read_all(std::cin, source);
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(path, "", std::string("cannot open: ") + std::strerror(EISDIR));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", std::string("cannot open: ") + std::strerror(errno));
  source.base_dir = std::filesystem::path(path).parent_path().string();
  return read_all(in, source);
}

}  // namespace

PolygonSoup read_gltf(std::istream& in, const GltfSource& source) {
  return read_gltf(std::span<const std::uint8_t>(read_all(in, source)), source);
}

GltfDocument load_gltf_document(const std::string& path, GltfContainer container,
                                bool allow_external_paths) {
  GltfSource source{path, "", container, allow_external_paths};
  const std::vector<std::uint8_t> bytes = read_source(path, source);
  GltfDocument d;
  d.name = path;
  d.base_dir = source.base_dir;
  d.model = load_model(bytes, source, d.warnings);
  check_extensions(d.model, message_name(path));
  // load_model has checked the GLB header, so the JSON chunk's length is in range.
  const bool binary = container == GltfContainer::kBinary ||
                      (bytes.size() >= 4 && load<std::uint32_t>(bytes.data()) == kGlbMagic);
  d.container = binary ? GltfContainer::kBinary : GltfContainer::kJson;
  const char* text = reinterpret_cast<const char*>(bytes.data());
  d.json = binary ? std::string(text + 20, load<std::uint32_t>(bytes.data() + 12))
                  : std::string(text, bytes.size());
  return d;
}

PolygonSoup read_gltf_primitive(const GltfDocument& document, std::size_t mesh,
                                std::size_t primitive) {
  const std::string file = message_name(document.name);
  const std::string place = "mesh " + std::to_string(mesh) + " primitive " + std::to_string(primitive);
  const tinygltf::Primitive& p = document.model.meshes.at(mesh).primitives.at(primitive);
  if (const char* name = mode_name(p.mode)) {
    throw InputError(file, place, std::string("a ") + name + " primitive has no faces");
  }
  PolygonSoup soup;
  soup.source = document.name;
  SoupBuilder builder(soup);
  builder.add(read_primitive_data(p, AccessorReader(document.model, file, place), file, place), place);
  if (soup.faces() == 0) throw InputError(file, place, "no faces");
  return soup;
}

PolygonSoup read_gltf_file(const std::string& path, GltfContainer container,
                           bool allow_external_paths) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(path, "", std::string("cannot open: ") + std::strerror(EISDIR));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", std::string("cannot open: ") + std::strerror(errno));
  const std::string base_dir = std::filesystem::path(path).parent_path().string();
  return read_gltf(in, GltfSource{path, base_dir, container, allow_external_paths});
}

}  // namespace fdtess
