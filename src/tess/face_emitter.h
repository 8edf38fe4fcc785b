#pragma once
// Turns a FacePlan into the face's lattice rows, in row-major order, by forward differencing:
// each sub-patch keeps the forward differences of its 4 columns (the paper's outer loop) and
// starts a row from the 4 column points whenever the row crosses it (the inner loop). All the
// sub-patches that a row crosses advance together, so a face of any depth comes out row by
// row with state for those sub-patches only, never for the lattice or the whole plan.
//
// Templated on the scalar (see forward_difference.h); `Out` receives every sample once:
//   out.sample(i, j, position, du, dv)   (du, dv: tangents; zero when derivatives are off)
//   out.point(i, j, const LimitSample&)  (a lattice point evaluated by limit masks)
//   out.points(i, j, positions, normals, count) (optional: samples i .. i+count-1 of row j,
//                                         normals null when derivatives are off)
//   out.end_row(j)
// In double, an `Out` that also has
//   out.run(i, j, const RowDifferences& d, skip, count)
//     (samples i .. i+count-1 of row j: d's samples skip .. skip+count-1, d's current one being 0)
// gets each patch's part of a row as one run instead, for tess/row_kernel.h to write in one
// tight loop. Runs are also forward-differenced from row to row: a row's start differences
// along u are linear in the four column points, so they are cubics in v too, and stepping them
// (RowStarts) replaces the per-row set-up, which dominates the small patches near an
// extraordinary vertex. The samples agree with the per-sample path to rounding, not to the bit.
//
// In double, sub-patches (not a whole-face patch) of at most kMaxStatelessPatchSize quads a
// side are not differenced: each row they cross is evaluated from the B-spline basis
// (small_patch.h) and handed over as points, the bits the face's lattice buffer
// (lattice_emitter.h) gives them. They hold no state: along a semi-sharp crease a row crosses
// hundreds of them at high depths, and a differenced patch's state is over a kilobyte.
#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "tess/face_plan.h"
#include "tess/forward_difference.h"
#include "tess/row_kernel.h"
#include "tess/small_patch.h"

namespace fdtess {

// Evaluated row by row, a patch of 4 quads a side took more instructions than its forward
// differences (the Duck at depth 7, the OpenSubdiv car at depth 6); of 1 or 2, fewer.
inline constexpr int kMaxStatelessPatchSize = 2;

// With an `Out` that also has
//   out.four_runs(i, j, rows, count)  (samples i .. i+count-1 of rows j .. j+3, rows[r]'s from
//                                     its current sample on; row_slots.h)
// the patches that the next four rows cross whole, with runs of at least kMinFourRowRun
// samples, go four rows at a time through fd_four_rows, which gives fd_row's bits: the same
// samples as one row at a time. Where two such patches share a border sample, the later one's
// four rows are written first, so the first patch's sample stands, as it does row by row.
inline constexpr int kMinFourRowRun = 9;

template <class T>
class FaceEmitter {
 public:
  explicit FaceEmitter(bool derivatives) : derivatives_(derivatives) {
    // The most a face without creases can need, so that the heap is the same at every depth.
    states_.reserve(kMaxPlacedPatches);
    free_.reserve(kMaxPlacedPatches);
    live_.reserve(kMaxPlacedPatches);
    order_.reserve(kMaxPlacedPatches);
    by_first_row_.reserve(kMaxPlacedPatches);
  }

  // Emits rows [row_begin, row_end) of the face (all of them by default). Rows before
  // row_begin are stepped through, not skipped, so every row comes out bit-identical to a
  // whole-face run: a face can be cut into bands for parallel work.
  template <class Out>
  void emit(const FacePlan& plan, Out& out, int row_begin = 0, int row_end = -1);

 private:
  struct PatchState {
    const PlacedPatch* patch;
    T h;
    RowStarts rows;  // runs only: the row's start differences, stepped along v
                     // (set up by start_patch_rows, row_kernel.h)
    int four_rows_through;  // the last row emit_four_rows gave it and stepped it past, or -1
  };
  // The per-sample path's state of a patch, kept apart so that the runs' states stay small.
  struct ColumnState {
    CubicFd<T> column[4];     // C_a(v) = sum_b B_b(v) P[a][b]
    QuadraticFd<T> slope[4];  // C_a'(v)
  };

  template <class Out>
  static constexpr bool kRuns = std::is_same_v<T, double> && requires(Out& o, const RowDifferences& d) { o.run(0, 0, d, 0, 0); };
  template <class Out>
  static constexpr bool kFourRuns =
      kRuns<Out> && requires(Out& o, const RowDifferences* const rows[4]) { o.four_runs(0, 0, rows, 0); };

  void start_columns(const PatchState& s, ColumnState& c) const;
  void step_columns(ColumnState& c) const;
  template <class Out>
  void emit_row(const PatchState& s, const ColumnState* c, int j, int first_i, Out& out) const;  // c: null for runs
  // Row j of an evaluated patch, from lattice position first_i on.
  template <class Out>
  void emit_evaluated_row(const PlacedPatch& p, int j, int first_i, Out& out) const;
  // Rows j .. j+3 of the live patches that cross all four with long enough runs.
  template <class Out>
  void emit_four_rows(int j, Out& out);
  // A whole-face patch stays differenced, as WholePatchEmitter differences it.
  static bool evaluated(const PlacedPatch& p, int face_size) {
    return std::is_same_v<T, double> && p.size <= kMaxStatelessPatchSize && p.size < face_size;
  }

