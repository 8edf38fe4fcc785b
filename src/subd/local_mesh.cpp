#include "subd/local_mesh.h"

#include <algorithm>
#include <cstdint>

namespace fdtess {

void LocalMesh::clear() {
  points.clear();
  quads.clear();
  boundary.clear();
  across.clear();
  sharpness.clear();
  point_crease.clear();
}

void LocalMesh::reserve(std::size_t quad_count, std::size_t point_count) {
  points.reserve(point_count);
  quads.reserve(quad_count);
  boundary.reserve(quad_count);
  across.reserve(quad_count);
  sharpness.reserve(quad_count);
  point_crease.reserve(point_count);
  link_offsets_.reserve(point_count + 1);
  link_edges_.reserve(4 * quad_count);
}

void VertexRing::reserve(std::size_t count) {
  edges.reserve(count + 1);
  diagonals.reserve(count);
  faces.reserve(count);
  corner.reserve(count);
  sharpness.reserve(count + 1);
}

int LocalMesh::add_point(const Vec3r& p, const PointCrease& crease) {
  points.push_back(p);
  point_crease.push_back(crease);
  return static_cast<int>(points.size()) - 1;
}

void LocalMesh::add_quad(const std::array<int, 4>& corners, const std::array<bool, 4>& on_boundary,
                         const std::array<float, 4>& edge_sharpness) {
  quads.push_back(corners);
  boundary.push_back(on_boundary);
  std::array<float, 4> s = edge_sharpness;
  for (int k = 0; k < 4; ++k)
    if (on_boundary[k]) s[k] = kInfiniteSharpness;
  sharpness.push_back(s);
}

void LocalMesh::link() {
  // The twin of the directed edge a -> b is b -> a: group the directed edges (slot 4*quad + k)
  // by their start point, a counting sort, then look for a among the few edges leaving b. A
  // local mesh is oriented and manifold, so each edge has at most one twin; O(edges x valence).
  const int point_count = static_cast<int>(points.size());
  auto start = [this](int slot) { return quads[slot >> 2][slot & 3]; };
  auto end = [this](int slot) { return quads[slot >> 2][(slot + 1) & 3]; };
  const int slots = 4 * static_cast<int>(quads.size());
  link_offsets_.assign(point_count + 1, 0);
  for (int e = 0; e < slots; ++e) ++link_offsets_[start(e) + 1];
  for (int p = 0; p < point_count; ++p) link_offsets_[p + 1] += link_offsets_[p];
  link_edges_.resize(slots);
  for (int e = 0; e < slots; ++e) link_edges_[link_offsets_[start(e)]++] = e;
  for (int p = point_count; p > 0; --p) link_offsets_[p] = link_offsets_[p - 1];  // back to starts
  link_offsets_[0] = 0;
  across.assign(quads.size(), std::array<int, 4>{-1, -1, -1, -1});
  for (int e = 0; e < slots; ++e) {
    const int a = start(e), b = end(e);
    for (int t = link_offsets_[b]; t < link_offsets_[b + 1]; ++t) {
      const int twin = link_edges_[t];
      if (end(twin) == a) {
        across[e >> 2][e & 3] = twin;
        break;
      }
    }
  }
}

int VertexRing::slot_of_face(int quad) const {
  auto it = std::find(faces.begin(), faces.end(), quad);
  return it == faces.end() ? -1 : static_cast<int>(it - faces.begin());
}

namespace {

// Steps clockwise around the vertex at corner k of quad q: to the quad across its out-edge k.
// Returns false at the surface boundary or at a cut-off edge (`cut` tells which).
bool step_clockwise(const LocalMesh& m, int& q, int& k, bool& cut) {
  const int twin = m.across[q][k];
  if (twin < 0) {
    cut = !m.boundary[q][k];
    return false;
  }
  q = twin >> 2;
  k = ((twin & 3) + 1) & 3;
  return true;
}

// Steps counter-clockwise: to the quad across the in-edge (k-1) of quad q.
bool step_counter_clockwise(const LocalMesh& m, int& q, int& k, bool& cut) {
  const int in_edge = (k + 3) & 3;
  const int twin = m.across[q][in_edge];
  if (twin < 0) {
    cut = !m.boundary[q][in_edge];
    return false;
  }
  q = twin >> 2;
  k = twin & 3;
  return true;
}

}  // namespace

bool collect_ring(const LocalMesh& m, int quad, int corner, VertexRing& ring) {
  ring.vertex = m.quads[quad][corner];
  ring.edges.clear();
  ring.diagonals.clear();
  ring.faces.clear();
  ring.corner.clear();
  ring.sharpness.clear();
  ring.crease = m.point_crease[ring.vertex];

  // Find the first face counter-clockwise: the start face itself for an interior vertex, the
  // face behind the leading boundary edge otherwise.
  int q = quad, k = corner;
  bool cut = false;
  ring.boundary = false;
  for (int steps = 0;; ++steps) {
    if (steps > kMaxValence) return false;
    int nq = q, nk = k;
    if (!step_clockwise(m, nq, nk, cut)) {
      if (cut) return false;
      ring.boundary = true;
      break;
    }
    q = nq;
    k = nk;
    if (q == quad && k == corner) break;  // came round: interior vertex
  }

  const int first_q = q, first_k = k;
  for (;;) {
    if (ring.face_count() >= kMaxValence) return false;
    const auto& f = m.quads[q];
    ring.edges.push_back(f[(k + 1) & 3]);
    ring.diagonals.push_back(f[(k + 2) & 3]);
    ring.faces.push_back(q);
    ring.corner.push_back(k);
    ring.sharpness.push_back(m.sharpness[q][k]);
    const int last_neighbour = f[(k + 3) & 3];
    const float last_sharpness = m.sharpness[q][(k + 3) & 3];
    if (!step_counter_clockwise(m, q, k, cut)) {
      if (cut || !ring.boundary) return false;
      ring.edges.push_back(last_neighbour);  // the trailing boundary edge
      ring.sharpness.push_back(last_sharpness);
      return true;
    }
    if (q == first_q && k == first_k) return !ring.boundary;
  }
}

bool has_creases(const VertexRing& ring, BoundaryMode mode) {
  const int n = static_cast<int>(ring.sharpness.size());
  for (int i = 0; i < n; ++i) {
    const bool on_boundary = ring.boundary && (i == 0 || i == n - 1);
    if (!on_boundary && is_sharp(ring.sharpness[i])) return true;
  }
  if (!is_sharp(ring.crease.vertex)) return false;
  return !(is_sharp_corner(ring, mode) && is_infinite(ring.crease.vertex));
}

bool is_regular_corner(const VertexRing& ring, BoundaryMode mode) {
  if (has_creases(ring, mode)) return false;
  if (!ring.boundary) return ring.face_count() == 4;
  return ring.face_count() == 2 || is_sharp_corner(ring, mode);
}

}  // namespace fdtess
