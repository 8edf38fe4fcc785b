// The tessellator's heap use does not grow with the depth: every allocation it makes while
// tessellating is counted, and the peak above the starting point is the same at depth 2 and
// depth 10. Measured with the plan tables off (TessellationOptions::plan_cache_bytes = 0): a
// table holds a face's whole plan, which has 3 sub-patches per level, so the tables do grow
// with the depth, up to their fixed capacity (tests/test_face_plan_cache.cpp checks that
// bound). The row-by-row emitter's heap is counted on its own too, on a face whose rows cross
// hundreds of sub-patches. The four-row buffers (tess/four_row_buffers.h) are mapped, not
// allocated, outside sanitizer builds, so they are not counted here: one fixed size per
// worker, kept in a pool from worker to worker, at every depth.
//
// This file is a test binary of its own (fdtess_memory_tests) because it replaces the global
// operator new and delete, every variant (the aligned ones included) that a sanitizer runtime
// would otherwise mix with ours.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

#include "../tess_test_support.h"
#include "tess/face_emitter.h"

namespace {
std::atomic<long long> g_live_bytes{0};
std::atomic<long long> g_peak_bytes{0};

// Each block carries its requested size in a header, so the count is exactly what was asked
// for, free of the allocator's rounding.
constexpr std::size_t kHeader = alignof(std::max_align_t);

void note_allocation(std::size_t n) {
  const long long now = g_live_bytes += static_cast<long long>(n);
  long long peak = g_peak_bytes.load();
  while (now > peak && !g_peak_bytes.compare_exchange_weak(peak, now)) {
  }
}
}  // namespace

namespace {
void* counted_allocate(std::size_t n) noexcept {
  auto* block = static_cast<unsigned char*>(std::malloc(n + kHeader));
  if (!block) return nullptr;
  *reinterpret_cast<std::size_t*>(block) = n;
  note_allocation(n);
  return block + kHeader;
}
void counted_free(void* p) noexcept {
  if (!p) return;
  unsigned char* block = static_cast<unsigned char*>(p) - kHeader;
  g_live_bytes -= static_cast<long long>(*reinterpret_cast<std::size_t*>(block));
  std::free(block);
}
void* counted_allocate_or_throw(std::size_t n) {
  void* p = counted_allocate(n);
  if (!p) throw std::bad_alloc();
  return p;
}
// Over-aligned types (the row kernels' vector lanes) come through the align_val_t variants:
// their header is one alignment wide, so that the block after it stays aligned.
void* counted_allocate_aligned(std::size_t n, std::align_val_t alignment) noexcept {
  const std::size_t a = std::max(static_cast<std::size_t>(alignment), kHeader);
  auto* block = static_cast<unsigned char*>(std::aligned_alloc(a, (n + a + a - 1) / a * a));
  if (!block) return nullptr;
  *reinterpret_cast<std::size_t*>(block) = n;
  note_allocation(n);
  return block + a;
}
void counted_free_aligned(void* p, std::align_val_t alignment) noexcept {
  if (!p) return;
  const std::size_t a = std::max(static_cast<std::size_t>(alignment), kHeader);
  unsigned char* block = static_cast<unsigned char*>(p) - a;
  g_live_bytes -= static_cast<long long>(*reinterpret_cast<std::size_t*>(block));
  std::free(block);
}
void* counted_allocate_aligned_or_throw(std::size_t n, std::align_val_t alignment) {
  void* p = counted_allocate_aligned(n, alignment);
  if (!p) throw std::bad_alloc();
  return p;
}
}  // namespace

