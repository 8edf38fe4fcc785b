#pragma once
// Sharpness of edges and vertices as OpenSubdiv defines it (Sdc::Crease, sdc/crease.h and
// crease.cpp; the rules are DeRose, Kass & Truong, "Subdivision Surfaces in Character
// Animation", SIGGRAPH 98, section 3, and Chaikin's decay of Hbr/RenderMan):
//   - sharpness 0 is smooth, >= 10 infinitely sharp (a boundary edge is infinitely sharp);
//   - semi-sharp values fall by 1 per level (uniform), or by Chaikin's rule: a child edge takes
//     3/4 of its parent's sharpness plus 1/4 of the mean of the other semi-sharp edges at its
//     end vertex, minus 1;
//   - a vertex's rule is Corner if it has sharpness or more than two sharp edges, else Smooth,
//     Dart or Crease for 0, 1 or 2 sharp edges;
//   - when a rule changes from parent to child, the two rules' points are blended by the
//     fractional weight of the sharpness that decayed.
// Sharpness is float, as in OpenSubdiv, so that the decay and the weights round alike.
#include <span>

namespace fdtess {

enum class CreaseMethod { kUniform, kChaikin };

inline constexpr float kInfiniteSharpness = 10.0f;  // Sdc::Crease::SHARPNESS_INFINITE

inline bool is_sharp(float s) { return s > 0.0f; }
inline bool is_infinite(float s) { return s >= kInfiniteSharpness; }
inline bool is_semi_sharp(float s) { return s > 0.0f && s < kInfiniteSharpness; }

enum class VertexRule { kSmooth, kDart, kCrease, kCorner };

// What a point carries from level to level: its own sharpness, and the sum and count of the
// semi-sharp edges around it, which Chaikin's rule needs at the far end of an edge whose ring
// is not at hand.
struct PointCrease {
  float vertex = 0.0f;
  float semi_sum = 0.0f;
  int semi_count = 0;
};

// Adds edge sharpness `s` to a point's summary.
inline void add_edge(PointCrease& c, float s) {
  if (!is_semi_sharp(s)) return;
  c.semi_sum += s;
  ++c.semi_count;
}

// Uniform decay, also that of vertex sharpness under both methods.
float decay(float s);

// The sharpness of the child of edge `s` (a parent edge) at its end point `end`.
float child_edge_sharpness(float s, const PointCrease& end, CreaseMethod method);

// The rule of a vertex with sharpness `vertex` and incident edges `edges`.
VertexRule vertex_rule(float vertex, std::span<const float> edges);

// The vertex rules of a parent vertex and its child, the first and last sharp edge of each
// (for the Crease rule's two neighbours), the child's summary and the fractional weight of the
// parent's rule where the two differ.
struct VertexTransition {
  VertexRule parent = VertexRule::kSmooth, child = VertexRule::kSmooth;
  int parent_pair[2] = {-1, -1}, child_pair[2] = {-1, -1};
  PointCrease child_crease;
  double parent_weight = 1.0;  // of the parent rule's point; 1 - it of the child rule's
};

VertexTransition vertex_transition(const PointCrease& vertex, std::span<const float> edges,
                                   CreaseMethod method);

}  // namespace fdtess
