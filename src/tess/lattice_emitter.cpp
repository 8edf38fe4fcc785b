#include "tess/lattice_emitter.h"

#include <algorithm>
#include <stdexcept>

#include "tess/small_patch.h"
#include "tess/whole_patch_emitter.h"

namespace fdtess {
namespace {

// Runs shorter than this go to fd_row one by one: for them, copying and stepping four rows'
// differences into place costs more than fd_four_rows saves.
constexpr int kMinGroupedRun = 9;

std::uint64_t points_from(int start, int count) { return ((std::uint64_t{1} << count) - 1) << start; }

}  // namespace

void LatticeEmitter::fill(const FacePlan& plan, int row_begin, int row_end) {
  if (plan.size > kMaxSize) throw std::logic_error("a face too large for the lattice buffer");
  if (positions_.empty()) {
    const std::size_t room = static_cast<std::size_t>(kMaxSize + 1) * (kMaxSize + 1 + kRowKernelSlack);
    positions_.resize(room);
    if (normals_) normal_buffer_.resize(room);
    order_.reserve(kMaxPlacedPatches);
  }
  stride_ = plan.size + 1 + kRowKernelSlack;
  for (int j = row_begin; j < row_end; ++j) {
    cursor_[j] = 0;
    covered_[j] = 0;
    unit_[j] = normals_;
  }
  // FaceEmitter's order: a point shared by patches is the first one's.
  order_.clear();
  for (const PlacedPatch& p : plan.patches)
    if (p.j0 < row_end && p.j0 + p.size >= row_begin) order_.push_back(&p);
  std::sort(order_.begin(), order_.end(), [](const PlacedPatch* x, const PlacedPatch* y) {
    return x->i0 < y->i0 || (x->i0 == y->i0 && x->j0 < y->j0);
  });
  for (const PlacedPatch* p : order_) place_patch(*p, row_begin, row_end);
  place_points(plan, row_begin, row_end);
}

// Row j's points that `patch` gives, the ones no patch before it took (FaceEmitter's rule):
// from the returned point to the patch's last, none when that is past it. Marks them taken.
int LatticeEmitter::claim(const PlacedPatch& patch, int j) {
  const int start = std::max(cursor_[j], patch.i0), end = patch.i0 + patch.size + 1;
  if (start < end) {
    cursor_[j] = end;
    covered_[j] |= points_from(start, end - start);
  }
  return start;
}

void LatticeEmitter::place_patch(const PlacedPatch& patch, int row_begin, int row_end) {
  const int n = patch.size, i0 = patch.i0;
  if (n <= kMaxEvaluatedPatchSize) {
    evaluate_patch(patch, row_begin, row_end);
    return;
  }
  start_patch_rows(patch.grid.data(), n, normals_, starts_);
  const int first = std::max(patch.j0, row_begin), last = std::min(patch.j0 + n, row_end - 1);
  if (first > patch.j0) step_rows(starts_, normals_, first - patch.j0);
  // Consecutive rows whose part starts at the same point (the patch's first, or the one after
  // a left neighbour's border) go to fd_four_rows together.
  int held = 0, held_start = i0;
  for (int j = first; j <= last; ++j) {
    const int start = claim(patch, j), count = i0 + n + 1 - start;
    if (held > 0 && start != held_start) {
      flush_group(patch, j - held, held, held_start);
      held = 0;
    }
    if (count >= kMinGroupedRun) {
      // Stepped past the patch's last row too: harmless, starts_ is set up afresh per patch.
      copy_and_step_rows(starts_, normals_, &group_[held++], 1);
      held_start = start;
      if (held == 4) {
        flush_group(patch, j - 3, held, start);
        held = 0;
      }
      continue;
    }
    if (count > 0) {
      // Writes one sample of slack past the run, where no patch before this one has written.
      fd_row(starts_.d[0], start - i0, count, position_row(j) + start, normals_ ? normal_row(j) + start : nullptr);
      unit_[j] = false;
    }
    if (j < patch.j0 + n) step_rows(starts_, normals_);
  }
  flush_group(patch, last + 1 - held, held, held_start);
}

// place_patch() for a small patch, evaluated at its points (small_patch.h).
void LatticeEmitter::evaluate_patch(const PlacedPatch& patch, int row_begin, int row_end) {
  const int n = patch.size, i0 = patch.i0, j0 = patch.j0;
  const int first = std::max(j0, row_begin), last = std::min(j0 + n, row_end - 1);
  int skip[kMaxEvaluatedPatchSize + 1];
  for (int j = first; j <= last; ++j) {
    skip[j - j0] = claim(patch, j) - i0;
    if (skip[j - j0] <= n) unit_[j] = false;
  }
  sample_patch_rows(patch.grid.data(), n, first - j0, last - j0, skip, position_row(j0) + i0,
                    normals_ ? normal_row(j0) + i0 : nullptr, static_cast<std::size_t>(stride_));
}

// Writes samples start .. i0 + size of rows first_row .. first_row + held - 1 from group_, and
// one sample of slack past each, where no patch before this one has written.
void LatticeEmitter::flush_group(const PlacedPatch& patch, int first_row, int held, int start) {
  const int skip = start - patch.i0, count = patch.size + 1 - skip;
  if (held == 4) {
    Vec3r* positions[4];
    Vec3r* normals[4];
    for (int r = 0; r < 4; ++r) {
      for (int k = 0; k < skip; ++k) group_[r].step();  // fd_row's own steps to its first sample
      positions[r] = position_row(first_row + r) + start;
      normals[r] = normals_ ? normal_row(first_row + r) + start : nullptr;
    }
    const RowDifferences* const rows[4] = {&group_[0], &group_[1], &group_[2], &group_[3]};
    if (!fd_four_rows(rows, count, positions, normals_ ? normals : nullptr))
      for (int r = 0; r < 4; ++r) unit_[first_row + r] = false;
    return;
  }
  for (int r = 0; r < held; ++r) {
    const int j = first_row + r;
    fd_row(group_[r], skip, count, position_row(j) + start, normals_ ? normal_row(j) + start : nullptr);
    unit_[j] = false;
  }
}

// Mask points go where no patch reached, after the patches, so no kernel's slack overwrites
// them; of two at one place, the first (FaceEmitter's choice).
void LatticeEmitter::place_points(const FacePlan& plan, int row_begin, int row_end) {
  for (const PlacedPoint& p : plan.points) {
    if (p.j < row_begin || p.j >= row_end || p.i < 0 || p.i > plan.size) continue;
    const std::uint64_t bit = std::uint64_t{1} << p.i;
    if (covered_[p.j] & bit) continue;
    covered_[p.j] |= bit;
    const std::size_t k = static_cast<std::size_t>(p.j) * stride_ + p.i;
    positions_[k] = p.sample.position;
    if (normals_) normal_buffer_[k] = p.sample.normal;
    unit_[p.j] = false;
  }
  const std::uint64_t whole_row = points_from(0, plan.size + 1);
  for (int j = row_begin; j < row_end; ++j)
    if (covered_[j] != whole_row) throw std::logic_error("face plan leaves a lattice point uncovered");
}

}  // namespace fdtess
