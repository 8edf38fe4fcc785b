#include "subd/limit_masks.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "subd/catmark_rules.h"

namespace fdtess {
namespace {

struct Tangents {
  Vec3r along, across;  // normal = along x across
};

// The 1-ring of a vertex as plain points: edge neighbours e (one more than the faces on a
// boundary), the far corner d of each face (face i between e[i] and e[i+1]), the sharpness of
// each edge and the crease data of its far end.
struct Ring {
  Vec3r v;
  PointCrease crease;
  bool boundary = false;
  std::vector<Vec3r> e, d;
  std::vector<float> sharpness;
  std::vector<PointCrease> far;
  int face = 0;  // the face being tessellated
  int faces() const { return static_cast<int>(d.size()); }
  int edges() const { return static_cast<int>(e.size()); }
};

// The trigonometry of Halstead's tangent masks for valence n: cos(k 2pi/n) for k = 0..n and
// the face points' scale. The same expressions whether looked up or computed.
struct TangentMask {
  double face_scale = 0;
  std::vector<double> cosines;
};

TangentMask tangent_mask(int n) {
  const double theta = 2.0 * std::numbers::pi / n;
  const double lambda =
      5.0 / 16.0 + (std::cos(theta) + std::cos(theta / 2) * std::sqrt(2.0 * (9.0 + std::cos(theta)))) / 16.0;
  TangentMask m;
  m.face_scale = 1.0 / (4.0 * lambda - 1.0);
  for (int k = 0; k <= n; ++k) m.cosines.push_back(std::cos(k * theta));
  return m;
}

// Valences up to this many have their masks computed once (they run for every extraordinary
// corner of every face); higher ones are computed per call.
constexpr int kTabulatedValences = 64;

const TangentMask& tangent_mask_of(int n, TangentMask& scratch) {
  static const std::vector<TangentMask> table = [] {
    std::vector<TangentMask> t(kTabulatedValences + 1);
    for (int k = 3; k <= kTabulatedValences; ++k) t[k] = tangent_mask(k);
    return t;
  }();
  if (n >= 3 && n <= kTabulatedValences) return table[n];
  scratch = tangent_mask(n);
  return scratch;
}

// Smooth interior vertex of valence n >= 3: Halstead's masks; the second tangent is the first
// rotated by one face, so the pair spans the tangent plane counter-clockwise.
LimitSample smooth_limit(const Ring& r) {
  const int n = r.faces();
  const double fw = 1.0 / (n * (n + 5.0));
  const double ew = 4.0 * fw;
  Vec3r pos = (1.0 - n * (ew + fw)) * r.v;
  for (int i = 0; i < n; ++i) pos = pos + ew * r.e[i] + fw * r.d[i];

  TangentMask scratch;
  const TangentMask& mask = tangent_mask_of(n, scratch);
  const double face_scale = mask.face_scale;
  const double* cosine = mask.cosines.data();
  Tangents t{};
  for (int i = 0; i < n; ++i) {
    const int prev = (i + n - 1) % n;
    // Weights of tan1 at index i; tan2's weight at index i is tan1's at i-1.
    const double e1 = 4.0 * cosine[i];
    const double d1 = face_scale * (cosine[i] + cosine[i + 1]);
    const double e2 = 4.0 * cosine[prev];
    const double d2 = face_scale * (cosine[prev] + cosine[prev + 1]);
    t.along = t.along + e1 * r.e[i] + d1 * r.d[i];
    t.across = t.across + e2 * r.e[i] + d2 * r.d[i];
  }
  return {pos, normalized(cross(t.along, t.across)), t.along, t.across, true};
}

// Ring subdivisions for a normal found by iteration: the error of the tangent-plane estimate
// shrinks by a factor of ~0.4 per step, so 48 steps take any starting ring below double rounding.
constexpr int kNormalRingSteps = 48;

// Largest coordinate of the edge points, to rescale a shrinking ring far from underflow.
double ring_size(const std::vector<Vec3r>& e) {
  double size = 0;
  for (const Vec3r& p : e) size = std::max({size, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  return size;
}

// The exact normal at a smooth boundary vertex of three or more faces (also one side of an
// infinitely sharp crease). Sdc's crease tangent mask (Biermann et al.'s formula) belongs to a
// different boundary rule, so it is not an eigenvector of this subdivision and misses the
// tangent plane by up to ~1e-2 rad; instead subdivide the ring about its (fixed) limit point
// until the tangent directions dominate.
Vec3r boundary_ring_normal(const Vec3r& v0, std::vector<Vec3r> e, std::vector<Vec3r> d, const Vec3r& limit) {
  const int k = static_cast<int>(d.size());
  std::vector<Vec3r> fp(k);
  Vec3r v = v0 - limit;
  for (Vec3r& p : e) p = p - limit;
  for (Vec3r& p : d) p = p - limit;
  for (int step = 0; step < kNormalRingSteps; ++step) {
    for (int i = 0; i < k; ++i) fp[i] = 0.25 * (v + e[i] + d[i] + e[i + 1]);
    const Vec3r v_next = 0.125 * (e[0] + e[k]) + 0.75 * v;
    e[0] = 0.5 * (v + e[0]);
    e[k] = 0.5 * (v + e[k]);
    for (int i = 1; i < k; ++i) e[i] = 0.25 * (v + e[i] + fp[i - 1] + fp[i]);
    d = fp;
    v = v_next;
    const double size = ring_size(e);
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

// Crease (and boundary) vertex: the limit lies on the crease's cubic B-spline curve. `e` runs
// from the leading to the trailing crease edge over the faces `d` of one side. The normal uses
// Sdc's crease masks where they are exact (one face: its special case, which both sides of the
// comparison share; two faces: the uniform B-spline cross tangent).
LimitSample crease_limit(const Vec3r& v, const std::vector<Vec3r>& e, const std::vector<Vec3r>& d) {
  const int faces = static_cast<int>(d.size());
  const Vec3r lead = e.front(), trail = e.back();
  const Vec3r pos = (2.0 / 3.0) * v + (1.0 / 6.0) * lead + (1.0 / 6.0) * trail;
  if (faces >= 3) return {pos, boundary_ring_normal(v, e, d, pos), {}, {}};

  Tangents t{};
  t.along = 0.5 * (lead - trail);
  if (faces == 1) {
    t.across = 3.0 * (lead - v) + 3.0 * (trail - v);
  } else {
    t.across = (-4.0 / 6.0) * v + (-1.0 / 6.0) * lead + (4.0 / 6.0) * e[1] + (-1.0 / 6.0) * trail +
               (1.0 / 6.0) * d[0] + (1.0 / 6.0) * d[1];
  }
  return {pos, normalized(cross(t.along, t.across)), {}, {}};
}

// The side of a Crease vertex that holds the face being tessellated, between sharp edges
// `a` < `b` of the ring, as a boundary ring.
LimitSample crease_side_limit(const Ring& r, int a, int b) {
  std::vector<Vec3r> e, d;
  const int n = r.faces(), m = r.edges();
  if (r.boundary || (r.face >= a && r.face < b)) {
    for (int i = a; i <= b; ++i) e.push_back(r.e[i]);
    for (int i = a; i < b; ++i) d.push_back(r.d[i]);
  } else {
    for (int i = b; i <= a + n; ++i) e.push_back(r.e[i % m]);
    for (int i = b; i < a + n; ++i) d.push_back(r.d[i % n]);
  }
  return crease_limit(r.v, e, d);
}

// One Catmull-Clark step of a Corner vertex's ring relative to the (fixed) vertex: sharp edges
// keep their midpoints, smooth ones the smooth rule.
void corner_ring_step(Ring& r, std::vector<Vec3r>& fp) {
  const int n = r.faces(), m = r.edges();
  fp.resize(n);
  for (int i = 0; i < n; ++i) fp[i] = 0.25 * (r.v + r.e[i] + r.d[i] + r.e[(i + 1) % m]);
  for (int i = 0; i < m; ++i) {
    const bool sharp = is_sharp(r.sharpness[i]) || (r.boundary && (i == 0 || i == m - 1));
    if (sharp) {
      r.e[i] = 0.5 * (r.v + r.e[i]);
    } else {
      r.e[i] = 0.25 * (r.v + r.e[i] + fp[(i + n - 1) % n] + fp[i]);
    }
  }
  r.d = fp;
}

// Corner: the vertex itself; the normal is the tangent plane of the face's own corner, spanned
// by its two edges' limit directions. Where both edges are sharp those are the edges
// themselves; otherwise the ring is subdivided until they have converged. Sdc treats an
// interior vertex of valence 2 as a corner too, from its first edges as they are (`converge`
// false): the sign of its normal is that of the face being tessellated, the limit normal there
// having none of its own.
LimitSample corner_limit(Ring r, bool converge) {
  const int m = r.edges();
  const int out = r.face, in = (r.face + 1) % m;
  const Vec3r v = r.v;
  if (converge && !(is_sharp(r.sharpness[out]) && is_sharp(r.sharpness[in]))) {
    for (Vec3r& p : r.e) p = p - v;
    for (Vec3r& p : r.d) p = p - v;
    r.v = {0, 0, 0};
    std::vector<Vec3r> fp;
    for (int step = 0; step < kNormalRingSteps; ++step) {
      corner_ring_step(r, fp);
      const double size = ring_size(r.e);
      if (!(size > 0)) return {v, {0, 0, 0}, {}, {}};
      for (Vec3r& p : r.e) p = (1.0 / size) * p;
      for (Vec3r& p : r.d) p = (1.0 / size) * p;
    }
    r.e[out] = r.e[out] + v;
    r.e[in] = r.e[in] + v;
  }
  return {v, normalized(cross(r.e[out] - v, r.e[in] - v)), {}, {}};
}

// One Catmull-Clark step of the ring with the crease rules: the ring of the vertex's child is
// made of the children of its edges and faces, so it subdivides on its own.
void refine_ring(Ring& r, CreaseMethod method, std::vector<Vec3r>& fp) {
  const int n = r.faces(), m = r.edges();
  fp.resize(n);
  for (int i = 0; i < n; ++i) fp[i] = 0.25 * (r.v + r.e[i] + r.d[i] + r.e[(i + 1) % m]);
  const RefinedPoint vp = catmark_vertex_point({r.v, r.crease, r.e, r.sharpness, fp}, method);
  for (int i = 0; i < m; ++i) {
    // Edge i lies between faces i-1 and i; a boundary edge has one face, and is infinitely
    // sharp, so its midpoint needs none.
    const Vec3r fa = fp[(i + n - 1) % n], fb = fp[i % n];
    float half_v = 0, half_far = 0;
    const RefinedPoint ep =
        catmark_edge_point({r.v, r.e[i], r.crease, r.far[i], r.sharpness[i], fa, fb}, method, half_v, half_far);
    r.e[i] = ep.position;
    r.far[i] = ep.crease;
    r.sharpness[i] = half_v;
  }
  r.d = fp;
  r.v = vp.position;
  r.crease = vp.crease;
}

bool has_semi_sharpness(const Ring& r) {
  if (is_semi_sharp(r.crease.vertex)) return true;
  return std::any_of(r.sharpness.begin(), r.sharpness.end(), is_semi_sharp);
}

// Semi-sharpness falls by at least 1 per level under both methods (crease.h), and anything
// from 10 on is infinite, so 10 levels always suffice.
constexpr int kMaxDecayLevels = 10;

// Fills `r` (whose vectors keep their capacity from call to call) with the ring of `vr`.
void make_ring(const LocalMesh& m, const VertexRing& vr, int quad, Ring& r) {
  r.v = m.points[vr.vertex];
  r.crease = vr.crease;
  r.boundary = vr.boundary;
  r.e.clear();
  r.far.clear();
  r.d.clear();
  for (int p : vr.edges) {
    r.e.push_back(m.points[p]);
    r.far.push_back(m.point_crease[p]);
  }
  for (int p : vr.diagonals) r.d.push_back(m.points[p]);
  r.sharpness.assign(vr.sharpness.begin(), vr.sharpness.end());
  r.face = std::max(0, vr.slot_of_face(quad));
}

}  // namespace

LimitSample limit_of(const LocalMesh& mesh, const VertexRing& ring, int quad, CreaseMethod method) {
  // Per thread, reused: this runs for every extraordinary corner of every face, and a ring
  // allocated per call costs more than its arithmetic.
  thread_local Ring r;
  thread_local std::vector<Vec3r> fp;
  make_ring(mesh, ring, quad, r);
  for (int level = 0; level < kMaxDecayLevels && has_semi_sharpness(r); ++level) refine_ring(r, method, fp);
  const VertexTransition t = vertex_transition(r.crease, r.sharpness, method);
  switch (t.parent) {
    case VertexRule::kCorner:
      return corner_limit(r, true);
    case VertexRule::kCrease:
      return crease_side_limit(r, t.parent_pair[0], t.parent_pair[1]);
    case VertexRule::kSmooth:
    case VertexRule::kDart:
      break;
  }
  if (r.faces() == 2) return corner_limit(r, false);
  return smooth_limit(r);
}

}  // namespace fdtess
