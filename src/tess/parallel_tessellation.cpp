#include "tess/parallel_tessellation.h"

#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <memory>
#include <vector>

#include "util/cache_line.h"
#include "util/ordered_pipeline.h"

namespace fdtess {
namespace {

struct Band {
  std::size_t face;
  int row_begin, row_end;
};

// What a worker produced for one chunk: the sink calls, recorded for in-order replay.
class RecordingSink : public ChunkSink {
 public:
  explicit RecordingSink(std::size_t samples) : samples_(samples) {}
  // Chunks are reused, so after the first round nothing here allocates or page-faults.
  void clear() override {
    events_.clear();
    positions_.clear();
    normals_.clear();
    uvs_.clear();
    positions_.reserve(samples_);
    normals_.reserve(samples_);
  }
  void begin_face(std::uint32_t face, int size) override { events_.push_back({Kind::kBegin, face, size, 0, 0, 0, false}); }
  void samples(const SampleSpan& s) override {
    events_.push_back({Kind::kSpan, s.face, s.row, s.first, s.count, positions_.size(), s.unit_normals});
    positions_.insert(positions_.end(), s.positions, s.positions + s.count);
    if (s.normals) normals_.insert(normals_.end(), s.normals, s.normals + s.count);
    if (s.uvs) uvs_.insert(uvs_.end(), s.uvs, s.uvs + s.count);
    has_normals_ = s.normals != nullptr;
    has_uvs_ = s.uvs != nullptr;
  }
  void end_face(std::uint32_t face) override { events_.push_back({Kind::kEnd, face, 0, 0, 0, 0, false}); }

  void replay(SampleSink& sink) const {
    for (const Event& e : events_) {
      switch (e.kind) {
        case Kind::kBegin: sink.begin_face(e.face, e.a); break;
        case Kind::kEnd: sink.end_face(e.face); break;
        case Kind::kSpan:
          sink.samples({e.face, e.a, e.b, e.count, positions_.data() + e.offset,
                        has_normals_ ? normals_.data() + e.offset : nullptr,
                        has_uvs_ ? uvs_.data() + e.offset : nullptr, e.unit_normals});
          break;
      }
    }
  }

 private:
  enum class Kind { kBegin, kSpan, kEnd };
  struct Event {
    Kind kind;
    std::uint32_t face;
    int a, b, count;  // begin: a = size; span: a = row, b = first
    std::size_t offset;
    bool unit_normals;
  };
  std::size_t samples_;
  CacheLineVector<Event> events_;
  CacheLineVector<Vec3r> positions_, normals_;
  CacheLineVector<Vec2r> uvs_;
  bool has_normals_ = false, has_uvs_ = false;
};

struct Chunk {
  std::vector<Band> bands;
  std::unique_ptr<ChunkSink> sink;
};

// Cuts the run into chunks of about `budget` samples, rows of one face at a time.
class ChunkSource {
 public:
  ChunkSource(const Tessellator& t, std::size_t budget, std::size_t first, std::size_t last)
      : faces_(last), rows_(t.lattice_size() + 1), budget_(std::max<std::size_t>(budget, 1)), face_(first) {}

  bool next(Chunk& chunk) {
    chunk.bands.clear();
    if (face_ >= faces_) return false;
    std::size_t samples = 0;
    while (face_ < faces_ && samples < budget_) {
      const std::size_t rows_wanted = (budget_ - samples + rows_ - 1) / rows_;
      const int take = static_cast<int>(std::min<std::size_t>(rows_wanted, static_cast<std::size_t>(rows_ - row_)));
      chunk.bands.push_back({face_, row_, row_ + take});
      samples += static_cast<std::size_t>(take) * static_cast<std::size_t>(rows_);
      row_ += take;
      if (row_ == rows_) {
        row_ = 0;
        ++face_;
      }
    }
    return !chunk.bands.empty();
  }

 private:
  std::size_t faces_;
  int rows_;
  std::size_t budget_;
  std::size_t face_;
  int row_ = 0;
};

}  // namespace

void run_parallel_chunks(const Tessellator& tessellator, const ParallelOptions& options,
                         std::size_t first, std::size_t last,
                         const std::function<std::unique_ptr<ChunkSink>()>& make_sink,
                         const std::function<void(ChunkSink&)>& finish) {
  ChunkSource source(tessellator, options.samples_per_chunk, first, last);
  if (options.threads <= 1) {
    TessellationWorker worker(tessellator);
    Chunk chunk;
    chunk.sink = make_sink();
    while (source.next(chunk)) {
      chunk.sink->clear();
      for (const Band& b : chunk.bands) worker.run_rows(*chunk.sink, b.face, b.row_begin, b.row_end);
      chunk.sink->end_chunk();
      finish(*chunk.sink);
    }
    return;
  }
  tbb::enumerable_thread_specific<std::unique_ptr<TessellationWorker>> workers;
  ordered_pipeline<Chunk>(
      options.threads,
      [&](Chunk& chunk) {
        if (!chunk.sink) chunk.sink = make_sink();
        return source.next(chunk);
      },
      [&](Chunk& chunk) {
        auto& worker = workers.local();
        if (!worker) worker = std::make_unique<TessellationWorker>(tessellator);
        chunk.sink->clear();
        for (const Band& b : chunk.bands) worker->run_rows(*chunk.sink, b.face, b.row_begin, b.row_end);
        chunk.sink->end_chunk();
      },
      [&](Chunk& chunk) { finish(*chunk.sink); });
}

void run_parallel(const Tessellator& tessellator, SampleSink& sink, const ParallelOptions& options,
                  std::size_t first, std::size_t last) {
  if (options.threads <= 1) {
    TessellationWorker(tessellator).run(sink, first, last);
    return;
  }
  // A chunk overshoots its budget by less than one row.
  const std::size_t samples = options.samples_per_chunk + tessellator.lattice_size() + 1;
  run_parallel_chunks(
      tessellator, options, first, last, [samples] { return std::make_unique<RecordingSink>(samples); },
      [&sink](ChunkSink& chunk) { static_cast<RecordingSink&>(chunk).replay(sink); });
}

}  // namespace fdtess
