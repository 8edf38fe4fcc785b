#pragma once
// Splitting a polygon soup into one soup per material, so that each material can become a
// glTF primitive of its own (glTF gives a primitive exactly one material).
#include <vector>

#include "io/polygon_soup.h"

namespace fdtess {

// One soup per material group, in order of each group's first face; faces of kNoMaterial form
// a group of their own. Each part holds only the positions and UVs its faces use, renumbered
// in order of first use; creases are kept where both ends are an edge of the part, corners
// where the part uses the vertex, holes where the face is in the part, all renumbered.
// face_origin follows the faces; source, materials, boundary_tag and crease_method are copied;
// face_material holds the group's material for every face (so part.face_material[0] names
// it); warnings stay with the whole soup, not its parts. A soup without face_material is
// returned whole as the single part. Expects a soup the readers made (indices in range).
std::vector<PolygonSoup> split_by_material(const PolygonSoup& soup);

}  // namespace fdtess
