#include "out/vertex_stream.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

#include "tess/parallel_tessellation.h"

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
  std::vector<FloatVertex> storage_;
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
    if (run_.room() < static_cast<std::size_t>(s.count)) flush();
    run_.append(s, import_ ? LatticeNumbering::elements_in_row(import_, n, s.row) : numbering_.owned_in_row(s.face, s.row),
                n, out_.uv_origin());
  }
  // Vertices selected elsewhere (OwnedSamples), after those held, with their records when
  // the writer has records encoded on the workers.
  void pass_on(std::span<const FloatVertex> run, std::span<const unsigned char> records) {
    flush();
    if (run.empty()) return;
    if (out_.record_bytes() > 0)
      out_.records(run, records);
    else
      out_.vertices(run);
    written_ += run.size();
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
// rows: the owned samples, as floats, in order. Progress and cancellation are the caller's, in
// chunk order (faces_begun).
class OwnedSamples : public ChunkSink {
 public:
  // `capacity`: at least the samples of a chunk.
  OwnedSamples(const LatticeNumbering& numbering, std::size_t capacity, const VertexWriter& writer)
      : numbering_(numbering), writer_(writer), origin_(writer.uv_origin()), run_(capacity),
        records_(capacity * writer.record_bytes()) {}
  void clear() override {
    run_.clear();
    faces_begun = 0;
  }
  void begin_face(std::uint32_t face, int size) override {
    if (size != numbering_.size() || !numbering_.range().contains(face))
      throw std::logic_error("tessellator and numbering disagree on face " + std::to_string(face));
    ++faces_begun;
  }
  void samples(const SampleSpan& s) override {
    if (run_.room() < static_cast<std::size_t>(s.count)) throw std::logic_error("chunk past its sample budget");
    const std::size_t before = run_.vertices().size();
    run_.append(s, numbering_.owned_in_row(s.face, s.row), numbering_.size(), origin_);
    const std::size_t bytes = writer_.record_bytes();
    if (bytes > 0) writer_.encode_records(run_.vertices().subspan(before), records_.data() + before * bytes);
  }
  std::span<const FloatVertex> vertices() const { return run_.vertices(); }
  std::span<const unsigned char> records() const {
    return {records_.data(), run_.vertices().size() * writer_.record_bytes()};
  }

  int faces_begun = 0;

 private:
  const LatticeNumbering& numbering_;
  const VertexWriter& writer_;
  UvOrigin origin_;
  VertexRun run_;
  std::vector<unsigned char> records_;
};

void run_range_in_parallel(const Tessellator& tessellator, const LatticeNumbering& numbering,
                           SelectingSink& sink, const VertexWriter& writer,
                           const std::function<bool()>& cancelled) {
  ParallelOptions options;
  options.threads = tessellator.threads();
  // Chunks whose vertices and records (about 0.9 MiB) stay in a core's cache until written:
  // with larger ones two workers wait on memory.
  options.samples_per_chunk = std::size_t{1} << 14;
  const std::size_t capacity = options.samples_per_chunk + numbering.size() + 1;
  run_parallel_chunks(
      tessellator, options, numbering.range().first, numbering.range().last,
      [&] { return std::make_unique<OwnedSamples>(numbering, capacity, writer); },
      [&](ChunkSink& chunk) {
        const auto& owned = static_cast<const OwnedSamples&>(chunk);
        for (int f = 0; f < owned.faces_begun; ++f) check_cancelled(cancelled);
        sink.pass_on(owned.vertices(), owned.records());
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
