// bench/kernels: the row kernels alone, each version of the four-row kernel by name, so that a
// version the tessellator does not pick on this processor is timed all the same:
//
//     kernels [Google Benchmark flags]
//
//   FourRows/<version>/samples:N  fd_four_rows of four rows of N samples, positions and normals
//                                 (version blocked: a block's tangents stored first, the AVX2
//                                 and baseline path; in_registers: x86-64-v4's one pass, reported
//                                 as skipped where the processor lacks it)
//   OneRow/samples:N              fd_row of one row of N samples
//
// N is a face's row at depths 2, 4, 6 and 8 (2^d + 1 samples). The rows are those of one
// bicubic patch of a torus-like grid, started by start_patch_rows as the tessellator starts
// them; items_per_second counts samples.
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

#include "tess/row_kernel.h"

namespace {

using fdtess::FourRowVersion;

// A curved control grid (a patch of a torus), so that no normal is zero.
void curved_grid(fdtess::Vec3r (&grid)[16]) {
  for (int b = 0; b < 4; ++b)
    for (int a = 0; a < 4; ++a) {
      const double u = 0.3 * a, v = 0.4 * b, r = 1.0 + 0.4 * std::cos(v);
      grid[4 * b + a] = {r * std::cos(u), r * std::sin(u), 0.4 * std::sin(v)};
    }
}

// Four rows' start differences at rows 0, 1, 2, 3 of a patch of `size` quads a side.
void four_rows_of_patch(int size, fdtess::RowDifferences (&rows)[4]) {
  fdtess::Vec3r grid[16];
  curved_grid(grid);
  fdtess::RowStarts starts;
  fdtess::start_patch_rows(grid, size, true, starts);
  fdtess::copy_and_step_rows(starts, true, rows, 4);
}

void four_rows(benchmark::State& state, FourRowVersion version) {
  if (!fdtess::runs_here(version)) {
    state.SkipWithError("this processor cannot run this version");
    for (auto _ : state) {
    }
    return;
  }
  const int count = static_cast<int>(state.range(0));
  fdtess::RowDifferences rows[4];
  four_rows_of_patch(count - 1, rows);
  const fdtess::RowDifferences* const in[4] = {&rows[0], &rows[1], &rows[2], &rows[3]};
  const std::size_t room = static_cast<std::size_t>(count + fdtess::kRowKernelSlack);
  std::vector<fdtess::Vec3r> positions(4 * room), normals(4 * room);
  fdtess::Vec3r* const p[4] = {&positions[0], &positions[room], &positions[2 * room], &positions[3 * room]};
  fdtess::Vec3r* const n[4] = {&normals[0], &normals[room], &normals[2 * room], &normals[3 * room]};
  for (auto _ : state) {
    benchmark::DoNotOptimize(fdtess::fd_four_rows(version, in, count, p, n));
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 4 * count);
}

void one_row(benchmark::State& state) {
  const int count = static_cast<int>(state.range(0));
  fdtess::RowDifferences rows[4];
  four_rows_of_patch(count - 1, rows);
  std::vector<fdtess::Vec3r> positions(static_cast<std::size_t>(count + fdtess::kRowKernelSlack));
  std::vector<fdtess::Vec3r> normals(positions.size());
  for (auto _ : state) {
    fdtess::fd_row(rows[0], 0, count, positions.data(), normals.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * count);
}

void register_all() {
  for (const auto& [name, version] : {std::pair{"blocked", FourRowVersion::kTangentsInBlocks},
                                      std::pair{"in_registers", FourRowVersion::kInRegisters}}) {
    const FourRowVersion v = version;
    benchmark::RegisterBenchmark((std::string("FourRows/") + name).c_str(),
                                 [v](benchmark::State& s) { four_rows(s, v); })
        ->ArgName("samples")
        ->Arg(5)
        ->Arg(17)
        ->Arg(65)
        ->Arg(257);
  }
  benchmark::RegisterBenchmark("OneRow", one_row)->ArgName("samples")->Arg(5)->Arg(17)->Arg(65)->Arg(257);
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
