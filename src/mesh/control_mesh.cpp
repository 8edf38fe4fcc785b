// Polygon soup -> CGAL Surface_mesh, with the topology checks and repairs described in
// control_mesh.h.
//
// The analysis is our own, by index: edge-face incidence from a sorted list of edge uses, vertex
// links by joining the faces around a vertex through the edges they share there, orientation by a
// union-find that carries the parity "reversed relative to the root". CGAL's whole-soup
// repair_polygon_soup is not used: it merges points by position and renumbers points and faces,
// and its duplicate-face test compares positions; here indices must stay stable and distinct
// vertices stay distinct. CGAL orients the soup (orient_polygon_soup); the mesh is built by
// manifold_builder.h, which gives the very mesh CGAL's polygon_soup_to_polygon_mesh gives, in a
// fraction of the time, and which is tried first: the analysis runs only on a soup it refuses.
// In the sanitizer and fuzzing builds, is_polygon_soup_a_polygon_mesh and the analysis
// cross-check every soup built and polygon_soup_to_polygon_mesh our build (CMakeLists.txt).
#include "mesh/control_mesh.h"

#include <boost/range/iterator_range.hpp>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>

#include <algorithm>
#include <bit>
#include <numeric>
#include <span>
#include <stdexcept>
#include <utility>

#include "mesh/manifold_builder.h"
#include "util/error.h"

namespace fdtess {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;

// Repairs are listed one per line up to this many, then one line counts the rest: a mesh with a
// thousand reversed faces needs a summary, not a thousand lines.
constexpr std::size_t kMaxRepairLines = 20;
// Faces named in one message: enough to find the spot in the file, short enough for one line.
constexpr std::size_t kMaxFacesNamed = 6;

std::span<const std::uint32_t> corners_of(const PolygonSoup& soup, std::size_t f) {
  return {soup.face_vertices.data() + soup.face_offsets[f], soup.face_size(f)};
}

// The file name for InputError ("" prints as <stdin>).
std::string file_of(const PolygonSoup& soup) { return soup.source == "-" ? "" : soup.source; }

bool has_origin(const PolygonSoup& soup, std::size_t f) {
  return soup.face_origin.has(f);
}

// "line 12" where the reader recorded an origin, else "face 5".
std::string face_label(const PolygonSoup& soup, std::size_t f) {
  return has_origin(soup, f) ? soup.face_origin[f] : "face " + std::to_string(f);
}

std::string face_list(const PolygonSoup& soup, std::span<const std::uint32_t> faces) {
  std::string s;
  for (std::size_t i = 0; i < faces.size() && i < kMaxFacesNamed; ++i)
    s += (i ? ", " : "") + face_label(soup, faces[i]);
  if (faces.size() > kMaxFacesNamed) s += ", ...";
  return s;
}

// Union-find over faces whose links carry a parity: parity(x) is 1 when x must be reversed to
// agree with its root's orientation.
class ParitySets {
 public:
  explicit ParitySets(std::size_t n) { reset(n); }
  // n singletons again, reusing the storage.
  void reset(std::size_t n) {
    parent_.resize(n);
    std::iota(parent_.begin(), parent_.end(), 0u);
    parity_.assign(n, 0);
    size_.assign(n, 1);
  }

  // The root of x and x's parity relative to it.
  std::pair<std::uint32_t, std::uint8_t> find(std::uint32_t x) {
    std::uint32_t root = x;
    std::uint8_t p = 0;
    while (parent_[root] != root) {
      p ^= parity_[root];
      root = parent_[root];
    }
    // Path compression: point every node on the way straight at the root.
    std::uint32_t cur = x;
    std::uint8_t pc = p;
    while (parent_[cur] != root && cur != root) {
      const std::uint32_t next = parent_[cur];
      const std::uint8_t pn = pc ^ parity_[cur];
      parent_[cur] = root;
      parity_[cur] = pc;
      cur = next;
      pc = pn;
    }
    return {root, p};
  }

  // Joins a and b so that parity(a) ^ parity(b) == relation. Returns false when they were
  // already joined with the opposite relation (an odd cycle: a one-sided surface).
  bool unite(std::uint32_t a, std::uint32_t b, std::uint8_t relation) {
    auto [ra, pa] = find(a);
    auto [rb, pb] = find(b);
    if (ra == rb) return (pa ^ pb) == relation;
    if (size_[ra] < size_[rb]) std::swap(ra, rb);
    parent_[rb] = ra;
    parity_[rb] = pa ^ pb ^ relation;
    size_[ra] += size_[rb];
    return true;
  }

