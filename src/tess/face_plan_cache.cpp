#include "tess/face_plan_cache.h"

#include <algorithm>
#include <map>
#include <mutex>

#include "tess/forward_difference.h"
#include "tess/small_patch.h"
#include "tess/table_product.h"

namespace fdtess {
namespace {

// Neighbourhoods with more points are planned, not tabulated: a table's size is its rows times
// its points, and a vertex of high valence is rare enough not to need one.
constexpr std::size_t kMaxTabulatedPoints = 64;

constexpr int kRowsPerPatch = 16;
constexpr int kRowsPerMaskPoint = 3;  // position, along, across

// Sub-patches of at most kMaxSampledPatchSize quads per side (small_patch.h), the smallest ones
// next to an extraordinary corner, are tabulated as their (size + 1)^2 lattice points instead
// (position and the two tangents, by the B-spline basis there): 9 rows of weights cost less
// than a patch's row starts and the stepping of its 3 short rows.


// Whether every plan of this neighbourhood is linear in its points: no creases, no boundary
// (their rules and limit normals are not all linear), and not too many points.
bool tabulable(const LocalMesh& m) {
  if (m.points.size() > kMaxTabulatedPoints) return false;
  for (std::size_t q = 0; q < m.quads.size(); ++q)
    for (int k = 0; k < 4; ++k)
      if (m.boundary[q][k] || m.sharpness[q][k] != 0.0f) return false;
  for (const PointCrease& c : m.point_crease)
    if (c.vertex != 0.0f || c.semi_count != 0) return false;
  return true;
}

// The topology a table depends on: the depth, the face, and the neighbourhood's quads (whose
// point numbers NeighbourhoodGatherer gives in an order fixed by the topology).
void make_key(const LocalMesh& m, int quad, int depth, std::vector<int>& key) {
  key.clear();
  key.push_back(depth);
  key.push_back(quad);
  key.push_back(static_cast<int>(m.points.size()));
  for (const auto& q : m.quads) key.insert(key.end(), q.begin(), q.end());
}

}  // namespace

std::unique_ptr<LinearFacePlan> LinearFacePlan::tabulate(const LocalMesh& neighbourhood, int quad, int depth,
                                                         FacePlanner& planner) {
  std::unique_ptr<LinearFacePlan> table(new LinearFacePlan);
  LinearFacePlan& t = *table;
  const int n = static_cast<int>(neighbourhood.points.size());
  t.points_ = n;
  t.stride_ = (n + 3) / 4 * 4;
  LocalMesh basis = neighbourhood;
  basis.link();  // the caller's neighbourhood may come unlinked (NeighbourhoodGatherer::gather)
  FacePlan plan;
  std::size_t planned_patches = 0, planned_points = 0;
  std::vector<RowSource> sources;
  // A row per value the table keeps, duplicates included. Only the kept values are written:
  // at high depths the small sub-patches' control points alone would be several times the
  // table, and memory the run has once held stays with it (cli/allocator.cpp).
  std::vector<double> planned;
  // Run b plans points b, b+1, b+2 as the unit vectors x, y, z (the others at the origin), so
  // each coordinate of each planned value is the weight of one point.
  for (int b = 0; b < n; b += 3) {
    for (int p = 0; p < n; ++p) basis.points[p] = {double(p == b), double(p == b + 1), double(p == b + 2)};
    if (!planner.plan(basis, quad, depth, plan)) return nullptr;
    if (b == 0) {
      t.size_ = plan.size;
      for (const PlacedPatch& pp : plan.patches) t.patches_.push_back({pp.i0, pp.j0, pp.size});
      for (const PlacedPoint& pt : plan.points) t.mask_points_.push_back({pt.i, pt.j});
      planned_patches = plan.patches.size();
      planned_points = plan.points.size();
      sources = t.choose_rows();
      std::size_t rows = 0;
      for (const RowSource& s : sources) rows += s.kind == RowSource::kPatch ? kRowsPerPatch : kRowsPerMaskPoint;
      planned.assign(rows * t.stride_, 0.0);
    }
    if (plan.patches.size() != planned_patches || plan.points.size() != planned_points) return nullptr;
    for (const PlacedPoint& pt : plan.points)
      if (!pt.sample.smooth) return nullptr;
    t.put_run(plan, sources, b, planned);
  }
  const int values = static_cast<int>(planned.size() / t.stride_);
  // One row per distinct value: a control point that several sub-patches share was computed
  // once by the planner and copied, so its weights are equal to the bit. Rows are compared in
  // place, as std::vector's operator< compares them.
  const auto row_less = [stride = t.stride_](const double* x, const double* y) {
    return std::lexicographical_compare(x, x + stride, y, y + stride);
  };
  std::map<const double*, int, decltype(row_less)> row_of(row_less);
  std::vector<const double*> rows;
  for (int v = 0; v < values; ++v) {
    const double* w = planned.data() + static_cast<std::ptrdiff_t>(v) * t.stride_;
    const auto [it, added] = row_of.emplace(w, static_cast<int>(row_of.size()));
    if (added) rows.push_back(w);
    t.value_of_.push_back(static_cast<std::uint16_t>(it->second));
  }
  // The rows in blocks of 8 (weights_), and each block's span of nonzero points: a sub-patch
  // near the extraordinary corner depends only on the points around it.
  const int blocks = (static_cast<int>(rows.size()) + 7) / 8;
  t.weights_.assign(static_cast<std::size_t>(blocks) * 8 * n, 0.0);
  t.first_point_.assign(blocks, static_cast<std::uint16_t>(n));
  t.last_point_.assign(blocks, 0);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const std::size_t block = r / 8, lane = r % 8;
    for (int p = 0; p < n; ++p) {
      const double w = rows[r][p];
      if (w == 0.0) continue;
      t.weights_[(block * n + p) * 8 + lane] = w;
      t.first_point_[block] = std::min<std::uint16_t>(t.first_point_[block], static_cast<std::uint16_t>(p));
      t.last_point_[block] = std::max<std::uint16_t>(t.last_point_[block], static_cast<std::uint16_t>(p + 1));
    }
  }
  return table;
}

