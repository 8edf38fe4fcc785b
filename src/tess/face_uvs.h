#pragma once
// Texture coordinates of a face's lattice, for the tessellator's span buffer (tessellator.cpp).
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "io/polygon_soup.h"
#include "subd/quad_mesh.h"
#include "util/vec3.h"

namespace fdtess {

class Tessellator;
class TessellationWorker;

// The UVs of one face's lattice rows: interpolated from the face's four corner UVs (linear
// mode), or tessellated from the UV mesh a band of rows at a time (the other modes), so that
// memory stays bounded at any depth. Rows are asked for in order within a face.
class UvRows {
 public:
  // `uv_tessellator`: the UV mesh's, or null for linear mode with `linear` corners.
  UvRows(const Tessellator* uv_tessellator, const std::vector<std::array<Vec2r, 4>>* linear, int size);
  ~UvRows();
  void begin(std::uint32_t face);
  Vec2r at(int i, int j);
  // Row j's size + 1 UVs, the same values as at(), valid until the next call of row() for
  // another row or of begin().
  const Vec2r* row(int j);

 private:
  static constexpr int kBandSamples = 1 << 15;
  struct Collector;
  void fill(int j);

  const std::vector<std::array<Vec2r, 4>>* linear_;
  int n_;
  double inv_n_ = 1.0 / n_;
  std::unique_ptr<TessellationWorker> worker_;
  int band_rows_ = 1;
  std::vector<Vec2r> rows_;  // the band's rows; in linear mode, the one row() made last
  std::uint32_t face_ = 0;
  int band_begin_ = -1, band_end_ = -1;
};

// Per face of the quad mesh, its four corner UVs under bilinear subdivision: the control face's
// own corners, or for a child of the first step its corner's UV, the midpoints of the two edges
// at it and the face's centroid (OpenSubdiv's FVAR_LINEAR_ALL).
std::vector<std::array<Vec2r, 4>> linear_corner_uvs(const PolygonSoup& soup, const QuadMesh& quads);

}  // namespace fdtess
