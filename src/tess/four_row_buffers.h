#pragma once
// Four rows of samples, positions and normals, as long as a row of the deepest lattice
// (kMaxDepth): where the emitters that forward-difference four rows at a time (WholePatchEmitter,
// and FaceEmitter through RowSlots) keep the rows ahead while the first goes out. A worker emits
// one face at a time, so one set serves both. It is made with the worker, 768 KiB whatever the
// depth, so what it takes does not depend on the depth, and only the pages that rows are
// written to become resident (49 KiB at depth 8, 768 KiB at depth 12).
//
// It is mapped on its own, on small pages: taken from the allocator, whose segments are on
// huge pages in the program (cli/allocator.cpp), the first rows written made 2 MiB resident at
// once (the 200,934-face sphere peaked 2 MiB higher at depths 4 and 5). Under AddressSanitizer
// it comes from the heap instead, where the sanitizer watches its bounds.
#if !defined(__SANITIZE_ADDRESS__)
#include <sys/mman.h>
#endif

#include <cstddef>
#include <new>

#include "tess/face_plan.h"
#include "tess/row_kernel.h"

namespace fdtess {

class FourRowBuffers {
 public:
  static constexpr int kMaxSamples = (1 << kMaxDepth) + 1;
  static constexpr std::size_t kStride = kMaxSamples + kRowKernelSlack;

  FourRowBuffers() : storage_(static_cast<Vec3r*>(allocate())) {}
  ~FourRowBuffers() { release(storage_); }
  FourRowBuffers(const FourRowBuffers&) = delete;
  FourRowBuffers& operator=(const FourRowBuffers&) = delete;

  Vec3r* positions(int r) { return storage_ + static_cast<std::size_t>(r) * kStride; }
  Vec3r* normals(int r) { return storage_ + static_cast<std::size_t>(4 + r) * kStride; }

 private:
  static constexpr std::size_t kBytes = 8 * kStride * sizeof(Vec3r);

  // Storage only, no values: a row's Vec3r are made by writing them.
  static void* allocate() {
#if defined(__SANITIZE_ADDRESS__)
    return ::operator new(kBytes);
#else
    void* p = mmap(nullptr, kBytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED) throw std::bad_alloc();
    madvise(p, kBytes, MADV_NOHUGEPAGE);  // a hint: where it is refused, the pages stay as they are
    return p;
#endif
  }
  static void release(void* p) {
#if defined(__SANITIZE_ADDRESS__)
    ::operator delete(p);
#else
    munmap(p, kBytes);
#endif
  }

  Vec3r* storage_;
};

}  // namespace fdtess
