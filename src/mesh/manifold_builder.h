#pragma once
// Builds a Surface_mesh's connectivity from the faces of an oriented manifold polygon mesh, and
// refuses faces that are not one: the control mesh (tried straight from the soup, which the
// analysis explains only when the builder refuses it: control_mesh.h), and the quad mesh after
// one global Catmull-Clark step.
//
// The result is, halfedge for halfedge, the mesh CGAL builds by adding the same faces one by
// one in order (Euler::add_face, as in polygon_soup_to_polygon_mesh): edges are numbered in the
// order the faces first use them, an edge's first halfedge runs the way its first face walks
// it, a face's halfedge runs from its last corner to its first, a border vertex keeps its
// incoming border halfedge and an interior vertex the incoming halfedge of its last face. The
// tests hold it against CGAL on every bundled mesh, in file order and shuffled. Why not CGAL's
// own: add_face checks and relinks the border around every face of a mesh that is already known
// to be manifold, which is most of the time of building a large control mesh.
#include <cstdint>
#include <span>
#include <stdexcept>

#include "mesh/control_mesh.h"

namespace fdtess {

// A mesh's faces as corner lists: face f is corners[offsets[f], offsets[f + 1]).
struct FaceCorners {
  std::span<const std::uint32_t> offsets;  // faces + 1 entries, starting at 0
  std::span<const std::uint32_t> corners;  // vertex indices
};

// Adds the faces to `mesh`, which holds its vertices (any number, some may stay isolated) and
// no edges or faces. Throws std::logic_error, leaving `mesh` unspecified, when the faces are not
// an oriented manifold mesh: a face of fewer than 3 corners or with a repeated vertex, an
// index out of range, an edge walked twice the same way or used by more than two faces, a
// vertex whose faces do not form one fan.
void add_manifold_faces(SurfaceMesh& mesh, FaceCorners faces);

// What add_manifold_faces throws for faces that are not an oriented manifold mesh (any other
// std::logic_error it throws is a misuse: a mesh with faces already, offsets that do not span
// the corners).
class NotAnOrientedManifold : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

// add_manifold_faces for faces not known to be an oriented manifold mesh: returns false, leaving
// `mesh` unspecified, where add_manifold_faces refuses them.
bool try_add_manifold_faces(SurfaceMesh& mesh, FaceCorners faces);

// Whether two meshes have the same vertices, edges and faces, linked the same way: the test
// that holds add_manifold_faces against CGAL's add_face.
bool same_connectivity(const SurfaceMesh& a, const SurfaceMesh& b);

}  // namespace fdtess