 private:
  std::vector<std::uint32_t> parent_;
  std::vector<std::uint8_t> parity_;
  std::vector<std::uint32_t> size_;
};

// One use of an undirected edge by a face.
struct EdgeUse {
  std::uint64_t key;  // min << 32 | max
  std::uint32_t face;
  bool forward;     // the face walks it from min to max
  bool degenerate;  // the face repeats a corner
};

// The analysis plus what the build needs besides the public facts.
struct Analysis {
  SoupTopology topology;
  std::vector<std::uint32_t> duplicate_of;  // parallel to topology.duplicate_faces
  std::vector<std::uint8_t> flip;           // per face: reverse it for a consistent orientation
  std::vector<std::uint32_t> orientation_component;  // per face: a representative face
};

void check_indices(const PolygonSoup& soup) {
  if (soup.face_offsets.empty() || soup.face_offsets.back() != soup.face_vertices.size())
    throw InputError(file_of(soup), "", "inconsistent face list");
  const std::size_t n = soup.positions.size();
  for (std::size_t f = 0; f < soup.faces(); ++f)
    for (std::uint32_t v : corners_of(soup, f))
      if (v >= n)
        throw InputError(file_of(soup), face_label(soup, f),
                         "face uses vertex " + std::to_string(v) + " but there are only " +
                             std::to_string(n) + " vertices");
}

void find_degenerate(const PolygonSoup& soup, std::vector<std::uint8_t>& degenerate,
                     std::vector<std::uint32_t>& list) {
  std::vector<std::uint32_t> sorted;
  for (std::size_t f = 0; f < soup.faces(); ++f) {
    auto c = corners_of(soup, f);
    sorted.assign(c.begin(), c.end());
    std::sort(sorted.begin(), sorted.end());
    if (c.size() < 3 || std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
      degenerate[f] = 1;
      list.push_back(static_cast<std::uint32_t>(f));
    }
  }
}

// Reorders `items` by key(item) < keys, a counting sort that keeps the order of equal keys;
// returns the groups' offsets: group k is items[offsets[k], offsets[k + 1]). O(items + keys).
template <class Item, class Key>
std::vector<std::uint32_t> group_by(std::vector<Item>& items, std::size_t keys, Key&& key) {
  std::vector<std::uint32_t> offsets(keys + 1, 0);
  for (const Item& item : items) ++offsets[key(item) + 1];
  std::partial_sum(offsets.begin(), offsets.end(), offsets.begin());
  std::vector<Item> sorted(items.size());
  std::vector<std::uint32_t> fill(offsets.begin(), offsets.end() - 1);
  for (const Item& item : items) sorted[fill[key(item)]++] = item;
  items = std::move(sorted);
  return offsets;
}

// std::stable_sort for the short groups of group_by: an insertion sort below 16 items, which
// needs no buffer.
template <class It, class Less>
void stable_sort_group(It begin, It end, Less&& less) {
  if (end - begin > 16) {
    std::stable_sort(begin, end, less);
    return;
  }
  for (It i = begin + 1; i < end; ++i)
    for (It j = i; j > begin && less(*j, *(j - 1)); --j) std::iter_swap(j, j - 1);
}

// Faces that repeat an earlier face's corner cycle, same orientation, any starting corner.
void find_duplicates(const PolygonSoup& soup, const std::vector<std::uint8_t>& degenerate,
                     Analysis& a) {
  const std::size_t nf = soup.faces();
  std::vector<std::uint32_t> start(nf, 0), order;
  for (std::size_t f = 0; f < nf; ++f) {
    if (degenerate[f]) continue;
    auto c = corners_of(soup, f);
    start[f] = static_cast<std::uint32_t>(std::min_element(c.begin(), c.end()) - c.begin());
    order.push_back(static_cast<std::uint32_t>(f));
  }
  auto at = [&](std::uint32_t f, std::size_t i) {
    auto c = corners_of(soup, f);
    return c[(start[f] + i) % c.size()];
  };
  auto less = [&](std::uint32_t f, std::uint32_t g) {
    if (soup.face_size(f) != soup.face_size(g)) return soup.face_size(f) < soup.face_size(g);
    for (std::size_t i = 0; i < soup.face_size(f); ++i)
      if (at(f, i) != at(g, i)) return at(f, i) < at(g, i);
    return false;
  };
  // Equal cycles share their smallest corner: sort within the groups of one smallest corner
  // (faces stay in face order inside a group, as `order` is), not the whole list.
  const std::vector<std::uint32_t> groups = group_by(order, soup.positions.size(),
                                                     [&](std::uint32_t f) { return at(f, 0); });
  std::vector<std::pair<std::uint32_t, std::uint32_t>> dups;  // (duplicate, original)
  for (std::size_t g = 0; g + 1 < groups.size(); ++g) {
    const auto begin = order.begin() + groups[g], end = order.begin() + groups[g + 1];
    if (end - begin < 2) continue;
    stable_sort_group(begin, end, less);
    for (auto i = begin + 1, first = begin; i < end; ++i) {
      if (less(*first, *i))
        first = i;
      else
        dups.push_back({*i, *first});
    }
  }
  std::sort(dups.begin(), dups.end());
  for (auto [d, o] : dups) {
    a.topology.duplicate_faces.push_back(d);
    a.duplicate_of.push_back(o);
  }
}

// The faces' edge uses, sorted by (key, face). A counting sort by the smaller vertex, straight
// from the faces (a use list built first and then sorted would be a second 16 bytes per corner
// of fresh memory, scattered into), keeps face order within a vertex's group; each group, about
// a vertex's valence long, is then sorted by the larger vertex.
std::vector<EdgeUse> collect_edge_uses(const PolygonSoup& soup,
                                       const std::vector<std::uint8_t>& degenerate,
                                       const std::vector<std::uint8_t>& duplicate) {
  auto for_each_use = [&](auto&& visit) {
    for (std::size_t f = 0; f < soup.faces(); ++f) {
      if (duplicate[f]) continue;
      auto c = corners_of(soup, f);
      for (std::size_t i = 0; i < c.size(); ++i) {
        const std::uint32_t a = c[i], b = c[(i + 1) % c.size()];
        if (a != b) visit(static_cast<std::uint32_t>(f), a, b);
      }
    }
  };
  const std::size_t nv = soup.positions.size();
  std::vector<std::uint32_t> groups(nv + 1, 0);
  for_each_use([&](std::uint32_t, std::uint32_t a, std::uint32_t b) { ++groups[std::min(a, b) + 1]; });
  std::partial_sum(groups.begin(), groups.end(), groups.begin());
  std::vector<EdgeUse> uses(groups[nv]);
  std::vector<std::uint32_t> fill(groups.begin(), groups.end() - 1);
  for_each_use([&](std::uint32_t f, std::uint32_t a, std::uint32_t b) {
    const std::uint64_t key = (std::uint64_t{std::min(a, b)} << 32) | std::max(a, b);
    uses[fill[std::min(a, b)]++] = {key, f, a < b, degenerate[f] != 0};
  });
  for (std::size_t g = 0; g < nv; ++g)
    stable_sort_group(uses.begin() + groups[g], uses.begin() + groups[g + 1],
                      [](const EdgeUse& x, const EdgeUse& y) { return x.key < y.key; });
  return uses;
}

// Edges: counts, valences, components, non-manifold edges and the orientation relation.
void analyse_edges(const std::vector<EdgeUse>& uses, Analysis& a,
                   ParitySets& components, ParitySets& orientation,
                   std::vector<std::uint32_t>& valence) {
  SoupTopology& t = a.topology;
  std::vector<const EdgeUse*> good;
  for (std::size_t i = 0, j = 0; i < uses.size(); i = j) {
    good.clear();
    for (j = i; j < uses.size() && uses[j].key == uses[i].key; ++j) {
      components.unite(uses[i].face, uses[j].face, 0);
      if (!uses[j].degenerate) good.push_back(&uses[j]);
    }
    ++t.edges;
    if (j - i == 1) ++t.boundary_edges;
    ++valence[uses[i].key >> 32];
    ++valence[uses[i].key & 0xffffffffu];
    if (good.size() > 2) {
      NonManifoldEdge e{static_cast<std::uint32_t>(uses[i].key >> 32),
                        static_cast<std::uint32_t>(uses[i].key & 0xffffffffu), {}};
      for (const EdgeUse* u : good) e.faces.push_back(u->face);
      e.faces.erase(std::unique(e.faces.begin(), e.faces.end()), e.faces.end());
      t.non_manifold_edges.push_back(std::move(e));
    } else if (good.size() == 2 && good[0]->face != good[1]->face) {
      // Two faces agree when they walk the shared edge in opposite directions.
      const std::uint8_t relation = good[0]->forward == good[1]->forward;
      if (!orientation.unite(good[0]->face, good[1]->face, relation))
        t.non_orientable_faces.push_back(good[0]->face);
    }
  }
}

// A face's corner at a vertex: the face and the corner's two neighbours along it.
struct FanCorner {
  std::uint32_t face, prev, next;
};

// Appends the face of each fan's first corner, in corner order, where a fan is the corners of
// one vertex connected through the edges they share there (a shared neighbour). Stars of up to
// 64 corners, every vertex of an ordinary mesh, take a flood fill over bit masks; larger ones
// sort their neighbours.
class FanFinder {
 public:
  void fans(std::span<const FanCorner> star, std::vector<std::uint32_t>& fan_faces) {
    if (star.size() <= 64)
      fans_by_masks(star, fan_faces);
    else
      fans_by_sorting(star, fan_faces);
  }

