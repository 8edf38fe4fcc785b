#include "out/lattice_numbering.h"

#include <limits>
#include <stdexcept>
#include <string>

namespace fdtess {
namespace {

constexpr std::uint32_t kNoFace = std::numeric_limits<std::uint32_t>::max();

constexpr std::uint8_t corner_bit(int k) { return std::uint8_t(1u << k); }
constexpr std::uint8_t edge_bit(int k) { return std::uint8_t(1u << (4 + k)); }

void corner_point(int k, int n, int& i, int& j) { edge_point(k, 0, n, i, j); }

}  // namespace

LatticeNumbering::LatticeNumbering(const QuadMesh& quads, int size)
    : LatticeNumbering(quads, size, {0, static_cast<std::uint32_t>(quads.first_halfedge.size())}) {}

LatticeNumbering::LatticeNumbering(const QuadMesh& quads, int size, FaceRange range)
    : quads_(quads), n_(size), range_(range) {
  if (n_ < 1) throw std::logic_error("lattice numbering needs at least one quad per side");
  if (range.last > quads.first_halfedge.size() || range.first > range.last)
    throw std::logic_error("lattice numbering: face range past the mesh");
  const std::uint64_t m = static_cast<std::uint64_t>(n_) - 1;
  vertex_owner_.assign(quads.mesh.num_vertices(), kNoFace);
  owned_.assign(range.size(), 0);
  offsets_.assign(range.size() + 1, 0);
  for (std::uint32_t f = range.first; f < range.last; ++f) {
    std::uint8_t bits = 0;
    for (int k = 0; k < 4; ++k) {
      const HalfedgeIndex h = face_halfedge(f, k);
      std::uint32_t& owner = vertex_owner_[quads.mesh.source(h).idx()];
      if (owner == kNoFace) {
        owner = f;
        bits |= corner_bit(k);
      }
      std::uint32_t g = kNoFace;
      if (!in_range_face(quads.mesh.opposite(h), g) || g > f) bits |= edge_bit(k);
      if (g == f) throw std::logic_error("face " + std::to_string(f) + " is its own neighbour");
    }
    owned_[f - range.first] = bits;
    std::uint64_t count = m * m;
    for (int k = 0; k < 4; ++k) count += ((bits & corner_bit(k)) ? 1 : 0) + ((bits & edge_bit(k)) ? m : 0);
    offsets_[f - range.first + 1] = offsets_[f - range.first] + count;
  }
}

bool LatticeNumbering::in_range_face(HalfedgeIndex h, std::uint32_t& face) const {
  if (quads_.mesh.is_border(h)) return false;
  const std::uint32_t g = static_cast<std::uint32_t>(quads_.mesh.face(h).idx());
  if (!range_.contains(g)) return false;
  face = g;
  return true;
}

HalfedgeIndex LatticeNumbering::face_halfedge(std::uint32_t f, int k) const {
  HalfedgeIndex h = quads_.first_halfedge[f];
  for (int s = 0; s < k; ++s) h = quads_.mesh.next(h);
  return h;
}

int LatticeNumbering::edge_number(std::uint32_t f, HalfedgeIndex h) const {
  for (int k = 0; k < 4; ++k)
    if (face_halfedge(f, k) == h) return k;
  throw std::logic_error("halfedge is not on face " + std::to_string(f));
}

bool LatticeNumbering::owns(std::uint32_t f, int i, int j) const {
  const std::uint8_t bits = ownership(f);
  const int n = n_;
  const bool i_in = i > 0 && i < n, j_in = j > 0 && j < n;
  if (i_in && j_in) return true;
  if (j_in) return bits & edge_bit(i == 0 ? 3 : 1);
  if (i_in) return bits & edge_bit(j == 0 ? 0 : 2);
  const int corner = j == 0 ? (i == 0 ? 0 : 1) : (i == 0 ? 3 : 2);
  return bits & corner_bit(corner);
}

// Counts the owned samples before (i, j) in row-major order: row 0 holds corner 0, edge 0 and
// corner 1; each inner row edge 3's sample, the interior, edge 1's sample; row N corner 3,
// edge 2 (reversed, as rows run in increasing i) and corner 2.
std::uint64_t LatticeNumbering::rank(std::uint32_t f, int i, int j) const {
  const std::uint8_t b = ownership(f);
  const std::uint64_t n = static_cast<std::uint64_t>(n_), m = n - 1;
  auto has = [b](std::uint8_t bit) -> std::uint64_t { return (b & bit) ? 1 : 0; };
  const std::uint64_t first_row = has(corner_bit(0)) + m * has(edge_bit(0)) + has(corner_bit(1));
  const std::uint64_t inner_row = has(edge_bit(3)) + m + has(edge_bit(1));
  const std::uint64_t ui = static_cast<std::uint64_t>(i);
  if (j == 0) {
    if (i == 0) return 0;
    return has(corner_bit(0)) + (ui < n ? ui - 1 : m * has(edge_bit(0)));
  }
  if (static_cast<std::uint64_t>(j) < n) {
    const std::uint64_t base = first_row + (static_cast<std::uint64_t>(j) - 1) * inner_row;
    if (i == 0) return base;
    return base + has(edge_bit(3)) + (ui < n ? ui - 1 : m);
  }
  const std::uint64_t base = first_row + m * inner_row;
  if (i == 0) return base;
  return base + has(corner_bit(3)) + (ui < n ? ui - 1 : m * has(edge_bit(2)));
}

LatticeNumbering::FaceIndices::FaceIndices(const LatticeNumbering& numbering, std::uint32_t f)
    : numbering_(numbering), face_(f) {
  const SurfaceMesh& mesh = numbering.quads_.mesh;
  const int n = numbering.n_;
  const std::uint8_t bits = numbering.ownership(f);
  for (int k = 0; k < 4; ++k) {
    const HalfedgeIndex h = numbering.face_halfedge(f, k);
    const VertexIndex v = mesh.source(h);
    const std::uint32_t g = numbering.vertex_owner_[v.idx()];
    int corner = 0;
    while (mesh.source(numbering.face_halfedge(g, corner)) != v) ++corner;
    int i = 0, j = 0;
    corner_point(corner, n, i, j);
    corner_[k] = numbering.block_offset(g) + numbering.rank(g, i, j);

    if (bits & edge_bit(k)) {
      edge_[k] = {f, k, false};
    } else {
      const HalfedgeIndex opposite = mesh.opposite(h);
      const std::uint32_t g_edge = static_cast<std::uint32_t>(mesh.face(opposite).idx());
      edge_[k] = {g_edge, numbering.edge_number(g_edge, opposite), true};
    }
  }
}

std::uint64_t LatticeNumbering::FaceIndices::edge_index(int k, int t) const {
  const EdgeRef& e = edge_[k];
  const int n = numbering_.n_;
  int i = 0, j = 0;
  edge_point(e.edge, e.flipped ? n - t : t, n, i, j);
  return numbering_.block_offset(e.face) + numbering_.rank(e.face, i, j);
}

std::uint64_t LatticeNumbering::FaceIndices::index(int i, int j) const {
  const int n = numbering_.n_;
  const bool i_in = i > 0 && i < n, j_in = j > 0 && j < n;
  if (i_in && j_in) return numbering_.block_offset(face_) + numbering_.rank(face_, i, j);
  if (i_in) return j == 0 ? edge_index(0, i) : edge_index(2, n - i);
  if (j_in) return i == n ? edge_index(1, j) : edge_index(3, n - j);
  return corner_[j == 0 ? (i == 0 ? 0 : 1) : (i == 0 ? 3 : 2)];
}

std::vector<FaceRange> split_faces(
    const QuadMesh& quads, int size,
    const std::function<bool(std::uint64_t vertices, std::uint64_t triangles)>& fits) {
  const SurfaceMesh& mesh = quads.mesh;
  const std::uint32_t faces = static_cast<std::uint32_t>(quads.first_halfedge.size());
  const std::uint64_t m = static_cast<std::uint64_t>(size) - 1;
  const std::uint64_t face_triangles = 2ull * size * size;
  // mark[v]: the first face of the range that last touched vertex v, which names the range.
  std::vector<std::uint32_t> mark(mesh.num_vertices(), kNoFace);
  // The samples face f adds to the range that starts at `first`: the rule of LatticeNumbering.
  auto added = [&](std::uint32_t f, std::uint32_t first) {
    std::uint64_t count = m * m;
    HalfedgeIndex h = quads.first_halfedge[f];
    for (int k = 0; k < 4; ++k, h = mesh.next(h)) {
      if (mark[mesh.source(h).idx()] != first) ++count;
      const HalfedgeIndex o = mesh.opposite(h);
      const bool shared = !mesh.is_border(o) && mesh.face(o).idx() >= first && mesh.face(o).idx() < f;
      if (!shared) count += m;
    }
    return count;
  };
  std::vector<FaceRange> ranges;
  std::uint32_t first = 0;
  std::uint64_t vertices = 0, triangles = 0;
  for (std::uint32_t f = 0; f < faces; ++f) {
    std::uint64_t count = added(f, first);
    if (f > first && !fits(vertices + count, triangles + face_triangles)) {
      ranges.push_back({first, f});
      first = f;
      vertices = triangles = 0;
      count = added(f, first);
    }
    HalfedgeIndex h = quads.first_halfedge[f];
    for (int k = 0; k < 4; ++k, h = mesh.next(h)) mark[mesh.source(h).idx()] = first;
    vertices += count;
    triangles += face_triangles;
  }
  if (faces > first) ranges.push_back({first, faces});
  return ranges;
}

}  // namespace fdtess