std::vector<LinearFacePlan::RowSource> LinearFacePlan::choose_rows() {
  std::vector<Placement> kept;
  std::vector<RowSource> sources;
  for (std::size_t p = 0; p < patches_.size(); ++p)
    if (patches_[p].size > kMaxSampledPatchSize) {
      kept.push_back(patches_[p]);
      sources.push_back({RowSource::kPatch, static_cast<int>(p), 0, 0});
    }
  // Candidate points: the planner's mask points first, then the small patches' lattice points
  // in plan order. Where two give one lattice point (a shared border), the first is kept, so
  // the choice is fixed by the plan. Rows are made only for the points kept.
  struct Candidate {
    int i, j;
    RowSource source;
  };
  std::vector<Candidate> candidates;
  for (std::size_t k = 0; k < mask_points_.size(); ++k)
    candidates.push_back({mask_points_[k].i, mask_points_[k].j, {RowSource::kMaskPoint, static_cast<int>(k), 0, 0}});
  for (std::size_t p = 0; p < patches_.size(); ++p) {
    const Placement& pl = patches_[p];
    if (pl.size > kMaxSampledPatchSize) continue;
    for (int b = 0; b <= pl.size; ++b)
      for (int a = 0; a <= pl.size; ++a)
        candidates.push_back({pl.i0 + a, pl.j0 + b, {RowSource::kLatticePoint, static_cast<int>(p), a, b}});
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& x, const Candidate& y) { return x.j < y.j || (x.j == y.j && x.i < y.i); });
  // A point on a kept patch's border is that patch's sample wherever the plan is emitted
  // (FaceEmitter and LatticeEmitter take a patch's samples before any point): no rows for it.
  auto on_kept_patch = [&](const Candidate& c) {
    for (const Placement& pl : kept)
      if (c.i >= pl.i0 && c.i <= pl.i0 + pl.size && c.j >= pl.j0 && c.j <= pl.j0 + pl.size) return true;
    return false;
  };
  std::vector<Point> chosen;
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const Candidate& c = candidates[k];
    if (k > 0 && candidates[k - 1].i == c.i && candidates[k - 1].j == c.j) continue;
    if (on_kept_patch(c)) continue;
    chosen.push_back({c.i, c.j});
    sources.push_back(c.source);
  }
  patches_ = std::move(kept);
  mask_points_ = std::move(chosen);
  return sources;
}