 private:
  static void fans_by_masks(std::span<const FanCorner> star, std::vector<std::uint32_t>& fan_faces) {
    const std::size_t k = star.size();
    std::uint64_t touches[64];
    for (std::size_t i = 0; i < k; ++i) {
      touches[i] = std::uint64_t{1} << i;
      for (std::size_t j = 0; j < i; ++j) {
        const FanCorner &x = star[i], &y = star[j];
        if (x.prev == y.prev || x.prev == y.next || x.next == y.prev || x.next == y.next) {
          touches[i] |= std::uint64_t{1} << j;
          touches[j] |= std::uint64_t{1} << i;
        }
      }
    }
    const std::uint64_t all = k == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << k) - 1;
    for (std::uint64_t reached = 0; reached != all;) {
      const int first = std::countr_zero(~reached);  // the lowest corner of a new fan
      fan_faces.push_back(star[static_cast<std::size_t>(first)].face);
      std::uint64_t fan = std::uint64_t{1} << first, grown = 0;
      while (grown != fan) {
        grown = fan;
        for (std::uint64_t rest = fan; rest; rest &= rest - 1) fan |= touches[std::countr_zero(rest)];
      }
      reached |= fan;
    }
  }

  void fans_by_sorting(std::span<const FanCorner> star, std::vector<std::uint32_t>& fan_faces) {
    const auto k = static_cast<std::uint32_t>(star.size());
    by_neighbour_.clear();
    for (std::uint32_t i = 0; i < k; ++i) {
      by_neighbour_.push_back({star[i].prev, i});
      by_neighbour_.push_back({star[i].next, i});
    }
    std::sort(by_neighbour_.begin(), by_neighbour_.end());
    sets_.reset(k);
    for (std::size_t i = 1; i < by_neighbour_.size(); ++i)
      if (by_neighbour_[i].first == by_neighbour_[i - 1].first)
        sets_.unite(by_neighbour_[i].second, by_neighbour_[i - 1].second, 0);
    seen_.assign(k, 0);
    for (std::uint32_t i = 0; i < k; ++i) {
      const std::uint32_t root = sets_.find(i).first;
      if (!seen_[root]) fan_faces.push_back(star[i].face);
      seen_[root] = 1;
    }
  }

