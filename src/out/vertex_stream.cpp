#include "out/vertex_stream.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

#include "tess/parallel_tessellation.h"
#include "util/cache_line.h"

namespace fdtess {
namespace {

// Vertices are handed on in runs of this many (or of a lattice row, if longer): a fixed buffer,
// whatever the depth.
constexpr std::size_t kRunCapacity = 4096;

// A fixed buffer of vertices, filled from the front, never reallocated.
class VertexRun {
 public:
  explicit VertexRun(std::size_t capacity) : storage_(capacity) {}
  std::size_t room() const { return storage_.size() - size_; }
  std::span<const FloatVertex> vertices() const { return {storage_.data(), size_}; }
  void clear() { size_ = 0; }
  // Appends the samples of `s` that `share` keeps (lattice row of size n); needs s.count of room.
  void append(const SampleSpan& s, const LatticeNumbering::RowShare& share, int n, UvOrigin origin) {
    share.for_each_run(n, s.first, s.first + s.count, [&](int begin, int end) {
      float_vertices(s, begin - s.first, end - s.first, origin, storage_.data() + size_);
      size_ += static_cast<std::size_t>(end - begin);
    });
  }

 private:
  CacheLineVector<FloatVertex> storage_;
  std::size_t size_ = 0;
};

// Keeps the samples that belong in the numbering's vertex buffer, in the order they come,
// which is the index order: of an imported face the border samples it lends the part, of a face
// in the range those it owns.
class SelectingSink : public SampleSink {
 public:
  SelectingSink(const LatticeNumbering& numbering, VertexWriter& out,
                const std::function<bool()>& cancelled)
      : numbering_(numbering), out_(out), cancelled_(cancelled),
        run_(std::max<std::size_t>(kRunCapacity, static_cast<std::size_t>(numbering.size()) + 1)) {}
  // The faces to come are imported ones, each lending `elements` (0: faces of the range).
  void select(ElementBits elements) { import_ = elements; }

  void begin_face(std::uint32_t face, int size) override {
    check_cancelled(cancelled_);
    if (size != numbering_.size() || (import_ == 0 && !numbering_.range().contains(face)))
      throw std::logic_error("tessellator and numbering disagree on face " + std::to_string(face));
  }
  void samples(const SampleSpan& s) override {
    const int n = numbering_.size();
    // Chosen before a flush, which could change any memory, so that n_ is read once.
    const LatticeNumbering::RowShare kept = numbering_.kept_in_row(s.face, import_, s.row);
    if (run_.room() < static_cast<std::size_t>(s.count)) flush();
    run_.append(s, kept, n, out_.uv_origin());
  }
  // Vertices selected elsewhere (OwnedChunk), after those held: as vertices, or as `count`
  // records with their bounds when the writer has records encoded on the workers.
  void pass_on(std::span<const FloatVertex> run) {
    flush();
    if (run.empty()) return;
    out_.vertices(run);
    written_ += run.size();
  }
  void pass_on(std::span<const unsigned char> records, const Bounds& bounds, std::size_t count) {
    flush();
    if (count == 0) return;
    out_.records(bounds, records);
    written_ += count;
  }
  void flush() {
    const std::span<const FloatVertex> held = run_.vertices();
    if (held.empty()) return;
    out_.vertices(held);
    written_ += held.size();
    run_.clear();
  }
  std::uint64_t written() const { return written_; }

 private:
  const LatticeNumbering& numbering_;
  VertexWriter& out_;
  const std::function<bool()>& cancelled_;
  ElementBits import_ = 0;
  VertexRun run_;
  std::uint64_t written_ = 0;
};

// SelectingSink's work for the faces of the range, done on a worker thread for one chunk of
// rows. Progress and cancellation are the caller's, in chunk order (faces_begun).
class OwnedChunk : public ChunkSink {
 public:
  explicit OwnedChunk(const LatticeNumbering& numbering) : numbering_(numbering) {}
  void begin_face(std::uint32_t face, int size) override {
    if (size != numbering_.size() || !numbering_.range().contains(face))
      throw std::logic_error("tessellator and numbering disagree on face " + std::to_string(face));
    ++faces_begun;
  }
  // Hands the chunk on, in order.
  virtual void pass_on(SelectingSink& sink) const = 0;

  int faces_begun = 0;