void LinearFacePlan::put_run(const FacePlan& plan, const std::vector<RowSource>& sources, int b,
                             std::vector<double>& rows) const {
  const int coordinates = std::min(3, points_ - b);
  double* row = rows.data();
  auto put = [&](const Vec3r& v) {
    const double c[3] = {v.x, v.y, v.z};
    for (int k = 0; k < coordinates; ++k) row[b + k] = c[k];
    row += stride_;
  };
  for (const RowSource& s : sources) {
    if (s.kind == RowSource::kPatch) {
      for (const Vec3r& c : plan.patches[s.index].grid) put(c);
      continue;
    }
    if (s.kind == RowSource::kMaskPoint) {
      const LimitSample& sample = plan.points[s.index].sample;
      put(sample.position);
      put(sample.along);
      put(sample.across);
      continue;
    }
    // Grid slot 4 j + i holds column i, row j; u runs along i (a), v along j (b). Each sum runs
    // over the slots in order from zero, as the sums of the slots' rows of weights ran when the
    // table kept those: the same bits.
    const PlacedPatch& pp = plan.patches[s.index];
    double bu[4], du[4], bv[4], dv[4];
    bspline_basis(double(s.a) / pp.size, bu, du);
    bspline_basis(double(s.b) / pp.size, bv, dv);
    Vec3r value[kRowsPerMaskPoint] = {};
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i) {
        const double w[kRowsPerMaskPoint] = {bu[i] * bv[j], du[i] * bv[j], bu[i] * dv[j]};
        const Vec3r& control = pp.grid[4 * j + i];
        for (int r = 0; r < kRowsPerMaskPoint; ++r) {
          value[r].x += w[r] * control.x;
          value[r].y += w[r] * control.y;
          value[r].z += w[r] * control.z;
        }
      }
    for (const Vec3r& v : value) put(v);
  }
}

void LinearFacePlan::apply(const std::vector<Vec3r>& points, FacePlan& out) const {
  // Per thread, reused: the points by coordinate, padded to whole blocks.
  thread_local std::vector<double> x, y, z;
  x.assign(stride_, 0.0);
  y.assign(stride_, 0.0);
  z.assign(stride_, 0.0);
  for (int p = 0; p < points_; ++p) {
    x[p] = points[p].x;
    y[p] = points[p].y;
    z[p] = points[p].z;
  }
  apply(x.data(), y.data(), z.data(), out);
}

void LinearFacePlan::apply(const double* x, const double* y, const double* z, FacePlan& out) const {
  thread_local std::vector<Vec3r> values;  // per thread, reused
  const int blocks = static_cast<int>(first_point_.size());
  values.resize(8 * static_cast<std::size_t>(blocks));
  table_product({weights_.data(), first_point_.data(), last_point_.data(), blocks, points_}, x, y, z, values.data());

  // As FacePlanner::plan does: room for the most a face can need, so the heap stays flat.
  out.patches.reserve(kMaxPlacedPatches);
  out.points.reserve(std::max<std::size_t>(kMaxPlacedPoints, mask_points_.size()));
  out.size = size_;
  // The sub-patches in the elements the last plan left, written over: a patch made afresh, as
  // a temporary zeroed and then copied, took over a third of this function's time.
  out.patches.resize(patches_.size());
  out.points.clear();
  const std::uint16_t* value = value_of_.data();
  PlacedPatch* pp = out.patches.data();
  for (const Placement& p : patches_) {
    pp->i0 = p.i0;
    pp->j0 = p.j0;
    pp->size = p.size;
    for (Vec3r& c : pp->grid) c = values[*value++];
    ++pp;
  }
  for (const Point& p : mask_points_) {
    const Vec3r& position = values[value[0]];
    const Vec3r& along = values[value[1]];
    const Vec3r& across = values[value[2]];
    out.points.push_back({p.i, p.j, {position, normalized(cross(along, across)), along, across, true}});
    value += kRowsPerMaskPoint;
  }
}