  // A patch's state lives only while rows cross it, in a slot of states_ reused after it
  // leaves: a face along a semi-sharp crease has hundreds of sub-patches at high depths, but a
  // row crosses far fewer of those that are differenced, and a state is over a kilobyte.
  struct Live {
    const PlacedPatch* patch;
    std::size_t order;  // its place in order_
    std::size_t slot;   // its state in states_; kNoState for an evaluated patch
  };
  static constexpr std::size_t kNoState = SIZE_MAX;
  std::size_t acquire_state();

  bool derivatives_;
  std::vector<PatchState> states_;
  std::vector<ColumnState> columns_;       // the per-sample path's, by states_ slot
  std::vector<std::size_t> free_;          // states_ slots not in use
  std::vector<const PlacedPatch*> order_;
  std::vector<std::size_t> by_first_row_;  // order_ indices by first row
  std::vector<Live> live_;                 // the current row's patches, in the order of order_
  RowDifferences four_[4];                 // emit_four_rows's rows
};

template <class T>
std::size_t FaceEmitter<T>::acquire_state() {
  if (free_.empty()) {
    states_.emplace_back();
    return states_.size() - 1;
  }
  const std::size_t slot = free_.back();
  free_.pop_back();
  return slot;
}

template <class T>
void FaceEmitter<T>::start_columns(const PatchState& s, ColumnState& c) const {
  for (int a = 0; a < 4; ++a) {
    Vec3<T> p[4];
    for (int b = 0; b < 4; ++b) {
      const Vec3r& q = s.patch->grid[4 * b + a];
      p[b] = {T(q.x), T(q.y), T(q.z)};
    }
    const auto coefficients = bspline_coefficients(p);
    c.column[a] = cubic_start(coefficients, s.h);
    if (derivatives_) c.slope[a] = derivative_start(coefficients, s.h);
  }
}

template <class T>
void FaceEmitter<T>::step_columns(ColumnState& c) const {
  for (int a = 0; a < 4; ++a) {
    c.column[a].step();
    if (derivatives_) c.slope[a].step();
  }
}

template <class T>
template <class Out>
void FaceEmitter<T>::emit_row(const PatchState& s, const ColumnState* c, int j, int first_i, Out& out) const {
  const int i0 = s.patch->i0, n = s.patch->size;
  if constexpr (kRuns<Out>) {
    // The run starts after the samples a patch to the left already gave (at most its border).
    const int skip = std::max(first_i - i0, 0);
    if (skip <= n) out.run(i0 + skip, j, s.rows.d[0], skip, n + 1 - skip);
  } else {
    Vec3<T> q[4], r[4];
    for (int a = 0; a < 4; ++a) q[a] = c->column[a].f;
    const auto cq = bspline_coefficients(q);
    CubicFd<T> pos = cubic_start(cq, s.h);
    QuadraticFd<T> du{};
    CubicFd<T> dv{};
    if (derivatives_) {
      for (int a = 0; a < 4; ++a) r[a] = c->slope[a].f;
      du = derivative_start(cq, s.h);
      dv = cubic_start(bspline_coefficients(r), s.h);
    }
    for (int i = 0;; ++i) {
      if (i0 + i >= first_i) out.sample(i0 + i, j, pos.f, du.f, dv.f);
      if (i == n) break;
      pos.step();
      if (derivatives_) {
        du.step();
        dv.step();
      }
    }
  }
}

template <class T>
template <class Out>
void FaceEmitter<T>::emit_evaluated_row(const PlacedPatch& p, int j, int first_i, Out& out) const {
  const int n = p.size, r = j - p.j0;
  int skip[kMaxStatelessPatchSize + 1] = {};
  skip[r] = std::max(first_i - p.i0, 0);
  if (skip[r] > n) return;
  Vec3r positions[kMaxStatelessPatchSize + 1 + kRowKernelSlack], normals[kMaxStatelessPatchSize + 1 + kRowKernelSlack];
  // Stride 0: the one row r lands at the start of the arrays.
  sample_patch_rows(p.grid.data(), n, r, r, skip, positions, derivatives_ ? normals : nullptr, 0);
  if constexpr (requires { out.points(0, 0, positions, normals, 0); }) {
    out.points(p.i0 + skip[r], j, positions + skip[r], derivatives_ ? normals + skip[r] : nullptr, n + 1 - skip[r]);
    return;
  }
  LimitSample sample;
  for (int i = skip[r]; i <= n; ++i) {
    sample.position = positions[i];
    if (derivatives_) sample.normal = normals[i];
    out.point(p.i0 + i, j, sample);
  }
}

template <class T>
template <class Out>
void FaceEmitter<T>::emit_four_rows(int j, Out& out) {
  for (auto entry = live_.rbegin(); entry != live_.rend(); ++entry) {
    const PlacedPatch& p = *entry->patch;
    if (entry->slot == kNoState || p.j0 + p.size < j + 3 || p.size + 1 < kMinFourRowRun) continue;
    PatchState& s = states_[entry->slot];
    if (j == p.j0) start_patch_rows(p.grid.data(), p.size, derivatives_, s.rows);
    // After the patch's last row the step is wasted, but harmless: the patch leaves.
    copy_and_step_rows(s.rows, derivatives_, four_, 4);
    const RowDifferences* const rows[4] = {&four_[0], &four_[1], &four_[2], &four_[3]};
    out.four_runs(p.i0, j, rows, p.size + 1);
    s.four_rows_through = j + 3;
  }
}

template <class T>
template <class Out>
void FaceEmitter<T>::emit(const FacePlan& plan, Out& out, int row_begin, int row_end) {
  if (row_end < 0) row_end = plan.size + 1;
  // Sorted as pointers: a PatchState is over a kilobyte, too big to move around in a sort.
  order_.clear();
  for (const auto& p : plan.patches) order_.push_back(&p);
  std::sort(order_.begin(), order_.end(), [](const PlacedPatch* x, const PlacedPatch* y) {
    return x->i0 < y->i0 || (x->i0 == y->i0 && x->j0 < y->j0);
  });
  const std::size_t active = order_.size();
  std::size_t point = 0;
  const auto& points = plan.points;
  // Fills lattice positions [cursor, end) of row j from the limit-mask points.
  auto fill_points = [&](int j, int& cursor, int end) {
    for (; cursor < end; ++cursor) {
      while (point < points.size() && (points[point].j < j || (points[point].j == j && points[point].i < cursor))) ++point;
      if (point == points.size() || points[point].j != j || points[point].i != cursor)
        throw std::logic_error("face plan leaves a lattice point uncovered");
      out.point(cursor, j, points[point].sample);
    }
  };
  // The patches that row j crosses, in the order above: they join at their first row and
  // leave after their last, so a row visits only its own.
  by_first_row_.resize(active);
  for (std::size_t k = 0; k < active; ++k) by_first_row_[k] = k;
  std::stable_sort(by_first_row_.begin(), by_first_row_.end(),
                   [&](std::size_t x, std::size_t y) { return order_[x]->j0 < order_[y]->j0; });
  free_.clear();
  for (std::size_t slot = 0; slot < states_.size(); ++slot) free_.push_back(slot);
  live_.clear();
  std::size_t joining = 0;
  for (int j = 0; j < row_end; ++j) {
    const bool wanted = j >= row_begin;
    for (; joining < active && order_[by_first_row_[joining]]->j0 == j; ++joining) {
      const std::size_t k = by_first_row_[joining];
      const Live entry{order_[k], k, evaluated(*order_[k], plan.size) ? kNoState : acquire_state()};
      if (entry.slot != kNoState) {
        PatchState& s = states_[entry.slot];
        s.patch = order_[k];
        s.h = T(1.0 / s.patch->size);
        s.four_rows_through = -1;
        if constexpr (!kRuns<Out>)
          if (columns_.size() < states_.size()) columns_.resize(states_.size());
      }
      live_.insert(std::upper_bound(live_.begin(), live_.end(), entry,
                                    [](const Live& x, const Live& y) { return x.order < y.order; }),
                   entry);
    }
    if constexpr (kFourRuns<Out>)
      if (wanted && (j - row_begin) % 4 == 0 && j + 4 <= row_end) emit_four_rows(j, out);
    int cursor = 0;
    for (const Live& entry : live_) {
      const PlacedPatch& p = *entry.patch;
      if (entry.slot == kNoState) {
        if (wanted && p.i0 + p.size >= cursor) {
          fill_points(j, cursor, p.i0);
          emit_evaluated_row(p, j, cursor, out);
          cursor = p.i0 + p.size + 1;
        }
        continue;
      }
      PatchState& s = states_[entry.slot];
      ColumnState* c = nullptr;
      if constexpr (!kRuns<Out>) c = &columns_[entry.slot];
      const bool given = s.four_rows_through >= j;  // and started and stepped
      if (j == p.j0 && !given) {
        if constexpr (kRuns<Out>) start_patch_rows(p.grid.data(), p.size, derivatives_, s.rows);
        else start_columns(s, *c);
      }
      if (wanted && p.i0 + p.size >= cursor) {
        fill_points(j, cursor, p.i0);
        if (!given) emit_row(s, c, j, cursor, out);
        cursor = p.i0 + p.size + 1;
      }
      if (j < p.j0 + p.size && !given) {
        if constexpr (kRuns<Out>) step_rows(s.rows, derivatives_);
        else step_columns(*c);
      }
    }
    std::erase_if(live_, [&](const Live& entry) {
      const PlacedPatch& p = *entry.patch;
      if (p.j0 + p.size != j) return false;
      if (entry.slot != kNoState) free_.push_back(entry.slot);
      return true;
    });
    if (!wanted) continue;
    fill_points(j, cursor, plan.size + 1);
    out.end_row(j);
  }
}

}  // namespace fdtess
