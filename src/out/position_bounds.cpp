#include "out/position_bounds.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "out/binary_stream.h"
#include "tess/gather.h"

namespace fdtess {
namespace {

// The float next to f toward -infinity (toward +infinity: `up`), as std::nextafter gives it
// for every f but NaN, without its library call: the call took most of the boxes' time.
float next_float(float f, bool up) {
  if (f == 0) return up ? std::numeric_limits<float>::denorm_min() : -std::numeric_limits<float>::denorm_min();
  const auto bits = std::bit_cast<std::uint32_t>(f);
  return std::bit_cast<float>((f > 0) == up ? bits + 1 : bits - 1);
}

// An axis-aligned box in float that holds points given in double: half the memory of
// doubles, for an array the size of the mesh.
struct Box {
  std::array<float, 3> lo{HUGE_VALF, HUGE_VALF, HUGE_VALF}, hi{-HUGE_VALF, -HUGE_VALF, -HUGE_VALF};
  void add(const Box& b) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], b.lo[a]);
      hi[a] = std::max(hi[a], b.hi[a]);
    }
  }
};

// The points' box in double, then rounded outwards to a Box once a side: the same box as
// rounding each point, as rounding is monotonic.
struct ExactBox {
  std::array<double, 3> lo{HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  void add(double x, double y, double z) {
    const double p[3] = {x, y, z};
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], p[a]), hi[a] = std::max(hi[a], p[a]);
  }
  void add(const Point3& p) { add(p.x(), p.y(), p.z()); }
  Box rounded_out() const {
    Box b;
    for (int a = 0; a < 3; ++a) {
      const float l = static_cast<float>(lo[a]), h = static_cast<float>(hi[a]);
      b.lo[a] = l > lo[a] ? next_float(l, false) : l;
      b.hi[a] = h < hi[a] ? next_float(h, true) : h;
    }
    return b;
  }
};

// A bicubic Bezier patch's 16 points, row by row (v), u along each row.
using BezierPatch = std::array<Vec3r, 16>;

// The regular face's B-spline patch over `grid` as a Bezier patch: along each axis, the
// segment over p0..p3 has the Bezier points (p0 + 4 p1 + p2, 4 p1 + 2 p2, 2 p1 + 4 p2,
// p1 + 4 p2 + p3) / 6.
BezierPatch bezier_of(const ControlGrid& grid) {
  static constexpr double kToBezier[4][4] = {{1, 4, 1, 0}, {0, 4, 2, 0}, {0, 2, 4, 0}, {0, 1, 4, 1}};
  BezierPatch along_u, out;
  for (int row = 0; row < 4; ++row)
    for (int a = 0; a < 4; ++a) {
      Vec3r s{0, 0, 0};
      for (int c = 0; c < 4; ++c) s += kToBezier[a][c] * grid[4 * row + c];
      along_u[4 * row + a] = s;
    }
  for (int r = 0; r < 4; ++r)
    for (int a = 0; a < 4; ++a) {
      Vec3r s{0, 0, 0};
      for (int c = 0; c < 4; ++c) s += kToBezier[r][c] * along_u[4 * c + a];
      out[4 * r + a] = (1.0 / 36) * s;
    }
  return out;
}

