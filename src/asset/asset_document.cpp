#include "asset/asset_document.h"

#include "out/float_text.h"
#include "util/error.h"

namespace fdtess {
namespace {

constexpr int kFloat = 5126, kUnsignedShort = 5123, kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;
constexpr int kTriangles = 4;
constexpr const char* kDraco = "KHR_draco_mesh_compression";
constexpr const char* kInstancing = "EXT_mesh_gpu_instancing";
constexpr int kUnused = -1;

std::uint64_t pad4(std::uint64_t n) { return (n + 3) & ~std::uint64_t{3}; }

// The array `key` of `j`, or an empty array when there is none.
const Json& array_of(const Json& j, const char* key) {
  static const Json kEmpty = Json::array();
  const auto it = j.find(key);
  return it != j.end() && it->is_array() ? *it : kEmpty;
}

// Old index -> new index for accessors or buffer views; kUnused for those left out.
class Renumbering {
 public:
  Renumbering(std::size_t size, const char* what, const std::string& file)
      : used_(size, false), what_(what), file_(file) {}

  // Marks the object `ref` names; `place` says who names it, for the message.
  void use(const Json& ref, const std::string& place) { used_[checked(ref, place)] = true; }
  bool used(std::size_t k) const { return used_[k]; }
  // Numbers the used objects in their order, from `first`.
  void number() {
    map_.assign(used_.size(), kUnused);
    int next = 0;
    for (std::size_t k = 0; k < used_.size(); ++k)
      if (used_[k]) map_[k] = next++;
    count_ = next;
  }
  int count() const { return count_; }
  void rename(Json& ref, const std::string& place) const { ref = map_[checked(ref, place)]; }

