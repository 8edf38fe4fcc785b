#include "tess/face_uvs.h"

#include <algorithm>

#include "tess/tessellator.h"

namespace fdtess {

UvRows::UvRows(const Tessellator* uv_tessellator, const std::vector<std::array<Vec2r, 4>>* linear, int size)
    : linear_(linear), n_(size) {
  if (uv_tessellator) {
    worker_ = std::make_unique<TessellationWorker>(*uv_tessellator);
    band_rows_ = std::max(1, kBandSamples / (size + 1));
    rows_.resize(static_cast<std::size_t>(band_rows_) * (size + 1));
  } else {
    rows_.resize(static_cast<std::size_t>(size) + 1);
  }
}

UvRows::~UvRows() = default;

void UvRows::begin(std::uint32_t face) {
  face_ = face;
  band_begin_ = band_end_ = -1;
}

Vec2r UvRows::at(int i, int j) {
  if (!worker_) {
    const auto& c = (*linear_)[face_];
    const double s = i * inv_n_, t = j * inv_n_;  // exact: n is a power of two
    const double w0 = (1 - s) * (1 - t), w1 = s * (1 - t), w2 = s * t, w3 = (1 - s) * t;
    return {w0 * c[0].x + w1 * c[1].x + w2 * c[2].x + w3 * c[3].x,
            w0 * c[0].y + w1 * c[1].y + w2 * c[2].y + w3 * c[3].y};
  }
  if (j < band_begin_ || j >= band_end_) fill(j);
  return rows_[static_cast<std::size_t>(j - band_begin_) * (n_ + 1) + i];
}

const Vec2r* UvRows::row(int j) {
  if (!worker_) {  // the row as a band of one
    if (j != band_begin_) {
      for (int i = 0; i <= n_; ++i) rows_[static_cast<std::size_t>(i)] = at(i, j);
      band_begin_ = j, band_end_ = j + 1;
    }
    return rows_.data();
  }
  if (j < band_begin_ || j >= band_end_) fill(j);
  return rows_.data() + static_cast<std::size_t>(j - band_begin_) * (n_ + 1);
}

// Keeps the UV mesh's points (u, v, 0) of the band as UVs.
struct UvRows::Collector : SampleSink {
  UvRows* rows;
  void samples(const SampleSpan& s) override {
    Vec2r* out = rows->rows_.data() + static_cast<std::size_t>(s.row - rows->band_begin_) * (rows->n_ + 1) + s.first;
    for (int k = 0; k < s.count; ++k) out[k] = {s.positions[k].x, s.positions[k].y};
  }
};

void UvRows::fill(int j) {
  band_begin_ = j;
  band_end_ = std::min(j + band_rows_, n_ + 1);
  Collector c;
  c.rows = this;
  worker_->run_rows(c, face_, band_begin_, band_end_);
}

std::vector<std::array<Vec2r, 4>> linear_corner_uvs(const PolygonSoup& soup, const QuadMesh& quads) {
  std::vector<std::array<Vec2r, 4>> out(quads.base_face.size());
  auto uv = [&](std::size_t corner) {
    const Vec2d& t = soup.uvs[soup.corner_uv[corner]];
    return Vec2r{t[0], t[1]};
  };
  auto mid = [](const Vec2r& a, const Vec2r& b) { return Vec2r{0.5 * (a.x + b.x), 0.5 * (a.y + b.y)}; };
  for (std::size_t f = 0; f < out.size(); ++f) {
    const std::size_t b = quads.base_face[f], base = soup.face_offsets[b], n = soup.face_size(b);
    if (!quads.refined) {
      for (std::size_t k = 0; k < 4; ++k) out[f][k] = uv(base + k);
      continue;
    }
    const std::size_t k = quads.sub_face[f];
    Vec2r centre{};
    for (std::size_t c = 0; c < n; ++c) {
      centre.x += uv(base + c).x;
      centre.y += uv(base + c).y;
    }
    centre = {centre.x / double(n), centre.y / double(n)};
    const Vec2r here = uv(base + k);
    out[f] = {here, mid(here, uv(base + (k + 1) % n)), centre, mid(uv(base + (k + n - 1) % n), here)};
  }
  return out;
}

}  // namespace fdtess
