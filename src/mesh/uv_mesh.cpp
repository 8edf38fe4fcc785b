#include "mesh/uv_mesh.h"

#include <CGAL/boost/graph/helpers.h>

#include <algorithm>
#include <map>
#include <set>
#include <stdexcept>
#include <unordered_map>
#include <utility>

#include "subd/crease.h"

namespace fdtess {
namespace {

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(a) << 32) | b;
}

// One run of faces around a vertex that meet across continuous edges.
struct Run {
  std::vector<HalfedgeIndex> halfedges;  // into the vertex, one per face, in fan order
  std::uint32_t value = 0;               // the UV index its corners share
  bool sharp_inside = false;             // an infinitely sharp edge lies between two of its faces
};

class UvMeshBuilder {
 public:
  UvMeshBuilder(const ControlMesh& control, UvMode mode, BoundaryMode boundary, bool creases)
      : c_(control), m_(control.mesh), mode_(mode), boundary_(boundary), creases_(creases) {}

  UvMesh build() {
    index_corners();
    if (creases_) index_tags();
    soup_.source = c_.soup.source;
    soup_.face_offsets = c_.soup.face_offsets;
    soup_.face_origin = c_.soup.face_origin;
    soup_.crease_method = c_.soup.crease_method;
    soup_.holes = c_.soup.holes;
    soup_.face_vertices.assign(c_.soup.face_vertices.size(), 0);
    for (VertexIndex v : m_.vertices())
      if (!m_.is_isolated(v)) split_vertex(v);
    if (creases_) carry_edge_tags();
    UvMesh out;
    out.boundary = mode_ == UvMode::kSmooth ? BoundaryMode::kEdgeOnly : BoundaryMode::kEdgeAndCorner;
    for (auto e : m_.edges())
      if (!m_.is_border(e) && !continuous(m_.halfedge(e))) ++out.seam_edges;
    out.control = build_control_mesh(std::move(soup_), {.repair = false});
    return out;
  }

 private:
  // corner_[h]: the soup corner of halfedge h's target in h's face.
  void index_corners() {
    corner_.assign(m_.num_halfedges(), 0);
    const PolygonSoup& s = c_.soup;
    for (std::size_t f = 0; f < s.faces(); ++f) {
      const std::size_t n = s.face_size(f), base = s.face_offsets[f];
      for (std::size_t k = 0; k < n; ++k) {
        const HalfedgeIndex h = CGAL::halfedge(VertexIndex(s.face_vertices[base + k]),
                                               VertexIndex(s.face_vertices[base + (k + 1) % n]), m_).first;
        corner_[h.idx()] = static_cast<std::uint32_t>(base + (k + 1) % n);
      }
    }
  }

  void index_tags() {
    for (const CreaseTag& t : c_.soup.creases) edge_sharpness_[edge_key(t.v0, t.v1)] = t.sharpness;
    for (const CornerTag& t : c_.soup.corners) vertex_sharpness_[t.vertex] = t.sharpness;
  }

  std::uint32_t uv_at(HalfedgeIndex h) const { return c_.soup.corner_uv[corner_[h.idx()]]; }

  float sharpness(HalfedgeIndex h) const {
    const auto it = edge_sharpness_.find(edge_key(m_.source(h).idx(), m_.target(h).idx()));
    return it == edge_sharpness_.end() ? 0.0f : it->second;
  }

  // Whether interior halfedge h's edge carries the same UVs at both ends on both sides.
  bool continuous(HalfedgeIndex h) const {
    const HalfedgeIndex o = m_.opposite(h);
    return uv_at(h) == uv_at(m_.prev(o)) && uv_at(m_.prev(h)) == uv_at(o);
  }

  // The fan of faces at v as halfedges into v, in order, starting after the border if any;
  // the edge between entries i and i+1 is edge(next(fan[i])).
  std::vector<HalfedgeIndex> fan(VertexIndex v, bool& boundary) const {
    std::vector<HalfedgeIndex> hs;
    for (HalfedgeIndex h : CGAL::halfedges_around_target(m_.halfedge(v), m_)) hs.push_back(h);
    const auto border = std::find_if(hs.begin(), hs.end(), [&](HalfedgeIndex h) { return m_.is_border(h); });
    boundary = border != hs.end();
    if (boundary) {
      std::rotate(hs.begin(), border, hs.end());
      hs.erase(hs.begin());
    }
    return hs;
  }

