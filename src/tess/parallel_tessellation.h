#pragma once
// Parallel tessellation with a oneTBB pipeline: a serial source cuts the faces' rows into
// chunks of bounded size, workers tessellate chunks into buffers in parallel, and a serial,
// in-order stage replays each buffer into the sink. The sink sees exactly the calls of a
// serial Tessellator::run, in the same order and with bit-identical samples, so the output is
// byte-identical for every thread count; memory is bounded by the chunks in flight.
#include <cstddef>

#include "tess/tessellator.h"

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

}  // namespace fdtess
