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
// buffer in index order, and a shared sample gets exactly one value: its owner's.
//
// Frames. Sample (i, j) of face f: i runs from corner 0 to corner 1, j from corner 0 to corner 3
// (QuadMesh::first_halfedge). Edge k of a face runs from corner k to corner k+1; a point at
// parameter t (0..N) from its start is (t, 0), (N, t), (N-t, N), (0, N-t) for k = 0..3. The two
// faces of an edge of an oriented manifold mesh run it in opposite directions, so the point at
// t on one side is the point at N-t on the other.
//
// A numbering may cover a range of faces only: then faces outside it do not exist for it (they
// own nothing and are nobody's neighbour), which is how a large output is cut into parts.
// Memory: O(F) for the block offsets plus O(V) for the vertex owners; nothing grows with N.
#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "subd/quad_mesh.h"

namespace fdtess {

struct FaceRange {
  std::uint32_t first = 0, last = 0;  // [first, last)
  std::uint32_t size() const { return last - first; }
  bool contains(std::uint32_t f) const { return f >= first && f < last; }
};

class LatticeNumbering {
 public:
  // `size` = N >= 1, quads per side of every face's lattice. Faces outside `range` are ignored.
  LatticeNumbering(const QuadMesh& quads, int size, FaceRange range);
  LatticeNumbering(const QuadMesh& quads, int size);  // all faces

  int size() const { return n_; }
  FaceRange range() const { return range_; }
  std::uint64_t vertex_count() const { return offsets_.back(); }
  std::uint64_t triangle_count() const { return 2ull * range_.size() * n_ * n_; }
  // First index of face f's block, and how many samples it owns (f in the range).
  std::uint64_t block_offset(std::uint32_t f) const { return offsets_[f - range_.first]; }
  std::uint64_t block_size(std::uint32_t f) const {
    return offsets_[f - range_.first + 1] - offsets_[f - range_.first];
  }

  // Which of face f's samples it owns: bit k = corner k, bit 4+k = edge k.
  std::uint8_t ownership(std::uint32_t f) const { return owned_[f - range_.first]; }
  bool owns(std::uint32_t f, int i, int j) const;

  // The global indices of one face's lattice, for the index buffer: index(i, j) for any sample
  // of the face, shared or not, in O(1) after an O(1) setup per face.
  class FaceIndices {
   public:
    FaceIndices(const LatticeNumbering& numbering, std::uint32_t f);
    std::uint64_t index(int i, int j) const;

   private:
    struct EdgeRef {      // where the samples inside edge k live
      std::uint32_t face;  // the face that owns them
      int edge;            // as that face's edge number
      bool flipped;        // the owner runs the edge the other way (parameter t -> N - t)
    };
    const LatticeNumbering& numbering_;
    std::uint32_t face_;
    std::array<std::uint64_t, 4> corner_{};
    std::array<EdgeRef, 4> edge_{};
    std::uint64_t edge_index(int k, int t) const;  // 0 < t < N
  };

  // Rank of an owned sample (i, j) within face f's block.
  std::uint64_t rank(std::uint32_t f, int i, int j) const;
  // The halfedge of face f's edge k, and the inverse: which edge of its face a halfedge is.
  HalfedgeIndex face_halfedge(std::uint32_t f, int k) const;
  int edge_number(std::uint32_t f, HalfedgeIndex h) const;

 private:
  bool in_range_face(HalfedgeIndex h, std::uint32_t& face) const;

  const QuadMesh& quads_;
  int n_;
  FaceRange range_;
  std::vector<std::uint64_t> offsets_;     // per face in the range, +1
  std::vector<std::uint8_t> owned_;        // per face in the range
  std::vector<std::uint32_t> vertex_owner_;  // per vertex of the quad mesh
};

// Cuts the faces [0, F) into consecutive ranges, each as long as `fits(vertices, triangles)`
// holds for the welded counts of that range alone (a range of one face is kept even when it does
// not fit). The counts are exact: those LatticeNumbering(quads, size, range) will have.
std::vector<FaceRange> split_faces(
    const QuadMesh& quads, int size,
    const std::function<bool(std::uint64_t vertices, std::uint64_t triangles)>& fits);

// The lattice position of parameter t (0..n) along edge k of a face, in that face's frame.
inline void edge_point(int k, int t, int n, int& i, int& j) {
  switch (k) {
    case 0: i = t, j = 0; break;
    case 1: i = n, j = t; break;
    case 2: i = n - t, j = n; break;
    default: i = 0, j = n - t; break;
  }
}

}  // namespace fdtess
