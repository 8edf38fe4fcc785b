#pragma once
// An OBJ with materials (`mtllib`, `usemtl`) as a glTF asset: one node and one mesh, each
// material group a primitive of its own, so that each keeps its material. The document is
// built here and converted like any glTF asset (asset_conversion.h).
//
// Each group is a control mesh of its own, as a glTF primitive is: where two groups meet, each
// has a boundary (the limit surfaces meet along the boundary curves, which interpolate the
// same control edges). Materials: Kd becomes baseColorFactor (alpha from d), map_Kd a
// baseColorTexture with its image by URI (found and rewritten like any external image, copied
// with --copy-images); metallicFactor 0, since OBJ's diffuse model is not a metal. Faces
// before any usemtl, or naming a material no .mtl defines, get glTF's default material.
#include "io/gltf_document.h"
#include "io/polygon_soup.h"

namespace fdtess {

// The asset for `soup` (an OBJ reader's soup with face_material). Names the input as
// soup.source; image URIs are the map_Kd paths relative to the OBJ's folder (the document's
// base_dir) when they lie below it.
GltfDocument obj_asset_document(const PolygonSoup& soup);

}  // namespace fdtess
