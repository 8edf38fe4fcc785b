// Topology report of a control mesh (see topology_report.h). Everything is found by walking the
// Surface_mesh's halfedges; the mesh is freshly built, so element indices are 0..n-1 without
// gaps and plain vectors serve as property maps.
#include "mesh/topology_report.h"

#include <queue>

#include "util/error.h"

namespace fdtess {
namespace {

BoundaryMode resolve_boundary(const TopologyOptions& options, const PolygonSoup& soup) {
  if (options.boundary) return *options.boundary;
  if (soup.boundary_tag) return *soup.boundary_tag;
  return BoundaryMode::kEdgeAndCorner;
}

[[noreturn]] void throw_overflow(int depth) {
  throw UsageError("depth " + std::to_string(depth) + ": the output counts do not fit in 64 bits");
}

std::uint64_t checked_mul(std::uint64_t a, std::uint64_t b, int depth) {
  std::uint64_t r = 0;
  if (__builtin_mul_overflow(a, b, &r)) throw_overflow(depth);
  return r;
}

std::uint64_t checked_add(std::uint64_t a, std::uint64_t b, int depth) {
  std::uint64_t r = 0;
  if (__builtin_add_overflow(a, b, &r)) throw_overflow(depth);
  return r;
}

// Per-vertex facts the counts below share.
struct VertexFacts {
  std::vector<std::uint8_t> regular;  // by vertex index
};

void count_vertices(const SurfaceMesh& m, BoundaryMode boundary, TopologyReport& r,
                    VertexFacts& facts) {
  facts.regular.assign(m.number_of_vertices(), 0);
  std::size_t extraordinary = 0, interior_extraordinary = 0;
  for (VertexIndex v : m.vertices()) {
    if (m.is_isolated(v)) {
      ++r.unreferenced_vertices;
      continue;
    }
    ++r.vertices;
    const std::size_t valence = m.degree(v);
    const bool on_boundary = m.is_border(v);
    ++r.valence_histogram[valence];
    const bool regular = is_regular_vertex(valence, on_boundary, boundary);
    facts.regular[v.idx()] = regular;
    if (!regular) {
      ++extraordinary;
      if (!on_boundary) ++interior_extraordinary;
    }
  }
  r.extraordinary_vertices = extraordinary;
  r.interior_extraordinary_vertices = interior_extraordinary;
}

std::size_t count_boundary_loops(const SurfaceMesh& m) {
  std::vector<std::uint8_t> seen(m.number_of_halfedges(), 0);
  std::size_t loops = 0;
  for (HalfedgeIndex h : m.halfedges()) {
    if (!m.is_border(h) || seen[h.idx()]) continue;
    ++loops;
    for (HalfedgeIndex g = h; !seen[g.idx()]; g = m.next(g)) seen[g.idx()] = 1;
  }
  return loops;
}

// Components (faces joined through edges), the Euler characteristic, and the genus when every
// component is closed.
void count_components(const SurfaceMesh& m, TopologyReport& r) {
  constexpr std::uint32_t kNone = 0xffffffffu;
  std::vector<std::uint32_t> component(m.number_of_faces(), kNone);
  std::size_t n = 0;
  for (FaceIndex seed : m.faces()) {
    if (component[seed.idx()] != kNone) continue;
    std::queue<FaceIndex> queue;
    queue.push(seed);
    component[seed.idx()] = static_cast<std::uint32_t>(n);
    while (!queue.empty()) {
      const FaceIndex f = queue.front();
      queue.pop();
      for (HalfedgeIndex h : m.halfedges_around_face(m.halfedge(f))) {
        const FaceIndex g = m.face(m.opposite(h));
        if (g != SurfaceMesh::null_face() && component[g.idx()] == kNone) {
          component[g.idx()] = static_cast<std::uint32_t>(n);
          queue.push(g);
        }
      }
    }
    ++n;
  }
  r.components = n;

  // chi per component: each vertex, edge and face counted in the component of a face it touches.
  std::vector<long long> chi(n, 0);
  std::vector<std::uint8_t> open(n, 0);
  auto component_of = [&](HalfedgeIndex h) {
    FaceIndex f = m.face(h);
    if (f == SurfaceMesh::null_face()) f = m.face(m.opposite(h));
    return component[f.idx()];
  };
  for (FaceIndex f : m.faces()) ++chi[component[f.idx()]];
  for (auto e : m.edges()) {
    const HalfedgeIndex h = m.halfedge(e);
    --chi[component_of(h)];
    if (m.is_border(e)) open[component_of(h)] = 1;
  }
  for (VertexIndex v : m.vertices())
    if (!m.is_isolated(v)) ++chi[component_of(m.halfedge(v))];

  r.euler_characteristic = static_cast<long long>(r.vertices) - static_cast<long long>(r.edges) +
                           static_cast<long long>(r.faces);
  long long genus = 0;
  for (std::size_t c = 0; c < n; ++c) {
    if (open[c]) return;  // genus stays unset
    genus += 1 - chi[c] / 2;
  }
  r.genus = genus;
}

OutputCounts count_output(const SurfaceMesh& m, const TopologyReport& r, const VertexFacts& facts,
                          int depth) {
  if (depth < 0) throw UsageError("depth must be 0 or more");
  const bool all_quads = r.face_sizes.size() == 1 && r.face_sizes.begin()->first == 4;
  if (!all_quads && depth == 0)
    throw UsageError("depth 0 needs a mesh of quads only; this mesh has other faces, whose first "
                     "level is one Catmull-Clark step (use depth 1 or more)");
  OutputCounts out;
  out.depth = depth;
  out.refined_first = !all_quads;
  const int levels = all_quads ? depth : depth - 1;
  if (levels >= 63) throw UsageError("depth " + std::to_string(depth) + " is too deep to count");
  out.quads_per_side = std::uint64_t{1} << levels;

  std::uint64_t v = r.vertices, e = r.edges, f = r.faces;
  if (!all_quads) {
    std::uint64_t corners = 0;
    for (auto [size, count] : r.face_sizes) corners += size * count;
    v = v + e + f;
    e = 2 * e + corners;
    f = corners;
  }
  // A quad is a regular patch when its four corners are. After the Catmull-Clark step, the quad
  // at corner c of an n-gon has c, two edge points (always regular) and the face point (regular
  // when n == 4) as corners.
  for (FaceIndex face : m.faces()) {
    const bool quad = m.degree(face) == 4;
    std::size_t regular_corners = 0, corners = 0;
    for (VertexIndex c : m.vertices_around_face(m.halfedge(face))) {
      regular_corners += facts.regular[c.idx()];
      ++corners;
    }
    if (all_quads) {
      (regular_corners == 4 ? out.patches_regular : out.patches_irregular) += 1;
    } else {
      const std::size_t regular = quad ? regular_corners : 0;
      out.patches_regular += regular;
      out.patches_irregular += corners - regular;
    }
  }

  const std::uint64_t n = out.quads_per_side, inner = n - 1;
  out.vertices = checked_add(
      checked_add(v, checked_mul(e, inner, depth), depth),
      checked_mul(f, checked_mul(inner, inner, depth), depth), depth);
  out.triangles = checked_mul(checked_mul(2, f, depth), checked_mul(n, n, depth), depth);
  return out;
}

}  // namespace

bool is_regular_vertex(std::size_t valence, bool on_boundary, BoundaryMode boundary) {
  if (!on_boundary) return valence == 4;
  return valence == 3 || (valence == 2 && boundary == BoundaryMode::kEdgeAndCorner);
}

std::string boundary_mode_name(BoundaryMode mode) {
  return mode == BoundaryMode::kEdgeOnly ? "edge-only" : "edge-and-corner";
}

TopologyReport report_topology(const ControlMesh& cm, const TopologyOptions& options) {
  const SurfaceMesh& m = cm.mesh;
  TopologyReport r;
  r.boundary = resolve_boundary(options, cm.soup);
  r.edges = m.number_of_edges();
  r.faces = m.number_of_faces();
  for (FaceIndex f : m.faces()) ++r.face_sizes[m.degree(f)];
  VertexFacts facts;
  count_vertices(m, r.boundary, r, facts);
  r.boundary_loops = count_boundary_loops(m);
  count_components(m, r);
  r.repairs = cm.repairs;
  r.duplicate_faces = cm.removed_faces.size();
  r.misoriented_faces = cm.reversed_faces.size();
  if (options.depth) r.output = count_output(m, r, facts, *options.depth);
  return r;
}

TopologyReport report_soup_topology(const PolygonSoup& soup, const SoupTopology& t,
                                    const TopologyOptions& options) {
  TopologyReport r;
  r.manifold = t.manifold();
  r.boundary = resolve_boundary(options, soup);
  r.vertices = t.vertices;
  r.unreferenced_vertices = t.unreferenced_vertices;
  r.edges = t.edges;
  r.faces = t.faces;
  r.face_sizes = t.face_sizes;
  r.valence_histogram = t.valence_histogram;
  r.components = t.components;
  r.euler_characteristic = static_cast<long long>(t.vertices) - static_cast<long long>(t.edges) +
                           static_cast<long long>(t.faces);
  r.problems = describe_soup_problems(soup, t, kMaxProblemsListed);
  r.degenerate_faces = t.degenerate_faces.size();
  r.non_manifold_edges = t.non_manifold_edges.size();
  r.non_manifold_vertices = t.non_manifold_vertices.size();
  r.non_orientable_components = t.non_orientable_faces.size();
  r.duplicate_faces = t.duplicate_faces.size();
  r.misoriented_faces = t.misoriented_faces;
  return r;
}

}  // namespace fdtess