  // Scratch for one star at a time, reused.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> by_neighbour_;  // (neighbour, corner)
  ParitySets sets_{0};
  std::vector<std::uint8_t> seen_;
};

// Vertex links: a vertex is manifold when its faces form one fan, i.e. are connected through
// the edges they share at the vertex.
void analyse_vertex_fans(const PolygonSoup& soup, const std::vector<std::uint8_t>& skip,
                         std::vector<NonManifoldVertex>& non_manifold) {
  const std::size_t nv = soup.positions.size();
  std::vector<std::uint32_t> offset(nv + 1, 0);
  for (std::size_t f = 0; f < soup.faces(); ++f)
    if (!skip[f])
      for (std::uint32_t v : corners_of(soup, f)) ++offset[v + 1];
  std::partial_sum(offset.begin(), offset.end(), offset.begin());
  std::vector<FanCorner> around(offset[nv]);
  std::vector<std::uint32_t> fill(offset.begin(), offset.end() - 1);
  for (std::size_t f = 0; f < soup.faces(); ++f) {
    if (skip[f]) continue;
    auto c = corners_of(soup, f);
    for (std::size_t i = 0; i < c.size(); ++i)
      around[fill[c[i]]++] = {static_cast<std::uint32_t>(f), c[(i + c.size() - 1) % c.size()],
                              c[(i + 1) % c.size()]};
  }
  FanFinder finder;
  std::vector<std::uint32_t> fan_faces;
  for (std::size_t v = 0; v < nv; ++v) {
    const std::uint32_t k = offset[v + 1] - offset[v];
    if (k < 2) continue;
    fan_faces.clear();
    // Corners are in face order, so each fan is named by its first face.
    finder.fans({around.data() + offset[v], k}, fan_faces);
    if (fan_faces.size() > 1) non_manifold.push_back({static_cast<std::uint32_t>(v), fan_faces});
  }
}

