// The tessellator's heap use does not grow with the depth: every allocation it makes while
// tessellating is counted, and the peak above the starting point is the same at depth 2 and
// depth 10. Measured with the plan tables off (TessellationOptions::plan_cache_bytes = 0): a
// table holds a face's whole plan, which has 3 sub-patches per level, so the tables do grow
// with the depth, up to their fixed capacity (tests/test_face_plan_cache.cpp checks that bound). This file is a test binary of its own (fdtess_memory_tests) because it replaces the
// global operator new and delete, every variant that a sanitizer runtime would otherwise mix
// with ours.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

#include "../tess_test_support.h"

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

}  // namespace
}  // namespace fdtess::testing
