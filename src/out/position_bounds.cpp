#include "out/position_bounds.h"

#include <CGAL/boost/graph/iterator.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "out/binary_stream.h"

namespace fdtess {
namespace {

// An axis-aligned box in float, rounded outwards from the points' doubles, so that it holds
// them: half the memory of doubles, for an array the size of the mesh.
struct Box {
  std::array<float, 3> lo{HUGE_VALF, HUGE_VALF, HUGE_VALF}, hi{-HUGE_VALF, -HUGE_VALF, -HUGE_VALF};
  void add(const Point3& p) {
    const double x[3] = {p.x(), p.y(), p.z()};
    for (int a = 0; a < 3; ++a) {
      float f = static_cast<float>(x[a]);
      lo[a] = std::min(lo[a], f > x[a] ? std::nextafter(f, -HUGE_VALF) : f);
      hi[a] = std::max(hi[a], f < x[a] ? std::nextafter(f, HUGE_VALF) : f);
    }
  }
  void add(const Box& b) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], b.lo[a]);
      hi[a] = std::max(hi[a], b.hi[a]);
    }
  }
};

// Per face, the box of the points its limit surface depends on: the corners of every face
// around each of its corners (its one-ring), as the union of its corners' boxes of their faces.
class ControlBoxes {
 public:
  explicit ControlBoxes(const SurfaceMesh& m) : m_(m), star_(m.num_vertices()) {
    for (FaceIndex f : m.faces()) {
      Box face;
      for (VertexIndex v : CGAL::vertices_around_face(m.halfedge(f), m)) face.add(m.point(v));
      for (VertexIndex v : CGAL::vertices_around_face(m.halfedge(f), m)) star_[v.idx()].add(face);
    }
  }
  Box of(std::uint32_t f) const {
    Box b;
    for (VertexIndex v : CGAL::vertices_around_face(m_.halfedge(FaceIndex(f)), m_)) b.add(star_[v.idx()]);
    return b;
  }
  // The box of every face's points.
  Box all() const {
    Box b;
    for (const Box& s : star_) b.add(s);
    return b;
  }

 private:
  const SurfaceMesh& m_;
  std::vector<Box> star_;
};

// The floats of the samples each face gives the vertex pass (its owned ones; an imported
// face's lent ones), added to one Bounds.
class SampledBounds : public SampleSink {
 public:
  explicit SampledBounds(const LatticeNumbering& numbering)
      : numbering_(numbering), row_(static_cast<std::size_t>(numbering.size()) + 1) {}
  // The next faces lend `elements` (0: faces of the range, which give what they own).
  void select(ElementBits elements) { import_ = elements; }
  void samples(const SampleSpan& s) override {
    const int n = numbering_.size();
    numbering_.kept_in_row(s.face, import_, s.row).for_each_run(n, s.first, s.first + s.count, [&](int begin, int end) {
      float_vertices(s, begin - s.first, end - s.first, UvOrigin::kTop, row_.data());
      bounds.add(std::span<const FloatVertex>(row_.data(), static_cast<std::size_t>(end - begin)));
    });
  }
  Bounds bounds;

 private:
  const LatticeNumbering& numbering_;
  std::vector<FloatVertex> row_;
  ElementBits import_ = 0;
};

bool has_zero(const Bounds& b) {
  for (int a = 0; a < 3; ++a)
    if (b.min[a] == 0 || b.max[a] == 0) return true;
  return false;
}

// The six extremes, e = 0..5: the maximum (e even) or the minimum (e odd) of axis e / 2, each
// as a value to maximise, so that one comparison serves all six.
constexpr int kExtremes = 6;
double reach(const Box& b, int e) { return e & 1 ? -double(b.lo[e / 2]) : double(b.hi[e / 2]); }
double extreme(const Bounds& b, int e) { return e & 1 ? -double(b.min[e / 2]) : double(b.max[e / 2]); }

