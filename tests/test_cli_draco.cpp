// `fdtess tessellate --draco` and `fdtess batch --draco` end to end: the options reach the
// writer (test_writer_draco.cpp checks the writer itself against the Draco decoder), an
// independent decoder reads what the command line wrote, and misuse is a usage error.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "test_cli_support.h"

namespace fdtess {
namespace {

using testing::CliRun;
using testing::lines_of;
using testing::slurp;
using testing::source_word;

class DracoCli : public testing::CliTest {
 protected:
  // glTF Transform with its own Draco decoder (tests/draco/read_draco.js): one JSON line.
  nlohmann::json read_with_gltf_transform(const std::string& name) const {
    const CliRun r = sh("node " + source_word("tests/draco/read_draco.js") + " " + name);
    EXPECT_EQ(r.exit_code, 0) << r.err << "(exit 127: node not found; run scripts/setup)";
    return r.exit_code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json{};
  }
  // The Khronos glTF-Validator's error count, from tests/validator/validate.js's report.
  bool validator_reports_no_error(const std::string& name) const {
    const CliRun r = sh("node " + source_word("tests/validator/validate.js") + " " + name);
    return r.out.find("errors 0 ") != std::string::npos;
  }
};

// open_grid at depth 6 has 16,641 samples: at least three chunks of at most 8,194 (the smallest
// chunk --draco-chunk takes; border samples are repeated in each chunk that holds them), so the
// chunking option reaches the writer too.
TEST_F(DracoCli, TessellateWritesAFileAnotherDecoderReadsWithTheCountsStatsReports) {
  const CliRun r = fdtess("tessellate " + source_word("data/open_grid.obj") +
                          " -o grid.glb -d 6 --draco --draco-chunk 8194 --stats");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json stats = nlohmann::json::parse(lines_of(r.err).back());
  const nlohmann::json decoded = read_with_gltf_transform("grid.glb");
  EXPECT_GE(decoded["primitives"].get<int>(), 3);
  EXPECT_EQ(decoded["vertices"], stats["output_vertices"]);  // border samples counted per chunk
  EXPECT_EQ(decoded["triangles"], stats["output_triangles"]);
  EXPECT_EQ(stats["output_bytes"], std::filesystem::file_size(file("grid.glb")));
  EXPECT_TRUE(validator_reports_no_error("grid.glb"));
}

TEST_F(DracoCli, GltfOutputAndStandardOutputAreCompressedToo) {
  ASSERT_EQ(fdtess("tessellate " + source_word("data/cube.obj") + " -o cube.gltf -d 3 --draco").exit_code, 0);
  const nlohmann::json gltf = nlohmann::json::parse(slurp(file("cube.gltf")));
  EXPECT_EQ(gltf["extensionsRequired"], nlohmann::json::array({"KHR_draco_mesh_compression"}));
  EXPECT_TRUE(validator_reports_no_error("cube.gltf"));

  ASSERT_EQ(fdtess("tessellate " + source_word("data/cube.obj") + " -o file.glb -d 3 --draco").exit_code, 0);
  const CliRun piped = sh(testing::fdtess_word() + " tessellate - -o - -d 3 --draco < " +
                          source_word("data/cube.obj") + " | cat > piped.glb");
  ASSERT_EQ(piped.exit_code, 0) << piped.err;
  EXPECT_EQ(slurp(file("piped.glb")), slurp(file("file.glb")));
  EXPECT_EQ(read_with_gltf_transform("piped.glb")["vertices"], 386);  // 6 x 8 x 8 quads, welded
}

// Fewer position bits make a smaller file: the quantization option reaches the encoder.
TEST_F(DracoCli, QuantizationAndLevelOptionsChangeTheEncoding) {
  const std::string in = source_word("data/spot.obj");
  ASSERT_EQ(fdtess("tessellate " + in + " -o p14.glb -d 2 --draco").exit_code, 0);
  ASSERT_EQ(fdtess("tessellate " + in + " -o p8.glb -d 2 --draco --draco-position-bits 8").exit_code, 0);
  ASSERT_EQ(fdtess("tessellate " + in + " -o n6.glb -d 2 --draco --draco-normal-bits 6").exit_code, 0);
  ASSERT_EQ(fdtess("tessellate " + in + " -o l0.glb -d 2 --draco --draco-level 0").exit_code, 0);
  const auto size = [&](const char* name) { return std::filesystem::file_size(file(name)); };
  EXPECT_LT(size("p8.glb"), size("p14.glb"));
  EXPECT_LT(size("n6.glb"), size("p14.glb"));
  EXPECT_NE(slurp(file("l0.glb")), slurp(file("p14.glb")));
  for (const char* name : {"p8.glb", "n6.glb", "l0.glb"}) EXPECT_TRUE(validator_reports_no_error(name)) << name;
}

TEST_F(DracoCli, BatchPassesTheDracoOptionsToEveryInput) {
  copy_source("data/cube.obj", "in/cube.obj");
  copy_source("data/torus_4x4.obj", "in/torus.obj");
  const CliRun r = fdtess("batch in --out-dir out -d 3 --draco --draco-position-bits 12 -j 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_EQ(fdtess("tessellate in/torus.obj -o torus.glb -d 3 --draco --draco-position-bits 12").exit_code, 0);
  EXPECT_EQ(slurp(file("out/torus.glb")), slurp(file("torus.glb")));
  EXPECT_EQ(read_with_gltf_transform("out/cube.glb")["vertices"], 386);
}

TEST_F(DracoCli, DracoWithObjOrPlyOutputOrOutOfRangeValuesIsAUsageError) {
  const std::string in = source_word("data/cube.obj");
  for (const std::string& args : {std::string(" -o out.obj --draco"), std::string(" -o out.ply --draco"),
                                  std::string(" -o out.glb --draco --draco-level 11"),
                                  std::string(" -o out.glb --draco --draco-position-bits 0"),
                                  std::string(" -o out.glb --draco --draco-chunk 100")}) {
    SCOPED_TRACE(args);
    const CliRun r = fdtess("tessellate " + in + args);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(lines_of(r.err).size(), 1u) << r.err;
    EXPECT_NE(r.err.find("draco"), std::string::npos) << r.err;
    EXPECT_TRUE(files_under(".").empty());
  }
}

}  // namespace
}  // namespace fdtess
