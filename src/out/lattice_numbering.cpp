#include "out/lattice_numbering.h"

#include <algorithm>
#include <bit>
#include <limits>
#include <stdexcept>
#include <string>

namespace fdtess {
namespace {

constexpr std::uint32_t kNoFace = std::numeric_limits<std::uint32_t>::max();

void corner_point(int k, int n, int& i, int& j) { edge_point(k, 0, n, i, j); }

// Counts the samples before (i, j) in row-major order among those of the elements `b` (and of
// the interior when `interior`): row 0 holds corner 0, edge 0 and corner 1; each inner row
// edge 3's sample, the interior's, edge 1's; row N corner 3, edge 2 (in increasing i) and
// corner 2. (i, j) itself must be one of those samples.
std::uint64_t rank(ElementBits b, bool interior, int size, int i, int j) {
  const std::uint64_t n = static_cast<std::uint64_t>(size), m = n - 1, mi = interior ? m : 0;
  auto has = [b](ElementBits bit) -> std::uint64_t { return (b & bit) ? 1 : 0; };
  const std::uint64_t first_row = has(corner_bit(0)) + m * has(edge_bit(0)) + has(corner_bit(1));
  const std::uint64_t inner_row = has(edge_bit(3)) + mi + has(edge_bit(1));
  const std::uint64_t ui = static_cast<std::uint64_t>(i), uj = static_cast<std::uint64_t>(j);
  if (uj == 0) {
    if (ui == 0) return 0;
    return has(corner_bit(0)) + (ui < n ? ui - 1 : m * has(edge_bit(0)));
  }
  if (uj < n) {
    const std::uint64_t base = first_row + (uj - 1) * inner_row;
    if (ui == 0) return base;
    return base + has(edge_bit(3)) + (ui < n ? ui - 1 : mi);
  }
  const std::uint64_t base = first_row + m * inner_row;
  if (ui == 0) return base;
  return base + has(corner_bit(3)) + (ui < n ? ui - 1 : m * has(edge_bit(2)));
}

// Set bits of each 4-bit value. std::popcount is a call into libgcc on the x86-64 baseline
// (no POPCNT instruction), and the numbering counts the elements of every face.
constexpr std::uint8_t kBitsSet[16] = {0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};
static_assert([] {
  for (unsigned v = 0; v < 16; ++v)
    if (kBitsSet[v] != std::popcount(v)) return false;
  return true;
}());

std::uint64_t element_samples(ElementBits b, int size) {
  const std::uint64_t m = static_cast<std::uint64_t>(size) - 1;
  return kBitsSet[b & 0x0F] + m * kBitsSet[b >> 4];
}

}  // namespace

LatticeNumbering::LatticeNumbering(const QuadMesh& quads, int size)
    : LatticeNumbering(quads, size, {0, static_cast<std::uint32_t>(quads.first_halfedge.size())}) {}

LatticeNumbering::LatticeNumbering(const QuadMesh& quads, int size, FaceRange part)
    : quads_(quads), n_(size), range_(part) {
  const std::uint32_t faces = static_cast<std::uint32_t>(quads.first_halfedge.size());
  if (n_ < 1) throw std::logic_error("lattice numbering needs at least one quad per side");
  if (part.last > faces || part.first > part.last)
    throw std::logic_error("lattice numbering: face range past the mesh");
  const std::uint64_t m = static_cast<std::uint64_t>(n_) - 1;
  vertex_owner_.assign(quads.mesh.num_vertices(), kNoFace);
  owned_.assign(faces, 0);
  offsets_.assign(faces + std::size_t{1}, 0);
  for (std::uint32_t f = 0; f < faces; ++f) {
    // A hole owns nothing and touches nothing: its border belongs to its other faces.
    if (quads.is_hole(f)) {
      offsets_[f + 1] = offsets_[f];
      continue;
    }
    if (range_.contains(f)) ++emitted_faces_;
    ElementBits bits = 0;
    for (int k = 0; k < 4; ++k) {
      const HalfedgeIndex h = face_halfedge(f, k);
      std::uint32_t& owner = vertex_owner_[quads.mesh.source(h).idx()];
      if (owner == kNoFace) {
        owner = f;
        bits |= corner_bit(k);
      }
      const std::uint32_t g = neighbour(f, h);
      if (g == f) throw std::logic_error("face " + std::to_string(f) + " is its own neighbour");
      if (g > f) bits |= edge_bit(k);
    }
    owned_[f] = bits;
    offsets_[f + 1] = offsets_[f] + m * m + element_samples(bits, n_);
  }
  if (part.first > 0) find_imports();
}

void LatticeNumbering::find_imports() {
  const SurfaceMesh& mesh = quads_.mesh;
  std::vector<std::pair<std::uint32_t, ElementBits>> wanted;
  for (std::uint32_t f = range_.first; f < range_.last; ++f) {
    if (quads_.is_hole(f)) continue;
    for (int k = 0; k < 4; ++k) {
      const HalfedgeIndex h = face_halfedge(f, k);
      const VertexIndex v = mesh.source(h);
      const std::uint32_t vertex_owner = vertex_owner_[v.idx()];
      if (vertex_owner < range_.first)
        wanted.emplace_back(vertex_owner, corner_bit(corner_number(vertex_owner, v)));
      const std::uint32_t g = neighbour(f, h);
      if (g < range_.first) wanted.emplace_back(g, edge_bit(edge_number(g, mesh.opposite(h))));  // g owns it
    }
  }
  std::sort(wanted.begin(), wanted.end());
  for (const auto& [face, bit] : wanted) {
    if (imports_.empty() || imports_.back().face != face) imports_.push_back({face, 0, 0});
    imports_.back().elements |= bit;
  }
  for (Import& imp : imports_) {
    imp.first = prefix_;
    prefix_ += element_samples(imp.elements, n_);
  }
}

std::uint32_t LatticeNumbering::neighbour(std::uint32_t f, HalfedgeIndex h) const {
  (void)f;
  const HalfedgeIndex o = quads_.mesh.opposite(h);
  if (quads_.mesh.is_border(o)) return kNoFace;
  const auto g = static_cast<std::uint32_t>(quads_.mesh.face(o).idx());
  return quads_.is_hole(g) ? kNoFace : g;
}

HalfedgeIndex LatticeNumbering::face_halfedge(std::uint32_t f, int k) const { return quads_.face_halfedge(f, k); }

int LatticeNumbering::edge_number(std::uint32_t f, HalfedgeIndex h) const {
  const int k = quads_.edge_number(f, h);
  if (k < 0) throw std::logic_error("halfedge is not on face " + std::to_string(f));
  return k;
}

int LatticeNumbering::corner_number(std::uint32_t f, VertexIndex v) const {
  const int k = quads_.corner_number(f, v);
  if (k < 0) throw std::logic_error("vertex is not on face " + std::to_string(f));
  return k;
}


bool LatticeNumbering::owns(std::uint32_t f, int i, int j) const {
  bool kept = false;
  owned_in_row(f, j).for_each_run(n_, i, i + 1, [&](int, int) { kept = true; });
  return kept;
}

std::uint64_t LatticeNumbering::index_of_owned(std::uint32_t g, int i, int j) const {
  if (range_.contains(g))
    return prefix_ + offsets_[g] - offsets_[range_.first] + rank(ownership(g), true, n_, i, j);
  const auto imp = std::lower_bound(imports_.begin(), imports_.end(), g,
                                    [](const Import& a, std::uint32_t face) { return a.face < face; });
  if (imp == imports_.end() || imp->face != g)
    throw std::logic_error("face " + std::to_string(g) + " owns a sample but is not imported");
  return imp->first + rank(imp->elements, false, n_, i, j);
}

LatticeNumbering::FaceIndices::FaceIndices(const LatticeNumbering& numbering, std::uint32_t f)
    : numbering_(numbering), face_(f) {
  const SurfaceMesh& mesh = numbering.quads_.mesh;
  const int n = numbering.n_;
  for (int k = 0; k < 4; ++k) {
    const HalfedgeIndex h = numbering.face_halfedge(f, k);
    const VertexIndex v = mesh.source(h);
    const std::uint32_t g = numbering.vertex_owner_[v.idx()];
    int i = 0, j = 0;
    corner_point(numbering.corner_number(g, v), n, i, j);
    corner_[k] = numbering.index_of_owned(g, i, j);
    if (numbering.ownership(f) & edge_bit(k)) {
      edge_[k] = {f, k, false};
    } else {
      const HalfedgeIndex opposite = mesh.opposite(h);
      const std::uint32_t owner = static_cast<std::uint32_t>(mesh.face(opposite).idx());
      edge_[k] = {owner, numbering.edge_number(owner, opposite), true};
    }
  }
  first_row_ = looked_up_row(0);
  last_row_ = looked_up_row(n);
  if (n > 1) inner_row_ = looked_up_row(1);
  if (n > 2) {
    const IndexRow next = looked_up_row(2);
    inner_row_step_ = {next.start - inner_row_.start, next.inner - inner_row_.inner, next.step - inner_row_.step,
                       next.end - inner_row_.end};
  }
}

std::uint64_t LatticeNumbering::FaceIndices::edge_index(int k, int t) const {
  const EdgeRef& e = edge_[k];
  const int n = numbering_.n_;
  int i = 0, j = 0;
  edge_point(e.edge, e.flipped ? n - t : t, n, i, j);
  return numbering_.index_of_owned(e.face, i, j);
}

std::uint64_t LatticeNumbering::FaceIndices::index(int i, int j) const {
  const int n = numbering_.n_;
  const bool i_in = i > 0 && i < n, j_in = j > 0 && j < n;
  if (i_in && j_in) return numbering_.index_of_owned(face_, i, j);
  if (i_in) return j == 0 ? edge_index(0, i) : edge_index(2, n - i);
  if (j_in) return i == n ? edge_index(1, j) : edge_index(3, n - j);
  return corner_[j == 0 ? (i == 0 ? 0 : 1) : (i == 0 ? 3 : 2)];
}

LatticeNumbering::IndexRow LatticeNumbering::FaceIndices::looked_up_row(int j) const {
  const int n = numbering_.n_;
  IndexRow row;
  row.start = index(0, j);
  row.end = index(n, j);
  if (n > 1) row.inner = index(1, j);
  if (n > 2) row.step = index(2, j) - row.inner;
  return row;
}

void LatticeNumbering::FaceIndices::row(int j, std::uint64_t* out) const {
  const int n = numbering_.n_;
  const IndexRow r = row(j);
  out[0] = r.start;
  for (int i = 1; i < n; ++i) out[i] = r.inner + static_cast<std::uint64_t>(i - 1) * r.step;
  out[n] = r.end;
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
  auto added = [&](std::uint32_t f, std::uint32_t first) -> std::uint64_t {
    if (quads.is_hole(f)) return 0;
    std::uint64_t count = m * m;
    HalfedgeIndex h = quads.first_halfedge[f];
    for (int k = 0; k < 4; ++k, h = mesh.next(h)) {
      if (mark[mesh.source(h).idx()] != first) ++count;
      const HalfedgeIndex o = mesh.opposite(h);
      const bool shared = !mesh.is_border(o) && !quads.is_hole(mesh.face(o).idx()) &&
                          mesh.face(o).idx() >= first && mesh.face(o).idx() < f;
      if (!shared) count += m;
    }
    return count;
  };
  std::vector<FaceRange> ranges;
  std::uint32_t first = 0;
  std::uint64_t vertices = 0, triangles = 0;
  for (std::uint32_t f = 0; f < faces; ++f) {
    std::uint64_t count = added(f, first);
    const std::uint64_t tris = quads.is_hole(f) ? 0 : face_triangles;
    if (f > first && !fits(vertices + count, triangles + tris)) {
      ranges.push_back({first, f});
      first = f;
      vertices = triangles = 0;
      count = added(f, first);
    }
    HalfedgeIndex h = quads.first_halfedge[f];
    if (!quads.is_hole(f))
      for (int k = 0; k < 4; ++k, h = mesh.next(h)) mark[mesh.source(h).idx()] = first;
    vertices += count;
    triangles += tris;
  }
  if (faces > first) ranges.push_back({first, faces});
  return ranges;
}

}  // namespace fdtess
