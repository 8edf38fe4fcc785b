#include "tess/table_product.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "util/cpu_features.h"

namespace fdtess {
namespace {

// GCC's generic vectors: one 256-bit register with AVX, two 128-bit halves on the baseline. The
// helpers take and give them by reference and are always inlined into each clone, so no call
// passes a vector across the two clones' calling conventions.
typedef double V4d __attribute__((vector_size(32)));

inline __attribute__((always_inline)) void load4(V4d& v, const double* p) { std::memcpy(&v, p, sizeof v); }

// The sums of two vectors of rows (w0's and w1's), a vector per coordinate: each version's
// inner loop, for its own vector type.
template <class V>
struct RowSums {
  static constexpr int kLanes = sizeof(V) / sizeof(double);
  V x0{}, y0{}, z0{}, x1{}, y1{}, z1{};

  // px, py, pz: the point's coordinates in every lane.
  inline __attribute__((always_inline)) void add(const V& w0, const V& w1, const V& px, const V& py, const V& pz) {
    x0 += w0 * px;
    y0 += w0 * py;
    z0 += w0 * pz;
    x1 += w1 * px;
    y1 += w1 * py;
    z1 += w1 * pz;
  }
  // The rows of w0 to out[0 .. kLanes), those of w1 to out[kLanes .. 2 kLanes).
  inline __attribute__((always_inline)) void store(Vec3r* out) const {
    for (int l = 0; l < kLanes; ++l) {
      out[l] = {x0[l], y0[l], z0[l]};
      out[kLanes + l] = {x1[l], y1[l], z1[l]};
    }
  }
};

__attribute__((target_clones("avx2", "default")))
void product_by_blocks(const TableWeights& table, const double* x, const double* y, const double* z, Vec3r* out) {
  const std::size_t block_size = static_cast<std::size_t>(table.points) * 8;
  const double* weights = table.weights;
  for (int b = 0; b < table.blocks; ++b, weights += block_size, out += 8) {
    RowSums<V4d> sums;
    for (int p = table.first_point[b]; p < table.last_point[b]; ++p) {
      V4d w0, w1;
      load4(w0, weights + 8 * p);
      load4(w1, weights + 8 * p + 4);
      sums.add(w0, w1, V4d{x[p], x[p], x[p], x[p]}, V4d{y[p], y[p], y[p], y[p]}, V4d{z[p], z[p], z[p], z[p]});
    }
    sums.store(out);
  }
}

#if FDTESS_X86_SIMD
typedef double V8d __attribute__((vector_size(64)));

inline __attribute__((always_inline)) void load8(V8d& v, const double* p) { std::memcpy(&v, p, sizeof v); }

// A block's 8 rows to one register per coordinate, two blocks at a time. One block alone would
// leave each sum a chain of one addition per point, so the additions' latency, not their
// number, would set the pace (an AVX-512 version of one block at a time gained nothing); two
// blocks give two independent chains per coordinate. Both run over the union of their spans
// of points: outside its own span a block's weights are zero, and adding a zero product
// leaves a sum's bits as they were (a sum that starts at +0 is never -0), so every lane has
// product_by_blocks' bits. A last odd block goes to product_by_blocks.
__attribute__((target("avx512f")))
void product_by_pairs_of_blocks(const TableWeights& table, const double* x, const double* y, const double* z,
                                Vec3r* out) {
  const std::size_t block_size = static_cast<std::size_t>(table.points) * 8;
  const double* weights = table.weights;
  int b = 0;
  for (; b + 1 < table.blocks; b += 2, weights += 2 * block_size, out += 16) {
    RowSums<V8d> sums;
    const int first = std::min(table.first_point[b], table.first_point[b + 1]);
    const int last = std::max(table.last_point[b], table.last_point[b + 1]);
    for (int p = first; p < last; ++p) {
      V8d w0, w1;
      load8(w0, weights + 8 * p);
      load8(w1, weights + block_size + 8 * p);
      // In registers: GCC would otherwise load each weight vector again for every coordinate,
      // and the loads, not the arithmetic, would set the pace.
      __asm__("" : "+v"(w0), "+v"(w1));
      const V8d px = {x[p], x[p], x[p], x[p], x[p], x[p], x[p], x[p]};
      const V8d py = {y[p], y[p], y[p], y[p], y[p], y[p], y[p], y[p]};
      const V8d pz = {z[p], z[p], z[p], z[p], z[p], z[p], z[p], z[p]};
      sums.add(w0, w1, px, py, pz);
    }
    sums.store(out);
  }
  if (b == table.blocks) return;
  const TableWeights last_block{weights, table.first_point + b, table.last_point + b, 1, table.points};
  product_by_blocks(last_block, x, y, z, out);
}
#endif

}  // namespace

bool runs_here(TableProductVersion version) {
  return version == TableProductVersion::kBlocks || has_avx512f();
}

void table_product(TableProductVersion version, const TableWeights& table, const double* x, const double* y,
                   const double* z, Vec3r* out) {
  if (!runs_here(version)) throw std::logic_error("a table product this processor cannot run");
#if FDTESS_X86_SIMD
  if (version == TableProductVersion::kPairsOfBlocks) return product_by_pairs_of_blocks(table, x, y, z, out);
#endif
  product_by_blocks(table, x, y, z, out);
}

void table_product(const TableWeights& table, const double* x, const double* y, const double* z, Vec3r* out) {
#if FDTESS_X86_SIMD
  if (has_avx512f()) return product_by_pairs_of_blocks(table, x, y, z, out);
#endif
  product_by_blocks(table, x, y, z, out);
}

}  // namespace fdtess