// Per orientable component, mark the smaller set of faces for reversal (on a tie, keep the
// orientation of the component's first face).
void choose_flips(const PolygonSoup& soup, const std::vector<std::uint8_t>& skip,
                  ParitySets& orientation, Analysis& a) {
  const std::size_t nf = soup.faces();
  std::vector<std::uint32_t> ones(nf, 0), count(nf, 0);
  std::vector<std::uint8_t> first_parity(nf, 2), bad(nf, 0);
  for (std::uint32_t f : a.topology.non_orientable_faces) bad[orientation.find(f).first] = 1;
  a.orientation_component.assign(nf, 0);
  for (std::uint32_t f = 0; f < nf; ++f) {
    if (skip[f]) continue;
    auto [root, p] = orientation.find(f);
    a.orientation_component[f] = root;
    ones[root] += p;
    ++count[root];
    if (first_parity[root] == 2) first_parity[root] = p;
  }
  a.flip.assign(nf, 0);
  for (std::uint32_t f = 0; f < nf; ++f) {
    if (skip[f]) continue;
    const std::uint32_t root = a.orientation_component[f];
    if (bad[root]) continue;
    const std::uint32_t zeros = count[root] - ones[root];
    const std::uint8_t flip_class =
        ones[root] != zeros ? (ones[root] < zeros) : !first_parity[root];
    a.flip[f] = orientation.find(f).second == flip_class;
    a.topology.misoriented_faces += a.flip[f];
  }
  // One face per non-orientable component.
  std::vector<std::uint32_t>& list = a.topology.non_orientable_faces;
  std::vector<std::uint8_t> named(nf, 0);
  std::vector<std::uint32_t> unique;
  for (std::uint32_t f = 0; f < nf; ++f) {
    const std::uint32_t root = a.orientation_component[f];
    if (!skip[f] && bad[root] && !named[root]) unique.push_back(f);
    if (!skip[f] && bad[root]) named[root] = 1;
  }
  list = std::move(unique);
}

Analysis analyse(const PolygonSoup& soup) {
  check_indices(soup);
  const std::size_t nf = soup.faces();
  Analysis a;
  SoupTopology& t = a.topology;
  std::vector<std::uint8_t> degenerate(nf, 0), duplicate(nf, 0), skip(nf, 0);
  find_degenerate(soup, degenerate, t.degenerate_faces);
  find_duplicates(soup, degenerate, a);
  for (std::uint32_t f : t.duplicate_faces) duplicate[f] = 1;
  for (std::size_t f = 0; f < nf; ++f) skip[f] = degenerate[f] || duplicate[f];

  std::vector<std::uint8_t> referenced(soup.positions.size(), 0);
  for (std::size_t f = 0; f < nf; ++f) {
    if (duplicate[f]) continue;
    ++t.faces;
    ++t.face_sizes[soup.face_size(f)];
    for (std::uint32_t v : corners_of(soup, f)) referenced[v] = 1;
  }
  t.vertices = static_cast<std::size_t>(std::count(referenced.begin(), referenced.end(), 1));
  t.unreferenced_vertices = soup.positions.size() - t.vertices;

  ParitySets components(nf), orientation(nf);  // components only ever join with parity 0
  std::vector<std::uint32_t> valence(soup.positions.size(), 0);
  analyse_edges(collect_edge_uses(soup, degenerate, duplicate), a, components, orientation,
                valence);
  for (std::size_t v = 0; v < valence.size(); ++v)
    if (referenced[v]) ++t.valence_histogram[valence[v]];
  std::vector<std::uint8_t> is_root(nf, 0);
  for (std::uint32_t f = 0; f < nf; ++f)
    if (!duplicate[f]) is_root[components.find(f).first] = 1;
  t.components = static_cast<std::size_t>(std::count(is_root.begin(), is_root.end(), 1));

  analyse_vertex_fans(soup, skip, t.non_manifold_vertices);
  choose_flips(soup, skip, orientation, a);
  return a;
}