std::size_t LinearFacePlan::bytes() const {
  return sizeof(*this) + weights_.capacity() * sizeof(double) +
         (value_of_.capacity() + first_point_.capacity() + last_point_.capacity()) * sizeof(std::uint16_t) +
         patches_.capacity() * sizeof(Placement) + mask_points_.capacity() * sizeof(Point);
}

std::size_t FacePlanCache::KeyHash::operator()(const Key& key) const {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the key's ints
  for (int k : key) {
    h ^= static_cast<std::uint32_t>(k);
    h *= 1099511628211ull;
  }
  return static_cast<std::size_t>(h);
}

bool FacePlanCache::find(const Key& key, std::shared_ptr<const LinearFacePlan>& plan) const {
  std::shared_lock lock(mutex_);
  const auto it = entries_.find(key);
  if (it == entries_.end()) return false;
  it->second.last_used.store(clock_.fetch_add(1, std::memory_order_relaxed), std::memory_order_relaxed);
  plan = it->second.plan;
  return true;
}

void FacePlanCache::insert(const Key& key, const std::shared_ptr<const LinearFacePlan>& plan) {
  const std::size_t bytes = (plan ? plan->bytes() : 0) + key.size() * sizeof(int) + sizeof(Entry);
  std::unique_lock lock(mutex_);
  if (entries_.count(key) != 0 || bytes > capacity_) return;
  // Least recently used first, among the tables that nothing outside the cache holds: a table
  // a worker keeps for its faces (ExtraordinaryPlans) stays in memory whether the cache keeps it
  // or not, so evicting it would free nothing and let the tables' total pass the capacity.
  // A table is a function of its key, so one evicted and built again is the same table:
  // eviction costs time, never bits.
  while (bytes_ + bytes > capacity_ && !entries_.empty()) {
    auto used = [](const auto& it) { return it->second.last_used.load(std::memory_order_relaxed); };
    auto oldest = entries_.end();
    for (bool held_too : {false, true}) {
      for (auto it = entries_.begin(); it != entries_.end(); ++it) {
        if (!held_too && it->second.plan.use_count() > 1) continue;
        if (oldest == entries_.end() || used(it) < used(oldest)) oldest = it;
      }
      if (oldest != entries_.end()) break;
    }
    bytes_ -= oldest->second.bytes;
    entries_.erase(oldest);
  }
  Entry& e = entries_[key];
  e.plan = plan;
  e.bytes = bytes;
  e.last_used.store(clock_.fetch_add(1, std::memory_order_relaxed), std::memory_order_relaxed);
  bytes_ += bytes;
}

std::shared_ptr<const LinearFacePlan> FacePlanCache::table(const LocalMesh& neighbourhood, int quad, int depth,
                                                           FacePlanner& planner) {
  if (capacity_ == 0 || !tabulable(neighbourhood)) return nullptr;  // capacity 0: tables off
  thread_local Key key;
  make_key(neighbourhood, quad, depth, key);
  std::shared_ptr<const LinearFacePlan> table;
  if (!find(key, table)) {
    table = LinearFacePlan::tabulate(neighbourhood, quad, depth, planner);
    insert(key, table);
  }
  return table;
}

bool FacePlanCache::plan(const LocalMesh& neighbourhood, int quad, int depth, FacePlanner& planner, FacePlan& out) {
  const std::shared_ptr<const LinearFacePlan> t = table(neighbourhood, quad, depth, planner);
  if (!t) return false;
  t->apply(neighbourhood.points, out);
  return true;
}

std::size_t FacePlanCache::tables() const {
  std::shared_lock lock(mutex_);
  std::size_t n = 0;
  for (const auto& [key, entry] : entries_) n += entry.plan != nullptr;
  return n;
}

std::size_t FacePlanCache::bytes() const {
  std::shared_lock lock(mutex_);
  return bytes_;
}

}  // namespace fdtess
