#pragma once
// One local Catmull-Clark split (split.h) of a neighbourhood, written down as a linear map of
// its points: what split_face, gather_regular_patch and extract_neighbourhood compute from the
// points is linear in them (every Catmark rule, crease blend and phantom point is a fixed
// weighted sum once the topology and sharpness are fixed), so a neighbourhood's topology alone
// fixes the weights. Bfr caches irregular patches by topology for the same reason.
//
// The split loop meets the same few topologies over and over: below the first level, the
// child at an extraordinary vertex of valence n has the same neighbourhood at every level (n
// faces round the vertex, regular vertices elsewhere), so its split is the per-valence
// subdivision matrix of Stam's method. SplitTemplates keeps those maps, keyed by the whole
// topology (quads, boundary, sharpness, point creases), so applying one is a few sparse dot
// products instead of a split.
//
// The weights are found by running the splitter itself on unit points, three inputs at a time
// (one per coordinate), so a template gives what the splitter gives, to rounding: its sums
// run in another order, so the bits may differ from a direct split's in the last place. Callers
// that need the same bits for the same face on every run (all of fdtess's outputs) must use
// templates for the same splits whether cached or not: find() builds one when it is missing.
//
// Memory: the cache's storage is reserved in one piece (about 0.75 MB) before first use and
// never grows: a mesh with more topologies than fit is served by a template built for one use.
#include <array>
#include <cstdint>
#include <vector>

#include "subd/local_mesh.h"
#include "subd/regular_patch.h"
#include "subd/split.h"

namespace fdtess {

enum class SplitChild { kPatch, kNeighbourhood };

// Flat arrays that templates are appended to: rows of weights and the children's topologies.
//
// A split's weights are few distinct numbers (the Catmark rules' fractions for a few valences,
// and their crease blends): a cache of 128 templates on OpenSubdiv's creased shapes holds about
// 45,000 weights of 15 to 31 distinct values. The cache keeps one byte per weight, an index into
// its `palette`; the template being built keeps its weights as they are, so a template with more
// distinct weights than a palette holds still serves its one use.
struct TemplateStore {
  static constexpr std::size_t kPaletteSize = 256;  // what a one-byte index reaches

  std::vector<std::uint32_t> row_begin;  // row r: entries [row_begin[r], row_begin[r] + row_size[r])
  std::vector<std::uint16_t> row_size;
  std::vector<std::uint16_t> column;
  std::vector<double> weight;               // entry e's weight itself; or, if empty,
  std::vector<std::uint8_t> weight_index;   // palette[weight_index[e]]
  std::vector<double> palette;
  std::vector<std::array<int, 4>> quads, across;
  std::vector<std::array<bool, 4>> boundary;
  std::vector<std::array<float, 4>> sharpness;
  std::vector<PointCrease> point_crease;
  std::vector<std::uint32_t> keys;

  void clear();
  // Room for indexed weights (the cache's form).
  void reserve(std::size_t rows, std::size_t weights, std::size_t quad_count, std::size_t points, std::size_t key_words);
  // Whether `other` (a store of weights themselves) can be appended without any array growing
  // past its capacity and without more distinct weights than the palette holds.
  bool has_room_for(const TemplateStore& other) const;
  // The index of weight `w` in the palette, which gains it if it is new; -1 if the palette is full.
  int palette_index(double w);
};

struct SplitTemplate {
  struct Child {
    SplitChild kind = SplitChild::kPatch;
    int quad = -1;                  // kNeighbourhood: the child quad in its neighbourhood
    std::uint32_t first_row = 0;    // kPatch: 16 rows, grid order; kNeighbourhood: one per point
    std::uint32_t quads_begin = 0, quad_count = 0;    // kNeighbourhood: its quads in the store
    std::uint32_t points_begin = 0, point_count = 0;  // and its points' creases
  };
  const TemplateStore* store = nullptr;
  std::array<Child, 4> children;  // child k: OpenSubdiv's child face k (split.h)
  std::uint32_t key_begin = 0, key_size = 0;

  // Rows first .. first + count - 1 applied to the parent's points, into out[0 .. count - 1].
  void rows(std::uint32_t first, std::uint32_t count, const std::vector<Vec3r>& points, Vec3r* out) const;
  // Child k's neighbourhood with its points computed from the parent's (no allocation when
  // `out` has room: reserve it for the largest valence).
  void child_mesh(int k, const std::vector<Vec3r>& parent_points, LocalMesh& out) const;
};

class SplitTemplates {
 public:
  SplitTemplates(BoundaryMode mode, CreaseMethod method) : mode_(mode), method_(method) {}

  // The template splitting `quad` of `mesh` (a neighbourhood from extract_neighbourhood, at
  // most 65,535 points). Valid until the next call. Returns null when the splitter fails
  // (an incomplete ring), as split_face does.
  const SplitTemplate* find(const LocalMesh& mesh, int quad);
  // The same, for a neighbourhood that is child `child` of a split by template `parent`: its
  // topology follows from the parent's, so the answer is remembered and the lookup skipped.
  const SplitTemplate* find(const LocalMesh& mesh, int quad, const SplitTemplate* parent, int child);

  std::size_t cached() const { return entries_.size(); }

  // Reserves the cache's fixed storage now (find() does it on first use otherwise), so that
  // a planner's heap use is the same whether or not its faces get deep enough to use it.
  void reserve();

 private:
  bool build(const LocalMesh& mesh, int quad);  // into scratch_ / built_
  void make_key(const LocalMesh& mesh, int quad);
  const SplitTemplate* store_built();

  BoundaryMode mode_;
  CreaseMethod method_;
  std::vector<std::uint32_t> key_;  // the topology being looked up
  TemplateStore cache_;
  std::vector<SplitTemplate> entries_;
  std::vector<std::array<std::int32_t, 4>> next_;  // per entry: each child's entry, or -1
  std::vector<std::uint64_t> table_hash_;  // open addressing: hash, and entry index + 1 (0: empty)
  std::vector<std::uint32_t> table_entry_;
  // The template being built, in its own store: kept for one use when the cache is full.
  TemplateStore scratch_;
  SplitTemplate built_;
  std::vector<double> dense_;
  LocalMesh unit_, refined_, child_;
  // Per child of the template being built: the refined mesh's point in each grid slot of a
  // regular child, or the refined point of each of an irregular child's points.
  std::array<PatchSlots, 4> child_slots_;
  std::array<std::vector<int>, 4> child_sources_;
  SplitScratch split_scratch_;
  SplitRecipe recipe_;  // how the first run of the template being built made its refined points
  VertexRing ring_;
};

}  // namespace fdtess