 protected:
  static void check_room(std::size_t room, const SampleSpan& s) {
    if (room < static_cast<std::size_t>(s.count)) throw std::logic_error("chunk past its sample budget");
  }
  const LatticeNumbering& numbering_;
};

// The owned samples of a chunk, as floats, in order: for a writer that takes vertices only.
class OwnedVertices final : public OwnedChunk {
 public:
  // `capacity`: at least the samples of a chunk.
  OwnedVertices(const LatticeNumbering& numbering, std::size_t capacity, UvOrigin origin)
      : OwnedChunk(numbering), origin_(origin), run_(capacity) {}
  void clear() override {
    run_.clear();
    faces_begun = 0;
  }
  void samples(const SampleSpan& s) override {
    check_room(run_.room(), s);
    run_.append(s, numbering_.owned_in_row(s.face, s.row), numbering_.size(), origin_);
  }
  void pass_on(SelectingSink& sink) const override { sink.pass_on(run_.vertices()); }

 private:
  UvOrigin origin_;
  VertexRun run_;
};

// The owned samples of a chunk as the writer's records, with their bounds. The floats wait in
// a buffer of a few rows that stays in the core's first-level cache, and are encoded from there
// whenever it fills, and at the chunk's end: a chunk's footprint is then its records alone,
// and the encoder's set-up comes once per buffer rather than once per span.
class OwnedRecords final : public OwnedChunk {
 public:
  // `capacity`: at least the samples of a chunk.
  OwnedRecords(const LatticeNumbering& numbering, std::size_t capacity, const VertexWriter& writer)
      : OwnedChunk(numbering), writer_(writer), origin_(writer.uv_origin()), record_bytes_(writer.record_bytes()),
        capacity_(capacity),
        pending_(std::max<std::size_t>(kPendingVertices, static_cast<std::size_t>(numbering.size()) + 1)),
        records_(capacity * record_bytes_) {}
  void clear() override {
    pending_.clear();
    count_ = 0;
    bounds_ = Bounds{};
    faces_begun = 0;
  }
  void samples(const SampleSpan& s) override {
    if (pending_.room() < static_cast<std::size_t>(s.count)) encode_pending();
    check_room(capacity_ - count_ - pending_.vertices().size(), s);
    pending_.append(s, numbering_.owned_in_row(s.face, s.row), numbering_.size(), origin_);
  }
  void end_chunk() override { encode_pending(); }
  void pass_on(SelectingSink& sink) const override {
    if (!pending_.vertices().empty()) throw std::logic_error("chunk passed on before its end");
    sink.pass_on({records_.data(), count_ * record_bytes_}, bounds_, count_);
  }

