// `fdtess tessellate` end to end: the built binary run through a shell, as a user would, with
// files, pipes and devices; exit codes are those of src/util/error.h.
#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include "file_test_support.h"

namespace fdtess {
namespace {

namespace fs = std::filesystem;

using testing::slurp;

// `text` as one shell word.
std::string quote(const std::string& text) {
  std::string s = "'";
  for (char c : text) s += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return s + "'";
}

std::string source(const std::string& relative) {
  return quote(std::string(FDTESS_SOURCE_DIR) + "/" + relative);
}

const std::string kFdtess = quote(FDTESS_BINARY);

class TessellateCli : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "fdtess_cli_XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path file(const std::string& name) const { return dir_ / name; }
  std::string path(const std::string& name) const { return quote(file(name).string()); }

  struct Run {
    int exit_code = -1;
    bool signalled = false;
    std::string err;
  };
  // Runs a shell command line; its stderr is captured (the command may redirect stdout).
  Run sh(const std::string& command) const {
    const fs::path err = dir_ / "stderr.txt";
    const std::string line = "{ " + command + "; } 2>" + quote(err.string());
    const int status = std::system(line.c_str());
    Run r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.signalled = WIFSIGNALED(status);
    r.err = slurp(err);
    fs::remove(err);
    return r;
  }
  Run tessellate(const std::string& args) const { return sh(kFdtess + " tessellate " + args); }

  // The Khronos glTF-Validator's verdict; "" when it found no error and no warning.
  std::string validation_problems(const std::string& name) const {
    const fs::path log = dir_ / "validation.txt";
    const int status = std::system(("node " + source("tests/validator/validate.js") + " " +
                                    path(name) + " >" + quote(log.string()) + " 2>&1")
                                       .c_str());
    const std::string report = slurp(log);
    fs::remove(log);
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return "";
    return "glTF-Validator (exit " + std::to_string(WEXITSTATUS(status)) +
           "; 127: node missing, 101: validator not installed, run scripts/setup): " + report;
  }

  bool only_expected_files(std::initializer_list<std::string> names) const {
    std::size_t count = 0;
    for (const auto& entry : fs::directory_iterator(dir_)) {
      ++count;
      if (std::find(names.begin(), names.end(), entry.path().filename().string()) == names.end())
        return false;
    }
    return count == names.size();
  }