struct Problem {
  std::string place, message;
};

std::vector<Problem> list_problems(const PolygonSoup& soup, const SoupTopology& t,
                                   std::size_t max) {
  std::vector<Problem> out;
  for (std::uint32_t f : t.degenerate_faces) {
    if (out.size() >= max) return out;
    auto c = corners_of(soup, f);
    std::string what;
    if (c.size() < 3) {
      what = "has " + std::to_string(c.size()) + " corners (a face needs at least 3)";
    } else {
      std::vector<std::uint32_t> sorted(c.begin(), c.end());
      std::sort(sorted.begin(), sorted.end());
      what = "repeats vertex " + std::to_string(*std::adjacent_find(sorted.begin(), sorted.end())) +
             " (a face's corners must be distinct)";
    }
    if (has_origin(soup, f))
      out.push_back({soup.face_origin[f], "face " + std::to_string(f) + " " + what});
    else
      out.push_back({"face " + std::to_string(f), what});
  }
  for (const NonManifoldEdge& e : t.non_manifold_edges) {
    if (out.size() >= max) return out;
    out.push_back({"edge " + std::to_string(e.v0) + "-" + std::to_string(e.v1),
                   "non-manifold (used by " + std::to_string(e.faces.size()) +
                       " faces: " + face_list(soup, e.faces) + ")"});
  }
  for (const NonManifoldVertex& v : t.non_manifold_vertices) {
    if (out.size() >= max) return out;
    out.push_back({"vertex " + std::to_string(v.vertex),
                   "non-manifold (" + std::to_string(v.fan_faces.size()) +
                       " separate fans of faces: " + face_list(soup, v.fan_faces) + ")"});
  }
  for (std::uint32_t f : t.non_orientable_faces) {
    if (out.size() >= max) return out;
    out.push_back({face_label(soup, f),
                   "the surface around this face is one-sided (like a Moebius strip): it "
                   "cannot be oriented"});
  }
  return out;
}

std::size_t problem_count(const SoupTopology& t) {
  return t.degenerate_faces.size() + t.non_manifold_edges.size() +
         t.non_manifold_vertices.size() + t.non_orientable_faces.size();
}

void throw_first_problem(const PolygonSoup& soup, const SoupTopology& t) {
  const std::vector<Problem> first = list_problems(soup, t, 1);
  if (first.empty()) return;
  std::string message = first[0].message;
  if (const std::size_t n = problem_count(t); n > 1)
    message += "; " + std::to_string(n - 1) + " more problem" + (n > 2 ? "s" : "") +
               " (fdtess info lists them)";
  throw InputError(file_of(soup), first[0].place, message);
}

void add_repair_line(ControlMesh& cm, std::size_t index, std::size_t total, std::string line) {
  if (index < kMaxRepairLines) {
    cm.repairs.push_back(std::move(line));
  } else if (index == kMaxRepairLines) {
    cm.repairs.push_back("... and " + std::to_string(total - kMaxRepairLines) + " more");
  }
}

// Removes the duplicate faces, keeping every per-face and per-corner array in step.
void remove_duplicates(PolygonSoup& soup, const Analysis& a, ControlMesh& cm) {
  const std::vector<std::uint32_t>& dups = a.topology.duplicate_faces;
  for (std::size_t i = 0; i < dups.size(); ++i)
    add_repair_line(cm, i, dups.size(),
                    "removed " + face_label(soup, dups[i]) + " (face " + std::to_string(dups[i]) +
                        "): it repeats " + face_label(soup, a.duplicate_of[i]) + " exactly");
  cm.removed_faces = dups;

  const std::size_t nf = soup.faces();
  std::vector<std::uint8_t> drop(nf, 0);
  for (std::uint32_t f : dups) drop[f] = 1;
  std::vector<std::uint32_t> new_index(nf, 0);
  PolygonSoup kept = soup;
  kept.face_vertices.clear();
  kept.corner_uv.clear();
  kept.face_offsets.assign(1, 0);
  kept.face_origin = {};
  const bool uvs = !soup.corner_uv.empty();
  for (std::size_t f = 0; f < nf; ++f) {
    new_index[f] = static_cast<std::uint32_t>(kept.faces());
    if (drop[f]) continue;
    const std::size_t b = soup.face_offsets[f], e = soup.face_offsets[f + 1];
    kept.face_vertices.insert(kept.face_vertices.end(), soup.face_vertices.begin() + b,
                              soup.face_vertices.begin() + e);
    if (uvs)
      kept.corner_uv.insert(kept.corner_uv.end(), soup.corner_uv.begin() + b,
                            soup.corner_uv.begin() + e);
    kept.face_offsets.push_back(static_cast<std::uint32_t>(kept.face_vertices.size()));
    if (soup.face_origin.has(f)) kept.face_origin.add_copy(soup.face_origin, f);
  }
  // A hole tag on a removed copy stays on the face it repeated.
  for (std::size_t i = 0; i < dups.size(); ++i) new_index[dups[i]] = new_index[a.duplicate_of[i]];
  for (std::uint32_t& h : kept.holes)
    if (h < nf) h = new_index[h];
  std::sort(kept.holes.begin(), kept.holes.end());
  kept.holes.erase(std::unique(kept.holes.begin(), kept.holes.end()), kept.holes.end());
  soup = std::move(kept);
}