 private:
  std::size_t checked(const Json& ref, const std::string& place) const {
    if (!ref.is_number_integer() || ref.get<long long>() < 0 ||
        static_cast<std::size_t>(ref.get<long long>()) >= used_.size()) {
      throw InputError(file_, place, std::string(what_) + " " + ref.dump() + " does not exist");
    }
    return static_cast<std::size_t>(ref.get<long long>());
  }
  std::vector<bool> used_;
  std::vector<int> map_;
  int count_ = 0;
  const char* what_;
  const std::string& file_;
};

std::string primitive_place(std::size_t m, std::size_t p) {
  return "mesh " + std::to_string(m) + " primitive " + std::to_string(p);
}

// Calls f(reference, place) for every accessor reference a copied object makes: copied
// primitives' attributes, indices and targets, skins, animation samplers, instancing nodes.
template <class F>
void for_each_kept_accessor_ref(Json& doc, const AssetPlan& plan, F&& f) {
  for (const PrimitivePlan& pp : plan.primitives) {
    if (pp.fate != PrimitiveFate::kCopy) continue;
    Json& prim = doc["meshes"][pp.mesh]["primitives"][pp.primitive];
    const std::string place = primitive_place(pp.mesh, pp.primitive);
    for (auto& [name, ref] : prim["attributes"].items()) f(ref, place + " " + name);
    if (prim.contains("indices")) f(prim["indices"], place + " indices");
    if (prim.contains("targets") && prim["targets"].is_array())
      for (Json& target : prim["targets"])
        for (auto& [name, ref] : target.items()) f(ref, place + " target " + name);
  }
  if (doc.contains("skins") && doc["skins"].is_array())
    for (std::size_t s = 0; s < doc["skins"].size(); ++s)
      if (doc["skins"][s].contains("inverseBindMatrices"))
        f(doc["skins"][s]["inverseBindMatrices"], "skin " + std::to_string(s));
  if (doc.contains("animations") && doc["animations"].is_array())
    for (std::size_t a = 0; a < doc["animations"].size(); ++a)
      for (Json& sampler : doc["animations"][a]["samplers"]) {
        f(sampler["input"], "animation " + std::to_string(a) + " sampler input");
        f(sampler["output"], "animation " + std::to_string(a) + " sampler output");
      }
  if (doc.contains("nodes") && doc["nodes"].is_array())
    for (std::size_t n = 0; n < doc["nodes"].size(); ++n) {
      Json& node = doc["nodes"][n];
      if (!node.contains("extensions") || !node["extensions"].contains(kInstancing)) continue;
      for (auto& [name, ref] : node["extensions"][kInstancing]["attributes"].items())
        f(ref, "node " + std::to_string(n) + " " + kInstancing + " " + name);
    }
}

// Calls f(reference, place) for every buffer view reference of kept accessors, images and
// copied Draco primitives.
template <class F>
void for_each_kept_view_ref(Json& doc, const AssetPlan& plan, const Renumbering& accessors, F&& f) {
  if (doc.contains("accessors"))
    for (std::size_t a = 0; a < doc["accessors"].size(); ++a) {
      if (!accessors.used(a)) continue;
      Json& acc = doc["accessors"][a];
      const std::string place = "accessor " + std::to_string(a);
      if (acc.contains("bufferView")) f(acc["bufferView"], place);
      if (acc.contains("sparse")) {
        f(acc["sparse"]["indices"]["bufferView"], place + " sparse indices");
        f(acc["sparse"]["values"]["bufferView"], place + " sparse values");
      }
    }
  if (doc.contains("images"))
    for (std::size_t i = 0; i < doc["images"].size(); ++i)
      if (doc["images"][i].contains("bufferView")) f(doc["images"][i]["bufferView"], "image " + std::to_string(i));
  for (const PrimitivePlan& pp : plan.primitives) {
    Json& prim = doc["meshes"][pp.mesh]["primitives"][pp.primitive];
    if (pp.fate == PrimitiveFate::kCopy && prim.contains("extensions") && prim["extensions"].contains(kDraco))
      f(prim["extensions"][kDraco]["bufferView"], primitive_place(pp.mesh, pp.primitive) + " " + kDraco);
  }
}

std::string bounds_token(std::size_t part, const char* which) {
  std::string token = "@fdtess-bounds-";
  token += std::to_string(part);
  token += "-";
  token += which;
  return token + "@";
}

// Appends the views and accessors of one tessellated part and rewrites its primitive.
void add_part(AssetDocument& d, Json& prim, const TessellatedPart& part, std::size_t k,
              std::uint64_t offset) {
  Json& views = d.json["bufferViews"];
  Json& accessors = d.json["accessors"];
  const int vertex_view = static_cast<int>(views.size());
  views.push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", part.vertex_view_bytes()},
                   {"byteStride", vertex_bytes(part.uvs)}, {"target", kArrayBuffer}});
  views.push_back({{"buffer", 0}, {"byteOffset", offset + part.vertex_view_bytes()},
                   {"byteLength", part.index_view_bytes()}, {"target", kElementArrayBuffer}});
  const int a = static_cast<int>(accessors.size());
  accessors.push_back({{"bufferView", vertex_view}, {"byteOffset", 0}, {"componentType", kFloat},
                       {"count", part.vertices}, {"type", "VEC3"},
                       {"max", bounds_token(k, "max")}, {"min", bounds_token(k, "min")}});
  accessors.push_back({{"bufferView", vertex_view}, {"byteOffset", 12}, {"componentType", kFloat},
                       {"count", part.vertices}, {"type", "VEC3"}});
  accessors.push_back({{"bufferView", vertex_view + 1}, {"byteOffset", 0},
                       {"componentType", part.index_bytes == 2 ? kUnsignedShort : kUnsignedInt},
                       {"count", part.indices}, {"type", "SCALAR"}});
  Json attributes = {{"POSITION", a}, {"NORMAL", a + 1}};
  if (part.uvs) {
    accessors.push_back({{"bufferView", vertex_view}, {"byteOffset", kVertexBytes},
                         {"componentType", kFloat}, {"count", part.vertices}, {"type", "VEC2"}});
    attributes["TEXCOORD_0"] = a + 3;
  }
  prim["attributes"] = attributes;
  prim["indices"] = a + 2;
  prim["mode"] = kTriangles;
  prim.erase("targets");
  if (prim.contains("extensions")) {
    prim["extensions"].erase(kDraco);
    if (prim["extensions"].empty()) prim.erase("extensions");
  }
}

// KHR_draco_mesh_compression stays listed only while a copied primitive still uses it.
void update_extension_lists(Json& doc, const AssetPlan& plan) {
  bool draco = false;
  for (const PrimitivePlan& pp : plan.primitives) {
    const Json& prim = doc["meshes"][pp.mesh]["primitives"][pp.primitive];
    draco |= prim.contains("extensions") && prim["extensions"].contains(kDraco);
  }
  if (draco) return;
  for (const char* list : {"extensionsUsed", "extensionsRequired"}) {
    if (!doc.contains(list) || !doc[list].is_array()) continue;
    Json kept = Json::array();
    for (const Json& name : doc[list])
      if (name != kDraco) kept.push_back(name);
    if (kept.empty()) doc.erase(list); else doc[list] = kept;
  }
}

void rename_images(Json& doc, const std::vector<std::optional<std::string>>& uris) {
  if (!doc.contains("images")) return;
  for (std::size_t i = 0; i < doc["images"].size() && i < uris.size(); ++i)
    if (uris[i]) doc["images"][i]["uri"] = *uris[i];
}