 private:
  // 16 KiB of floats: a few rows at the depths where rows are short, one row (the least that
  // fits a span) beyond.
  static constexpr std::size_t kPendingVertices = 512;
  void encode_pending() {
    const std::span<const FloatVertex> kept = pending_.vertices();
    if (kept.empty()) return;
    writer_.encode_records(kept, records_.data() + count_ * record_bytes_, bounds_);
    count_ += kept.size();
    pending_.clear();
  }
  const VertexWriter& writer_;
  UvOrigin origin_;
  std::size_t record_bytes_;
  std::size_t capacity_;
  VertexRun pending_;  // owned samples not yet encoded
  CacheLineVector<unsigned char> records_;
  std::size_t count_ = 0;  // records
  Bounds bounds_;
};

void run_range_in_parallel(const Tessellator& tessellator, const LatticeNumbering& numbering,
                           SelectingSink& sink, const VertexWriter& writer,
                           const std::function<bool()>& cancelled) {
  ParallelOptions options;
  options.threads = tessellator.threads();
  // Chunks whose records (about 0.4 MiB) stay in a core's cache until written: with larger
  // ones two workers wait on memory.
  options.samples_per_chunk = std::size_t{1} << 14;
  const std::size_t capacity = options.samples_per_chunk + numbering.size() + 1;
  const bool records = writer.record_bytes() > 0;
  run_parallel_chunks(
      tessellator, options, numbering.range().first, numbering.range().last,
      [&]() -> std::unique_ptr<ChunkSink> {
        if (records) return std::make_unique<OwnedRecords>(numbering, capacity, writer);
        return std::make_unique<OwnedVertices>(numbering, capacity, writer.uv_origin());
      },
      [&](ChunkSink& chunk) {
        const auto& owned = static_cast<const OwnedChunk&>(chunk);
        for (int f = 0; f < owned.faces_begun; ++f) check_cancelled(cancelled);
        owned.pass_on(sink);
      });
}

}  // namespace

namespace {
// A whole FloatVertex as one vector: position, normal, texture coordinate.
typedef float Floats8 __attribute__((vector_size(32)));
static_assert(sizeof(Floats8) == sizeof(FloatVertex));
}  // namespace

// std::min and std::max of each coordinate (v < min ? v : min, min < v ? v : min), for all
// eight floats of each vertex at once; the normal's lanes are computed and dropped. A free
// function, not Bounds::add itself: Clang 14 does not link target_clones on member functions.
__attribute__((target_clones("avx2", "default")))
void add_to_bounds(std::span<const FloatVertex> run, Bounds& bounds) {
  float lanes_lo[8], lanes_hi[8];
  bounds.to_lanes(lanes_lo, lanes_hi);
  Floats8 lo, hi;
  std::memcpy(&lo, lanes_lo, sizeof lo);
  std::memcpy(&hi, lanes_hi, sizeof hi);
#pragma GCC unroll 4
  for (const FloatVertex& vertex : run) {
    Floats8 v;
    std::memcpy(&v, &vertex, sizeof v);
    lo = v < lo ? v : lo;
    hi = hi < v ? v : hi;
  }
  std::memcpy(lanes_lo, &lo, sizeof lo);
  std::memcpy(lanes_hi, &hi, sizeof hi);
  bounds.from_lanes(lanes_lo, lanes_hi);
}

void Bounds::to_lanes(float lo[8], float hi[8]) const {
  const float l[8] = {min[0], min[1], min[2], 0, 0, 0, uv_min[0], uv_min[1]};
  const float h[8] = {max[0], max[1], max[2], 0, 0, 0, uv_max[0], uv_max[1]};
  std::memcpy(lo, l, sizeof l);
  std::memcpy(hi, h, sizeof h);
}

void Bounds::from_lanes(const float lo[8], const float hi[8]) {
  for (int a = 0; a < 3; ++a) {
    min[a] = lo[a];
    max[a] = hi[a];
  }
  for (int a = 0; a < 2; ++a) {
    uv_min[a] = lo[6 + a];
    uv_max[a] = hi[6 + a];
  }
}

void Bounds::add(std::span<const FloatVertex> run) { add_to_bounds(run, *this); }

void Bounds::add(const Bounds& later) {
  for (int a = 0; a < 3; ++a) {
    min[a] = later.min[a] < min[a] ? later.min[a] : min[a];
    max[a] = max[a] < later.max[a] ? later.max[a] : max[a];
  }
  for (int a = 0; a < 2; ++a) {
    uv_min[a] = later.uv_min[a] < uv_min[a] ? later.uv_min[a] : uv_min[a];
    uv_max[a] = uv_max[a] < later.uv_max[a] ? later.uv_max[a] : uv_max[a];
  }
}

void check_cancelled(const std::function<bool()>& cancelled) {
  if (cancelled && cancelled()) throw Interrupted();
}

WorkMeter::WorkMeter(const WriteOptions& options, std::uint64_t total)
    : counted_(options), progress_(options.progress), cancelled_(options.cancelled), total_(total) {
  counted_.progress = nullptr;
  counted_.cancelled = [this] {
    if (progress_) progress_(done_, total_);
    ++done_;
    return cancelled_ && cancelled_();
  };
}

void WorkMeter::finish() {
  if (done_ != total_)
    throw std::logic_error("the passes visited " + std::to_string(done_) + " faces, " +
                           std::to_string(total_) + " expected");
  if (progress_) progress_(done_, total_);
}

std::uint64_t run_vertex_pass(const Tessellator& tessellator, const LatticeNumbering& numbering,
                              VertexWriter& out, const std::function<bool()>& cancelled) {
  SelectingSink sink(numbering, out, cancelled);
  // Imported samples are evaluated by their owner, alone: the values it gave them in its part.
  for (const LatticeNumbering::Import& imp : numbering.imports()) {
    sink.select(imp.elements);
    tessellator.run(sink, imp.face, imp.face + 1);
  }
  sink.select(0);
  if (tessellator.threads() > 1)
    run_range_in_parallel(tessellator, numbering, sink, out, cancelled);
  else
    tessellator.run(sink, numbering.range().first, numbering.range().last);
  sink.flush();
  if (sink.written() != numbering.vertex_count())
    throw std::logic_error("vertex pass wrote " + std::to_string(sink.written()) + " vertices, " +
                           std::to_string(numbering.vertex_count()) + " expected");
  return sink.written();
}

}  // namespace fdtess
