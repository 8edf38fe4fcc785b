#pragma once
// Parallel tessellation with a oneTBB pipeline: a serial source cuts the faces' rows into
// chunks of bounded size, workers tessellate chunks into buffers in parallel, and a serial,
// in-order stage replays each buffer into the sink. The sink sees exactly the calls of a
// serial Tessellator::run, in the same order and with bit-identical samples, so the output is
// byte-identical for every thread count; memory is bounded by the chunks in flight.
#include <cstddef>
#include <functional>
#include <memory>

#include "tess/tessellator.h"
#include "util/cache_line.h"

namespace fdtess {

struct ParallelOptions {
  int threads = 1;                              // 1: a plain serial run on this thread
  std::size_t samples_per_chunk = std::size_t{1} << 16;  // ~3 MiB of samples per chunk
};

// Faces [first, last) of the quad mesh, as Tessellator::run(sink, first, last) would.
void run_parallel(const Tessellator& tessellator, SampleSink& sink, const ParallelOptions& options,
                  std::size_t first, std::size_t last);
inline void run_parallel(const Tessellator& tessellator, SampleSink& sink, const ParallelOptions& options) {
  run_parallel(tessellator, sink, options, 0, tessellator.faces());
}

// A sink that one chunk of rows is tessellated into on a worker thread. Chunk sinks are
// reused: clear() comes before each new chunk. The slots' sinks are made one after another on
// one thread, then written by different workers at once, with every row: each sink starts and
// ends on its own cache lines (kCacheLine), or the cores take the lines between two sinks from
// each other (false sharing, which cost the PLY vertex pass a fifth of its time at -j 2).
class alignas(kCacheLine) ChunkSink : public SampleSink {
 public:
  virtual void clear() = 0;
  // After the chunk's last rows, on the worker that tessellated it.
  virtual void end_chunk() {}
};

// The general form, for callers that turn samples into output on the worker threads too:
// each of a fixed number of chunk slots gets a sink from make_sink() (called on the calling
// thread); a chunk's rows are tessellated into its slot's sink on a worker, then finish(sink)
// runs in chunk order, never two at once. With one thread everything runs on this thread.
void run_parallel_chunks(const Tessellator& tessellator, const ParallelOptions& options,
                         std::size_t first, std::size_t last,
                         const std::function<std::unique_ptr<ChunkSink>()>& make_sink,
                         const std::function<void(ChunkSink&)>& finish);

}  // namespace fdtess
