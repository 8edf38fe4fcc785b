#include "io/soup_split.h"

#include <algorithm>
#include <cassert>
#include <set>
#include <unordered_map>
#include <utility>

namespace fdtess {
namespace {

using Edge = std::pair<std::uint32_t, std::uint32_t>;
Edge edge(std::uint32_t a, std::uint32_t b) { return a < b ? Edge{a, b} : Edge{b, a}; }

// Renumbers indices of the whole soup in order of first use: kept[new] = old.
class Renumbering {
 public:
  explicit Renumbering(std::size_t size) : to_new_(size, kAbsent) {}
  std::uint32_t add(std::uint32_t old) {
    if (to_new_[old] == kAbsent) {
      to_new_[old] = static_cast<std::uint32_t>(kept_.size());
      kept_.push_back(old);
    }
    return to_new_[old];
  }
  bool has(std::uint32_t old) const { return old < to_new_.size() && to_new_[old] != kAbsent; }
  std::uint32_t operator[](std::uint32_t old) const { return to_new_[old]; }
  const std::vector<std::uint32_t>& kept() const { return kept_; }

 private:
  static constexpr std::uint32_t kAbsent = 0xFFFFFFFF;
  std::vector<std::uint32_t> to_new_, kept_;
};

// The part of `soup` made of `faces` (indices in ascending order), all of material `material`.
PolygonSoup extract(const PolygonSoup& soup, const std::vector<std::uint32_t>& faces,
                    std::uint32_t material) {
  PolygonSoup part;
  part.source = soup.source;
  part.materials = soup.materials;
  part.boundary_tag = soup.boundary_tag;
  part.crease_method = soup.crease_method;
  Renumbering vertices(soup.positions.size()), uvs(soup.uvs.size());
  std::set<Edge> edges;
  std::unordered_map<std::uint32_t, std::uint32_t> face_to_new;
  for (std::uint32_t f : faces) {
    face_to_new.emplace(f, static_cast<std::uint32_t>(part.faces()));
    const std::uint32_t begin = soup.face_offsets[f], end = soup.face_offsets[f + 1];
    for (std::uint32_t c = begin; c < end; ++c) {
      part.face_vertices.push_back(vertices.add(soup.face_vertices[c]));
      if (!soup.corner_uv.empty()) part.corner_uv.push_back(uvs.add(soup.corner_uv[c]));
      const std::uint32_t next = c + 1 < end ? c + 1 : begin;
      edges.insert(edge(soup.face_vertices[c], soup.face_vertices[next]));
    }
    part.face_offsets.push_back(static_cast<std::uint32_t>(part.face_vertices.size()));
    if (soup.face_origin.has(f)) part.face_origin.add_copy(soup.face_origin, f);
  }
  part.face_material.assign(part.faces(), material);
  for (std::uint32_t v : vertices.kept()) part.positions.push_back(soup.positions[v]);
  for (std::uint32_t t : uvs.kept()) part.uvs.push_back(soup.uvs[t]);
  for (const CreaseTag& c : soup.creases) {
    if (edges.count(edge(c.v0, c.v1))) part.creases.push_back({vertices[c.v0], vertices[c.v1], c.sharpness});
  }
  for (const CornerTag& c : soup.corners) {
    if (vertices.has(c.vertex)) part.corners.push_back({vertices[c.vertex], c.sharpness});
  }
  for (std::uint32_t h : soup.holes) {
    if (const auto it = face_to_new.find(h); it != face_to_new.end()) part.holes.push_back(it->second);
  }
  return part;
}

}  // namespace

std::vector<PolygonSoup> split_by_material(const PolygonSoup& soup) {
  if (soup.face_material.empty()) return {soup};
  assert(soup.face_material.size() == soup.faces());
  // Groups in order of first face: group_of maps a material (or kNoMaterial) to its group.
  std::unordered_map<std::uint32_t, std::size_t> group_of;
  std::vector<std::uint32_t> group_material;
  std::vector<std::vector<std::uint32_t>> group_faces;
  for (std::uint32_t f = 0; f < soup.faces(); ++f) {
    const std::uint32_t m = soup.face_material[f];
    const auto [it, added] = group_of.emplace(m, group_faces.size());
    if (added) {
      group_material.push_back(m);
      group_faces.emplace_back();
    }
    group_faces[it->second].push_back(f);
  }
  std::vector<PolygonSoup> parts;
  parts.reserve(group_faces.size());
  for (std::size_t g = 0; g < group_faces.size(); ++g) {
    parts.push_back(extract(soup, group_faces[g], group_material[g]));
  }
  return parts;
}

}  // namespace fdtess
