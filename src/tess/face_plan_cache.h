#pragma once
// Plans of irregular faces as tabulated linear maps, as Bfr caches its irregular patches.
//
// Without creases or a boundary nearby, everything FacePlanner computes from a neighbourhood's
// points is linear in them: the local splits, the sub-patches' control points, and the limit
// position and two tangents at each extraordinary corner (the normal is their normalised cross
// product). The map depends only on the neighbourhood's topology and the depth, and
// NeighbourhoodGatherer numbers the points in an order fixed by the topology, so faces alike
// share it: the first such face tabulates it by planning basis points (three per run, one in
// each coordinate); every face then costs one product of that table with its points, instead
// of a chain of local splits, neighbourhood copies, template lookups and ring walks.
//
// A table is a function of its key alone, so a face's plan does not depend on which faces came
// before, on the thread, or on what was evicted: output stays byte-identical for any order and
// any number of threads. The cache is shared by the workers of one tessellation and holds at
// most `capacity_bytes`; the least recently used tables go first.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <shared_mutex>
#include <unordered_map>
#include <vector>

#include "tess/face_plan.h"

namespace fdtess {

// A face plan as a linear map of its neighbourhood's points: every control point of every
// sub-patch, and the limit position and tangents of every mask point, is one row of weights.
class LinearFacePlan {
 public:
  // Tabulates the plan `planner` makes of face `quad` of `neighbourhood` at `depth`. Returns
  // null when the plan is not linear in the points (a limit normal other than the smooth one)
  // or the planner fails.
  static std::unique_ptr<LinearFacePlan> tabulate(const LocalMesh& neighbourhood, int quad, int depth,
                                                  FacePlanner& planner);

  // The plan of a neighbourhood with this one's topology and `points`.
  void apply(const std::vector<Vec3r>& points, FacePlan& out) const;
  // The same from the points' coordinates, each array stride() long: point p's at [p], zeros
  // from points() on.
  void apply(const double* x, const double* y, const double* z, FacePlan& out) const;

  int points() const { return points_; }
  int stride() const { return stride_; }

  std::size_t bytes() const;

 private:
  struct Placement {
    int i0, j0, size;
  };
  struct Point {
    int i, j;
  };
  // Where a table's rows come from in a plan: the 16 grid points of a sub-patch kept whole, or
  // the 3 values (position, along, across) of a mask point or of a lattice point of a small
  // sub-patch.
  struct RowSource {
    enum Kind { kPatch, kMaskPoint, kLatticePoint } kind;
    int index;  // the plan's sub-patch, or its mask point
    int a, b;   // kLatticePoint: the point's place in its sub-patch
  };
  // From the first plan (patches_ and mask_points_ as planned): replaces the sub-patches of at
  // most kMaxSampledPatchSize quads per side by their lattice points, leaves in patches_ and
  // mask_points_ what the table holds, and returns where each of its rows comes from.
  std::vector<RowSource> choose_rows();
  // Writes run `b`'s coordinates (points b, b+1, b+2 as unit vectors) of every row into
  // `rows`, a row of stride_ weights per value.
  void put_run(const FacePlan& plan, const std::vector<RowSource>& sources, int b, std::vector<double>& rows) const;

  int size_ = 1;
  int points_ = 0;  // neighbourhood points
  int stride_ = 0;  // length of apply()'s coordinate arrays: points_ rounded up to a multiple of 4
  std::vector<Placement> patches_;
  std::vector<Point> mask_points_;
  // The values the plan needs, once each: sibling sub-patches share most of their control
  // points. value_of_[16 p + m] is grid slot m of patch p; the mask points follow, 3 each
  // (position, along, across). Each value is a row of weights, one per point, in the layout of
  // table_product.h (blocks of 8 rows, each zero outside [first_point_[b], last_point_[b])).
  // Rows past the last value are zero.
  std::vector<std::uint16_t> value_of_;
  std::vector<double> weights_;
  std::vector<std::uint16_t> first_point_, last_point_;
};

class FacePlanCache {
 public:
  static constexpr std::size_t kDefaultCapacityBytes = std::size_t{1} << 20;

  explicit FacePlanCache(std::size_t capacity_bytes = kDefaultCapacityBytes) : capacity_(capacity_bytes) {}

  // Plans face `quad` of `neighbourhood` (linked or not) at `depth` into `out` through a shared table, built
  // with `planner` (the calling thread's) when it is missing. Returns false, leaving `out`
  // alone, when the neighbourhood is not one a table can serve or the capacity is 0 (tables
  // off): then plan with the planner.
  bool plan(const LocalMesh& neighbourhood, int quad, int depth, FacePlanner& planner, FacePlan& out);
  // The table plan() applies, built when missing; null where plan() returns false.
  std::shared_ptr<const LinearFacePlan> table(const LocalMesh& neighbourhood, int quad, int depth,
                                              FacePlanner& planner);

  // Tables held, the bytes they take, and the most they may take (for tests and benchmarks).
  std::size_t tables() const;
  std::size_t bytes() const;
  std::size_t capacity() const { return capacity_; }

 private:
  using Key = std::vector<int>;
  struct KeyHash {
    std::size_t operator()(const Key& key) const;
  };
  struct Entry {
    std::shared_ptr<const LinearFacePlan> plan;  // null: the topology is planned, not tabulated
    std::size_t bytes = 0;
    mutable std::atomic<std::uint64_t> last_used{0};
  };

  // Whether `key` is held; if so, `plan` is its table (null for a topology that is planned).
  bool find(const Key& key, std::shared_ptr<const LinearFacePlan>& plan) const;
  void insert(const Key& key, const std::shared_ptr<const LinearFacePlan>& plan);

  std::size_t capacity_;
  mutable std::shared_mutex mutex_;
  std::unordered_map<Key, Entry, KeyHash> entries_;
  std::size_t bytes_ = 0;
  mutable std::atomic<std::uint64_t> clock_{0};
};

}  // namespace fdtess
