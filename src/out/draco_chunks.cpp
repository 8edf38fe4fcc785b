#include "out/draco_chunks.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace fdtess {
namespace {

// A sample of the band's face that another face owns: where it lies in the owner's lattice,
// and where it goes in the chunk.
struct Borrowed {
  std::uint32_t owner;
  int i, j;  // in the owner's frame
  std::uint32_t local;
  bool operator<(const Borrowed& o) const {
    return owner != o.owner ? owner < o.owner : j != o.j ? j < o.j : i < o.i;
  }
};

// Ownership by the rule of LatticeNumbering: a corner belongs to the lowest-numbered face
// around its vertex, an edge to the lower-numbered of its two faces (to its only face on the
// boundary).
class BorderOwners {
 public:
  BorderOwners(const QuadMesh& quads, int n) : quads_(quads), n_(n) {}

  // Appends the borrowed sample (i, j) of face f, on corner k, if another face owns it.
  void corner(std::uint32_t f, int k, std::uint32_t local, std::vector<Borrowed>& out) const {
    const SurfaceMesh& mesh = quads_.mesh;
    const VertexIndex v = mesh.source(quads_.face_halfedge(f, k));
    std::uint32_t owner = f;
    const HalfedgeIndex start = mesh.halfedge(v);  // a halfedge into v
    HalfedgeIndex h = start;
    do {
      if (!mesh.is_border(h)) owner = std::min(owner, static_cast<std::uint32_t>(mesh.face(h).idx()));
      h = mesh.opposite(mesh.next(h));
    } while (h != start);
    if (owner == f) return;
    for (int c = 0; c < 4; ++c) {
      if (mesh.source(quads_.face_halfedge(owner, c)) != v) continue;
      int i = 0, j = 0;
      edge_point(c, 0, n_, i, j);
      out.push_back({owner, i, j, local});
      return;
    }
    throw std::logic_error("vertex is not on its owner face " + std::to_string(owner));
  }

  // Appends the borrowed sample at parameter t (0 < t < N) of edge k of face f, if another
  // face owns the edge.
  void edge(std::uint32_t f, int k, int t, std::uint32_t local, std::vector<Borrowed>& out) const {
    const SurfaceMesh& mesh = quads_.mesh;
    const HalfedgeIndex o = mesh.opposite(quads_.face_halfedge(f, k));
    if (mesh.is_border(o)) return;
    const std::uint32_t g = static_cast<std::uint32_t>(mesh.face(o).idx());
    if (g >= f) return;
    for (int e = 0; e < 4; ++e) {
      if (quads_.face_halfedge(g, e) != o) continue;
      int i = 0, j = 0;
      edge_point(e, n_ - t, n_, i, j);  // the owner runs the edge the other way
      out.push_back({g, i, j, local});
      return;
    }
    throw std::logic_error("edge is not on its owner face " + std::to_string(g));
  }

 private:
  const QuadMesh& quads_;
  int n_;
};

// Writes samples of rows into the chunk: every sample of the band's own face, or only the
// borrowed ones (sorted by row, then i) of an owner face.
class BandSink : public SampleSink {
 public:
  BandSink(ChunkMesh& out, int n, int row_first) : out_(out), n_(n), row_first_(row_first) {}
  void take_all() { all_ = true; }
  void take(std::span<const Borrowed> borrowed) { all_ = false, borrowed_ = borrowed, next_ = 0; }

  void samples(const SampleSpan& s) override {
    if (all_) {
      const std::size_t base = static_cast<std::size_t>(s.row - row_first_) * (n_ + 1);
      for (int k = 0; k < s.count; ++k) put(base + s.first + k, s, k);
      return;
    }
    while (next_ < borrowed_.size() && borrowed_[next_].j == s.row &&
           borrowed_[next_].i < s.first + s.count) {
      const Borrowed& b = borrowed_[next_++];
      if (b.i < s.first) throw std::logic_error("borrowed sample missed");
      put(b.local, s, b.i - s.first);
    }
  }
  bool all_taken() const { return next_ == borrowed_.size(); }

