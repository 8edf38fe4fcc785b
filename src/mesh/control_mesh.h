#pragma once
// The control mesh: a CGAL Surface_mesh built from a polygon soup, read-only afterwards.
// It is the only O(input) structure of a run (DESIGN.md, memory budget).
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>

#include <string>
#include <vector>

#include "io/polygon_soup.h"

namespace fdtess {

using Kernel = CGAL::Simple_cartesian<double>;
using Point3 = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point3>;
using VertexIndex = SurfaceMesh::Vertex_index;
using FaceIndex = SurfaceMesh::Face_index;
using HalfedgeIndex = SurfaceMesh::Halfedge_index;

struct ControlMeshOptions {
  // Let CGAL repair the soup where that does not change the surface (duplicate faces,
  // degenerate faces, inconsistent orientation). Each repair is listed in ControlMesh::repairs.
  bool repair = true;
};

struct ControlMesh {
  // The soup as it was built into `mesh`, after any repair: vertex i of the mesh is
  // soup.positions[i] and face f of the mesh is soup face f, so tests can hand this very soup
  // to a reference implementation.
  PolygonSoup soup;
  SurfaceMesh mesh;
  std::vector<std::string> repairs;  // one human-readable line per repair made
};

// Builds the control mesh. Throws InputError naming the file and the face or vertex when the
// soup is not a 2-manifold surface that CGAL can build without changing it.
ControlMesh build_control_mesh(PolygonSoup soup, const ControlMeshOptions& options = {});

}  // namespace fdtess
