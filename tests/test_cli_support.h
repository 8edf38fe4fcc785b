#pragma once
// Running the built fdtess through a shell, as a user would, in a scratch folder: what the CLI
// tests that came after test_cli_info and test_cli_tessellate share.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "file_test_support.h"

namespace fdtess::testing {

// `text` as one shell word.
inline std::string shell_word(const std::string& text) {
  std::string s = "'";
  for (char c : text) s += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return s + "'";
}

// A file of the source tree, as a shell word.
inline std::string source_word(const std::string& relative) {
  return shell_word(std::string(FDTESS_SOURCE_DIR) + "/" + relative);
}

inline const std::string& fdtess_word() {
  static const std::string word = shell_word(FDTESS_BINARY);
  return word;
}

struct CliRun {
  int exit_code = -1;
  std::string out, err;
};

inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t at = 0;
  for (std::size_t nl; (nl = text.find('\n', at)) != std::string::npos; at = nl + 1)
    lines.push_back(text.substr(at, nl - at));
  if (at < text.size()) lines.push_back(text.substr(at));
  return lines;
}

// A scratch folder that is also the working directory of the commands run in it.
class CliTest : public ::testing::Test {
 protected:
  // Runs `command` (shell words) with the scratch folder as working directory, standard input
  // from /dev/null unless the command redirects it; stdout and stderr are captured.
  CliRun sh(const std::string& command) const {
    const std::filesystem::path out = dir_ / ".stdout", err = dir_ / ".stderr";
    const std::string line = "cd " + shell_word(dir_.path().string()) + " && { " + command +
                             "; } </dev/null >" + shell_word(out.string()) + " 2>" +
                             shell_word(err.string());
    const int status = std::system(line.c_str());
    CliRun r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    std::filesystem::remove(out);
    std::filesystem::remove(err);
    return r;
  }
  // `fdtess ARGS`.
  CliRun fdtess(const std::string& args) const { return sh(fdtess_word() + " " + args); }

  std::filesystem::path file(const std::string& name) const { return dir_ / name; }
  // Copies a file of the source tree into the scratch folder as `name`.
  void copy_source(const std::string& relative, const std::string& name) const {
    std::filesystem::create_directories(file(name).parent_path());
    std::filesystem::copy_file(std::string(FDTESS_SOURCE_DIR) + "/" + relative, file(name));
  }
  // Every regular file below `folder`, relative to it, sorted.
  std::vector<std::string> files_under(const std::string& folder) const {
    std::vector<std::string> names;
    if (!std::filesystem::exists(file(folder))) return names;
    for (const auto& e : std::filesystem::recursive_directory_iterator(file(folder)))
      if (e.is_regular_file()) names.push_back(e.path().lexically_relative(file(folder)).string());
    std::sort(names.begin(), names.end());
    return names;
  }

  TempDir dir_{"fdtess_cli"};
};

}  // namespace fdtess::testing