  fs::path dir_;
};

std::size_t lines(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

TEST_F(TessellateCli, FileAndPipeGiveTheSameValidGlb) {
  Run a = tessellate(source("data/torus_4x4.obj") + " -o " + path("out.glb") + " -d 4");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_EQ(a.err, "");
  Run b = sh("cat " + source("data/torus_4x4.obj") + " | " + kFdtess + " tessellate - -o - -d 4 > " +
             path("pipe.glb"));
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(validation_problems("out.glb"), "");
  EXPECT_EQ(validation_problems("pipe.glb"), "");
  const std::string file_bytes = slurp(file("out.glb")), pipe_bytes = slurp(file("pipe.glb"));
  EXPECT_GT(file_bytes.size(), 1000u);
  EXPECT_TRUE(file_bytes == pipe_bytes) << "the file and the pipe differ";
  EXPECT_TRUE(only_expected_files({"out.glb", "pipe.glb"}));
}

TEST_F(TessellateCli, OutputIsByteIdenticalForEveryThreadCount) {
  // spot has triangles, pentagons and extraordinary vertices: split faces and regular ones.
  for (const char* threads : {"1", "2", "3"}) {
    Run r = tessellate(source("data/spot.obj") + " -o " + path(std::string("j") + threads + ".glb") +
                       " -d 5 -j " + threads);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const std::string one = slurp(file("j1.glb"));
  EXPECT_GT(one.size(), 100000u);
  EXPECT_TRUE(one == slurp(file("j2.glb"))) << "-j 2 differs from -j 1";
  EXPECT_TRUE(one == slurp(file("j3.glb"))) << "-j 3 differs from -j 1";
  EXPECT_EQ(validation_problems("j2.glb"), "");
}

TEST_F(TessellateCli, WritesEachFormatByItsExtension) {
  for (const char* name : {"out.glb", "out.gltf", "out.obj", "out.ply"}) {
    Run r = tessellate(source("data/tri_ngon.obj") + " -o " + path(name) + " -d 2");
    ASSERT_EQ(r.exit_code, 0) << name << ": " << r.err;
  }
  EXPECT_EQ(slurp(file("out.glb")).substr(0, 4), "glTF");
  EXPECT_EQ(slurp(file("out.gltf")).substr(0, 9), "{\"asset\":");
  EXPECT_EQ(slurp(file("out.obj")).substr(0, 8), "# fdtess");
  EXPECT_EQ(slurp(file("out.ply")).substr(0, 4), "ply\n");
  EXPECT_EQ(validation_problems("out.gltf"), "");
  EXPECT_TRUE(only_expected_files({"out.glb", "out.gltf", "out.bin", "out.obj", "out.ply"}));
}

TEST_F(TessellateCli, FormatOptionOverridesTheExtensionAndStdoutDefaultsToGlb) {
  ASSERT_EQ(tessellate(source("data/cube.obj") + " -o - > " + path("a.out")).exit_code, 0);
  EXPECT_EQ(slurp(file("a.out")).substr(0, 4), "glTF");
  ASSERT_EQ(tessellate(source("data/cube.obj") + " -o - --format obj > " + path("b.out")).exit_code, 0);
  EXPECT_EQ(slurp(file("b.out")).substr(0, 8), "# fdtess");
  ASSERT_EQ(tessellate(source("data/cube.obj") + " --format ply -o " + path("c.glb")).exit_code, 0);
  EXPECT_EQ(slurp(file("c.glb")).substr(0, 4), "ply\n");
}

// Standard output has no place for a .bin: the buffers are embedded as data URIs.
TEST_F(TessellateCli, GltfToStandardOutputIsSelfContainedAndValid) {
  Run r = tessellate(source("data/open_grid.obj") + " -o - --format gltf -d 3 > " + path("s.gltf"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(slurp(file("s.gltf")).find("data:application/octet-stream;base64,"), std::string::npos);
  EXPECT_EQ(validation_problems("s.gltf"), "");
  EXPECT_TRUE(only_expected_files({"s.gltf"}));
}

TEST_F(TessellateCli, BadInputLeavesAnExistingOutputUntouched) {
  { std::ofstream(file("bad.obj")) << "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 9\n"; }
  for (const char* name : {"out.glb", "out.obj"}) {
    { std::ofstream(file(name)) << "precious"; }
    Run r = tessellate(path("bad.obj") + " -o " + path(name));
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_EQ(lines(r.err), 1u) << r.err;
    EXPECT_EQ(r.err.rfind("fdtess: ", 0), 0u) << r.err;
    EXPECT_EQ(slurp(file(name)), "precious");
  }
  EXPECT_TRUE(only_expected_files({"bad.obj", "out.glb", "out.obj"}));
}

TEST_F(TessellateCli, MissingInputIsExit1AndCreatesNothing) {
  Run r = tessellate(path("missing.obj") + " -o " + path("out.glb"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(lines(r.err), 1u) << r.err;
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(TessellateCli, ToAFullDiskIsOneLineAndExit3) {
  Run r = tessellate(source("data/torus_4x4.obj") + " -o /dev/full -d 4");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(lines(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find("fdtess: /dev/full: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
}

TEST_F(TessellateCli, ToDevNullWritesItDirectly) {
  Run r = tessellate(source("data/cube.obj") + " -o /dev/null -d 3");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  struct stat st {};
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
}

TEST_F(TessellateCli, IntoAClosedPipeStopsQuietlyWithoutACrash) {
  for (const char* format : {"glb", "obj"}) {
    Run r = sh("{ " + kFdtess + " tessellate " + source("data/torus_4x4.obj") + " -o - -d 8 --format " +
               format + " 2>" + path("err.txt") + "; echo $? >" + path("status.txt") +
               "; } | head -c 100 >/dev/null");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    // fdtess must exit by itself, not be killed by SIGPIPE (status 141).
    const int status = std::stoi(slurp(file("status.txt")));
    EXPECT_NE(status, 0) << format;
    EXPECT_LT(status, 128) << format << ": killed by a signal";
    EXPECT_EQ(slurp(file("err.txt")), "") << format;
  }
}

TEST_F(TessellateCli, DepthOutOfRangeIsAUsageError) {
  for (const char* depth : {"13", "-1", "x"}) {
    Run r = tessellate(source("data/cube.obj") + " -o " + path("out.glb") + " -d " + depth);
    EXPECT_EQ(r.exit_code, 2) << depth << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1u) << r.err;
  }
  // A mesh with triangles spends its first level on a Catmull-Clark step: depth 0 is too low.
  EXPECT_EQ(tessellate(source("data/tri_ngon.obj") + " -o " + path("out.glb") + " -d 0").exit_code, 2);
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(TessellateCli, UnknownExtensionIsAUsageError) {
  Run r = tessellate(source("data/cube.obj") + " -o " + path("out.xyz"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--format"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(TessellateCli, RefusesAGlbPastFourGiBAndSuggestsGltf) {
  Run r = tessellate(source("data/torus_4x4.obj") + " -o " + path("big.glb") + " -d 12");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(".gltf"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(TessellateCli, StatsIsOneJsonObjectOnTheLastLineOfStderr) {
  Run r = tessellate(source("data/tri_ngon.obj") + " -o " + path("out.glb") + " -d 3 --stats");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_EQ(lines(r.err), 1u) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.err);
  for (const char* key : {"input_faces", "patches_regular", "patches_irregular",
                          "extraordinary_vertices", "depth", "output_vertices", "output_triangles",
                          "output_bytes", "seconds", "peak_rss_bytes"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["input_faces"], 11);
  EXPECT_EQ(j["depth"], 3);
  // After the first Catmull-Clark step: V = 11 + 20 + 11 = 42, E = 2 * 20 + 40 = 80, F = 40
  // quads of 4 x 4: V + E(N-1) + F(N-1)^2 vertices and 2 F N^2 triangles.
  EXPECT_EQ(j["output_triangles"], 2 * 40 * 16);
  EXPECT_EQ(j["output_vertices"], 42 + 80 * 3 + 40 * 9);
  EXPECT_EQ(j["patches_regular"].get<int>() + j["patches_irregular"].get<int>(), 40);
  EXPECT_EQ(j["output_bytes"], fs::file_size(file("out.glb")));
  EXPECT_GT(j["peak_rss_bytes"].get<std::uint64_t>(), 0u);
}

// Creases and corners are honoured, silently; holes are not yet, and say so once.
TEST_F(TessellateCli, CreaseCornerAndHoleTagsAreHonouredWithoutWarnings) {
  std::string obj = slurp(std::string(FDTESS_SOURCE_DIR) + "/data/cube.obj");
  obj += "t crease 4/1/0 0 1 1 2 2.0\nt corner 1/1/0 6 3.0\n";
  { std::ofstream(file("creased.obj")) << obj; }
  Run creased = tessellate(path("creased.obj") + " -o " + path("out.glb") + " --stats");
  EXPECT_EQ(creased.exit_code, 0) << creased.err;
  obj += "t hole 1/0/0 2\n";
  { std::ofstream(file("tagged.obj")) << obj; }
  Run r = tessellate(path("tagged.obj") + " -o " + path("out.glb") + " --stats");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
  // One face of six is a hole: five sixths of the triangles.
  auto triangles = [](const std::string& stats) {
    const auto at = stats.find("\"output_triangles\":");
    return std::stoull(stats.substr(at + 19));
  };
  EXPECT_EQ(6 * triangles(r.err), 5 * triangles(creased.err));
}

// catmark_chaikin0 and catmark_chaikin1 differ only in their creasemethod tag (normal, chaikin):
// --crease-method overrides the tag, so each run with the other's method gives the other's bytes.
TEST_F(TessellateCli, CreaseMethodOptionOverridesTheTag) {
  const std::string dir = std::string(FDTESS_SOURCE_DIR) + "/tests/data/osd/";
  auto run = [&](const std::string& input, const std::string& options, const std::string& out) {
    Run r = tessellate(dir + input + " -o " + path(out) + " -d 3 " + options);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return slurp(file(out).string());
  };
  const std::string uniform = run("catmark_chaikin0.obj", "", "uniform.glb");
  const std::string chaikin = run("catmark_chaikin1.obj", "", "chaikin.glb");
  EXPECT_NE(uniform, chaikin);
  EXPECT_EQ(run("catmark_chaikin0.obj", "--crease-method chaikin", "a.glb"), chaikin);
  EXPECT_EQ(run("catmark_chaikin1.obj", "--crease-method uniform", "b.glb"), uniform);
}

// `t interpolateboundary` in the file chooses the rule unless --boundary is given.
TEST_F(TessellateCli, BoundaryTagSetsTheRuleUnlessTheOptionIsGiven) {
  std::string obj = slurp(std::string(FDTESS_SOURCE_DIR) + "/data/open_grid.obj");
  { std::ofstream(file("edge_only.obj")) << obj << "t interpolateboundary 1/0/0 2\n"; }
  auto run = [&](const std::string& input, const std::string& options, const std::string& out) {
    Run r = tessellate(input + " -o " + path(out) + " -d 2 " + options);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return slurp(file(out));
  };
  const std::string plain = run(source("data/open_grid.obj"), "", "a.obj");
  const std::string plain_edge_only = run(source("data/open_grid.obj"), "--boundary edge-only", "b.obj");
  const std::string tagged = run(path("edge_only.obj"), "", "c.obj");
  const std::string tagged_forced = run(path("edge_only.obj"), "--boundary edge-and-corner", "d.obj");
  EXPECT_NE(plain, plain_edge_only);
  EXPECT_EQ(tagged, plain_edge_only);
  EXPECT_EQ(tagged_forced, plain);
}

TEST_F(TessellateCli, ObjTrianglesOption) {
  ASSERT_EQ(tessellate(source("data/cube.obj") + " -o " + path("q.obj") + " -d 1").exit_code, 0);
  ASSERT_EQ(tessellate(source("data/cube.obj") + " -o " + path("t.obj") + " -d 1 --triangles").exit_code, 0);
  auto faces = [](const std::string& text, int corners) {
    std::istringstream in(text);
    std::string line;
    int n = 0;
    while (std::getline(in, line))
      if (line.rfind("f ", 0) == 0 && std::count(line.begin(), line.end(), ' ') == corners) ++n;
    return n;
  };
  EXPECT_EQ(faces(slurp(file("q.obj")), 4), 6 * 4);
  EXPECT_EQ(faces(slurp(file("t.obj")), 3), 6 * 4 * 2);
}

// SIGINT while writing: the partial output is removed, the target is untouched, exit 130.
TEST_F(TessellateCli, InterruptedRemovesThePartialOutput) {
  { std::ofstream(file("out.glb")) << "precious"; }
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string out = file("out.glb").string(), err = file("err.txt").string();
    const std::string input = std::string(FDTESS_SOURCE_DIR) + "/data/torus_4x4.obj";
    if (!std::freopen(err.c_str(), "w", stderr)) ::_exit(99);
    ::execl(FDTESS_BINARY, FDTESS_BINARY, "tessellate", input.c_str(), "-o", out.c_str(), "-d",
            "10", static_cast<char*>(nullptr));
    ::_exit(98);
  }
  // Wait until the temporary exists, so that the signal comes while writing.
  bool writing = false;
  for (int k = 0; k < 500 && !writing; ++k) {
    for (const auto& entry : fs::directory_iterator(dir_))
      if (entry.path().filename().string().rfind("out.glb.tmp", 0) == 0) writing = true;
    if (!writing) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(pid, SIGINT);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(writing) << "the run never started writing";
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 130) << slurp(file("err.txt"));
  EXPECT_EQ(slurp(file("err.txt")), "fdtess: interrupted\n");
  EXPECT_EQ(slurp(file("out.glb")), "precious");
  EXPECT_TRUE(only_expected_files({"out.glb", "err.txt"}));
}

}  // namespace
}  // namespace fdtess
