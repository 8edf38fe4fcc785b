#include "tess/tessellator.h"

#include <algorithm>
#include <cstdint>
#include <string>

#include "tess/face_emitter.h"
#include "tess/gather.h"
#include "mesh/uv_mesh.h"
#include "tess/parallel_tessellation.h"
#include "util/error.h"

namespace fdtess {
namespace {

// Samples are handed to the sink in runs of at most this many: a fixed buffer, so the
// tessellator's memory does not grow with the row length 2^depth + 1.
constexpr int kSpanCapacity = 256;

// Texture coordinates of one face's lattice rows, for the span buffer: interpolated from the
// face's corners (linear mode), or tessellated from the UV mesh a band of rows at a time, so
// that memory stays O(row length) at any depth.
class UvRows {
 public:
  UvRows(const Tessellator* uv_tessellator, const std::vector<std::array<Vec2r, 4>>* linear, int size)
      : linear_(linear), n_(size) {
    if (uv_tessellator) {
      worker_ = std::make_unique<TessellationWorker>(*uv_tessellator);
      band_rows_ = std::max(1, kBandSamples / (size + 1));
      rows_.resize(static_cast<std::size_t>(band_rows_) * (size + 1));
    }
  }

  void begin(std::uint32_t face) {
    face_ = face;
    band_begin_ = band_end_ = -1;
  }

  Vec2r at(int i, int j) {
    if (!worker_) {
      const auto& c = (*linear_)[face_];
      const double s = i * inv_n_, t = j * inv_n_;  // exact: n is a power of two
      const double w0 = (1 - s) * (1 - t), w1 = s * (1 - t), w2 = s * t, w3 = (1 - s) * t;
      return {w0 * c[0].x + w1 * c[1].x + w2 * c[2].x + w3 * c[3].x,
              w0 * c[0].y + w1 * c[1].y + w2 * c[2].y + w3 * c[3].y};
    }
    if (j < band_begin_ || j >= band_end_) fill(j);
    return rows_[static_cast<std::size_t>(j - band_begin_) * (n_ + 1) + i];
  }

 private:
  static constexpr int kBandSamples = 1 << 15;

  struct Collector : SampleSink {
    UvRows* rows;
    void samples(const SampleSpan& s) override {
      Vec2r* out = rows->rows_.data() + static_cast<std::size_t>(s.row - rows->band_begin_) * (rows->n_ + 1) + s.first;
      for (int k = 0; k < s.count; ++k) out[k] = {s.positions[k].x, s.positions[k].y};
    }
  };

  void fill(int j) {
    band_begin_ = j;
    band_end_ = std::min(j + band_rows_, n_ + 1);
    Collector c;
    c.rows = this;
    worker_->run_rows(c, face_, band_begin_, band_end_);
  }

  const std::vector<std::array<Vec2r, 4>>* linear_;
  int n_;
  double inv_n_ = 1.0 / n_;
  std::unique_ptr<TessellationWorker> worker_;
  int band_rows_ = 1;
  std::vector<Vec2r> rows_;
  std::uint32_t face_ = 0;
  int band_begin_ = -1, band_end_ = -1;
};

// The positions a face takes across UV seams (seam_sources.h), fetched as the face's rows reach
// them: per borrowed element a segment of at most kSegment steps is kept, so memory does not
// grow with the depth. Normals stay the face's own: where a seam is also a sharp crease, each
// side has its own normal.
class BorrowedValues {
 public:
  BorrowedValues(int size, TessellationWorker& owners) : n_(size), owners_(owners) {}

  void begin(const FaceBorrows* b) {
    borrows_ = b;
    for (Segment& s : segments_) s.first = s.last = -1;
  }

  // Replaces p by the borrowed position where (i, j) is a borrowed sample.
  void apply(int i, int j, Vec3r& p) {
    if (!borrows_ || (i != 0 && i != n_ && j != 0 && j != n_)) return;
    int e, t;
    element_of(i, j, e, t);
    if (!(borrows_->elements & (1u << e))) return;
    Segment& s = segments_[e];
    if (t < s.first || t > s.last) fetch(e, t);
    p = s.positions[t - s.first];
  }

 private:
  static constexpr int kSegment = 256;
  struct Segment {
    int first = -1, last = -1;  // steps held, inclusive
    Vec3r positions[kSegment];
  };