void reverse_face(PolygonSoup& soup, std::size_t f) {
  const std::size_t b = soup.face_offsets[f], e = soup.face_offsets[f + 1];
  std::reverse(soup.face_vertices.begin() + b, soup.face_vertices.begin() + e);
  if (!soup.corner_uv.empty())
    std::reverse(soup.corner_uv.begin() + b, soup.corner_uv.begin() + e);
}

using Polygons = std::vector<std::vector<std::size_t>>;

Polygons polygons_of(const PolygonSoup& soup) {
  Polygons polygons(soup.faces());
  for (std::size_t f = 0; f < soup.faces(); ++f) {
    auto c = corners_of(soup, f);
    polygons[f].assign(c.begin(), c.end());
  }
  return polygons;
}

struct ReversalRecorder : PMP::Default_orientation_visitor {
  std::vector<std::uint8_t>* reversed = nullptr;
  void polygon_orientation_reversed(std::size_t p) { (*reversed)[p] ^= 1; }
};

// Orients the soup with CGAL, then keeps each component's majority orientation (CGAL keeps the
// orientation of each component's first face), and mirrors the result into the soup's corners
// and UVs.
void orient(PolygonSoup& soup, const std::vector<Point3>& points, Polygons& polygons,
            const Analysis& a, ControlMesh& cm) {
  const std::size_t nf = soup.faces();
  std::vector<std::uint8_t> reversed(nf, 0);
  ReversalRecorder recorder;
  recorder.reversed = &reversed;
  std::vector<Point3> oriented_points = points;
  if (!PMP::orient_polygon_soup(oriented_points, polygons, CGAL::parameters::visitor(recorder)))
    throw std::logic_error("orient_polygon_soup duplicated vertices of a manifold soup");
  std::vector<std::uint8_t> undo(nf, 0);  // per component representative
  for (std::size_t f = 0; f < nf; ++f)
    if (reversed[f] != a.flip[f]) undo[a.orientation_component[f]] = 1;
  for (std::size_t f = 0; f < nf; ++f) {
    if (undo[a.orientation_component[f]]) std::reverse(polygons[f].begin(), polygons[f].end());
    if (a.flip[f]) {
      reverse_face(soup, f);
      cm.reversed_faces.push_back(static_cast<std::uint32_t>(f));
    }
  }
  for (std::size_t i = 0; i < cm.reversed_faces.size(); ++i)
    add_repair_line(cm, i, cm.reversed_faces.size(),
                    "reversed " + face_label(soup, cm.reversed_faces[i]) +
                        " to agree with the orientation of its neighbours");
  if (polygons != polygons_of(soup))
    throw std::logic_error("CGAL's orientation differs from the analysis");
}

std::vector<Point3> points_of(const PolygonSoup& soup) {
  std::vector<Point3> points;
  points.reserve(soup.positions.size());
  for (const Vec3d& x : soup.positions) points.emplace_back(x[0], x[1], x[2]);
  return points;
}

#if FDTESS_CGAL_CROSS_CHECK
// A face's corners as a range CGAL takes (Boost.Range: std::span is not one in C++20).
using FaceView = boost::iterator_range<const std::uint32_t*>;

std::vector<FaceView> face_views(const PolygonSoup& soup) {
  std::vector<FaceView> faces;
  faces.reserve(soup.faces());
  for (std::size_t f = 0; f < soup.faces(); ++f) {
    const std::span<const std::uint32_t> c = corners_of(soup, f);
    faces.emplace_back(c.data(), c.data() + c.size());
  }
  return faces;
}
#endif

