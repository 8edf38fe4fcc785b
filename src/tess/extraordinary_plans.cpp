#include "tess/extraordinary_plans.h"

#include <algorithm>

namespace fdtess {

bool ExtraordinaryPlans::plan(FaceIndex face, NeighbourhoodGatherer& gatherer, LocalMesh& scratch,
                              FacePlanner& planner, FacePlan& out) {
  if (!gatherer.walk_corner_rings(face, rings_)) return false;
  if (seen_.empty()) seen_.assign(gatherer.mesh().num_vertices(), 0);
  Layout& layout = layout_for(rings_.valence);
  if (!layout.learnt) learn(face, gatherer, scratch, planner, layout);
  if (!layout.table || !matches(layout)) return false;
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
  return true;
}

void ExtraordinaryPlans::learn(FaceIndex face, NeighbourhoodGatherer& gatherer, LocalMesh& scratch,
                               FacePlanner& planner, Layout& layout) {
  gatherer.gather(face, scratch, false);
  const int points = static_cast<int>(scratch.points.size());
  const int faces = (rings_.count - 4) / 2;
  // A neighbourhood that wraps onto itself (a vertex met by two steps that are distinct in the
  // generic pattern) would teach a pattern no ordinary face has: wait for an ordinary one.
  if (points != 2 * faces - 16) return;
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
  std::uint32_t key = 0;
  for (int k = 0; k < 4; ++k) key = key << 8 | static_cast<std::uint32_t>(valence[k]);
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
