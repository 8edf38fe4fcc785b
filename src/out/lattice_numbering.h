#pragma once
// Welding without a hash map (DESIGN.md): every sample of the output lattice gets a global index
// from the topology of the quad mesh alone, so that a sample shared by several faces is written
// once and the index buffer refers to it by formula.
//
// Numbering. A lattice of N quads per side on each face of the quad mesh has, over the mesh,
// V corner samples (the mesh's vertices that have a face), N-1 samples inside each of the E
// edges and (N-1)^2 inside each of the F faces. Each face owns its interior samples plus the
// edges and corners of which it is the first (lowest-numbered) face; a face's owned samples form
// one contiguous block, in the row-major order in which the tessellator emits them (j, then i),
// and the blocks follow in face order. So tessellating the faces in order produces the vertex
// buffer in index order, and a shared sample gets exactly one value: its owner's. A hole face
// counts as absent: it owns nothing, and its edges and corners go to the faces around it.
//
// Frames. Sample (i, j) of face f: i runs from corner 0 to corner 1, j from corner 0 to corner 3
// (QuadMesh::first_halfedge). Edge k of a face runs from corner k to corner k+1; a point at
// parameter t (0..N) from its start is (t, 0), (N, t), (N-t, N), (0, N-t) for k = 0..3. The two
// faces of an edge of an oriented manifold mesh run it in opposite directions, so the point at
// t on one side is the point at N-t on the other.
//
// Parts. A numbering may cover a range of faces [a, b) only, as a self-contained vertex set for
// one primitive of a large output: the samples its faces touch. Those owned by faces in the
// range come in their global order, after a prefix of the ones owned by earlier faces (on the
// seam with earlier parts), which are imported: per such owner face, the border samples it owns
// that the range touches, in its row-major order. Tessellating each importing owner face alone
// gives them the very values the owner gave them in its own part, so parts meet without cracks.
//
// Memory: O(F) for the block offsets, O(V) for the vertex owners, O(faces of the range) for the
// imports; nothing grows with N.
#include <cstdint>
#include <functional>
#include <vector>

#include "subd/quad_mesh.h"
#include "tess/sample_sink.h"  // edge_point

namespace fdtess {

struct FaceRange {
  std::uint32_t first = 0, last = 0;  // [first, last)
  std::uint32_t size() const { return last - first; }
  bool contains(std::uint32_t f) const { return f >= first && f < last; }
};

// Border elements of a face as bits: bit k = corner k, bit 4+k = edge k (its N-1 inner samples).
using ElementBits = std::uint8_t;
constexpr ElementBits corner_bit(int k) { return ElementBits(1u << k); }
constexpr ElementBits edge_bit(int k) { return ElementBits(1u << (4 + k)); }

class LatticeNumbering {
 public:
  // `size` = N >= 1, quads per side of every face's lattice. The whole mesh, or a part of it.
  LatticeNumbering(const QuadMesh& quads, int size);
  LatticeNumbering(const QuadMesh& quads, int size, FaceRange part);

  int size() const { return n_; }
  FaceRange range() const { return range_; }
  std::uint64_t vertex_count() const { return prefix_ + own_count(); }
  std::uint64_t triangle_count() const { return 2ull * emitted_faces_ * n_ * n_; }
  // Whether face f is a hole (QuadMesh::hole): it owns no sample and has no quads.
  bool is_hole(std::uint32_t f) const { return quads_.is_hole(f); }

  // Which samples of one lattice row a face keeps, in three runs: i = 0, the inner samples
  // 0 < i < N, and i = N. Every row has this shape, so a writer copies whole runs instead of
  // asking about each sample.
  struct RowShare {
    bool first = false, inner = false, last = false;
    // Calls run(begin, end) for the kept samples of [begin, end) (i values), run by run.
    template <class Run>
    void for_each_run(int n, int begin, int end, Run&& run) const;
  };
  // The samples of row j that face f owns (none for a hole). Inline: it runs for every span of
  // samples, and out of line GCC returns the three flags through the stack, a store-forwarding
  // stall on every call (measured with perf: a tenth of the vertex pass's time at -j 2).
  RowShare owned_in_row(std::uint32_t f, int j) const {
    return is_hole(f) ? RowShare{} : row_share(ownership(f), true, n_, j);
  }
  // Whether face f (any face of the mesh) owns its sample (i, j): owned_in_row asked about one
  // sample, so that the rule is written once.
  bool owns(std::uint32_t f, int i, int j) const;
  // The samples of row j on the border elements named (never the interior).
  static RowShare elements_in_row(ElementBits elements, int n, int j) { return row_share(elements, false, n, j); }
  // The samples of row j of face f that the numbering's vertex buffer holds: the border
  // elements `lent` of a face it imports from, or (lent 0) what a face of the range owns. The
  // one choice of every writer of the vertex pass; inline like owned_in_row.
  RowShare kept_in_row(std::uint32_t f, ElementBits lent, int j) const {
    return lent ? elements_in_row(lent, n_, j) : owned_in_row(f, j);
  }

  // Samples owned by an earlier face that the part touches: they are indices
  // [first, first + count) of the part, in the owner's row-major order.
  struct Import {
    std::uint32_t face;
    ElementBits elements;  // which of its border elements
    std::uint64_t first;
  };
  const std::vector<Import>& imports() const { return imports_; }