// Adds the soup's vertices and faces to `mesh`; returns false, leaving `mesh` unspecified, when
// the faces are not an oriented manifold mesh. The sanitizer and fuzzing builds also have CGAL
// check a soup that was built and build the mesh its own way, and require the same mesh.
bool try_build_mesh(const PolygonSoup& soup, SurfaceMesh& mesh) {
  mesh.reserve(static_cast<SurfaceMesh::size_type>(soup.positions.size()), 0, 0);
  for (const Vec3d& x : soup.positions) mesh.add_vertex(Point3(x[0], x[1], x[2]));
  if (!try_add_manifold_faces(mesh, {soup.face_offsets, soup.face_vertices})) return false;
#if FDTESS_CGAL_CROSS_CHECK
  const std::vector<FaceView> faces = face_views(soup);
  if (!PMP::is_polygon_soup_a_polygon_mesh(faces))
    throw std::logic_error("the builder took a soup that CGAL rejects as a polygon mesh");
  SurfaceMesh by_cgal;
  PMP::polygon_soup_to_polygon_mesh(points_of(soup), faces, by_cgal);
  if (!same_connectivity(mesh, by_cgal))
    throw std::logic_error("the control mesh differs from CGAL's build of the same soup");
#endif
  return true;
}

// The control mesh of a soup that needs neither a message nor a repair, built without the
// analysis, which is two fifths of the work of loading a large mesh. The builder refuses all
// that the analysis reports or repairs (indices past the positions, degenerate, duplicate and
// misoriented faces, non-manifold edges and vertices, one-sided surfaces), so what it takes is
// built exactly as the analysed path would build it; what it refuses goes that path. The
// sanitizer and fuzzing builds run the analysis anyway and require it to find nothing.
bool build_clean_soup(PolygonSoup& soup, ControlMesh& cm) {
  const bool well_formed = !soup.face_offsets.empty() && soup.face_offsets.front() == 0 &&
                           soup.face_offsets.back() == soup.face_vertices.size();
  if (!well_formed || soup.faces() == 0 || !try_build_mesh(soup, cm.mesh)) {
    cm.mesh = SurfaceMesh();
    return false;
  }
#if FDTESS_CGAL_CROSS_CHECK
  const Analysis a = analyse(soup);
  if (problem_count(a.topology) > 0 || !a.topology.duplicate_faces.empty() ||
      a.topology.misoriented_faces > 0)
    throw std::logic_error("the builder took a soup the analysis reports or repairs");
#endif
  cm.soup = std::move(soup);
  return true;
}

}  // namespace

SoupTopology analyse_soup_topology(const PolygonSoup& soup) { return analyse(soup).topology; }

std::vector<std::string> describe_soup_problems(const PolygonSoup& soup,
                                                const SoupTopology& topology,
                                                std::size_t max_lines) {
  std::vector<std::string> lines;
  for (const Problem& p : list_problems(soup, topology, max_lines))
    lines.push_back(p.place + ": " + p.message);
  return lines;
}

ControlMesh build_control_mesh(PolygonSoup soup, const ControlMeshOptions& options) {
  ControlMesh cm;
  if (build_clean_soup(soup, cm)) return cm;
  Analysis a = analyse(soup);
  throw_first_problem(soup, a.topology);
  if (soup.faces() == 0) throw InputError(file_of(soup), "", "no faces: nothing to subdivide");
  if (!a.topology.duplicate_faces.empty()) {
    const std::uint32_t f = a.topology.duplicate_faces[0];
    if (!options.repair)
      throw InputError(file_of(soup), face_label(soup, f),
                       "face repeats " + face_label(soup, a.duplicate_of[0]) +
                           " exactly (repairs are off)");
    remove_duplicates(soup, a, cm);
    a = analyse(soup);  // faces are renumbered
  }
  if (a.topology.misoriented_faces > 0) {
    if (!options.repair) {
      const auto f = static_cast<std::size_t>(
          std::find(a.flip.begin(), a.flip.end(), 1) - a.flip.begin());
      throw InputError(file_of(soup), face_label(soup, f),
                       "face is oriented against its neighbours (repairs are off)");
    }
    Polygons polygons = polygons_of(soup);
    orient(soup, points_of(soup), polygons, a, cm);  // and the soup's corners with them
  }
  if (!try_build_mesh(soup, cm.mesh))
    throw std::logic_error("the builder refuses a soup the analysis passed");
  cm.soup = std::move(soup);
  return cm;
}

}  // namespace fdtess
