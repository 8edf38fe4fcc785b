// `fdtess info` and `fdtess --version` end to end: the built binary is run with its output
// captured; exit codes are those of src/util/error.h.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "fdtess/version.h"
#include "file_test_support.h"

namespace fdtess {
namespace {

using nlohmann::json;

struct RunResult {
  int exit_code = -1;
  std::string out, err;
};

using testing::slurp;

std::string source(const std::string& relative) {
  return std::string(FDTESS_SOURCE_DIR) + "/" + relative;
}

// `relative` as one shell word: the path under the source tree, in single quotes.
std::string arg(const std::string& relative) {
  std::string s(1, '\'');
  s.append(source(relative));
  s.push_back('\'');
  return s;
}

// Runs `fdtess ARGS` in a shell (ARGS are shell words), stdin from `input` when given.
RunResult fdtess(const std::string& args, const std::string& input = "/dev/null") {
  const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  const std::string stem = "fdtess_cli_" + name + "_" + std::to_string(::getpid());
  const std::filesystem::path out = dir / (stem + ".out"), err = dir / (stem + ".err");
  const std::string command = std::string("'") + FDTESS_BINARY + "' " + args + " <'" + input +
                              "' >'" + out.string() + "' 2>'" + err.string() + "'";
  const int status = std::system(command.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

bool is_one_error_line(const std::string& err) {
  return err.rfind("fdtess: ", 0) == 0 && err.find('\n') == err.size() - 1;
}

TEST(CliInfo, VersionPrintsTheNameAndVersion) {
  const RunResult r = fdtess("--version");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out, std::string("fdtess ") + kVersion + "\n");
}

TEST(CliInfo, JsonHasEveryDocumentedKey) {
  const RunResult r = fdtess("info --json -d 2 " + arg("data/cube.obj"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  for (const char* key :
       {"vertices", "edges", "faces", "face_sizes", "boundary_loops", "components", "genus",
        "valence_histogram", "extraordinary_vertices", "interior_extraordinary_vertices",
        "non_manifold", "depth", "patches_regular", "patches_irregular", "output_vertices",
        "output_triangles", "euler_characteristic", "unreferenced_vertices", "manifold",
        "boundary_interpolation"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["vertices"], 8);
  EXPECT_EQ(j["edges"], 12);
  EXPECT_EQ(j["faces"], 6);
  EXPECT_EQ(j["face_sizes"], json({{"4", 6}}));
  EXPECT_EQ(j["valence_histogram"], json({{"3", 8}}));
  EXPECT_EQ(j["genus"], 0);
  EXPECT_EQ(j["extraordinary_vertices"], 8);
  EXPECT_EQ(j["output_vertices"], 98);
  EXPECT_EQ(j["output_triangles"], 192);
  EXPECT_TRUE(j["non_manifold"]["found"].empty());
  EXPECT_TRUE(j["non_manifold"]["repaired"].empty());
}

TEST(CliInfo, WithoutDepthThereAreNoOutputKeys) {
  const RunResult r = fdtess("info --json " + arg("data/open_grid.obj"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_FALSE(j.contains("output_vertices"));
  EXPECT_TRUE(j["genus"].is_null());
  EXPECT_EQ(j["boundary_loops"], 1);
}

TEST(CliInfo, BoundaryOptionChangesTheClassification) {
  const std::string grid = arg("data/open_grid.obj");
  EXPECT_EQ(json::parse(fdtess("info --json --boundary edge-only " + grid).out)
                ["extraordinary_vertices"], 4);
  EXPECT_EQ(json::parse(fdtess("info --json --boundary edge-and-corner " + grid).out)
                ["extraordinary_vertices"], 0);
}

TEST(CliInfo, HumanOutputIsAReadableBlock) {
  const RunResult r = fdtess("info -d 1 " + arg("data/torus_4x4.obj"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("vertices                16"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("genus                   1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("16 regular, 0 irregular"), std::string::npos) << r.out;
  EXPECT_TRUE(r.err.empty()) << r.err;
}

TEST(CliInfo, ReadsStandardInputGivenAsDash) {
  const RunResult r = fdtess("info --json -", source("data/cube.obj"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["vertices"], 8);
}

TEST(CliInfo, NonManifoldInputIsReportedWithExit0) {
  const RunResult r =
      fdtess("info --json -d 2 " + arg("tests/data/mesh/draco_non_manifold_wrap.obj"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["manifold"], false);
  EXPECT_EQ(j["vertices"], 10);
  EXPECT_EQ(j["faces"], 12);
  EXPECT_EQ(j["non_manifold"]["non_manifold_edges"], 1);
  ASSERT_EQ(j["non_manifold"]["found"].size(), 1u);
  EXPECT_EQ(j["non_manifold"]["found"][0],
            "edge 0-1: non-manifold (used by 4 faces: line 13, line 14, line 15, line 16)");
  EXPECT_TRUE(j["genus"].is_null());
  EXPECT_TRUE(j["output_vertices"].is_null());
}

TEST(CliInfo, NonManifoldVerticesAreListed) {
  const RunResult r = fdtess("info --json " + arg("tests/data/mesh/catmark_gregory_test4.obj"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["non_manifold"]["non_manifold_vertices"], 1);
  EXPECT_NE(j["non_manifold"]["found"][0].get<std::string>().find("2 separate fans of faces"),
            std::string::npos);
}

TEST(CliInfo, RepairsAreListed) {
  // The cube with its first face written the other way round.
  const std::filesystem::path file = std::filesystem::temp_directory_path() /
                                     ("fdtess_cli_repairs_" + std::to_string(::getpid()) + ".obj");
  {
    std::ofstream out(file);
    out << "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\n"
           "v -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
           "f 2 3 4 1\nf 5 6 7 8\nf 1 2 6 5\nf 3 4 8 7\nf 1 5 8 4\nf 2 3 7 6\n";
  }
  const RunResult r = fdtess("info --json '" + file.string() + "'");
  std::filesystem::remove(file);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["manifold"], true);
  EXPECT_EQ(j["genus"], 0);
  EXPECT_EQ(j["non_manifold"]["misoriented_faces"], 1);
  ASSERT_EQ(j["non_manifold"]["repaired"].size(), 1u);
  EXPECT_EQ(j["non_manifold"]["repaired"][0],
            "reversed line 9 to agree with the orientation of its neighbours");
}

TEST(CliInfo, ReaderWarningsGoToStandardErrorAndInfoStillReports) {
  // catmark_smoothtris0 has a `t smoothtriangles` tag, which the reader ignores with a warning.
  const RunResult r = fdtess("info --json " + arg("tests/data/mesh/catmark_smoothtris0.obj"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.rfind("fdtess: warning: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("smoothtriangles"), std::string::npos) << r.err;
  EXPECT_EQ(json::parse(r.out)["faces"], 80);
}

TEST(CliInfo, AMissingFileIsOneErrorLineAndExit1) {
  const RunResult r = fdtess("info " + arg("tests/data/mesh/no_such_file.obj"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(is_one_error_line(r.err)) << r.err;
  EXPECT_NE(r.err.find("no_such_file.obj"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
}

TEST(CliInfo, AMalformedFileIsOneErrorLineAndExit1) {
  // OpenSubdiv's catmark_nonman_edges has faces that repeat a vertex.
  const RunResult r = fdtess("info " + arg("tests/data/mesh/catmark_nonman_edges.obj"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(is_one_error_line(r.err)) << r.err;
  EXPECT_NE(r.err.find("catmark_nonman_edges.obj:line "), std::string::npos) << r.err;
}

TEST(CliInfo, UsageErrorsExit2WithOneLine) {
  const std::string cube = arg("data/cube.obj");
  for (const std::string& args :
       {std::string(""), std::string("info"), std::string("frobnicate"),
        "info --no-such-option " + cube, "info --boundary sideways " + cube,
        "info -d -1 " + cube, "info -d 31 " + cube, "info -d x " + cube,
        "info --input-format stl " + cube, "info " + cube + " extra",
        "info -d 0 " + arg("data/tri_ngon.obj")}) {
    const RunResult r = fdtess(args);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_TRUE(is_one_error_line(r.err)) << args << ": " << r.err;
  }
}

TEST(CliInfo, HelpExits0) {
  const RunResult r = fdtess("info --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("--boundary"), std::string::npos);
}

// OpenSubdiv regression shapes against the statistics published with them (referenced
// vertices, faces, Euler characteristic, closed or not).
TEST(CliInfo, OpenSubdivShapesMatchTheirPublishedStatistics) {
  struct Shape {
    const char* name;
    int vertices, faces, chi;
    bool closed, manifold;
  };
  const Shape shapes[] = {
      {"catmark_car", 1642, 1575, 37, false, true},
      {"catmark_edgeonly", 40, 20, 4, false, true},
      {"catmark_gregory_test4", 12, 8, 0, false, false},
      {"catmark_nonman_bareverts", 15, 8, 1, false, true},
      {"catmark_nonman_verts", 48, 20, 4, false, false},
      {"catmark_nonquads", 33, 17, 4, false, true},
      {"catmark_pyramid", 5, 5, 2, true, true},
      {"catmark_quadstrips", 126, 52, 11, false, true},
      {"catmark_smoothtris0", 42, 80, 2, true, true},
      {"catmark_toroidal_tet", 20, 24, -4, true, true},
      {"catmark_torus", 32, 32, 0, true, true},
      {"catmark_val2_nonman", 27, 15, 7, false, false},
      {"catmark_xord_interior", 151, 71, 9, false, true},
  };
  for (const Shape& s : shapes) {
    const RunResult r =
        fdtess("info --json -d 1 " + arg("tests/data/mesh/" + std::string(s.name) + ".obj"));
    ASSERT_EQ(r.exit_code, 0) << s.name << ": " << r.err;
    const json j = json::parse(r.out);
    EXPECT_EQ(j["vertices"], s.vertices) << s.name;
    EXPECT_EQ(j["faces"], s.faces) << s.name;
    EXPECT_EQ(j["euler_characteristic"], s.chi) << s.name;
    EXPECT_EQ(j["manifold"], s.manifold) << s.name;
    if (s.manifold) {
      EXPECT_EQ(j["boundary_loops"] == 0, s.closed) << s.name;
      EXPECT_EQ(j["genus"].is_null(), !s.closed) << s.name;
      EXPECT_FALSE(j["output_vertices"].is_null()) << s.name;
    }
  }
}

TEST(CliInfo, ToroidalTetHasGenus3AndCarHas31Components) {
  const json tet =
      json::parse(fdtess("info --json " + arg("tests/data/mesh/catmark_toroidal_tet.obj")).out);
  EXPECT_EQ(tet["genus"], 3);
  const json car =
      json::parse(fdtess("info --json " + arg("tests/data/mesh/catmark_car.obj")).out);
  EXPECT_EQ(car["components"], 31);
  EXPECT_EQ(car["boundary_loops"], 11);
}

TEST(CliInfo, GlbBoxIsTheWeldedCubeOf8Vertices) {
  // Box.glb splits its 8 corners into 24 vertices at the normal seams; as a control mesh they
  // are welded: a closed genus-0 triangle mesh.
  const RunResult r = fdtess("info --json -d 1 " + arg("tests/data/mesh/Box.glb"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["vertices"], 8);
  EXPECT_EQ(j["faces"], 12);
  EXPECT_EQ(j["edges"], 18);
  EXPECT_EQ(j["genus"], 0);
  EXPECT_EQ(j["output_vertices"], 8 + 18 + 12);  // after the one Catmull-Clark step
  EXPECT_EQ(j["output_triangles"], 2 * 36);
}

TEST(CliInfo, TheInputFormatCanBeForced) {
  const RunResult r = fdtess("info --json --input-format obj -", source("data/cube.obj"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["faces"], 6);
  EXPECT_EQ(fdtess("info --input-format glb -", source("data/cube.obj")).exit_code, 1);
}

TEST(CliInfo, BareVerticesAreUnreferencedNotCounted) {
  const json j = json::parse(
      fdtess("info --json " + arg("tests/data/mesh/catmark_nonman_bareverts.obj")).out);
  EXPECT_EQ(j["vertices"], 15);
  EXPECT_EQ(j["unreferenced_vertices"], 10);
}

}  // namespace
}  // namespace fdtess