  // Steps [t, ...) of element e in the order our rows reach them: edges 2 and 3 are reached
  // from their far end.
  void fetch(int e, int t) {
    Segment& s = segments_[e];
    const bool backwards = e == 6 || e == 7;
    if (e < 4) s.first = s.last = 0;
    else if (backwards) s.first = std::max(1, t - kSegment + 1), s.last = t;
    else s.first = t, s.last = std::min(n_ - 1, t + kSegment - 1);
    const int theirs = borrows_->from[e].element;
    int lo = n_, hi = 0;  // the owner's rows that hold them
    for (int u : {s.first, s.last}) {
      int oi, oj;
      owner_point(theirs, u, oi, oj);
      lo = std::min(lo, oj), hi = std::max(hi, oj);
    }
    Collector c(this, e, theirs);
    owners_.run_rows(c, borrows_->from[e].owner, lo, hi + 1);
  }

  // The owner's lattice point for our step t: the same corner, or the same edge run the other
  // way (the two faces of an edge of an oriented mesh run it in opposite directions).
  void owner_point(int owner_element, int t, int& i, int& j) const {
    if (owner_element < 4) {
      i = (owner_element == 1 || owner_element == 2) ? n_ : 0;
      j = (owner_element >= 2) ? n_ : 0;
      return;
    }
    edge_point(owner_element - 4, n_ - t, n_, i, j);
  }
  // Which border element (i, j) is on (corner k = k, edge k = 4 + k), and its step along it.
  void element_of(int i, int j, int& e, int& t) const {
    t = 0;
    if ((i == 0 || i == n_) && (j == 0 || j == n_)) {
      e = j == 0 ? (i == 0 ? 0 : 1) : (i == n_ ? 2 : 3);
      return;
    }
    if (j == 0) e = 4, t = i;
    else if (i == n_) e = 5, t = j;
    else if (j == n_) e = 6, t = n_ - i;
    else e = 7, t = n_ - j;
  }

  // Picks the segment's samples out of the owner's rows.
  struct Collector : SampleSink {
    Collector(BorrowedValues* v, int e, int oe) : values(v), ours(e), theirs(oe) {}
    BorrowedValues* values;
    int ours, theirs;
    void samples(const SampleSpan& s) override {
      const int n = values->n_;
      Segment& seg = values->segments_[ours];
      for (int k = 0; k < s.count; ++k) {
        const int i = s.first + k, j = s.row;
        if (i != 0 && i != n && j != 0 && j != n) continue;
        int e, t;
        values->element_of(i, j, e, t);
        if (e != theirs) continue;
        const int step = theirs < 4 ? 0 : n - t;  // our step
        if (step >= seg.first && step <= seg.last) seg.positions[step - seg.first] = s.positions[k];
      }
    }
  };

  int n_;
  TessellationWorker& owners_;
  const FaceBorrows* borrows_ = nullptr;
  Segment segments_[8];
};

// Collects the emitter's samples into fixed-size spans for the sink.
class SpanBuffer {
 public:
  SpanBuffer(SampleSink& sink, bool normals, UvRows* uvs, BorrowedValues* borrowed)
      : sink_(sink), normals_(normals), uvs_(uvs), borrowed_(borrowed) {}

  void begin(std::uint32_t face) { face_ = face; }
  void sample(int i, int j, const Vec3r& p, const Vec3r& du, const Vec3r& dv) {
    push(i, j, p, normals_ ? normalized(cross(du, dv)) : Vec3r{});
  }
  void point(int i, int j, const LimitSample& s) { push(i, j, s.position, s.normal); }
  void end_row(int) { flush(); }

 private:
  void push(int i, int j, Vec3r p, Vec3r n) {
    if (count_ == kSpanCapacity) flush();
    if (count_ == 0) {
      first_ = i;
      row_ = j;
    }
    if (borrowed_) borrowed_->apply(i, j, p);
    positions_[count_] = p;
    normals_buf_[count_] = n;
    if (uvs_) uvs_buf_[count_] = uvs_->at(i, j);
    ++count_;
  }
  void flush() {
    if (count_ == 0) return;
    sink_.samples({face_, row_, first_, count_, positions_, normals_ ? normals_buf_ : nullptr,
                   uvs_ ? uvs_buf_ : nullptr});
    count_ = 0;
  }

