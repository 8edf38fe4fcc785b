// What a failed or killed run leaves behind, and whether a run can be repeated: the output is
// written to a temporary beside the target and renamed only on success, so a run killed at any
// moment leaves the previous output as it was; and the same input gives the same bytes on
// every run and every thread count.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "file_test_support.h"

namespace fdtess {
namespace {

namespace fs = std::filesystem;
using testing::slurp;
using testing::TempDir;

std::string source(const std::string& relative) {
  return std::string(FDTESS_SOURCE_DIR) + "/" + relative;
}

// Starts `fdtess tessellate INPUT -o OUTPUT ARGS...` with stderr to `err`; returns its pid.
pid_t start(const std::vector<std::string>& args, const fs::path& err) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (!std::freopen(err.c_str(), "w", stderr)) ::_exit(99);
    std::vector<char*> argv{const_cast<char*>(FDTESS_BINARY), const_cast<char*>("tessellate")};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(FDTESS_BINARY, argv.data());
    ::_exit(98);
  }
  return pid;
}

int finish(pid_t pid) {
  int status = 0;
  if (::waitpid(pid, &status, 0) != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::vector<fs::path> temporaries(const fs::path& dir, const std::string& target) {
  std::vector<fs::path> found;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().filename().string().rfind(target + ".tmp", 0) == 0) found.push_back(entry.path());
  return found;
}

// Waits until the run has created its temporary and written into it.
bool wait_until_writing(const fs::path& dir, const std::string& target) {
  for (int k = 0; k < 1000; ++k) {
    for (const fs::path& t : temporaries(dir, target)) {
      std::error_code ec;
      if (fs::file_size(t, ec) > 0) return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

TEST(OutputSafety, SigkillMidWriteLeavesThePreviousOutputAndTheNextRunSucceeds) {
  TempDir dir;
  const fs::path out = dir / "out.glb";
  { std::ofstream(out) << "previous output"; }
  const pid_t pid = start({source("data/torus_4x4.obj"), "-o", out.string(), "-d", "10", "-q"},
                          dir / "err.txt");
  ASSERT_GT(pid, 0);
  const bool writing = wait_until_writing(dir.path(), "out.glb");
  ::kill(pid, SIGKILL);
  EXPECT_EQ(finish(pid), 128 + SIGKILL);
  ASSERT_TRUE(writing) << "the run never started writing";

  EXPECT_EQ(slurp(out), "previous output");
  const std::vector<fs::path> left = temporaries(dir.path(), "out.glb");
  ASSERT_EQ(left.size(), 1u) << "a killed run can leave only its own temporary";

  // The next run ignores the stale temporary (its own has a fresh unique name) and replaces
  // the output.
  EXPECT_EQ(finish(start({source("data/torus_4x4.obj"), "-o", out.string(), "-d", "2", "-q"},
                         dir / "err2.txt")),
            0)
      << slurp(dir / "err2.txt");
  EXPECT_EQ(slurp(out).substr(0, 4), "glTF");
  EXPECT_TRUE(fs::exists(left[0])) << "another run's temporary is not this run's to delete";
}

TEST(OutputSafety, SigintRemovesTheTemporaryAndExits130) {
  TempDir dir;
  const fs::path out = dir / "out.ply";
  { std::ofstream(out) << "previous output"; }
  const pid_t pid = start({source("data/torus_4x4.obj"), "-o", out.string(), "-d", "10", "-q"},
                          dir / "err.txt");
  ASSERT_GT(pid, 0);
  const bool writing = wait_until_writing(dir.path(), "out.ply");
  ::kill(pid, SIGINT);
  EXPECT_EQ(finish(pid), 130) << slurp(dir / "err.txt");
  ASSERT_TRUE(writing);
  EXPECT_EQ(slurp(out), "previous output");
  EXPECT_TRUE(temporaries(dir.path(), "out.ply").empty());
}

TEST(OutputSafety, TheSameInputGivesTheSameBytesOnEveryRunAndThreadCount) {
  TempDir dir;
  for (const std::string mesh : {"data/spot.obj", "data/tri_ngon.obj", "data/open_grid.obj"}) {
    for (const std::string format : {"glb", "obj", "ply"}) {
      SCOPED_TRACE(mesh + " as " + format);
      std::string first;
      int run = 0;
      for (const std::string threads : {"1", "1", "2", "3"}) {
        const fs::path out = dir / ("out" + std::to_string(run++) + "." + format);
        ASSERT_EQ(finish(start({source(mesh), "-o", out.string(), "-d", "3", "-j", threads, "-q"},
                               dir / "err.txt")),
                  0)
            << slurp(dir / "err.txt");
        const std::string bytes = slurp(out);
        ASSERT_GT(bytes.size(), 1000u);
        if (first.empty()) first = bytes;
        EXPECT_TRUE(bytes == first) << "-j " << threads << " differs from the first run";
      }
    }
  }
}

// A new file among the device nodes is always a typo; /dev/shm is an ordinary scratch folder.
TEST(OutputSafety, NoNewFileIsCreatedInDevButDevShmIsAFolderLikeAnyOther) {
  const fs::path typo = "/dev/fdtess-output-typo.ply";
  const pid_t refused = start({source("data/torus_4x4.obj"), "-o", typo.string(), "-d", "1"},
                              fs::temp_directory_path() / "fdtess-dev-err.txt");
  EXPECT_NE(finish(refused), 0);
  EXPECT_FALSE(fs::exists(typo));

  std::error_code ec;
  ASSERT_TRUE(fs::is_directory("/dev/shm", ec) && ::access("/dev/shm", W_OK) == 0)
      << "Linux systems have a writable /dev/shm";
  const fs::path scratch = fs::path("/dev/shm") / ("fdtess-test-" + std::to_string(::getpid()) + ".ply");
  const pid_t allowed = start({source("data/torus_4x4.obj"), "-o", scratch.string(), "-d", "1"},
                              fs::temp_directory_path() / "fdtess-dev-err.txt");
  EXPECT_EQ(finish(allowed), 0);
  EXPECT_GT(fs::file_size(scratch, ec), 0u);
  fs::remove(scratch, ec);
}

}  // namespace
}  // namespace fdtess