 private:
  // As the vertex pass does, for glTF.
  void put(std::size_t at, const SampleSpan& s, int k) {
    out_.vertices[at] = float_vertex(s, k, UvOrigin::kTop);
  }
  ChunkMesh& out_;
  int n_, row_first_;
  bool all_ = true;
  std::span<const Borrowed> borrowed_;
  std::size_t next_ = 0;
};

// The samples of the band that its face does not own, with their owners' coordinates.
std::vector<Borrowed> borrowed_samples(const Tessellator& tessellator, const ChunkPlan& plan) {
  const int n = tessellator.lattice_size(), r0 = plan.rows_first, r1 = plan.rows_last;
  const std::uint32_t f = plan.faces.first;
  const BorderOwners owners(tessellator.welding_mesh(), n);
  auto local = [&](int i, int j) { return static_cast<std::uint32_t>((j - r0) * (n + 1) + i); };
  std::vector<Borrowed> b;
  if (r0 == 0) {
    owners.corner(f, 0, local(0, 0), b);
    owners.corner(f, 1, local(n, 0), b);
    for (int i = 1; i < n; ++i) owners.edge(f, 0, i, local(i, 0), b);
  }
  if (r1 == n) {
    owners.corner(f, 2, local(n, n), b);
    owners.corner(f, 3, local(0, n), b);
    for (int i = 1; i < n; ++i) owners.edge(f, 2, n - i, local(i, n), b);
  }
  for (int j = std::max(r0, 1); j <= std::min(r1, n - 1); ++j) {
    owners.edge(f, 1, j, local(n, j), b);
    owners.edge(f, 3, n - j, local(0, j), b);
  }
  std::sort(b.begin(), b.end());
  return b;
}

void build_band(const Tessellator& tessellator, const ChunkPlan& plan, ChunkMesh& out,
                const std::function<bool()>& cancelled) {
  const int n = tessellator.lattice_size(), r0 = plan.rows_first, r1 = plan.rows_last;
  out.vertices.resize(static_cast<std::size_t>(r1 - r0 + 1) * (n + 1));
  TessellationWorker worker(tessellator);
  BandSink sink(out, n, r0);
  check_cancelled(cancelled);
  sink.take_all();
  worker.run_rows(sink, plan.faces.first, r0, r1 + 1);
  // Then the owners' values over the face's own for the samples it does not own.
  const std::vector<Borrowed> borrowed = borrowed_samples(tessellator, plan);
  for (std::size_t a = 0, b = 0; a < borrowed.size(); a = b) {
    while (b < borrowed.size() && borrowed[b].owner == borrowed[a].owner) ++b;
    check_cancelled(cancelled);
    int j_min = n, j_max = 0;
    for (std::size_t k = a; k < b; ++k) j_min = std::min(j_min, borrowed[k].j), j_max = std::max(j_max, borrowed[k].j);
    sink.take(std::span(borrowed).subspan(a, b - a));
    worker.run_rows(sink, borrowed[a].owner, j_min, j_max + 1);
    if (!sink.all_taken()) throw std::logic_error("owner face did not give every borrowed sample");
  }
  const std::uint32_t row = static_cast<std::uint32_t>(n + 1);
  for (int j = 0; j < r1 - r0; ++j) {
    for (int i = 0; i < n; ++i) {
      const std::uint32_t a = j * row + i, b = a + 1, c = b + row, d = a + row;
      out.indices.insert(out.indices.end(), {a, b, c, a, c, d});
    }
  }
}

class AppendingWriter : public VertexWriter {
 public:
  explicit AppendingWriter(std::vector<FloatVertex>& out) : out_(out) {}
  void vertices(std::span<const FloatVertex> run) override { out_.insert(out_.end(), run.begin(), run.end()); }
  UvOrigin uv_origin() const override { return UvOrigin::kTop; }

 private:
  std::vector<FloatVertex>& out_;
};

}  // namespace

std::vector<ChunkPlan> plan_chunks(const Tessellator& tessellator, std::uint64_t max_vertices) {
  const QuadMesh& quads = tessellator.welding_mesh();
  const int n = tessellator.lattice_size();
  const std::uint64_t row = static_cast<std::uint64_t>(n) + 1;
  if (max_vertices < 2 * row) throw std::logic_error("chunk smaller than two lattice rows");
  std::vector<ChunkPlan> plans;
  const auto ranges = split_faces(quads, n, [max_vertices](std::uint64_t vertices, std::uint64_t) {
    return vertices <= max_vertices;
  });
  for (const FaceRange& range : ranges) {
    if (range.size() == 1 && quads.is_hole(range.first)) continue;  // nothing to write
    if (range.size() == 1 && row * row > max_vertices) {
      const int rows = static_cast<int>(max_vertices / row - 1);  // quad rows a band
      for (int r = 0; r < n; r += rows) {
        ChunkPlan p{range, r, std::min(n, r + rows)};
        p.vertices = static_cast<std::uint64_t>(p.rows_last - r + 1) * row;
        p.triangles = 2ull * static_cast<std::uint64_t>(p.rows_last - r) * n;
        plans.push_back(p);
      }
      continue;
    }
    const LatticeNumbering numbering(quads, n, range);
    if (numbering.triangle_count() == 0) continue;  // holes only
    plans.push_back({range, 0, 0, numbering.vertex_count(), numbering.triangle_count()});
  }
  return plans;
}

void build_chunk(const Tessellator& tessellator, const ChunkPlan& plan, ChunkMesh& out,
                 const std::function<bool()>& cancelled) {
  out.vertices.clear();
  out.indices.clear();
  out.uvs = tessellator.has_uvs();
  out.vertices.reserve(plan.vertices);
  out.indices.reserve(3 * plan.triangles);
  if (plan.band()) {
    build_band(tessellator, plan, out, cancelled);
  } else {
    const LatticeNumbering numbering(tessellator.welding_mesh(), tessellator.lattice_size(), plan.faces);
    AppendingWriter writer(out.vertices);
    run_vertex_pass(tessellator, numbering, writer, cancelled);
    for_each_quad(numbering, cancelled, [&](std::uint64_t a, std::uint64_t b, std::uint64_t c, std::uint64_t d) {
      const auto ua = static_cast<std::uint32_t>(a), ub = static_cast<std::uint32_t>(b),
                 uc = static_cast<std::uint32_t>(c), ud = static_cast<std::uint32_t>(d);
      out.indices.insert(out.indices.end(), {ua, ub, uc, ua, uc, ud});
    });
  }
  if (out.vertices.size() != plan.vertices || out.indices.size() != 3 * plan.triangles)
    throw std::logic_error("chunk differs from its plan");
}

}  // namespace fdtess