  SampleSink& sink_;
  bool normals_;
  UvRows* uvs_;
  BorrowedValues* borrowed_;
  std::uint32_t face_ = 0;
  int row_ = 0, first_ = 0, count_ = 0;
  Vec3r positions_[kSpanCapacity];
  Vec3r normals_buf_[kSpanCapacity];
  Vec2r uvs_buf_[kSpanCapacity];
};

// Per face of the quad mesh, its four corner UVs under bilinear subdivision: the control
// face's own corners, or for a child of the first step its corner's UV, the midpoints of the
// two edges at it and the face's centroid (OpenSubdiv's FVAR_LINEAR_ALL).
std::vector<std::array<Vec2r, 4>> linear_corner_uvs(const PolygonSoup& soup, const QuadMesh& quads) {
  std::vector<std::array<Vec2r, 4>> out(quads.base_face.size());
  auto uv = [&](std::size_t corner) {
    const Vec2d& t = soup.uvs[soup.corner_uv[corner]];
    return Vec2r{t[0], t[1]};
  };
  auto mid = [](const Vec2r& a, const Vec2r& b) { return Vec2r{0.5 * (a.x + b.x), 0.5 * (a.y + b.y)}; };
  for (std::size_t f = 0; f < out.size(); ++f) {
    const std::size_t b = quads.base_face[f], base = soup.face_offsets[b], n = soup.face_size(b);
    if (!quads.refined) {
      for (std::size_t k = 0; k < 4; ++k) out[f][k] = uv(base + k);
      continue;
    }
    const std::size_t k = quads.sub_face[f];
    Vec2r centre{};
    for (std::size_t c = 0; c < n; ++c) {
      centre.x += uv(base + c).x;
      centre.y += uv(base + c).y;
    }
    centre = {centre.x / double(n), centre.y / double(n)};
    const Vec2r here = uv(base + k);
    out[f] = {here, mid(here, uv(base + (k + 1) % n)), centre, mid(uv(base + (k + n - 1) % n), here)};
  }
  return out;
}

// "line 12" (or "mesh 0 primitive 1") for face f of the control mesh, else "face f".
std::string face_place(const PolygonSoup& soup, std::size_t f) {
  if (f < soup.face_origin.size() && !soup.face_origin[f].empty()) return soup.face_origin[f];
  return "face " + std::to_string(f);
}

// The tessellator's buffers are sized for the largest valence, which must stay bounded: a
// vertex with more edges, or (when the mesh is refined once first) a face with more corners,
// whose centre becomes a vertex of that valence, is refused with its place named.
void check_valences(const ControlMesh& control, bool refined) {
  const SurfaceMesh& m = control.mesh;
  for (VertexIndex v : m.vertices()) {
    const auto degree = static_cast<std::size_t>(m.degree(v));
    if (degree <= static_cast<std::size_t>(kMaxValence)) continue;
    HalfedgeIndex h = m.halfedge(v);
    if (m.is_border(h)) h = m.opposite(h);
    throw InputError(control.soup.source, face_place(control.soup, m.face(h)),
                     "the face's vertex " + std::to_string(static_cast<std::size_t>(v)) +
                         " has " + std::to_string(degree) + " edges; at most " +
                         std::to_string(kMaxValence) + " are supported");
  }
  if (!refined) return;
  for (FaceIndex f : m.faces()) {
    const auto corners = static_cast<std::size_t>(m.degree(f));
    if (corners <= static_cast<std::size_t>(kMaxValence)) continue;
    throw InputError(control.soup.source, face_place(control.soup, f),
                     "the face has " + std::to_string(corners) +
                         " corners, and its centre after one Catmull-Clark step would have as "
                         "many edges; at most " + std::to_string(kMaxValence) +
                         " are supported (split the face)");
  }
}

}  // namespace

Tessellator::Tessellator(const ControlMesh& control, const TessellationOptions& options)
    : options_(options) {
  const bool quads = all_quads(control);
  if (options.depth < 0 || options.depth > kMaxDepth)
    throw UsageError("depth " + std::to_string(options.depth) + " is out of range 0.." + std::to_string(kMaxDepth));
  if (!quads && options.depth < 1)
    throw UsageError("depth 0 needs an all-quad mesh: this mesh has non-quad faces, which take one subdivision level");
  check_valences(control, !quads);
  if (options.crease_method) crease_method_ = *options.crease_method;
  else if (control.soup.crease_method == "chaikin") crease_method_ = CreaseMethod::kChaikin;
  quads_ = make_quad_mesh(control, options.boundary, {options.creases, crease_method_});
  face_depth_ = quads ? options.depth : options.depth - 1;
  for (VertexIndex v : quads_.mesh.vertices())
    max_valence_ = std::max(max_valence_, static_cast<int>(quads_.mesh.degree(v)));
  if (max_valence_ > kMaxValence)
    throw InputError(control.soup.source, "", "a vertex has " + std::to_string(max_valence_) +
                     " edges; at most " + std::to_string(kMaxValence) + " are supported");
  if (options.uv != UvMode::kNone && !control.soup.corner_uv.empty()) set_up_uvs(control);
}

void Tessellator::set_up_uvs(const ControlMesh& control) {
  UvMesh uv = build_uv_mesh(control, options_.uv, options_.boundary, options_.creases);
  uv_seam_edges_ = uv.seam_edges;
  if (options_.uv == UvMode::kLinear) {
    uv_quads_ = make_quad_mesh(uv.control, uv.boundary);
    linear_uvs_ = linear_corner_uvs(control.soup, quads_);
  } else {
    TessellationOptions o;
    o.depth = options_.depth;
    o.boundary = uv.boundary;
    o.normals = false;
    o.creases = true;
    o.crease_method = crease_method_;
    o.uv = UvMode::kNone;
    uv_tessellator_ = std::make_unique<Tessellator>(uv.control, o);
  }
  has_uvs_ = true;
  seams_ = SeamSources(quads_, welding_mesh());
}

const QuadMesh& Tessellator::welding_mesh() const {
  if (!has_uvs_) return quads_;
  return uv_tessellator_ ? uv_tessellator_->quads_ : uv_quads_;
}

struct TessellationWorker::State {
  State(const Tessellator& t, const TessellationOptions& o, int max_valence, const QuadMesh& quads)
      : gatherer(quads), planner(o.boundary, t.crease_method_, max_valence), emitter(o.normals), normals(o.normals) {
    neighbourhood.reserve(neighbourhood_quads(max_valence), neighbourhood_points(max_valence));
  }
  // Texture coordinates and seam values, for a tessellator that has UVs.
  std::unique_ptr<UvRows> uvs;
  std::unique_ptr<BorrowedValues> borrowed;
  std::unique_ptr<TessellationWorker> owners;
  LocalMesh neighbourhood;
  NeighbourhoodGatherer gatherer;
  FacePlanner planner;
  FacePlan plan;
  ControlGrid fast_grid;
  FaceEmitter<double> emitter;
  bool normals;
  std::size_t planned_face = SIZE_MAX;
};

TessellationWorker::TessellationWorker(const Tessellator& tessellator) : TessellationWorker(tessellator, false) {}

TessellationWorker::TessellationWorker(const Tessellator& tessellator, bool own_values_only)
    : tess_(tessellator),
      state_(std::make_unique<State>(tessellator, tessellator.options_, tessellator.max_valence_, tessellator.quads_)) {
  if (own_values_only || !tessellator.has_uvs_) return;
  const int n = tessellator.lattice_size();
  state_->uvs = std::make_unique<UvRows>(tessellator.uv_tessellator_.get(), &tessellator.linear_uvs_, n);
  state_->owners = std::make_unique<TessellationWorker>(tessellator, true);
  state_->borrowed = std::make_unique<BorrowedValues>(n, *state_->owners);
}

TessellationWorker::~TessellationWorker() = default;

void TessellationWorker::run(SampleSink& sink, std::size_t first, std::size_t last) {
  for (std::size_t f = first; f < last; ++f) run_rows(sink, f, 0, tess_.lattice_size() + 1);
}

void TessellationWorker::run_rows(SampleSink& sink, std::size_t f, int row_begin, int row_end) {
  State& st = *state_;
  const FaceIndex face(static_cast<std::uint32_t>(f));
  if (st.planned_face != f) {
    if (st.gatherer.gather_interior_regular(face, st.fast_grid)) {
      st.plan.size = tess_.lattice_size();
      st.plan.points.clear();
      st.plan.patches.assign(1, PlacedPatch{0, 0, st.plan.size, st.fast_grid});
    } else {
      const int quad = st.gatherer.gather(face, st.neighbourhood);
      if (!st.planner.plan(st.neighbourhood, quad, tess_.face_depth_, st.plan))
        throw std::logic_error("face " + std::to_string(f) + ": incomplete neighbourhood");
    }
    st.planned_face = f;
  }
  const auto id = static_cast<std::uint32_t>(f);
  if (row_begin == 0) sink.begin_face(id, st.plan.size);
  if (st.uvs) {
    st.uvs->begin(id);
    st.borrowed->begin(tess_.seams_.of(id));
  }
  SpanBuffer buffer(sink, st.normals, st.uvs.get(), st.borrowed.get());
  buffer.begin(id);
  st.emitter.emit(st.plan, buffer, row_begin, row_end);
  if (row_end == st.plan.size + 1) sink.end_face(id);
}

void Tessellator::run(SampleSink& sink, std::size_t first, std::size_t last) const {
  run_parallel(*this, sink, {options_.threads}, first, last);
}

Tessellator::PatchCounts Tessellator::patch_counts() const {
  PatchCounts counts;
  LocalMesh neighbourhood;
  NeighbourhoodGatherer gatherer(quads_);
  ControlGrid grid;
  VertexRing ring;
  for (std::size_t f = 0; f < faces(); ++f) {
    const int quad = gatherer.gather(FaceIndex(static_cast<std::uint32_t>(f)), neighbourhood);
    if (gather_regular_patch(neighbourhood, quad, options_.boundary, grid, ring))
      ++counts.regular;
    else
      ++counts.irregular;
  }
  return counts;
}

}  // namespace fdtess