// Calls sample(k) for every face k of the range (counted from its first) that may reach an
// extreme, as `found` (the bounds of the samples so far, sample() adding to them) shows. Two
// passes, each face's box built once in each: the face that reaches furthest toward each
// extreme, then every face whose box comes within `margin` of an extreme found. A face left
// out has every sample short of a value that was written.
template <class Sample>
void sample_near_extremes(const ControlBoxes& boxes, FaceRange range, double margin, const Bounds& found,
                          Sample&& sample) {
  if (range.size() == 0) return;
  std::array<std::uint32_t, kExtremes> furthest{};
  std::array<double, kExtremes> furthest_reach{};
  for (std::uint32_t k = 0; k < range.size(); ++k) {
    const Box b = boxes.of(range.first + k);
    for (int e = 0; e < kExtremes; ++e)
      if (const double r = reach(b, e); k == 0 || r > furthest_reach[e]) furthest[e] = k, furthest_reach[e] = r;
  }
  for (const std::uint32_t k : furthest) sample(k);
  for (std::uint32_t k = 0; k < range.size(); ++k) {
    const Box b = boxes.of(range.first + k);
    for (int e = 0; e < kExtremes; ++e)
      if (reach(b, e) + margin >= extreme(found, e)) {
        sample(k);
        break;
      }
  }
}

// The Bounds of a vertex pass whose vertices all had the texture coordinate (0, 0): b's
// positions, and that coordinate once there is a vertex.
Bounds without_uvs(Bounds b) {
  const Bounds empty;
  b.uv_min = b.min[0] <= b.max[0] ? std::array<float, 2>{0, 0} : empty.uv_min;
  b.uv_max = b.min[0] <= b.max[0] ? std::array<float, 2>{0, 0} : empty.uv_max;
  return b;
}

}  // namespace

Bounds position_bounds(const Tessellator& tessellator, const LatticeNumbering& numbering,
                       const std::function<bool()>& cancelled, std::uint64_t* faces_tessellated) {
  const FaceRange range = numbering.range();
  const ControlBoxes boxes(tessellator.quad_mesh().mesh);
  // Forward differencing in double strays from the hull by about 1e-12 of the model
  // (docs/ALGORITHM.md, Accuracy); a face is left out only when its box falls short of an
  // extreme by ten thousand times that.
  const Box all = boxes.all();
  double size = 0;
  for (int a = 0; a < 3; ++a)
    size = std::max({size, std::abs(double(all.lo[a])), std::abs(double(all.hi[a])), double(all.hi[a]) - all.lo[a]});
  const double margin = 1e-8 * size;

  TessellationWorker worker(tessellator);
  SampledBounds sink(numbering);
  const int rows = tessellator.lattice_size() + 1;
  for (const LatticeNumbering::Import& imp : numbering.imports()) {
    sink.select(imp.elements);
    worker.run_rows(sink, imp.face, 0, rows);
  }
  sink.select(0);
  std::vector<std::uint8_t> sampled(range.size(), 0);
  std::uint64_t tessellated = numbering.imports().size();
  auto sample = [&](std::uint32_t k) {
    if (sampled[k]) return;
    sampled[k] = 1;
    ++tessellated;
    worker.run_rows(sink, range.first + k, 0, rows);
  };
  sample_near_extremes(boxes, range, margin, sink.bounds, sample);
  // Where an extreme is zero, which of -0 and +0 the pass keeps depends on the order of the
  // samples (the first of equal values): only the whole pass gives it.
  Bounds bounds = sink.bounds;
  if (has_zero(bounds) || range.size() == 0) {
    BinaryVertexWriter bounds_only(nullptr, false);
    run_vertex_pass(tessellator, numbering, bounds_only, cancelled);
    bounds = bounds_only.bounds;
    tessellated = vertex_pass_faces(numbering);
  } else {
    for (std::uint64_t f = 0; f < vertex_pass_faces(numbering); ++f) check_cancelled(cancelled);
  }
  if (faces_tessellated) *faces_tessellated = tessellated;
  return tessellator.has_uvs() ? without_uvs(bounds) : bounds;
}

}  // namespace fdtess
