// Replays every input the fuzzers found (tests/fuzz/regressions/TARGET/) and every seed
// (tests/fuzz/corpus/obj/, gltf/, pipeline/) through the fuzz targets' own entry logic
// (fuzz/fuzz_entries.h): each must be accepted or refused with a documented error, never
// anything else. A crash or a sanitizer report fails the binary; scripts/test-sanitize runs
// this under ASan and UBSan.
#include <gtest/gtest.h>

#include <algorithm>
#include <exception>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <typeinfo>
#include <vector>

#include "file_test_support.h"
#include "fuzz/fuzz_entries.h"

namespace fdtess {
namespace {

namespace fs = std::filesystem;
using fuzz::Outcome;
using Entry = std::function<Outcome(std::span<const std::uint8_t>)>;

const fs::path kFuzzDir = fs::path(FDTESS_SOURCE_DIR) / "tests" / "fuzz";

std::vector<fs::path> files_in(const fs::path& dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

// Runs `entry` on the file; an escaping exception is a test failure naming the file and type.
std::optional<Outcome> replay(const Entry& entry, const fs::path& file) {
  const std::string bytes = testing::slurp(file);
  try {
    return entry(std::span(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()));
  } catch (const std::exception& e) {
    ADD_FAILURE() << file << ": " << typeid(e).name() << ": " << e.what();
  } catch (...) {
    ADD_FAILURE() << file << ": an exception that is not a std::exception";
  }
  return std::nullopt;
}

const std::map<std::string, Entry>& entries() {
  static const std::map<std::string, Entry> m = {
      {"obj_reader", fuzz::run_obj_reader},
      {"gltf_reader", fuzz::run_gltf_reader},
      {"pipeline", fuzz::run_pipeline},
  };
  return m;
}

// The seed folder of a target: obj_reader's is corpus/obj.
fs::path seeds_of(const std::string& target) {
  return kFuzzDir / "corpus" / target.substr(0, target.find("_reader"));
}

void replay_folder(const std::string& target, const fs::path& folder) {
  for (const fs::path& file : files_in(folder)) {
    SCOPED_TRACE(file.string());
    const std::optional<Outcome> outcome = replay(entries().at(target), file);
    if (outcome) ::testing::Test::RecordProperty(file.filename().string(), fuzz::outcome_name(*outcome));
  }
}

TEST(FuzzRegressions, EveryFoundInputEndsInADocumentedOutcome) {
  for (const auto& [target, entry] : entries()) replay_folder(target, kFuzzDir / "regressions" / target);
}

TEST(FuzzRegressions, EverySeedEndsInADocumentedOutcome) {
  for (const auto& [target, entry] : entries()) {
    EXPECT_GE(files_in(seeds_of(target)).size(), 10u) << target;
    replay_folder(target, seeds_of(target));
  }
}

// The entries do real work: known seeds end as the readers' tests say they should.
TEST(FuzzRegressions, EntriesReachTheReadersAndTheWriters) {
  const auto run = [](const std::string& target, const std::string& name) {
    return replay(entries().at(target), seeds_of(target) / name);
  };
  EXPECT_EQ(run("obj_reader", "cube.obj"), Outcome::kAccepted);
  EXPECT_EQ(run("obj_reader", "draco_inf_nan.obj"), Outcome::kInputError);
  EXPECT_EQ(run("obj_reader", "assimp_box_UTF16BE.obj"), Outcome::kInputError);
  EXPECT_EQ(run("gltf_reader", "Box.glb"), Outcome::kAccepted);
  EXPECT_EQ(run("gltf_reader", "Box_Draco.glb"), Outcome::kAccepted);
  EXPECT_EQ(run("gltf_reader", "Box_embedded.gltf"), Outcome::kAccepted);
  EXPECT_EQ(run("gltf_reader", "BoxWithInfinites.glb"), Outcome::kInputError);
  EXPECT_EQ(run("pipeline", "cube.obj"), Outcome::kAccepted);
  EXPECT_EQ(run("pipeline", "tri_ngon.obj"), Outcome::kAccepted);
  EXPECT_EQ(run("pipeline", "Box_Draco.glb"), Outcome::kAccepted);
  EXPECT_EQ(run("pipeline", "draco_non_manifold_wrap.obj"), Outcome::kInputError);
}

}  // namespace
}  // namespace fdtess
