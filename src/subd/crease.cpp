#include "subd/crease.h"

namespace fdtess {

float decay(float s) {
  if (!is_sharp(s)) return 0.0f;
  if (is_infinite(s)) return kInfiniteSharpness;
  return s > 1.0f ? s - 1.0f : 0.0f;
}

float child_edge_sharpness(float s, const PointCrease& end, CreaseMethod method) {
  if (method == CreaseMethod::kUniform || !is_semi_sharp(s) || end.semi_count < 2) return decay(s);
  // Chaikin: the mean of the other semi-sharp edges at the end vertex (s is one of them).
  const float others = (end.semi_sum - s) / static_cast<float>(end.semi_count - 1);
  const float child = (0.75f * s + 0.25f * others) - 1.0f;
  return is_sharp(child) ? child : 0.0f;
}

namespace {

VertexRule rule_of(float vertex, int sharp_edges) {
  if (is_sharp(vertex) || sharp_edges > 2) return VertexRule::kCorner;
  return sharp_edges == 0 ? VertexRule::kSmooth : sharp_edges == 1 ? VertexRule::kDart : VertexRule::kCrease;
}

}  // namespace

VertexRule vertex_rule(float vertex, std::span<const float> edges) {
  int sharp = 0;
  for (float s : edges) sharp += is_sharp(s);
  return rule_of(vertex, sharp);
}

VertexTransition vertex_transition(const PointCrease& vertex, std::span<const float> edges,
                                   CreaseMethod method) {
  VertexTransition t;
  t.child_crease.vertex = decay(vertex.vertex);
  int parent_sharp = 0, child_sharp = 0;
  // Sdc::Crease::ComputeFractionalWeightAtVertex: the mean sharpness of what decayed to zero.
  int transitions = 0;
  float transition_sum = 0.0f;
  if (is_sharp(vertex.vertex) && !is_sharp(t.child_crease.vertex)) {
    transitions = 1;
    transition_sum = vertex.vertex;
  }
  for (int i = 0; i < static_cast<int>(edges.size()); ++i) {
    const float s = edges[i], c = child_edge_sharpness(s, vertex, method);
    if (is_sharp(s)) {
      if (parent_sharp++ == 0) t.parent_pair[0] = i;
      t.parent_pair[1] = i;
    }
    if (is_sharp(c)) {
      if (child_sharp++ == 0) t.child_pair[0] = i;
      t.child_pair[1] = i;
    }
    add_edge(t.child_crease, c);
    const bool decayed = method == CreaseMethod::kUniform ? (is_sharp(s) && s <= 1.0f) : (is_sharp(s) && !is_sharp(c));
    if (decayed) {
      transition_sum += s;
      ++transitions;
    }
  }
  t.parent = rule_of(vertex.vertex, parent_sharp);
  t.child = rule_of(t.child_crease.vertex, child_sharp);
  if (t.parent != t.child && transitions > 0) {
    const float w = transition_sum / static_cast<float>(transitions);
    t.parent_weight = w > 1.0f ? 1.0f : w;
  } else if (t.parent != t.child) {
    t.parent_weight = 0.0f;
  }
  return t;
}

}  // namespace fdtess
