#include "out/vertex_stream.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include "tess/parallel_tessellation.h"

namespace fdtess {
namespace {

// Vertices are handed on in runs of this many: a fixed buffer, whatever the depth.
constexpr std::size_t kRunCapacity = 4096;

// Keeps the samples that belong in the numbering's vertex buffer, in the order they come,
// which is the index order: of an imported face the border samples it lends the part, of a face
// in the range those it owns.
class SelectingSink : public SampleSink {
 public:
  SelectingSink(const LatticeNumbering& numbering, VertexWriter& out,
                const std::function<bool()>& cancelled)
      : numbering_(numbering), out_(out), cancelled_(cancelled) {
    run_.reserve(kRunCapacity);
  }
  // The faces to come are imported ones, each lending `elements` (0: faces of the range).
  void select(ElementBits elements) { import_ = elements; }

  void begin_face(std::uint32_t face, int size) override {
    check_cancelled(cancelled_);
    if (size != numbering_.size() || (import_ == 0 && !numbering_.range().contains(face)))
      throw std::logic_error("tessellator and numbering disagree on face " + std::to_string(face));
  }
  void samples(const SampleSpan& s) override {
    const int n = numbering_.size();
    const UvOrigin origin = out_.uv_origin();
    auto keep = [&](int k) {
      const int i = s.first + k;
      return import_ ? LatticeNumbering::on_elements(import_, n, i, s.row) : numbering_.owns(s.face, i, s.row);
    };
    auto push = [&](int k) {
      run_.push_back(float_vertex(s, k, origin));
      if (run_.size() == kRunCapacity) flush();
    };
    // Inside a face's own range every inner sample of an inner row is its own: only the row's
    // two ends need the ownership test.
    const bool own_inner = import_ == 0 && s.row > 0 && s.row < n && !numbering_.is_hole(s.face);
    if (!own_inner) {
      for (int k = 0; k < s.count; ++k)
        if (keep(k)) push(k);
      return;
    }
    int k = 0, last = s.count;
    if (s.first == 0) {
      if (keep(0)) push(0);
      k = 1;
    }
    if (s.first + s.count - 1 == n) --last;
    for (; k < last; ++k) push(k);
    if (last < s.count && keep(last)) push(last);
  }
  // Vertices selected elsewhere (OwnedSamples), after those held.
  void pass_on(std::span<const FloatVertex> run) {
    flush();
    if (run.empty()) return;
    out_.vertices(run);
    written_ += run.size();
  }
  void flush() {
    if (run_.empty()) return;
    out_.vertices(run_);
    written_ += run_.size();
    run_.clear();
  }
  std::uint64_t written() const { return written_; }

 private:
  const LatticeNumbering& numbering_;
  VertexWriter& out_;
  const std::function<bool()>& cancelled_;
  ElementBits import_ = 0;
  std::vector<FloatVertex> run_;
  std::uint64_t written_ = 0;
};

// SelectingSink's work for the faces of the range, done on a worker thread for one chunk of
// rows: the owned samples, as floats, in order. Progress and cancellation are the caller's, in
// chunk order (faces_begun).
class OwnedSamples : public ChunkSink {
 public:
  OwnedSamples(const LatticeNumbering& numbering, std::size_t capacity, UvOrigin origin)
      : numbering_(numbering), origin_(origin) {
    run.reserve(capacity);
  }
  void clear() override {
    run.clear();
    faces_begun = 0;
  }
  void begin_face(std::uint32_t face, int size) override {
    if (size != numbering_.size() || !numbering_.range().contains(face))
      throw std::logic_error("tessellator and numbering disagree on face " + std::to_string(face));
    ++faces_begun;
  }
  void samples(const SampleSpan& s) override {
    const int n = numbering_.size();
    // As SelectingSink: inner samples of an inner row are the face's own.
    if (s.row > 0 && s.row < n && !numbering_.is_hole(s.face)) {
      for (int k = 0; k < s.count; ++k) {
        const int i = s.first + k;
        if ((i > 0 && i < n) || numbering_.owns(s.face, i, s.row)) run.push_back(float_vertex(s, k, origin_));
      }
      return;
    }
    for (int k = 0; k < s.count; ++k)
      if (numbering_.owns(s.face, s.first + k, s.row))
        run.push_back(float_vertex(s, k, origin_));
  }

  std::vector<FloatVertex> run;
  int faces_begun = 0;

 private:
  const LatticeNumbering& numbering_;
  UvOrigin origin_;
};

void run_range_in_parallel(const Tessellator& tessellator, const LatticeNumbering& numbering,
                           SelectingSink& sink, UvOrigin origin,
                           const std::function<bool()>& cancelled) {
  ParallelOptions options;
  options.threads = tessellator.threads();
  const std::size_t capacity = options.samples_per_chunk + numbering.size() + 1;
  run_parallel_chunks(
      tessellator, options, numbering.range().first, numbering.range().last,
      [&] { return std::make_unique<OwnedSamples>(numbering, capacity, origin); },
      [&](ChunkSink& chunk) {
        const auto& owned = static_cast<const OwnedSamples&>(chunk);
        for (int f = 0; f < owned.faces_begun; ++f) check_cancelled(cancelled);
        sink.pass_on(owned.run);
      });
}

}  // namespace

void Bounds::add(std::span<const FloatVertex> run) {
  for (const FloatVertex& v : run) {
    for (int a = 0; a < 3; ++a) {
      min[a] = std::min(min[a], v.position[a]);
      max[a] = std::max(max[a], v.position[a]);
    }
    for (int a = 0; a < 2; ++a) {
      uv_min[a] = std::min(uv_min[a], v.uv[a]);
      uv_max[a] = std::max(uv_max[a], v.uv[a]);
    }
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
    run_range_in_parallel(tessellator, numbering, sink, out.uv_origin(), cancelled);
  else
    tessellator.run(sink, numbering.range().first, numbering.range().last);
  sink.flush();
  if (sink.written() != numbering.vertex_count())
    throw std::logic_error("vertex pass wrote " + std::to_string(sink.written()) + " vertices, " +
                           std::to_string(numbering.vertex_count()) + " expected");
  return sink.written();
}

}  // namespace fdtess
