// A parallel run hands the sink exactly what a serial run does: the same calls in the same
// order with bit-identical samples, whatever the thread count and however faces are cut.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <memory>
#include <vector>

#include "tess/parallel_tessellation.h"
#include "tess_test_support.h"

namespace fdtess::testing {
namespace {

// Every call and every sample's bits, in order.
class LogSink : public SampleSink {
 public:
  void begin_face(std::uint32_t face, int size) override { log_.insert(log_.end(), {1.0, double(face), double(size)}); }
  void samples(const SampleSpan& s) override {
    log_.insert(log_.end(), {2.0, double(s.face), double(s.row), double(s.first), double(s.count)});
    for (int k = 0; k < s.count; ++k) {
      log_.insert(log_.end(), {s.positions[k].x, s.positions[k].y, s.positions[k].z});
      log_.insert(log_.end(), {s.normals[k].x, s.normals[k].y, s.normals[k].z});
    }
  }
  void end_face(std::uint32_t face) override { log_.insert(log_.end(), {3.0, double(face)}); }
  const std::vector<double>& log() const { return log_; }

 private:
  std::vector<double> log_;
};

bool bitwise_equal(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// Runs `mesh` at `depth` serially, then with each thread count and chunk size, and expects the
// sink to see the same calls and bits every time.
void expect_parallel_runs_match_serial(const char* mesh, int depth, std::initializer_list<int> thread_counts,
                                       std::initializer_list<std::size_t> chunks) {
  SCOPED_TRACE(mesh);
  const ControlMesh control = load_mesh(mesh);
  TessellationOptions options;
  options.depth = depth;
  const Tessellator tess(control, options);
  LogSink serial;
  tess.run(serial);
  for (int threads : thread_counts)
    for (std::size_t chunk : chunks) {
      LogSink parallel;
      run_parallel(tess, parallel, {threads, chunk});
      EXPECT_TRUE(bitwise_equal(serial.log(), parallel.log())) << threads << " threads, chunks of " << chunk;
    }
}

TEST(ParallelTessellation, MatchesTheSerialRunBitForBit) {
  // Small chunks cut faces into row bands: the hardest case for determinism.
  for (const char* mesh : {"data/spot.obj", "data/cube.obj", "data/open_grid.obj"})
    expect_parallel_runs_match_serial(mesh, 4, {2, 3}, {std::size_t{50}, std::size_t{1} << 16});
}

TEST(ParallelTessellation, MatchesTheSerialRunBitForBitOnFacesOfMoreThan32Quads) {
  // At depth 6 the faces along semi-sharp creases go through the row-by-row emitter, whose
  // smallest sub-patches are evaluated row by row: a band must start them as a whole face does.
  for (const char* mesh : {"tests/data/osd/catmark_cube_creases2.obj", "tests/data/osd/catmark_tent_creases1.obj"})
    expect_parallel_runs_match_serial(mesh, 6, {2}, {std::size_t{100}, std::size_t{1000}});
}

// A sink that only notes where it lies in memory.
class PlacedSink : public ChunkSink {
 public:
  void clear() override {}
  void begin_face(std::uint32_t, int) override {}
  void samples(const SampleSpan&) override {}
  void end_face(std::uint32_t) override {}
  char bytes[24] = {};  // smaller than a cache line: packed, two sinks would share one
};

// The workers write their chunks' sinks at once, so no two sinks may share a cache line.
TEST(ParallelTessellation, NoTwoChunkSinksShareACacheLine) {
  const ControlMesh control = load_mesh("data/cube.obj");
  TessellationOptions options;
  options.depth = 2;
  const Tessellator tess(control, options);
  std::vector<const PlacedSink*> sinks;
  run_parallel_chunks(
      tess, {3, 5}, 0, tess.faces(),
      [&sinks] {
        auto sink = std::make_unique<PlacedSink>();
        sinks.push_back(sink.get());
        return sink;
      },
      [](ChunkSink&) {});
  ASSERT_GE(sinks.size(), 2u);
  for (const PlacedSink* a : sinks) {
    const auto begin = reinterpret_cast<std::uintptr_t>(a);
    EXPECT_EQ(begin % kCacheLine, 0u);
    for (const PlacedSink* b : sinks) {
      const auto other = reinterpret_cast<std::uintptr_t>(b);
      if (a != b) {
        EXPECT_TRUE(other + sizeof(PlacedSink) <= begin || begin + sizeof(PlacedSink) <= other);
      }
    }
  }
  EXPECT_EQ(sizeof(PlacedSink) % kCacheLine, 0u);
}

}  // namespace
}  // namespace fdtess::testing
