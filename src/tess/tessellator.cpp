#include "tess/tessellator.h"

#include <algorithm>
#include <cstdint>
#include <string>

#include "tess/extraordinary_plans.h"
#include "tess/face_emitter.h"
#include "tess/face_plan_cache.h"
#include "tess/row_kernel.h"
#include "tess/gather.h"
#include "tess/lattice_emitter.h"
#include "mesh/uv_mesh.h"
#include "tess/face_uvs.h"
#include "tess/seam_positions.h"
#include "tess/small_patch.h"
#include "tess/whole_patch_emitter.h"
#include "tess/parallel_tessellation.h"
#include "tess/row_slots.h"
#include "util/error.h"

namespace fdtess {
namespace {

// Samples are handed to the sink in runs of at most this many: a fixed buffer, so the
// tessellator's memory does not grow with the row length 2^depth + 1.
constexpr int kSpanCapacity = 256;

// The rows of a small face or of a lattice of points, gathered for the sink: kept by the
// worker, so that starting a face does not clear 12 KiB.
struct SpanArrays {
  Vec3r positions[kSpanCapacity + kRowKernelSlack];
  Vec3r normals[kSpanCapacity + kRowKernelSlack];
};

// Row j of `face`, `length` samples, to the sink in spans of at most kSpanCapacity from the
// start of the row (uvs null: none).
__attribute__((always_inline)) inline void send_row(SampleSink& sink, std::uint32_t face, int j, int length,
                                                    const Vec3r* positions, const Vec3r* normals, const Vec2r* uvs,
                                                    bool unit_normals) {
  for (int first = 0; first < length; first += kSpanCapacity) {
    const int count = std::min(kSpanCapacity, length - first);
    sink.samples({face, j, first, count, positions + first, normals ? normals + first : nullptr,
                  uvs ? uvs + first : nullptr, unit_normals});
  }
}

// A face's rows, as the row emitters hand them over, to the sink in spans of kSpanCapacity
// from the start of each row: the spans are the same whichever emitter gives the row, so the
// output is too.
struct RowsToSink {
  SampleSink& sink;
  std::uint32_t face;
  int length;
  // Inlined into each emitter's loop: a call per row was 10% of a regular face's emission.
  __attribute__((always_inline)) void row(int j, const Vec3r* positions, const Vec3r* normals, bool unit_normals) {
    send_row(sink, face, j, length, positions, normals, nullptr, unit_normals);
  }
};

// The same with texture coordinates and the positions borrowed across UV seams: each border
// sample is given its borrowed position, in the order of the row. The emitters hand over rows
// of their own buffers, written in place.
struct TexturedRowsToSink {
  SampleSink& sink;
  std::uint32_t face;
  int length;
  UvRows& uvs;
  SeamPositions& borrowed;
  void row(int j, Vec3r* positions, const Vec3r* normals, bool unit_normals) {
    const Vec2r* uv = uvs.row(j);
    const int n = length - 1;
    if (borrowed.active() && (j == 0 || j == n)) {  // seams lie on the face's border
      for (int i = 0; i <= n; ++i) borrowed.apply(i, j, positions[i]);
    } else if (borrowed.active()) {
      borrowed.apply(0, j, positions[0]);
      borrowed.apply(n, j, positions[n]);
    }
    send_row(sink, face, j, length, positions, normals, uv, unit_normals);
  }
};

// Rows [row_begin, row_end) of a plan that is_point_lattice() takes, of at most
// kSpanCapacity points each: the points' values as they are, the normals with no promise
// (FaceEmitter's rows make none either, so the bytes are the same as through it).
template <class Rows>
void emit_point_rows(const FacePlan& plan, int row_begin, int row_end, bool normals, SpanArrays& spans,
                     Rows& rows) {
  const int n = plan.size + 1;
  for (int j = row_begin; j < row_end; ++j) {
    const PlacedPoint* row = plan.points.data() + static_cast<std::size_t>(j) * n;
    for (int i = 0; i < n; ++i) {
      spans.positions[i] = row[i].sample.position;
      spans.normals[i] = row[i].sample.normal;
    }
    rows.row(j, spans.positions, normals ? spans.normals : nullptr, false);
  }
}

// Rows [row_begin, row_end) of a whole-face patch small enough to sample (small_patch.h).
void emit_sampled_rows(const PlacedPatch& patch, int row_begin, int row_end, bool normals, SpanArrays& spans,
                       RowsToSink& rows) {
  const int n = patch.size + 1;
  sample_whole_patch_rows(patch, spans.positions, normals ? spans.normals : nullptr);
  for (int j = row_begin; j < row_end; ++j)
    rows.row(j, spans.positions + j * n, normals ? spans.normals + j * n : nullptr, false);
}

// "line 12" (or "mesh 0 primitive 1") for face f of the control mesh, else "face f".
std::string face_place(const PolygonSoup& soup, std::size_t f) {
  if (soup.face_origin.has(f)) return soup.face_origin[f];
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
    : options_(options), plan_cache_(std::make_shared<FacePlanCache>(options.plan_cache_bytes)) {
  build(control, nullptr);
}

Tessellator::Tessellator(ControlMesh& control, const TessellationOptions& options, ControlMeshUse use)
    : options_(options), plan_cache_(std::make_shared<FacePlanCache>(options.plan_cache_bytes)) {
  build(control, use == ControlMeshUse::kTake ? &control : nullptr);
}

void Tessellator::build(const ControlMesh& control, ControlMesh* owner) {
  const TessellationOptions& options = options_;
  const bool quads = all_quads(control);
  if (options.depth < 0 || options.depth > kMaxDepth)
    throw UsageError("depth " + std::to_string(options.depth) + " is out of range 0.." + std::to_string(kMaxDepth));
  if (!quads && options.depth < 1)
    throw UsageError("depth 0 needs an all-quad mesh: this mesh has non-quad faces, which take one subdivision level");
  check_valences(control, !quads);
  if (options.crease_method) crease_method_ = *options.crease_method;
  else if (control.soup.crease_method == "chaikin") crease_method_ = CreaseMethod::kChaikin;
  // The UV mesh is built from the control mesh's connectivity, so before that may be taken.
  std::optional<UvMesh> uv;
  if (options.uv != UvMode::kNone && !control.soup.corner_uv.empty())
    uv = build_uv_mesh(control, options.uv, options.boundary, options.creases);
  const CreaseSettings creases{options.creases, crease_method_};
  // From here on control.mesh may be empty: only its soup is read.
  quads_ = owner ? take_quad_mesh(*owner, options.boundary, creases) : make_quad_mesh(control, options.boundary, creases);
  face_depth_ = quads ? options.depth : options.depth - 1;
  for (VertexIndex v : quads_.mesh.vertices())
    max_valence_ = std::max(max_valence_, static_cast<int>(quads_.mesh.degree(v)));
  if (max_valence_ > kMaxValence)
    throw InputError(control.soup.source, "", "a vertex has " + std::to_string(max_valence_) +
                     " edges; at most " + std::to_string(kMaxValence) + " are supported");
  if (options.plan_cache_bytes > 0) layout_counts_ = std::make_shared<const LayoutCounts>(LayoutCounts::of(quads_));
  if (uv) set_up_uvs(control.soup, std::move(*uv));
}

void Tessellator::set_up_uvs(const PolygonSoup& soup, UvMesh&& uv) {
  uv_seam_edges_ = uv.seam_edges;
  if (options_.uv == UvMode::kLinear) {
    uv_quads_ = take_quad_mesh(uv.control, uv.boundary);
    linear_uvs_ = linear_corner_uvs(soup, quads_);
  } else {
    TessellationOptions o;
    o.depth = options_.depth;
    o.boundary = uv.boundary;
    o.normals = false;
    o.creases = true;
    o.crease_method = crease_method_;
    o.uv = UvMode::kNone;
    uv_tessellator_ = std::make_unique<Tessellator>(uv.control, o, ControlMeshUse::kTake);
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
      : gatherer(quads),
        planner(o.boundary, t.crease_method_, max_valence),
        extraordinary(*t.plan_cache_, t.face_depth_, t.layout_counts_.get()),
        emitter(o.normals),
        whole_patch(o.normals, four_rows),
        lattice(o.normals),
        normals(o.normals) {
    neighbourhood.reserve(neighbourhood_quads(max_valence), neighbourhood_points(max_valence));
  }
  // Texture coordinates and seam values, for a tessellator that has UVs.
  std::unique_ptr<UvRows> uvs;
  std::unique_ptr<SeamPositions> borrowed;
  std::unique_ptr<TessellationWorker> owners;
  LocalMesh neighbourhood;
  NeighbourhoodGatherer gatherer;
  FacePlanner planner;
  ExtraordinaryPlans extraordinary;
  FacePlan plan;
  FaceEmitter<double> emitter;
  FourRowBuffers four_rows;  // before the emitters that hold it
  WholePatchEmitter whole_patch;
  LatticeEmitter lattice;
  SpanArrays spans;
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
  state_->borrowed = std::make_unique<SeamPositions>(n, *state_->owners);
}

TessellationWorker::~TessellationWorker() = default;

void TessellationWorker::run(SampleSink& sink, std::size_t first, std::size_t last) {
  for (std::size_t f = first; f < last; ++f) run_rows(sink, f, 0, tess_.lattice_size() + 1);
}

void TessellationWorker::run_rows(SampleSink& sink, std::size_t f, int row_begin, int row_end) {
  State& st = *state_;
  const FaceIndex face(static_cast<std::uint32_t>(f));
  if (st.planned_face != f) {
    // The grid is gathered straight into the plan's one patch: built aside and copied in, its
    // 384 bytes were copied twice a face, over a quarter of this function's time on a mesh of
    // regular and irregular faces. Where the gathering fails, the paths below make the whole
    // plan afresh; the plan shrinks to one patch only for a regular face, since a table's plan
    // that grew it back would make its patches anew.
    if (st.plan.patches.empty()) st.plan.patches.resize(1);
    PlacedPatch& whole = st.plan.patches[0];
    if (st.gatherer.gather_interior_regular(face, whole.grid)) {
      st.plan.size = tess_.lattice_size();
      st.plan.points.clear();
      st.plan.patches.resize(1);
      whole.i0 = 0;
      whole.j0 = 0;
      whole.size = st.plan.size;
    } else if (const auto served = st.extraordinary.plan(face, st.gatherer, st.neighbourhood, st.planner, st.plan);
               served != ExtraordinaryPlans::Outcome::kPlanned) {
      const int quad = st.gatherer.gather(face, st.neighbourhood, false);
      const bool tabulated = served == ExtraordinaryPlans::Outcome::kGathered &&
                             tess_.plan_cache_->plan(st.neighbourhood, quad, tess_.face_depth_, st.planner, st.plan);
      if (!tabulated) {
        st.neighbourhood.link();
        if (!st.planner.plan(st.neighbourhood, quad, tess_.face_depth_, st.plan))
          throw std::logic_error("face " + std::to_string(f) + ": incomplete neighbourhood");
      }
    }
    // FaceEmitter takes a small face's samples as points; the rows below sample it themselves.
    if (st.uvs && samples_whole_patch(st.plan)) sample_whole_patch(st.plan);
    st.planned_face = f;
  }
  const auto id = static_cast<std::uint32_t>(f);
  if (row_begin == 0) sink.begin_face(id, st.plan.size);
  if (st.uvs) {
    st.uvs->begin(id);
    st.borrowed->begin(tess_.seams_.of(id));
  }
  // One flat chain, each case with its own sink: gathered into a helper taking the sink by
  // reference, the same choices cost 480 more instructions a face (the Duck at depth 5).
  if (!st.uvs && samples_whole_patch(st.plan)) {
    RowsToSink rows{sink, id, st.plan.size + 1};
    emit_sampled_rows(st.plan.patches[0], row_begin, row_end, st.normals, st.spans, rows);
  } else if (!st.uvs && WholePatchEmitter::takes(st.plan)) {
    RowsToSink rows{sink, id, st.plan.size + 1};
    st.whole_patch.emit(st.plan.patches[0], row_begin, row_end, rows);
  } else if (!st.uvs && st.plan.size < kSpanCapacity && is_point_lattice(st.plan)) {
    RowsToSink rows{sink, id, st.plan.size + 1};
    emit_point_rows(st.plan, row_begin, row_end, st.normals, st.spans, rows);
  } else if (!st.uvs && LatticeEmitter::takes(st.plan)) {
    RowsToSink rows{sink, id, st.plan.size + 1};
    st.lattice.emit(st.plan, row_begin, row_end, rows);
  } else if (!st.uvs) {
    RowsToSink rows{sink, id, st.plan.size + 1};
    RowSlots<RowsToSink> slots(st.four_rows, st.normals, rows);
    st.emitter.emit(st.plan, slots, row_begin, row_end);
  } else if (WholePatchEmitter::takes(st.plan)) {
    TexturedRowsToSink rows{sink, id, st.plan.size + 1, *st.uvs, *st.borrowed};
    st.whole_patch.emit(st.plan.patches[0], row_begin, row_end, rows);
  } else if (st.plan.size < kSpanCapacity && is_point_lattice(st.plan)) {
    TexturedRowsToSink rows{sink, id, st.plan.size + 1, *st.uvs, *st.borrowed};
    emit_point_rows(st.plan, row_begin, row_end, st.normals, st.spans, rows);
  } else if (LatticeEmitter::takes(st.plan)) {
    TexturedRowsToSink rows{sink, id, st.plan.size + 1, *st.uvs, *st.borrowed};
    st.lattice.emit(st.plan, row_begin, row_end, rows);
  } else {
    TexturedRowsToSink rows{sink, id, st.plan.size + 1, *st.uvs, *st.borrowed};
    RowSlots<TexturedRowsToSink> slots(st.four_rows, st.normals, rows);
    st.emitter.emit(st.plan, slots, row_begin, row_end);
  }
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
    // The run's own test first (TessellationWorker::run_rows): most faces pass it, at a
    // fraction of the cost of gathering their neighbourhood.
    if (gatherer.gather_interior_regular(FaceIndex(static_cast<std::uint32_t>(f)), grid)) {
      ++counts.regular;
      continue;
    }
    const int quad = gatherer.gather(FaceIndex(static_cast<std::uint32_t>(f)), neighbourhood);
    if (gather_regular_patch(neighbourhood, quad, options_.boundary, grid, ring))
      ++counts.regular;
    else
      ++counts.irregular;
  }
  return counts;
}

}  // namespace fdtess
