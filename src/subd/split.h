#pragma once
// One local Catmull-Clark step around a face (the recursive splitter of the paper, section on
// irregular patches; rules of OpenSubdiv's Sdc Catmark scheme with smooth boundaries as
// infinitely sharp creases, and the crease rules of catmark_rules.h). Only the points that the face's four children need are computed:
// the vertex points of the face's corners, the edge points of the edges at those corners and
// the face points of the faces around them. The refined local mesh therefore holds exactly the
// children's neighbourhoods, so the working set stays O(valence) at every level.
#include <array>

#include "subd/local_mesh.h"

namespace fdtess {

// How split_face makes a child's points: the rings of the face's corners, and the parent edges
// (quad, edge) whose points it makes, in order (the point numbering is split_face's). Enough to make the same
// points again from other points on the same topology (split_points), without its walks.
struct SplitRecipe {
  std::array<VertexRing, 4> corner_rings;
  std::vector<std::array<int, 2>> edges;
};

// Buffers the splitter reuses from call to call, so that it allocates nothing per face.
struct SplitScratch {
  SplitRecipe recipe;           // split_face's, when the caller keeps none
  std::vector<int> edge_child;  // per directed parent edge slot 4 q + k: its child point, or -1
  std::vector<int> remap;       // after extract_neighbourhood: each src point's index in dst, or -1
  std::vector<Vec3r> neighbours, face_centres;
};

// Refines the neighbourhood of `quad` in `parent` into `child`. child_quad[k] is the child of
// the face at its corner k; its corner 0 is the child of that corner, its corner 1 the midpoint
// child of edge k, corner 2 the face point, corner 3 the child of edge k-1 (OpenSubdiv's child
// face order). The child's sharpness decays by `method`. Returns false if a corner's ring is
// incomplete in `parent`. With `recipe`, the caller keeps how the child's points were made.
bool split_face(const LocalMesh& parent, int quad, CreaseMethod method, LocalMesh& child,
                std::array<int, 4>& child_quad, SplitScratch& scratch, SplitRecipe* recipe = nullptr);

// The child's points that split_face would make from `parent`, whose topology, creases and
// sharpness are those it recorded `recipe` on (only the points differ): the same operations in
// the same order, so the same bits.
void split_points(const LocalMesh& parent, const SplitRecipe& recipe, CreaseMethod method, std::vector<Vec3r>& points,
                  SplitScratch& scratch);

// Copies into `dst` the quads of `src` that touch a corner of `quad`, and returns the index of
// `quad` in `dst`. Keeps the recursion's local mesh from growing level by level.
int extract_neighbourhood(const LocalMesh& src, int quad, LocalMesh& dst, SplitScratch& scratch);

}  // namespace fdtess
