// `fdtess batch` end to end: the built binary on folders of small meshes, with a bad file among
// good ones, resumed runs, --stats lines, a child killed by a signal and an interrupted batch.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "test_cli_support.h"

namespace fdtess {
namespace {

using testing::CliRun;
using testing::lines_of;
using testing::slurp;
using testing::source_word;

using Files = std::vector<std::string>;

class BatchCli : public testing::CliTest {
 protected:
  // in/cube.obj, in/sub/spot.obj, in/sub/bad.obj (an index past the vertices), in/notes.txt.
  void make_inputs() const {
    copy_source("data/cube.obj", "in/cube.obj");
    copy_source("data/spot.obj", "in/sub/spot.obj");
    std::ofstream(file("in/sub/bad.obj")) << "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 9\n";
    std::ofstream(file("in/notes.txt")) << "not a mesh\n";
  }
  std::string last_line(const std::string& text) const {
    const std::vector<std::string> lines = lines_of(text);
    return lines.empty() ? "" : lines.back();
  }
};

TEST_F(BatchCli, OneBadFileAmongGoodOnesFailsAloneAndTheBatchExits1) {
  make_inputs();
  const CliRun r = fdtess("batch in --out-dir out -d 2 -j 2");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(files_under("out"), (Files{"cube.glb", "sub/spot.glb"}));
  EXPECT_EQ(slurp(file("out/cube.glb")).substr(0, 4), "glTF");
  const std::vector<std::string> lines = lines_of(r.err);
  ASSERT_EQ(lines.size(), 2u) << r.err;
  EXPECT_EQ(lines[0], "fdtess: in/sub/bad.obj:line 4: vertex index 9 is past the 3 vertices of the file");
  EXPECT_EQ(lines[1], "fdtess: batch: 2 converted, 1 failed, 0 skipped");
  EXPECT_EQ(r.out, "");
}

TEST_F(BatchCli, OutputsAreTheBytesTessellateWritesWithTheSameOptions) {
  make_inputs();
  ASSERT_EQ(fdtess("batch in/sub/spot.obj --out-dir out -d 2 --boundary edge-only").exit_code, 0);
  ASSERT_EQ(fdtess("tessellate in/sub/spot.obj -o d2.glb -d 2 --boundary edge-only").exit_code, 0);
  ASSERT_EQ(fdtess("tessellate in/sub/spot.obj -o d3.glb").exit_code, 0);
  const std::string batch = slurp(file("out/spot.glb"));
  EXPECT_GT(batch.size(), 1000u);
  EXPECT_TRUE(batch == slurp(file("d2.glb"))) << "batch did not pass -d/--boundary on";
  EXPECT_FALSE(batch == slurp(file("d3.glb")));
}

TEST_F(BatchCli, OutputIsByteIdenticalForOneJobAndTwo) {
  make_inputs();
  copy_source("data/torus_4x4.obj", "in/torus.obj");
  ASSERT_EQ(fdtess("batch in --out-dir j1 -d 3 -j 1").exit_code, 1);
  ASSERT_EQ(fdtess("batch in --out-dir j2 -d 3 -j 2").exit_code, 1);
  const Files expected{"cube.glb", "sub/spot.glb", "torus.glb"};
  ASSERT_EQ(files_under("j1"), expected);
  ASSERT_EQ(files_under("j2"), expected);
  for (const std::string& name : expected)
    EXPECT_TRUE(slurp(file("j1/" + name)) == slurp(file("j2/" + name))) << name;
}

TEST_F(BatchCli, FileArgumentsGoToTheirBaseNameWithTheFormatsExtension) {
  const CliRun r = fdtess("batch " + source_word("data/cube.obj") + " " +
                          source_word("data/torus_4x4.obj") + " --out-dir out --format obj -d 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(files_under("out"), (Files{"cube.obj", "torus_4x4.obj"}));
  EXPECT_EQ(slurp(file("out/cube.obj")).substr(0, 8), "# fdtess");
  EXPECT_EQ(r.err, "fdtess: batch: 2 converted, 0 failed, 0 skipped\n");
}

TEST_F(BatchCli, GltfOutputsKeepTheirBinBesideThem) {
  copy_source("data/cube.obj", "in/a/cube.obj");
  ASSERT_EQ(fdtess("batch in --out-dir out --format gltf -d 1").exit_code, 0);
  EXPECT_EQ(files_under("out"), (Files{"a/cube.bin", "a/cube.gltf"}));
}

TEST_F(BatchCli, SkipExistingLeavesOutputsAloneAndCountsThem) {
  make_inputs();
  std::filesystem::create_directories(file("out"));
  std::ofstream(file("out/cube.glb")) << "precious";
  const CliRun r = fdtess("batch in --out-dir out -d 1 --skip-existing");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(slurp(file("out/cube.glb")), "precious");
  EXPECT_EQ(last_line(r.err), "fdtess: batch: 1 converted, 1 failed, 1 skipped");
  // Resuming: everything that was converted is skipped.
  std::filesystem::remove(file("in/sub/bad.obj"));
  const CliRun again = fdtess("batch in --out-dir out -d 1 --skip-existing");
  EXPECT_EQ(again.exit_code, 0);
  EXPECT_EQ(again.err, "fdtess: batch: 0 converted, 0 failed, 2 skipped\n");
  // Without the option an existing output is replaced.
  ASSERT_EQ(fdtess("batch in --out-dir out -d 1").exit_code, 0);
  EXPECT_EQ(slurp(file("out/cube.glb")).substr(0, 4), "glTF");
}

TEST_F(BatchCli, StatsPrintsOneJsonLinePerInputOnStdout) {
  make_inputs();
  std::filesystem::create_directories(file("out"));
  std::ofstream(file("out/cube.glb")) << "old";
  const CliRun r = fdtess("batch in --out-dir out -d 2 --stats --skip-existing");
  EXPECT_EQ(r.exit_code, 1);
  std::map<std::string, nlohmann::json> by_input;
  for (const std::string& line : lines_of(r.out)) {
    const nlohmann::json j = nlohmann::json::parse(line);
    by_input[j["input"]] = j;
  }
  ASSERT_EQ(by_input.size(), 3u) << r.out;
  EXPECT_EQ(by_input["in/cube.obj"]["status"], "skipped");
  const nlohmann::json& spot = by_input["in/sub/spot.obj"];
  EXPECT_EQ(spot["status"], "converted");
  EXPECT_EQ(spot["output"], "out/sub/spot.glb");
  EXPECT_EQ(spot["depth"], 2);
  EXPECT_EQ(spot["output_bytes"], std::filesystem::file_size(file("out/sub/spot.glb")));
  const nlohmann::json& bad = by_input["in/sub/bad.obj"];
  EXPECT_EQ(bad["status"], "failed");
  EXPECT_EQ(bad["exit_code"], 1);
  EXPECT_NE(bad["error"].get<std::string>().find("vertex index 9"), std::string::npos);
  // The stats lines are not also on stderr.
  EXPECT_EQ(r.err.find('{'), std::string::npos) << r.err;
}

TEST_F(BatchCli, MissingArgumentsAndClashingOutputsFailAloneWithOneLineEach) {
  copy_source("data/cube.obj", "in/cube.obj");
  copy_source("data/cube.obj", "in/cube.gltf.obj");  // cube.gltf.glb: no clash
  copy_source("data/cube.obj", "in/cube.OBJ");       // cube.glb, before cube.obj in name order
  const CliRun r = fdtess("batch missing.obj in in/cube.obj --out-dir out -d 1");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(files_under("out"), (Files{"cube.glb", "cube.gltf.glb"}));
  const std::vector<std::string> lines = lines_of(r.err);
  ASSERT_EQ(lines.size(), 3u) << r.err;
  EXPECT_EQ(lines[0], "fdtess: missing.obj: cannot open: No such file or directory");
  EXPECT_EQ(lines[1], "fdtess: in/cube.obj: its output out/cube.glb is also the output of in/cube.OBJ");
  EXPECT_EQ(lines[2], "fdtess: batch: 2 converted, 2 failed, 0 skipped");
}

TEST_F(BatchCli, TheOutputFolderInsideAnInputFolderIsNotSearched) {
  copy_source("data/cube.obj", "in/cube.obj");
  ASSERT_EQ(fdtess("batch in --out-dir in/out -d 1").exit_code, 0);
  const CliRun again = fdtess("batch in --out-dir in/out -d 1");
  EXPECT_EQ(again.exit_code, 0);
  EXPECT_EQ(again.err, "fdtess: batch: 1 converted, 0 failed, 0 skipped\n");
  EXPECT_EQ(files_under("in"), (Files{"cube.obj", "out/cube.glb"}));
}

TEST_F(BatchCli, UsageErrorsAreOneLineAndExit2BeforeAnyWork) {
  make_inputs();
  for (const char* args : {"batch in", "batch --out-dir out", "batch in --out-dir out -j 0",
                           "batch in --out-dir out -d 13", "batch in --out-dir out --format xyz",
                           "batch in --out-dir out --frobnicate"}) {
    const CliRun r = fdtess(args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_EQ(lines_of(r.err).size(), 1u) << args << ": " << r.err;
    EXPECT_EQ(r.err.rfind("fdtess: ", 0), 0u) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(file("out")));
}

TEST_F(BatchCli, NoInputFoundIsExit1) {
  std::filesystem::create_directories(file("empty"));
  const CliRun r = fdtess("batch empty --out-dir out");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "fdtess: batch: no .obj, .gltf or .glb file in the inputs\n");
}

TEST_F(BatchCli, ProgressIsOneBarOverTheInputs) {
  make_inputs();
  const CliRun quiet = fdtess("batch in --out-dir a -d 1");
  EXPECT_EQ(quiet.err.find('\r'), std::string::npos) << "a bar on a file";
  const CliRun forced = fdtess("batch in --out-dir b -d 1 --progress -j 1");
  EXPECT_NE(forced.err.find("3/3 inputs"), std::string::npos) << forced.err;
  EXPECT_EQ(forced.err.find("faces"), std::string::npos) << "a child drew its own bar";
}

// A child that dies of a signal (as under the out-of-memory killer) fails alone.
TEST_F(BatchCli, AChildKilledByASignalFailsAloneAndTheOthersFinish) {
  copy_source("data/torus_4x4.obj", "in/big.obj");
  copy_source("data/cube.obj", "in/small.obj");
  // The big input runs for seconds at depth 11; the script kills its process with SIGKILL.
  const CliRun r = sh(testing::fdtess_word() +
                      " batch in --out-dir out -d 11 --format ply -j 2 & B=$!; C=; "
                      "for i in $(seq 500); do C=$(ps -o pid=,args= --ppid $B | "
                      "grep big.obj | awk '{print $1}'); [ -n \"$C\" ] && break; sleep 0.01; done; "
                      "sleep 0.2; kill -KILL $C; wait $B");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("fdtess: in/big.obj: killed by signal 9 (Killed; out of memory?)"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(last_line(r.err), "fdtess: batch: 1 converted, 1 failed, 0 skipped") << r.err;
  EXPECT_EQ(files_under("out"), Files{"small.ply"}) << "a temporary was left behind";
}

// SIGINT to the batch: its children stop, no partial output stays, exit 130.
TEST_F(BatchCli, InterruptedStopsTheChildrenAndLeavesNoPartialOutput) {
  copy_source("data/torus_4x4.obj", "in/a.obj");
  copy_source("data/torus_4x4.obj", "in/b.obj");
  copy_source("data/torus_4x4.obj", "in/c.obj");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    if (::chdir(dir_.path().c_str()) != 0) ::_exit(99);
    if (!std::freopen(".err", "w", stderr)) ::_exit(99);
    ::execl(FDTESS_BINARY, FDTESS_BINARY, "batch", "in", "--out-dir", "out", "-d", "10", "-j",
            "2", "--format", "ply", static_cast<char*>(nullptr));
    ::_exit(98);
  }
  // Wait until a child writes, so that the signal comes mid-run.
  bool writing = false;
  for (int k = 0; k < 500 && !writing; ++k) {
    for (const std::string& name : files_under("out"))
      if (name.find(".tmp") != std::string::npos) writing = true;
    if (!writing) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(pid, SIGINT);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(writing) << "no child started writing";
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  const std::string err = slurp(file(".err"));
  EXPECT_EQ(WEXITSTATUS(status), 130) << err;
  EXPECT_EQ(err, "fdtess: batch interrupted: 0 converted, 0 failed, 0 skipped, 3 not done\n");
  EXPECT_TRUE(files_under("out").empty());
}

}  // namespace
}  // namespace fdtess
