// Every input the test suite has, good or bad, run through `fdtess tessellate` as a user runs
// it: its peak resident memory must stay within twice what mesh/memory_estimate.h predicts
// from the input's size. A leak, a buffer that grows with the depth, or a reader that
// allocates by what a hostile header claims shows up here as a run over budget.
//
// Resident memory means something else under AddressSanitizer (shadow memory, quarantine), so
// this file is compiled only into the plain build, which CI runs first.
#include <gtest/gtest.h>

#if !defined(__SANITIZE_ADDRESS__)

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "io/read_input.h"
#include "mesh/memory_estimate.h"
#include "tess_test_support.h"
#include "util/error.h"

namespace fdtess {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> every_input() {
  std::vector<fs::path> inputs;
  for (const char* folder : {"data", "tests/data"}) {
    for (const auto& entry : fs::recursive_directory_iterator(testing::source_path(folder))) {
      const std::string ext = entry.path().extension().string();
      if (entry.is_regular_file() && (ext == ".obj" || ext == ".gltf" || ext == ".glb"))
        inputs.push_back(entry.path());
    }
  }
  std::sort(inputs.begin(), inputs.end());
  return inputs;
}

// The prediction for `path`: from its soup when it reads, else from what reading it holds.
std::uint64_t prediction(const fs::path& path, int threads) {
  const bool whole = path.extension() != ".obj";
  try {
    MemoryEstimateInput in = memory_estimate_input(read_input(path.string(), ReadOptions{}), threads);
    if (whole) in.whole_file_bytes = fs::file_size(path);
    return predicted_peak_bytes(in);
  } catch (const InputError&) {
    MemoryEstimateInput in;
    in.whole_file_bytes = whole ? fs::file_size(path) : 0;
    in.threads = threads;
    return predicted_peak_bytes(in);
  }
}

struct ChildRun {
  int status = -1;
  std::uint64_t peak_bytes = 0;
};

ChildRun run_fdtess(const fs::path& input, int depth, int threads) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (!std::freopen("/dev/null", "w", stderr)) ::_exit(99);
    const std::string d = std::to_string(depth), j = std::to_string(threads);
    ::execl(FDTESS_BINARY, FDTESS_BINARY, "tessellate", input.c_str(), "-o", "/dev/null",
            "--format", "glb", "-d", d.c_str(), "-j", j.c_str(), "-q", "--no-progress",
            static_cast<char*>(nullptr));
    ::_exit(98);
  }
  ChildRun run;
  struct rusage usage {};
  if (pid > 0 && ::wait4(pid, &run.status, 0, &usage) == pid)
    run.peak_bytes = static_cast<std::uint64_t>(usage.ru_maxrss) * 1024;  // Linux: KiB
  return run;
}

TEST(MemoryPrediction, NoTestInputExceedsTwiceItsPredictedPeak) {
  const std::vector<fs::path> inputs = every_input();
  ASSERT_GT(inputs.size(), 50u);
  int tessellated = 0;
  double lowest = 1e30, highest = 0;  // peak / prediction, for docs/RELIABILITY.md
  std::string highest_run;
  for (const fs::path& input : inputs) {
    for (const auto& [depth, threads] : {std::pair{3, 1}, std::pair{5, 2}}) {
      SCOPED_TRACE(input.string() + " -d " + std::to_string(depth) + " -j " + std::to_string(threads));
      const ChildRun run = run_fdtess(input, depth, threads);
      ASSERT_TRUE(WIFEXITED(run.status)) << "killed by signal " << WTERMSIG(run.status);
      ASSERT_NE(WEXITSTATUS(run.status), 98) << "could not run " << FDTESS_BINARY;
      if (WEXITSTATUS(run.status) == 0) ++tessellated;
      const std::uint64_t predicted = prediction(input, threads);
      EXPECT_LE(run.peak_bytes, 2 * predicted);
      const double ratio = double(run.peak_bytes) / double(predicted);
      lowest = std::min(lowest, ratio);
      if (ratio > highest) highest = ratio, highest_run = input.filename().string() + " -d " + std::to_string(depth);
    }
  }
  EXPECT_GT(tessellated, 40) << "most inputs are good meshes";
  std::printf("peak RSS / prediction over %zu runs: %.2f to %.2f (highest: %s)\n", 2 * inputs.size(),
              lowest, highest, highest_run.c_str());
}

}  // namespace
}  // namespace fdtess

#endif  // !__SANITIZE_ADDRESS__