  // Cuts the fan at v into runs; sets `cut` when a seam ends or passes at v.
  std::vector<Run> runs_of(const std::vector<HalfedgeIndex>& hs, bool boundary, bool& cut) const {
    const std::size_t n = hs.size();
    // joined[i]: faces i and i+1 (cyclically) meet across a continuous edge.
    std::vector<char> joined(n, 0);
    cut = false;
    for (std::size_t i = 0; i + 1 < n || (!boundary && i < n); ++i) {
      joined[i] = continuous(m_.next(hs[i]));
      cut = cut || !joined[i];
    }
    std::size_t start = 0;
    if (!boundary && cut)
      while (joined[(start + n - 1) % n]) ++start;  // begin right after a cut
    std::vector<Run> runs;
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t i = (start + k) % n;
      if (k == 0 || !joined[(i + n - 1) % n]) runs.push_back({{}, uv_at(hs[i]), false});
      else if (creases_ && is_infinite(sharpness(m_.next(hs[(i + n - 1) % n])))) runs.back().sharp_inside = true;
      runs.back().halfedges.push_back(hs[i]);
    }
    return runs;
  }

  // OpenSubdiv's choice of which UV values at a vertex are corners
  // (FVarLevel::completeTopologyFromFaceValues).
  std::vector<char> sharp_runs(const std::vector<Run>& runs, bool boundary, bool cut, std::size_t faces,
                               bool vertex_infinite) const {
    const bool linear_boundaries = mode_ == UvMode::kBoundaries || mode_ == UvMode::kLinear;
    const bool dependent = mode_ == UvMode::kCornersPlus1 || mode_ == UvMode::kCornersPlus2;
    const bool sharpen_darts = mode_ == UvMode::kCornersPlus2 || linear_boundaries;
    const bool corners_sharp = mode_ != UvMode::kSmooth;
    const bool geometric_corner = boundary && faces == 1;
    std::vector<char> sharp(runs.size(), 0);
    const bool mismatch =
        cut || (boundary && (linear_boundaries || (geometric_corner && boundary_ == BoundaryMode::kEdgeOnly && corners_sharp)));
    if (!mismatch) {
      // The vertex's own rules; only a boundary corner under edge-and-corner needs saying.
      if (geometric_corner && boundary_ == BoundaryMode::kEdgeAndCorner) sharp.assign(runs.size(), 1);
      return sharp;
    }
    // Per distinct value: faces, and whether it is disjoint (several runs, or an infinitely
    // sharp edge inside its run).
    std::map<std::uint32_t, std::pair<std::size_t, bool>> values;
    for (const Run& r : runs) {
      auto [it, added] = values.try_emplace(r.value, 0, false);
      it->second.first += r.halfedges.size();
      it->second.second = it->second.second || !added || r.sharp_inside;
    }
    bool all = linear_boundaries || vertex_infinite || (dependent && values.size() > 2) ||
               (sharpen_darts && values.size() == 1 && !boundary);
    if (!all && dependent && values.size() == 2) {
      for (const auto& [value, info] : values) {
        all = all || info.second;
        if (mode_ == UvMode::kCornersPlus2) all = all || info.first == 1;
      }
    }
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const auto& [size, disjoint] = values.at(runs[k].value);
      sharp[k] = all || disjoint || (size == 1 && corners_sharp);
    }
    return sharp;
  }

  void split_vertex(VertexIndex v) {
    bool boundary = false, cut = false;
    const std::vector<HalfedgeIndex> hs = fan(v, boundary);
    const std::vector<Run> runs = runs_of(hs, boundary, cut);
    float tag = 0.0f;
    if (creases_) {
      const auto it = vertex_sharpness_.find(v.idx());
      if (it != vertex_sharpness_.end()) tag = it->second;
    }
    const bool vertex_infinite = is_infinite(tag) ||
                                 (boundary && hs.size() == 1 && boundary_ == BoundaryMode::kEdgeAndCorner);
    const std::vector<char> sharp = sharp_runs(runs, boundary, cut, hs.size(), vertex_infinite);
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const auto id = static_cast<std::uint32_t>(soup_.positions.size());
      const Vec2d& uv = c_.soup.uvs[runs[k].value];
      soup_.positions.push_back({uv[0], uv[1], 0.0});
      for (HalfedgeIndex h : runs[k].halfedges) soup_.face_vertices[corner_[h.idx()]] = id;
      const float s = sharp[k] ? kInfiniteSharpness : tag;
      if (is_sharp(s)) soup_.corners.push_back({id, s});
    }
  }

  // Each tagged edge of the control mesh becomes the UV edges of its faces.
  void carry_edge_tags() {
    std::set<std::uint64_t> done;
    const PolygonSoup& s = c_.soup;
    for (std::size_t f = 0; f < s.faces(); ++f) {
      const std::size_t n = s.face_size(f), base = s.face_offsets[f];
      for (std::size_t k = 0; k < n; ++k) {
        const std::size_t a = base + k, b = base + (k + 1) % n;
        const auto it = edge_sharpness_.find(edge_key(s.face_vertices[a], s.face_vertices[b]));
        if (it == edge_sharpness_.end()) continue;
        const std::uint32_t ua = soup_.face_vertices[a], ub = soup_.face_vertices[b];
        if (done.insert(edge_key(ua, ub)).second) soup_.creases.push_back({ua, ub, it->second});
      }
    }
  }

  const ControlMesh& c_;
  const SurfaceMesh& m_;
  UvMode mode_;
  BoundaryMode boundary_;
  bool creases_;
  std::vector<std::uint32_t> corner_;
  std::unordered_map<std::uint64_t, float> edge_sharpness_;
  std::unordered_map<std::uint32_t, float> vertex_sharpness_;
  PolygonSoup soup_;
};

}  // namespace

UvMesh build_uv_mesh(const ControlMesh& control, UvMode mode, BoundaryMode boundary, bool creases) {
  if (mode == UvMode::kNone || control.soup.corner_uv.empty())
    throw std::logic_error("build_uv_mesh: no texture coordinates to build from");
  return UvMeshBuilder(control, mode, boundary, creases).build();
}

}  // namespace fdtess
