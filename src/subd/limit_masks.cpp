#include "subd/limit_masks.h"

#include <algorithm>
#include <cmath>
#include <vector>
#include <numbers>

namespace fdtess {
namespace {

struct Tangents {
  Vec3r along, across;  // normal = along x across
};

// Smooth interior vertex of valence n >= 3: Halstead's masks; the second tangent is the first
// rotated by one face, so the pair spans the tangent plane counter-clockwise.
LimitSample smooth_limit(const LocalMesh& m, const VertexRing& r) {
  const int n = r.face_count();
  const auto& P = m.points;
  const double fw = 1.0 / (n * (n + 5.0));
  const double ew = 4.0 * fw;
  Vec3r pos = (1.0 - n * (ew + fw)) * P[r.vertex];
  for (int i = 0; i < n; ++i) pos = pos + ew * P[r.edges[i]] + fw * P[r.diagonals[i]];

  const double theta = 2.0 * std::numbers::pi / n;
  const double lambda =
      5.0 / 16.0 + (std::cos(theta) + std::cos(theta / 2) * std::sqrt(2.0 * (9.0 + std::cos(theta)))) / 16.0;
  const double face_scale = 1.0 / (4.0 * lambda - 1.0);
  Tangents t{};
  for (int i = 0; i < n; ++i) {
    const int prev = (i + n - 1) % n;
    const Vec3r e = P[r.edges[i]], d = P[r.diagonals[i]];
    // Weights of tan1 at index i; tan2's weight at index i is tan1's at i-1.
    const double e1 = 4.0 * std::cos(i * theta);
    const double d1 = face_scale * (std::cos(i * theta) + std::cos((i + 1) * theta));
    const double e2 = 4.0 * std::cos(prev * theta);
    const double d2 = face_scale * (std::cos(prev * theta) + std::cos((prev + 1) * theta));
    t.along = t.along + e1 * e + d1 * d;
    t.across = t.across + e2 * e + d2 * d;
  }
  return {pos, normalized(cross(t.along, t.across))};
}

// Ring subdivisions for the normal at a boundary vertex of three or more faces: the error of
// the tangent-plane estimate shrinks by a factor of ~0.4 per step, so 48 steps take any
// starting ring below double rounding.
constexpr int kBoundaryRingSteps = 48;

// The exact normal at a smooth boundary vertex of three or more faces. Sdc's crease tangent
// mask (Biermann et al.'s formula) belongs to a different boundary rule, so it is not an
// eigenvector of this subdivision and misses the tangent plane by up to ~1e-2 rad; instead
// subdivide the ring about its (fixed) limit point until the tangent directions dominate.
Vec3r boundary_ring_normal(const LocalMesh& m, const VertexRing& r, const Vec3r& limit) {
  const int k = r.face_count();
  std::vector<Vec3r> e(k + 1), d(k), fp(k);
  Vec3r v = m.points[r.vertex] - limit;
  for (int i = 0; i <= k; ++i) e[i] = m.points[r.edges[i]] - limit;
  for (int i = 0; i < k; ++i) d[i] = m.points[r.diagonals[i]] - limit;
  for (int step = 0; step < kBoundaryRingSteps; ++step) {
    for (int i = 0; i < k; ++i) fp[i] = 0.25 * (v + e[i] + d[i] + e[i + 1]);
    const Vec3r v_next = 0.125 * (e[0] + e[k]) + 0.75 * v;
    e[0] = 0.5 * (v + e[0]);
    e[k] = 0.5 * (v + e[k]);
    for (int i = 1; i < k; ++i) e[i] = 0.25 * (v + e[i] + fp[i - 1] + fp[i]);
    d = fp;
    v = v_next;
    // Rescale so the shrinking ring stays far from underflow; directions are all we need.
    double size = 0;
    for (const Vec3r& p : e) size = std::max({size, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
    if (!(size > 0)) return {0, 0, 0};
    const double inv = 1.0 / size;
    v = inv * v;
    for (Vec3r& p : e) p = inv * p;
    for (Vec3r& p : d) p = inv * p;
  }
  const Vec3r along = e[0] - e[k];
  Vec3r across{};
  for (int i = 1; i < k; ++i) across = across + std::sin(std::numbers::pi * i / k) * (e[i] - v);
  return normalized(cross(along, across));
}

// Boundary (crease) vertex: the limit lies on the boundary's cubic B-spline curve. The normal
// uses Sdc's crease masks where they are exact (one face: its special case, which both sides
// of the comparison share; two faces: the uniform B-spline cross tangent).
LimitSample crease_limit(const LocalMesh& m, const VertexRing& r) {
  const auto& P = m.points;
  const int faces = r.face_count();
  const Vec3r v = P[r.vertex];
  const Vec3r lead = P[r.edges.front()], trail = P[r.edges.back()];
  const Vec3r pos = (2.0 / 3.0) * v + (1.0 / 6.0) * lead + (1.0 / 6.0) * trail;
  if (faces >= 3) return {pos, boundary_ring_normal(m, r, pos)};

  Tangents t{};
  t.along = 0.5 * (lead - trail);
  if (faces == 1) {
    t.across = 3.0 * (lead - v) + 3.0 * (trail - v);
  } else {
    t.across = (-4.0 / 6.0) * v + (-1.0 / 6.0) * lead + (4.0 / 6.0) * P[r.edges[1]] +
               (-1.0 / 6.0) * trail + (1.0 / 6.0) * P[r.diagonals[0]] + (1.0 / 6.0) * P[r.diagonals[1]];
  }
  return {pos, normalized(cross(t.along, t.across))};
}

// Sharp corner, and Sdc's treatment of an interior vertex of valence 2: the vertex itself,
// tangents along its first two edges. At an interior valence-2 vertex the sign is that of the
// face the ring starts from (collect_ring starts at the face being tessellated): the limit
// normal there has no sign of its own.
LimitSample corner_limit(const LocalMesh& m, const VertexRing& r) {
  const auto& P = m.points;
  const Vec3r v = P[r.vertex];
  return {v, normalized(cross(P[r.edges[0]] - v, P[r.edges[1]] - v))};
}

}  // namespace

LimitSample limit_of(const LocalMesh& mesh, const VertexRing& ring, BoundaryMode mode) {
  if (is_sharp_corner(ring, mode)) return corner_limit(mesh, ring);
  if (ring.boundary) return crease_limit(mesh, ring);
  if (ring.face_count() == 2) return corner_limit(mesh, ring);
  return smooth_limit(mesh, ring);
}

}  // namespace fdtess
