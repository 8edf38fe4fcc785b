#pragma once
// Four rows of samples, positions and normals, of up to kMaxSamples each: where the emitters
// that forward-difference four rows at a time (WholePatchEmitter, and FaceEmitter through
// RowSlots) keep the rows ahead while the first goes out. A worker emits one face at a time, so
// one set serves both. It is allocated with the worker, 192 KiB whatever the depth, so the heap
// is the same at every depth; its pages are left untouched until rows are written, so a run
// that writes only short rows is resident only for those.
#include <cstddef>
#include <memory>
#include <new>

#include "tess/row_kernel.h"

namespace fdtess {

class FourRowBuffers {
 public:
  static constexpr int kMaxSamples = 1025;  // rows of lattices up to depth 10
  static constexpr std::size_t kStride = kMaxSamples + kRowKernelSlack;

  // Storage only, no values: operator new creates the Vec3r objects without writing them.
  FourRowBuffers() : storage_(static_cast<Vec3r*>(::operator new(8 * kStride * sizeof(Vec3r)))) {}

  Vec3r* positions(int r) { return storage_.get() + static_cast<std::size_t>(r) * kStride; }
  Vec3r* normals(int r) { return storage_.get() + static_cast<std::size_t>(4 + r) * kStride; }

 private:
  struct Release {
    void operator()(Vec3r* p) const { ::operator delete(p); }
  };
  std::unique_ptr<Vec3r, Release> storage_;
};

}  // namespace fdtess
