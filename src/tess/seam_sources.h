#pragma once
// Where the two sides of a UV seam get their positions. A sample on a seam is written once per
// side (the output is welded by the UV mesh), but both copies must carry the same position and
// normal to the bit, or the surface cracks. So the face that owns the sample in the position
// mesh (the first face to touch it) computes it, and every other face that writes a copy
// takes that face's value instead of its own: it tessellates the few rows of the owner that
// hold the shared edge or corner (tessellating a face alone gives exactly the values it gives
// in a whole run). Faces away from seams borrow nothing and pay nothing.
#include <cstdint>
#include <vector>

#include "subd/quad_mesh.h"

namespace fdtess {

struct BorrowedElement {
  std::uint32_t owner = 0;  // the face whose value is taken
  int element = 0;          // its corner (0..3) or edge (4..7) that coincides with ours
};

struct FaceBorrows {
  std::uint8_t elements = 0;  // bit k: corner k, bit 4+k: edge k of this face borrows
  BorrowedElement from[8];
};

class SeamSources {
 public:
  SeamSources() = default;
  // `positions`: the quad mesh; `uvs`: the same faces cut open along the UV seams.
  SeamSources(const QuadMesh& positions, const QuadMesh& uvs);
  // Null for a face that writes only values it computes itself.
  const FaceBorrows* of(std::uint32_t face) const {
    return face < index_.size() && index_[face] != kNone ? &borrows_[index_[face]] : nullptr;
  }

 private:
  static constexpr std::uint32_t kNone = UINT32_MAX;
  std::vector<std::uint32_t> index_;  // per face, into borrows_
  std::vector<FaceBorrows> borrows_;
};

}  // namespace fdtess
