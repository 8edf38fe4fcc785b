#include "subd/catmark_rules.h"

namespace fdtess {
namespace {

Vec3r smooth_vertex(const VertexStencil& s) {
  const int n = static_cast<int>(s.neighbours.size());
  const double dn = n;
  Vec3r sum{};
  for (int i = 0; i < n; ++i) sum = sum + s.neighbours[i] + s.face_centres[i];
  return ((dn - 2.0) / dn) * s.vertex + (1.0 / (dn * dn)) * sum;
}

Vec3r rule_point(const VertexStencil& s, VertexRule rule, const int pair[2]) {
  switch (rule) {
    case VertexRule::kSmooth:
    case VertexRule::kDart:
      return smooth_vertex(s);
    case VertexRule::kCrease:
      return 0.125 * (s.neighbours[pair[0]] + s.neighbours[pair[1]]) + 0.75 * s.vertex;
    case VertexRule::kCorner:
      break;
  }
  return s.vertex;
}

}  // namespace

RefinedPoint catmark_vertex_point(const VertexStencil& s, CreaseMethod method) {
  const VertexTransition t = vertex_transition(s.crease, s.sharpness, method);
  RefinedPoint out{{}, t.child_crease};
  // Smooth and Dart parents stay smooth whatever the child (Sdc's early return).
  if (t.parent == VertexRule::kSmooth || t.parent == VertexRule::kDart) {
    out.position = smooth_vertex(s);
    return out;
  }
  const Vec3r parent = rule_point(s, t.parent, t.parent_pair);
  if (t.child == t.parent) {
    out.position = parent;
    return out;
  }
  const Vec3r child = rule_point(s, t.child, t.child_pair);
  out.position = t.parent_weight * parent + (1.0 - t.parent_weight) * child;
  return out;
}

RefinedPoint catmark_edge_point(const EdgeStencil& s, CreaseMethod method, float& half_a, float& half_b) {
  half_a = child_edge_sharpness(s.sharpness, s.at_a, method);
  half_b = child_edge_sharpness(s.sharpness, s.at_b, method);
  RefinedPoint out;
  add_edge(out.crease, half_a);
  add_edge(out.crease, half_b);
  const Vec3r mid = 0.5 * (s.a + s.b);
  if (!is_sharp(s.sharpness)) {
    out.position = 0.5 * mid + 0.25 * (s.face_a + s.face_b);
    return out;
  }
  // The child vertex is a Crease when both halves stay sharp: then the midpoint.
  if (is_sharp(half_a) && is_sharp(half_b)) {
    out.position = mid;
    return out;
  }
  const double w = s.sharpness;  // Sdc uses the parent's sharpness as the weight, unclamped
  const Vec3r smooth = 0.5 * mid + 0.25 * (s.face_a + s.face_b);
  out.position = w * mid + (1.0 - w) * smooth;
  return out;
}

}  // namespace fdtess
