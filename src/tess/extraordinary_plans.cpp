#include "tess/extraordinary_plans.h"

#include <algorithm>

namespace fdtess {

LayoutCounts LayoutCounts::of(const QuadMesh& quads) {
  const SurfaceMesh& m = quads.mesh;
  std::vector<std::uint32_t> keys;
  for (const FaceIndex face : m.faces()) {
    // The corners as walk_corner_rings takes them. Faces the regular fast path takes and faces
    // whose walk stops at a corner are not counted; a face whose walk would stop further out
    // is, which can only make its layout look commoner.
    if (has_regular_interior_corners(quads, face)) continue;
    int valence[4];
    bool walkable = true;
    HalfedgeIndex h = quads.first_halfedge[face];
    for (int k = 0; k < 4 && walkable; ++k, h = m.next(h)) {
      const VertexIndex v = m.source(h);
      walkable = quads.smooth_interior_vertex[v.idx()];
      valence[k] = static_cast<int>(m.degree(v));
    }
    if (walkable) keys.push_back(layout_key(valence));
  }
  std::sort(keys.begin(), keys.end());
  LayoutCounts counts;
  for (std::size_t k = 0; k < keys.size(); ++k) {
    if (k == 0 || keys[k] != keys[k - 1]) counts.counts_.emplace_back(keys[k], 0);
    ++counts.counts_.back().second;
  }
  return counts;
}

std::size_t LayoutCounts::faces(std::uint32_t key) const {
  const auto it = std::lower_bound(counts_.begin(), counts_.end(), std::pair<std::uint32_t, std::size_t>{key, 0});
  return it != counts_.end() && it->first == key ? it->second : 0;
}

ExtraordinaryPlans::Outcome ExtraordinaryPlans::plan(FaceIndex face, NeighbourhoodGatherer& gatherer,
                                                     LocalMesh& scratch, FacePlanner& planner, FacePlan& out) {
  if (!gatherer.walk_corner_rings(face, rings_)) return Outcome::kGathered;
  if (seen_.empty()) seen_.assign(gatherer.mesh().num_vertices(), 0);
  Layout& layout = layout_for(rings_.valence);
  if (!layout.learnt) learn(face, gatherer, scratch, planner, layout);
  if (layout.afresh) return Outcome::kAfresh;
  if (!layout.table || !matches(layout)) return Outcome::kGathered;
  const LinearFacePlan& table = *layout.table;
  x_.assign(table.stride(), 0.0);
  y_.assign(table.stride(), 0.0);
  z_.assign(table.stride(), 0.0);
  const SurfaceMesh& m = gatherer.mesh();
  for (int p = 0; p < table.points(); ++p) {
    const Point3& q = m.point(VertexIndex(rings_.vertices[layout.first_step[p]]));
    x_[p] = q.x();
    y_[p] = q.y();
    z_[p] = q.z();
  }
  table.apply(x_.data(), y_.data(), z_.data(), out);
  return Outcome::kPlanned;
}

void ExtraordinaryPlans::learn(FaceIndex face, NeighbourhoodGatherer& gatherer, LocalMesh& scratch,
                               FacePlanner& planner, Layout& layout) {
  const int faces = (rings_.count - 4) / 2;
  // The points of such a neighbourhood; tabulate() plans once per three of them.
  const int table_points = 2 * faces - 16;
  if (counts_ && counts_->faces(layout_key(rings_.valence)) < static_cast<std::size_t>((table_points + 2) / 3)) {
    layout.learnt = true;
    layout.afresh = true;
    return;
  }
  gatherer.gather(face, scratch, false);
  const int points = static_cast<int>(scratch.points.size());
  // A neighbourhood that wraps onto itself (a vertex met by two steps that are distinct in the
  // generic pattern) would teach a pattern no ordinary face has: wait for an ordinary one.
  if (points != table_points) return;
  layout.learnt = true;
  std::shared_ptr<const LinearFacePlan> table = cache_.table(scratch, 0, depth_, planner);
  if (!table || held_bytes_ + table->bytes() > cache_.capacity()) return;
  layout.first_step.assign(points, UINT16_MAX);
  for (int step = 0; step < rings_.count; ++step) {
    const int p = gatherer.gathered_index(VertexIndex(rings_.vertices[step]));
    if (p < 0) return;
    if (layout.first_step[p] == UINT16_MAX) layout.first_step[p] = static_cast<std::uint16_t>(step);
    else layout.repeats.emplace_back(static_cast<std::uint16_t>(step), static_cast<std::uint16_t>(p));
  }
  for (const std::uint16_t s : layout.first_step)
    if (s == UINT16_MAX) return;  // a point the walk does not meet
  held_bytes_ += table->bytes();
  layout.table = std::move(table);
}

ExtraordinaryPlans::Layout& ExtraordinaryPlans::layout_for(const int (&valence)[4]) {
  const std::uint32_t key = layout_key(valence);
  if (last_ < layouts_.size() && layouts_[last_].first == key) return layouts_[last_].second;
  for (last_ = 0; last_ < layouts_.size(); ++last_)
    if (layouts_[last_].first == key) return layouts_[last_].second;
  layouts_.emplace_back(key, Layout{});
  return layouts_.back().second;
}

bool ExtraordinaryPlans::matches(const Layout& layout) {
  const std::uint32_t* v = rings_.vertices.data();
  for (const auto& [step, point] : layout.repeats)
    if (v[step] != v[layout.first_step[point]]) return false;
  // The other steps' vertices must all differ.
  if (++check_ == 0) {  // the numbers wrapped around: forget them all
    std::fill(seen_.begin(), seen_.end(), 0);
    check_ = 1;
  }
  for (const std::uint16_t step : layout.first_step) {
    std::uint32_t& seen = seen_[v[step]];
    if (seen == check_) return false;
    seen = check_;
  }
  return true;
}

}  // namespace fdtess