// Copied views first, each at a 4-byte boundary (no glTF component is wider than 4 bytes, so
// every accessor stays aligned), then each part's two views.
void lay_out(AssetDocument& d, const Json& doc, const DocumentInput& in, Renumbering& views) {
  const Json& input_views = array_of(doc, "bufferViews");
  Json out_views = Json::array();
  for (std::size_t v = 0; v < input_views.size(); ++v) {
    if (!views.used(v)) continue;
    const tinygltf::BufferView& view = in.model.bufferViews.at(v);
    Json j = input_views[v];
    j["buffer"] = 0;
    j["byteOffset"] = d.buffer_bytes;
    out_views.push_back(j);
    d.copied.push_back({v, d.buffer_bytes, view.byteLength});
    d.buffer_bytes = pad4(d.buffer_bytes + view.byteLength);
  }
  d.json["bufferViews"] = out_views;
  for (const TessellatedPart& part : in.parts) {
    d.part_offsets.push_back(d.buffer_bytes);
    d.buffer_bytes = pad4(d.buffer_bytes + part.vertex_view_bytes() + part.index_view_bytes());
  }
}

}  // namespace

AssetDocument build_asset_document(const DocumentInput& in) {
  AssetDocument d;
  d.json = in.json;
  Json& doc = d.json;
  Renumbering accessors(array_of(doc, "accessors").size(), "accessor", in.file);
  Renumbering views(array_of(doc, "bufferViews").size(), "bufferView", in.file);
  for_each_kept_accessor_ref(doc, in.plan, [&](Json& ref, const std::string& place) { accessors.use(ref, place); });
  accessors.number();
  for_each_kept_view_ref(doc, in.plan, accessors, [&](Json& ref, const std::string& place) { views.use(ref, place); });
  views.number();
  for_each_kept_view_ref(doc, in.plan, accessors, [&](Json& ref, const std::string& place) { views.rename(ref, place); });

  const Json input_accessors = array_of(doc, "accessors");
  Json kept = Json::array();
  for (std::size_t a = 0; a < input_accessors.size(); ++a)
    if (accessors.used(a)) kept.push_back(input_accessors[a]);
  for_each_kept_accessor_ref(doc, in.plan, [&](Json& ref, const std::string& place) { accessors.rename(ref, place); });
  lay_out(d, in.json, in, views);
  doc["accessors"] = kept;

  std::size_t k = 0;
  for (const PrimitivePlan& pp : in.plan.primitives) {
    Json& prim = doc["meshes"][pp.mesh]["primitives"][pp.primitive];
    if (pp.tessellated_here()) {
      add_part(d, prim, in.parts[k], k, d.part_offsets[k]);
      ++k;
    } else if (pp.fate == PrimitiveFate::kTessellate) {  // the output of an earlier primitive
      const PrimitivePlan& first = in.plan.primitives[pp.same_as];
      const Json& shared = doc["meshes"][first.mesh]["primitives"][first.primitive];
      for (const char* key : {"attributes", "indices", "mode"}) prim[key] = shared[key];
      prim.erase("targets");
    }
  }
  update_extension_lists(doc, in.plan);
  rename_images(doc, in.image_uris);
  doc["asset"]["generator"] = in.generator;
  for (const char* key : {"accessors", "bufferViews"})
    if (doc[key].empty()) doc.erase(key);
  if (d.buffer_bytes == 0)
    doc.erase("buffers");
  else
    doc["buffers"] = Json::array({Json{{"byteLength", d.buffer_bytes}}});
  return d;
}

std::string bounds_array_text(const std::array<float, 3>& v) {
  std::string s = "[";
  for (int k = 0; k < 3; ++k) {
    s += float_text_fixed_width(v[k]);
    s += k < 2 ? "," : "]";
  }
  return s;
}

std::string document_text(const AssetDocument& document, const std::vector<Bounds>* bounds,
                          std::vector<std::size_t>& bounds_at) {
  const std::string raw = document.json.dump(-1, ' ', false, Json::error_handler_t::replace);
  std::string text;
  text.reserve(raw.size());
  bounds_at.clear();
  std::size_t from = 0;
  for (std::size_t k = 0; k < document.part_offsets.size(); ++k) {
    for (const char* which : {"max", "min"}) {
      std::string token = "\"";
      token += bounds_token(k, which);
      token += "\"";
      const std::size_t at = raw.find(token, from);
      if (at == raw.npos) throw std::logic_error("no bounds placeholder for part " + std::to_string(k));
      text.append(raw, from, at - from);
      bounds_at.push_back(text.size());
      const Bounds b = bounds ? (*bounds)[k] : Bounds{};
      const std::array<float, 3> value = !bounds ? std::array<float, 3>{0, 0, 0}
                                         : std::string(which) == "max" ? b.max : b.min;
      text += bounds_array_text(value);
      from = at + token.size();
    }
  }
  text.append(raw, from, raw.npos);
  return text;
}

}  // namespace fdtess