// Per face, the box of the points its limit surface depends on: the corners of every face
// around each of its corners (its one-ring), as the union of its corners' boxes of their faces.
// Cheap, but loose near an extreme: a convex surface's control points stand off it, so on a
// sphere of 600 faces a quarter of the faces had such a box past the extreme that some face's
// samples reached. may_reach() narrows a regular face down to its own patch.
class ControlBoxes {
 public:
  explicit ControlBoxes(const QuadMesh& quads) : m_(quads.mesh), star_(m_.num_vertices()), gatherer_(quads) {
    for (FaceIndex f : m_.faces()) {
      ExactBox points;
      const std::array<VertexIndex, 4> v = corners_of(f.idx());
      for (int k = 0; k < 4; ++k) points.add(m_.point(v[k]));
      const Box face = points.rounded_out();
      for (int k = 0; k < 4; ++k) star_[v[k].idx()].add(face);
    }
  }
  // The box of face f's own corners.
  ExactBox corners(std::uint32_t f) const {
    ExactBox b;
    for (VertexIndex v : corners_of(f)) b.add(m_.point(v));
    return b;
  }
  Box of(std::uint32_t f) const {
    Box b;
    for (VertexIndex v : corners_of(f)) b.add(star_[v.idx()]);
    return b;
  }
  // Whether face f's limit surface may have a point in a box `near` takes: its box of() does,
  // and, for a regular interior face (a bicubic B-spline patch), so does the box of its Bezier
  // points, whose hull holds the patch and lies inside the B-spline one. (Halving the Bezier
  // patches three times over took 6,162 faces of 452,542 instead of 6,173 on the bundled and
  // sample meshes: not worth it.) The roundings are far inside the margin `near` allows.
  template <class Near>
  bool may_reach(std::uint32_t f, const Near& near) {
    if (!near(of(f))) return false;
    ControlGrid grid;
    if (!gatherer_.gather_interior_regular(FaceIndex(f), grid)) return true;
    ExactBox b;
    for (const Vec3r& p : bezier_of(grid)) b.add(p.x, p.y, p.z);
    return near(b.rounded_out());
  }
  // The box of every face's points.
  Box all() const {
    Box b;
    for (const Box& s : star_) b.add(s);
    return b;
  }

 private:
  // Every face of a QuadMesh has 4 corners: a fixed walk, not CGAL's general circulator.
  std::array<VertexIndex, 4> corners_of(std::uint32_t f) const {
    HalfedgeIndex h = m_.halfedge(FaceIndex(f));
    std::array<VertexIndex, 4> v;
    for (int k = 0; k < 4; ++k, h = m_.next(h)) v[k] = m_.target(h);
    return v;
  }

  const SurfaceMesh& m_;
  std::vector<Box> star_;
  NeighbourhoodGatherer gatherer_;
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
template <class AnyBox>
double reach(const AnyBox& b, int e) { return e & 1 ? -double(b.lo[e / 2]) : double(b.hi[e / 2]); }
double extreme(const Bounds& b, int e) { return e & 1 ? -double(b.min[e / 2]) : double(b.max[e / 2]); }

// Calls sample(k) for every face k of the range (counted from its first) that may reach an
// extreme, as `found` (the bounds of the samples so far, sample() adding to them) shows. Two
// passes: first, toward each extreme, the face with the furthest corner, as a start for
// `found` (the faces of the furthest one-ring tie, and most of them fall short); then every
// face whose surface may come within `margin` of an extreme found (ControlBoxes::may_reach).
// A face left out has every sample short of a value that was written.
template <class Sample>
void sample_near_extremes(ControlBoxes& boxes, FaceRange range, double margin, const Bounds& found,
                          Sample&& sample) {
  if (range.size() == 0) return;
  std::array<std::uint32_t, kExtremes> furthest{};
  std::array<double, kExtremes> furthest_reach{};
  for (std::uint32_t k = 0; k < range.size(); ++k) {
    const ExactBox b = boxes.corners(range.first + k);
    for (int e = 0; e < kExtremes; ++e)
      if (const double r = reach(b, e); k == 0 || r > furthest_reach[e]) furthest[e] = k, furthest_reach[e] = r;
  }
  for (const std::uint32_t k : furthest) sample(k);
  for (std::uint32_t k = 0; k < range.size(); ++k) {
    auto near = [&](const Box& b) {
      for (int e = 0; e < kExtremes; ++e)
        if (reach(b, e) + margin >= extreme(found, e)) return true;
      return false;
    };
    if (boxes.may_reach(range.first + k, near)) sample(k);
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
  ControlBoxes boxes(tessellator.quad_mesh());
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
