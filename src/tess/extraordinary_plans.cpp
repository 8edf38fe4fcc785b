#include "tess/extraordinary_plans.h"

#include <algorithm>
#include <iterator>

namespace fdtess {

bool ExtraordinaryPlans::plan(FaceIndex face, NeighbourhoodGatherer& gatherer, LocalMesh& scratch,
                              FacePlanner& planner, FacePlan& out) {
  if (!gatherer.walk_corner_rings(face, kMaxValence, rings_)) return false;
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
  const int faces = static_cast<int>(rings_.vertices.size() - 4) / 2;
  // A neighbourhood that wraps onto itself (a vertex met by two steps that are distinct in the
  // generic pattern) would teach a pattern no ordinary face has: wait for an ordinary one.
  if (points != 2 * faces - 16) return;
  layout.learnt = true;
  layout.table = cache_.table(scratch, 0, depth_, planner);
  if (!layout.table) return;
  layout.first_step.assign(points, UINT16_MAX);
  for (std::size_t step = 0; step < rings_.vertices.size(); ++step) {
    const int p = gatherer.gathered_index(VertexIndex(rings_.vertices[step]));
    if (p < 0) {
      layout.table = nullptr;
      return;
    }
    if (layout.first_step[p] == UINT16_MAX) layout.first_step[p] = static_cast<std::uint16_t>(step);
    else layout.repeats.emplace_back(static_cast<std::uint16_t>(step), static_cast<std::uint16_t>(p));
  }
  for (const std::uint16_t s : layout.first_step)
    if (s == UINT16_MAX) layout.table = nullptr;  // a point the walk does not meet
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

bool ExtraordinaryPlans::matches(const Layout& layout) const {
  const std::vector<std::uint32_t>& v = rings_.vertices;
  for (const auto& [step, point] : layout.repeats)
    if (v[step] != v[layout.first_step[point]]) return false;
  // The other steps' vertices must all differ: an open-addressing set of at most 64 of them.
  constexpr std::uint32_t kEmpty = UINT32_MAX;
  std::uint32_t set[128];
  std::fill(std::begin(set), std::end(set), kEmpty);
  for (const std::uint16_t step : layout.first_step) {
    const std::uint32_t id = v[step];
    std::uint32_t slot = (id * 2654435761u) >> 25;
    while (set[slot] != kEmpty) {
      if (set[slot] == id) return false;
      slot = (slot + 1) & 127;
    }
    set[slot] = id;
  }
  return true;
}

}  // namespace fdtess
