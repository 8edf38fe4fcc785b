// The command line as a whole, end to end: `help`, usage errors of every subcommand, -v, and the
// progress bar (on a terminal, made with script(1), and not on a file unless forced).
#include <gtest/gtest.h>

#include <string>

#include "test_cli_support.h"

namespace fdtess {
namespace {

using testing::CliRun;
using testing::lines_of;
using testing::shell_word;
using testing::source_word;

class CommandsCli : public testing::CliTest {};

std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST_F(CommandsCli, HelpSubcommandPrintsThatSubcommandsHelp) {
  for (const char* sub : {"info", "tessellate", "batch"}) {
    const CliRun help = fdtess(std::string("help ") + sub);
    const CliRun dashed = fdtess(std::string(sub) + " --help");
    EXPECT_EQ(help.exit_code, 0) << sub;
    EXPECT_EQ(dashed.exit_code, 0) << sub;
    EXPECT_EQ(help.out, dashed.out) << sub;
    EXPECT_NE(help.out.find(std::string("Usage: fdtess ") + sub), std::string::npos) << help.out;
    EXPECT_EQ(help.err, "");
  }
}

TEST_F(CommandsCli, HelpAloneIsTheTopLevelHelpAndNamesEverySubcommand) {
  const CliRun help = fdtess("help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_EQ(help.out, fdtess("--help").out);
  for (const char* sub : {"info", "tessellate", "batch", "help"})
    EXPECT_NE(help.out.find(std::string("  ") + sub + " "), std::string::npos) << sub;
}

TEST_F(CommandsCli, HelpOfAnUnknownSubcommandIsAUsageError) {
  const CliRun r = fdtess("help frobnicate");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "fdtess: no subcommand 'frobnicate' (see fdtess --help)\n");
}

TEST_F(CommandsCli, UnknownOptionsAndBadValuesAreOneLineAndExit2) {
  const std::string cube = source_word("data/cube.obj");
  for (const std::string& args :
       {std::string(""), std::string("frobnicate"), "info " + cube + " --frobnicate",
        "tessellate " + cube + " -o x.glb --frobnicate", "tessellate " + cube + " -o x.glb -d 13",
        "tessellate " + cube + " -o x.glb --format xyz", "tessellate " + cube + " -o x.glb -j 0",
        "tessellate " + cube + " -o x.glb --boundary sharp",
        "tessellate " + cube + " -o x.glb --progress --no-progress",
        "tessellate " + cube + " -o x.glb --max-output-bytes lots", "tessellate " + cube,
        "batch " + cube + " --out-dir out -j many"}) {
    const CliRun r = fdtess(args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_EQ(lines_of(r.err).size(), 1u) << args << ": " << r.err;
    EXPECT_EQ(r.err.rfind("fdtess: ", 0), 0u) << args << ": " << r.err;
  }
  EXPECT_TRUE(files_under(".").empty());
}

TEST_F(CommandsCli, MaxOutputBytesRefusesALargerOutputBeforeAnyWork) {
  const CliRun r = fdtess("tessellate " + source_word("data/cube.obj") +
                          " -o x.glb -d 6 --max-output-bytes 100KB");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("over the limit of 100000 bytes"), std::string::npos) << r.err;
  EXPECT_TRUE(files_under(".").empty());
}

TEST_F(CommandsCli, VerboseSaysEachStage) {
  const CliRun r = fdtess("tessellate " + source_word("data/spot.obj") + " -o x.glb -d 2 -v");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> lines = lines_of(r.err);
  ASSERT_EQ(lines.size(), 3u) << r.err;
  EXPECT_EQ(lines[0].rfind("fdtess: read ", 0), 0u) << lines[0];
  EXPECT_NE(lines[0].find("180 faces"), std::string::npos) << lines[0];
  EXPECT_EQ(lines[1].rfind("fdtess: depth 2: 732 patches (378 regular, 354 irregular)", 0), 0u)
      << lines[1];
  EXPECT_NE(lines[1].find("on 1 thread (control mesh "), std::string::npos) << lines[1];
  EXPECT_NE(lines[1].find(" s, set-up "), std::string::npos) << lines[1];
  // 2930 welded samples, and a vertex more per extra side of a sample on spot's UV seams.
  EXPECT_EQ(lines[2].rfind("fdtess: wrote x.glb (glb): 3229 vertices, 5856 triangles", 0), 0u)
      << lines[2];
}

TEST_F(CommandsCli, NoProgressBarWhenStderrIsAFile) {
  const CliRun r = fdtess("tessellate " + source_word("data/spot.obj") + " -o x.glb -d 3");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.err, "");
}

// Every pass over the faces counts: two to a file, three for a GLB to a pipe (bounds first).
TEST_F(CommandsCli, ForcedProgressReaches100PercentOnceOverEveryPass) {
  const std::string cube = source_word("data/cube.obj");  // 6 faces of 4 x 4 at depth 2
  const struct {
    std::string args;
    const char* total;
  } cases[] = {{"-o x.glb", "12/12 faces"},          {"-o - > y.glb", "18/18 faces"},
               {"-o x.gltf", "12/12 faces"},         {"-o - --format gltf > y.gltf", "18/18 faces"},
               {"-o x.obj --triangles", "12/12 faces"}, {"-o x.ply", "12/12 faces"}};
  for (const auto& c : cases) {
    const CliRun r = fdtess("tessellate " + cube + " -d 2 --progress " + c.args);
    ASSERT_EQ(r.exit_code, 0) << c.args << ": " << r.err;
    EXPECT_EQ(occurrences(r.err, "100%"), 1u) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.total), std::string::npos) << c.args << ": " << r.err;
    EXPECT_EQ(r.err.back(), '\n') << "the bar's line is not ended";
    EXPECT_EQ(lines_of(r.err).size(), 1u) << c.args << ": " << r.err;
  }
}

// On a terminal (script(1) gives the command one) the bar is drawn unless --no-progress.
TEST_F(CommandsCli, ProgressBarOnATerminalUnlessNoProgress) {
  if (sh("command -v script").exit_code != 0) GTEST_SKIP() << "script(1) is not installed";
  const std::string run = testing::fdtess_word() + " tessellate " + source_word("data/spot.obj") +
                          " -o x.glb -d 3";
  const CliRun tty = sh("script -qec " + shell_word(run) + " /dev/null");
  ASSERT_EQ(tty.exit_code, 0) << tty.out;
  EXPECT_NE(tty.out.find("100%  1464/1464 faces"), std::string::npos) << tty.out;
  const CliRun off = sh("script -qec " + shell_word(run + " --no-progress") + " /dev/null");
  ASSERT_EQ(off.exit_code, 0) << off.out;
  EXPECT_EQ(off.out.find("faces"), std::string::npos) << off.out;
}

}  // namespace
}  // namespace fdtess
