#pragma once
// Four rows of samples, positions and normals, as long as a row of the deepest lattice
// (kMaxDepth): where the emitters that forward-difference four rows at a time (WholePatchEmitter,
// and FaceEmitter through RowSlots) keep the rows ahead while the first goes out. A worker emits
// one face at a time, so one set serves both.
//
// A set is 768 KiB whatever the depth, and only the pages that rows are written to become
// resident (49 KiB at depth 8, 768 KiB at depth 12). Sets are mapped on their own, on small
// pages, and kept in a pool for the next worker, never unmapped:
// - taken from the program's allocator, whose segments are on huge pages (cli/allocator.cpp),
//   the first rows written made 2 MiB resident at once (the 200,934-face sphere peaked 1.9 MiB
//   higher at depths 4 and 5);
// - mapped afresh for each worker, every worker paid about 9 page faults for its first rows
//   (bench/tessellate, a worker per pass: the torus at depth 2 took 0.204 ms a pass, not 0.116).
// The pool holds at most as many sets as there were workers at once. Under AddressSanitizer the
// sets come from the heap instead, where the sanitizer watches their bounds.
#include <cstddef>

#include "tess/face_plan.h"
#include "tess/row_kernel.h"

namespace fdtess {

class FourRowBuffers {
 public:
  static constexpr int kMaxSamples = (1 << kMaxDepth) + 1;
  static constexpr std::size_t kStride = kMaxSamples + kRowKernelSlack;

  FourRowBuffers();   // takes a set from the pool, or maps one
  ~FourRowBuffers();  // gives it back
  FourRowBuffers(const FourRowBuffers&) = delete;
  FourRowBuffers& operator=(const FourRowBuffers&) = delete;

  Vec3r* positions(int r) { return storage_ + static_cast<std::size_t>(r) * kStride; }
  Vec3r* normals(int r) { return storage_ + static_cast<std::size_t>(4 + r) * kStride; }

 private:
  Vec3r* storage_;
};

}  // namespace fdtess