void* operator new(std::size_t n) { return counted_allocate_or_throw(n); }
void* operator new[](std::size_t n) { return counted_allocate_or_throw(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return counted_allocate(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return counted_allocate(n); }
void operator delete(void* p) noexcept { counted_free(p); }
void operator delete[](void* p) noexcept { counted_free(p); }
void operator delete(void* p, std::size_t) noexcept { counted_free(p); }
void operator delete[](void* p, std::size_t) noexcept { counted_free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { counted_free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { counted_free(p); }
void* operator new(std::size_t n, std::align_val_t a) { return counted_allocate_aligned_or_throw(n, a); }
void* operator new[](std::size_t n, std::align_val_t a) { return counted_allocate_aligned_or_throw(n, a); }
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return counted_allocate_aligned(n, a);
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return counted_allocate_aligned(n, a);
}
void operator delete(void* p, std::align_val_t a) noexcept { counted_free_aligned(p, a); }
void operator delete[](void* p, std::align_val_t a) noexcept { counted_free_aligned(p, a); }
void operator delete(void* p, std::size_t, std::align_val_t a) noexcept { counted_free_aligned(p, a); }
void operator delete[](void* p, std::size_t, std::align_val_t a) noexcept { counted_free_aligned(p, a); }
void operator delete(void* p, std::align_val_t a, const std::nothrow_t&) noexcept { counted_free_aligned(p, a); }
void operator delete[](void* p, std::align_val_t a, const std::nothrow_t&) noexcept { counted_free_aligned(p, a); }

namespace fdtess::testing {
namespace {

class DiscardingSink : public SampleSink {
 public:
  void samples(const SampleSpan& s) override { count += static_cast<std::size_t>(s.count); }
  std::size_t count = 0;
};

// Peak heap bytes allocated by Tessellator::run above what was live when it started.
long long heap_growth_of_run(const ControlMesh& control, int depth, BoundaryMode mode) {
  TessellationOptions options;
  options.depth = depth;
  options.boundary = mode;
  options.plan_cache_bytes = 0;
  const Tessellator tess(control, options);
  DiscardingSink sink;
  const long long before = g_live_bytes.load();
  g_peak_bytes = before;
  tess.run(sink);
  const long long growth = g_peak_bytes.load() - before;
  const double n = tess.lattice_size() + 1.0;
  EXPECT_EQ(sink.count, static_cast<std::size_t>(tess.faces() * n * n));
  return growth;
}

struct MemoryCase {
  const char* mesh;
  BoundaryMode mode;
  // The depth compared with 10. A semi-sharp crease of sharpness s keeps the faces along it
  // irregular for ceil(s) levels, so the plan of such a face grows with the depth until then
  // (by up to 2^ceil(s) sub-patches) and stays flat after: compare from that depth on.
  // A mesh that takes one Catmull-Clark step first has its faces split below their first level
  // only from depth 3: the split templates' working buffers (subd/split_template.h, sized by
  // the valence, not the depth) first appear there.
  int from_depth = 2;
};

class TessellatorMemory : public ::testing::TestWithParam<MemoryCase> {};

TEST_P(TessellatorMemory, HeapUseDoesNotGrowWithDepth) {
  const ControlMesh control = load_mesh(GetParam().mesh);
  const int from = GetParam().from_depth;
  const long long at2 = heap_growth_of_run(control, from, GetParam().mode);
  const long long at10 = heap_growth_of_run(control, 10, GetParam().mode);
  std::cout << "  " << GetParam().mesh << ": heap growth " << at2 << " B at depth " << from << ", " << at10
            << " B at depth 10\n";
  EXPECT_GT(at2, 0) << "the counter sees the tessellator's working buffers";
  EXPECT_LE(at10, at2);
}

INSTANTIATE_TEST_SUITE_P(
    RegularIrregularAndBoundary, TessellatorMemory,
    ::testing::Values(MemoryCase{"data/torus_4x4.obj", BoundaryMode::kEdgeAndCorner},
                      MemoryCase{"data/cube.obj", BoundaryMode::kEdgeAndCorner},
                      MemoryCase{"data/open_grid.obj", BoundaryMode::kEdgeOnly},
                      MemoryCase{"tests/data/osd/catmark_pole64.obj", BoundaryMode::kEdgeAndCorner, 3},
                      // Creases: infinitely sharp ones with corners, semi-sharp ones decaying.
                      MemoryCase{"tests/data/osd/catmark_cube_creases2.obj", BoundaryMode::kEdgeAndCorner},
                      MemoryCase{"tests/data/osd/catmark_tent_creases1.obj", BoundaryMode::kEdgeAndCorner},
                      MemoryCase{"tests/data/osd/catmark_single_crease.obj", BoundaryMode::kEdgeAndCorner, 6}));

// The production path's sample sink: runs, evaluated points and mask points, all discarded.
struct DiscardingRows {
  std::size_t samples = 0;
  void sample(int, int, const Vec3r&, const Vec3r&, const Vec3r&) { ++samples; }
  void point(int, int, const LimitSample&) { ++samples; }
  void points(int, int, const Vec3r*, const Vec3r*, int count) { samples += static_cast<std::size_t>(count); }
  void run(int, int, const RowDifferences&, int, int count) { samples += static_cast<std::size_t>(count); }
  void end_row(int) {}
};

TEST(FaceEmitterMemory, SubPatchesOfOneOrTwoQuadsHoldNoState) {
  // A row along a semi-sharp crease at a high depth crosses hundreds of the smallest
  // sub-patches: here 256 of 1 quad and 128 of 2 in rows 0 to 3, the rest mask points. A
  // differenced patch's state is over a kilobyte; these are evaluated row by row instead.
  constexpr int kSize = 256;
  FacePlan plan;
  plan.size = kSize;
  ControlGrid grid;
  for (int k = 0; k < 16; ++k) grid[k] = {k % 4 * 1.0, k / 4 * 1.0, 0.1 * k};
  for (int i = 0; i < kSize; ++i) plan.patches.push_back({i, 0, 1, grid});
  for (int i = 0; i < kSize; i += 2) plan.patches.push_back({i, 1, 2, grid});
  for (int j = 4; j <= kSize; ++j)
    for (int i = 0; i <= kSize; ++i) plan.points.push_back({i, j, LimitSample{}});
  FaceEmitter<double> emitter(true);
  DiscardingRows out;
  const long long before = g_live_bytes.load();
  g_peak_bytes = before;
  emitter.emit(plan, out);
  const long long growth = g_peak_bytes.load() - before;
  EXPECT_EQ(out.samples, static_cast<std::size_t>((kSize + 1) * (kSize + 1)));
  // What the emitter's lists of 384 patches take, 8 to 24 bytes each, as they grow.
  EXPECT_LT(growth, 384 * 64) << "the sub-patches took state";
}

}  // namespace
}  // namespace fdtess::testing
