#pragma once
// Plans of irregular faces found from a walk of the halfedges.
//
// Away from creases and boundaries, irregular faces are alike: their corners' valences (after
// a global Catmull-Clark step, one or two of them other than 4) fix their neighbourhood.
// FacePlanCache serves each a tabulated plan, but reaches it through a gathered LocalMesh (a
// search per point) and a key of the whole topology (a hash and a lock per face), which at low
// depths cost more than the table's product itself. Here a walk of the face's corner rings
// (NeighbourhoodGatherer::walk_corner_rings) and the four valences find the table instead.
// Where each walked vertex goes in the table's point order is learnt once per four valences,
// from the first such face's gathered LocalMesh, and a face is served only when its walk meets
// its vertices in the same pattern (the same steps meeting the same vertex, all others
// distinct): then its gathered LocalMesh would have the same topology and numbering, so the
// table sees the same points in the same order and the plan is the gathered path's to the
// bit. Any other face is left to that path.
//
// The tables a worker refers to stay alive while it does, evicted from the cache or not, so a
// worker holds at most the cache's capacity of them; the faces of any further four valences
// take the gathered path (the same table, so the same bits).
//
// A table costs one planning per three of its points to build, so it pays only where at least
// that many faces share it. Given the mesh's LayoutCounts, the faces of rarer four valences are
// planned afresh, without a table: the OpenSubdiv car built 47 tables at depth 2, most for
// sets of valences on one or two faces, which took more time to build than they saved, and
// memory that grew with the depth. Which faces those are is a property of the mesh, not of the order of the faces or
// of the threads, so the output stays the same for any of them.
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "tess/face_plan.h"
#include "tess/face_plan_cache.h"
#include "tess/gather.h"

namespace fdtess {

// Four corner valences in face order, packed: the key of a layout.
inline std::uint32_t layout_key(const int (&valence)[4]) {
  std::uint32_t key = 0;
  for (int k = 0; k < 4; ++k) key = key << 8 | static_cast<std::uint32_t>(valence[k]);
  return key;
}

// How many faces of a mesh have each set of four corner valences: the irregular faces whose
// corners are smooth interior ones, those ExtraordinaryPlans may serve.
class LayoutCounts {
 public:
  static LayoutCounts of(const QuadMesh& quads);
  std::size_t faces(std::uint32_t key) const;

 private:
  std::vector<std::pair<std::uint32_t, std::size_t>> counts_;  // sorted by key
};

class ExtraordinaryPlans {
 public:
  // Plans at face depth `depth`, through `cache`'s tables (shared by the workers). `counts`:
  // the mesh's, which leave rare layouts without a table; null tabulates every layout.
  ExtraordinaryPlans(FacePlanCache& cache, int depth, const LayoutCounts* counts = nullptr)
      : cache_(cache), depth_(depth), counts_(counts) {}

  enum class Outcome {
    kPlanned,   // `out` holds the face's plan, from its table
    kGathered,  // left to the gathered path: a table by the whole topology's key, or the planner
    kAfresh,    // a layout too rare for a table: for the planner alone
  };
  // Plans `face` into `out` when it is such a face and its table exists, learning the table
  // and its point order with `gatherer`, `scratch` and `planner` the first time. Leaves `out`
  // alone for every other face.
  Outcome plan(FaceIndex face, NeighbourhoodGatherer& gatherer, LocalMesh& scratch, FacePlanner& planner,
               FacePlan& out);

  // Bytes of the tables this one refers to: at most the cache's capacity.
  std::size_t held_bytes() const { return held_bytes_; }

 private:
  struct Layout {
    bool learnt = false;
    bool afresh = false;                           // too rare for a table (LayoutCounts)
    std::shared_ptr<const LinearFacePlan> table;  // null: such faces take the gathered path
    std::vector<std::uint16_t> first_step;         // per table point, the walk step meeting it first
    std::vector<std::pair<std::uint16_t, std::uint16_t>> repeats;  // (step, point) met again
  };

  void learn(FaceIndex face, NeighbourhoodGatherer& gatherer, LocalMesh& scratch, FacePlanner& planner,
             Layout& layout);
  bool matches(const Layout& layout);
  Layout& layout_for(const int (&valence)[4]);

  FacePlanCache& cache_;
  int depth_;
  const LayoutCounts* counts_;
  std::size_t held_bytes_ = 0;  // of the tables the layouts refer to
  CornerRings rings_;
  // By the four valences, packed; a mesh has few distinct ones, so a short list searched in
  // order, the last one found first.
  std::vector<std::pair<std::uint32_t, Layout>> layouts_;
  std::size_t last_ = 0;
  std::vector<double> x_, y_, z_;
  // Per mesh vertex, the number of the last check that met it (matches): a vertex met twice
  // in one check has its number already. Made on first use.
  std::vector<std::uint32_t> seen_;
  std::uint32_t check_ = 0;
};

}  // namespace fdtess