  // The indices of one lattice row, i = 0..N, as four numbers. The inner samples of a row
  // (0 < i < N) are an arithmetic sequence: inside the face they are numbered one after the
  // other; on the face's first or last row they lie on an edge, which runs along a row of its
  // owner (step +1 or -1) or along a column (step: the owner's samples per inner row, either
  // way). Unsigned arithmetic wraps correctly for a falling sequence.
  struct IndexRow {
    std::uint64_t start = 0;  // i = 0
    std::uint64_t inner = 0;  // i = 1, when N > 1
    std::uint64_t step = 0;   // from inner sample i to i + 1
    std::uint64_t end = 0;    // i = N
    std::uint64_t at(int i, int n) const {
      return i == 0 ? start : i == n ? end : inner + static_cast<std::uint64_t>(i - 1) * step;
    }
  };

  // The indices of one face's lattice, for the index buffer: index(i, j) for any sample of a
  // face in the range, shared or not, in O(1) after an O(1) setup per face.
  class FaceIndices {
   public:
    FaceIndices(const LatticeNumbering& numbering, std::uint32_t f);
    std::uint64_t index(int i, int j) const;
    // Row j's indices (index(i, j) for i = 0..N) in O(1), without a lookup: the setup looked up
    // rows 0, 1, 2 and N, and every field of an IndexRow is affine in j for 0 < j < N (each
    // element's samples step evenly along the owner's rows and columns).
    IndexRow row(int j) const;
    // The same row written out, index(i, j) into out[0..N].
    void row(int j, std::uint64_t* out) const;

   private:
    IndexRow looked_up_row(int j) const;  // row(j) from index(), sample by sample
    struct EdgeRef {       // where the samples inside edge k live
      std::uint32_t face;  // the face that owns them
      int edge;            // as that face's edge number
      bool flipped;        // the owner runs the edge the other way (parameter t -> N - t)
    };
    std::uint64_t edge_index(int k, int t) const;  // 0 < t < N
    const LatticeNumbering& numbering_;
    std::uint32_t face_;
    std::uint64_t corner_[4] = {};
    EdgeRef edge_[4] = {};
    IndexRow first_row_, last_row_;       // j = 0 and j = N
    IndexRow inner_row_, inner_row_step_;  // j = 1, and the change from j to j + 1 for 0 < j < N
  };

 private:
  ElementBits ownership(std::uint32_t f) const { return owned_[f]; }
  std::uint64_t own_count() const { return offsets_[range_.last] - offsets_[range_.first]; }
  // The index in this numbering of sample (i, j) of face g, which owns it.
  std::uint64_t index_of_owned(std::uint32_t g, int i, int j) const;
  HalfedgeIndex face_halfedge(std::uint32_t f, int k) const;
  // The face across face f's halfedge h, or none (kNoFace) on the border or at a hole.
  std::uint32_t neighbour(std::uint32_t f, HalfedgeIndex h) const;
  int edge_number(std::uint32_t f, HalfedgeIndex h) const;
  int corner_number(std::uint32_t f, VertexIndex v) const;
  void find_imports();

  // Row j's three runs on the elements `bits`, with the interior's inner samples when `interior`.
  static RowShare row_share(ElementBits bits, bool interior, int n, int j) {
    if (j == 0) return {bool(bits & corner_bit(0)), bool(bits & edge_bit(0)), bool(bits & corner_bit(1))};
    if (j == n) return {bool(bits & corner_bit(3)), bool(bits & edge_bit(2)), bool(bits & corner_bit(2))};
    return {bool(bits & edge_bit(3)), interior, bool(bits & edge_bit(1))};
  }

  const QuadMesh& quads_;
  int n_;
  FaceRange range_;
  std::vector<std::uint64_t> offsets_;       // global block offsets, per face, +1
  std::vector<ElementBits> owned_;           // per face
  std::vector<std::uint32_t> vertex_owner_;  // per vertex of the quad mesh
  std::vector<Import> imports_;              // by face
  std::uint64_t prefix_ = 0;                 // samples imported
  std::uint64_t emitted_faces_ = 0;          // faces of the range that are not holes
};

inline LatticeNumbering::IndexRow LatticeNumbering::FaceIndices::row(int j) const {
  if (j == 0) return first_row_;
  if (j == numbering_.n_) return last_row_;
  const auto rows = static_cast<std::uint64_t>(j - 1);
  const IndexRow& a = inner_row_;
  const IndexRow& d = inner_row_step_;
  return {a.start + rows * d.start, a.inner + rows * d.inner, a.step + rows * d.step, a.end + rows * d.end};
}

template <class Run>
void LatticeNumbering::RowShare::for_each_run(int n, int begin, int end, Run&& run) const {
  if (first && begin == 0) run(0, 1);
  if (inner) {
    const int a = begin > 1 ? begin : 1, b = end < n ? end : n;
    if (a < b) run(a, b);
  }
  if (last && end == n + 1 && begin <= n) run(n, n + 1);
}

// Cuts the faces [0, F) into consecutive ranges, each as long as `fits(vertices, triangles)`
// holds for the counts of that range alone (a range of one face is kept even when it does not
// fit). The counts are exact: those LatticeNumbering(quads, size, range) will have.
std::vector<FaceRange> split_faces(
    const QuadMesh& quads, int size,
    const std::function<bool(std::uint64_t vertices, std::uint64_t triangles)>& fits);

}  // namespace fdtess
