// man/fdtess.1 against the program: every option and subcommand that --help prints is in the
// manual, so the two cannot drift apart; and mandoc's lint finds nothing in it.
#include <gtest/gtest.h>

#include <cctype>
#include <set>
#include <string>

#include "test_cli_support.h"

namespace fdtess {
namespace {

using testing::CliRun;
using testing::lines_of;

class ManPage : public testing::CliTest {
 protected:
  std::string page() const { return testing::slurp(std::string(FDTESS_SOURCE_DIR) + "/man/fdtess.1"); }
};

// The option names --help lists: the first word of each option line, "-d,--depth" and the like.
std::set<std::string> options_in_help(const std::string& help) {
  std::set<std::string> names;
  for (const std::string& line : lines_of(help)) {
    const std::size_t start = line.find_first_not_of(' ');
    if (start == std::string::npos || start == 0 || line[start] != '-') continue;
    const std::string word = line.substr(start, line.find_first_of(" {", start) - start);
    std::size_t at = 0;
    for (std::size_t comma; at <= word.size(); at = comma + 1) {
      comma = word.find(',', at);
      if (comma == std::string::npos) comma = word.size();
      names.insert(word.substr(at, comma - at));
    }
  }
  return names;
}

// The subcommands the top-level help lists.
std::set<std::string> subcommands_in_help(const std::string& help) {
  std::set<std::string> names;
  bool in_list = false;
  for (const std::string& line : lines_of(help)) {
    if (line == "Subcommands:") {
      in_list = true;
    } else if (in_list && line.rfind("  ", 0) == 0) {
      names.insert(line.substr(2, line.find(' ', 2) - 2));
    } else {
      in_list = false;
    }
  }
  return names;
}

// `.Fl -depth` for --depth, `.Fl d` for -d, as a whole name: what follows it is not a letter,
// a digit or a dash.
bool documents_option(const std::string& page, const std::string& option) {
  const std::string wanted = "Fl " + option.substr(1);  // mdoc's Fl adds the first dash
  for (std::size_t at = page.find(wanted); at != std::string::npos; at = page.find(wanted, at + 1)) {
    const std::size_t next = at + wanted.size();
    if (next == page.size()) return true;
    const unsigned char c = static_cast<unsigned char>(page[next]);
    if (!std::isalnum(c) && c != '-') return true;
  }
  return false;
}

TEST_F(ManPage, EveryOptionThatHelpPrintsIsInTheManPage) {
  const std::string man = page();
  const CliRun top = fdtess("--help");
  ASSERT_EQ(top.exit_code, 0);
  const std::set<std::string> subcommands = subcommands_in_help(top.out);
  ASSERT_EQ(subcommands, (std::set<std::string>{"batch", "help", "info", "tessellate"}));
  std::size_t checked = 0;
  for (const std::string& option : options_in_help(top.out)) {
    EXPECT_TRUE(documents_option(man, option)) << option << " (fdtess --help)";
    ++checked;
  }
  for (const std::string& sub : subcommands) {
    EXPECT_NE(man.find(".Ss " + sub + "\n"), std::string::npos) << "no section for " << sub;
    const CliRun help = fdtess(sub + " --help");
    ASSERT_EQ(help.exit_code, 0) << sub;
    for (const std::string& option : options_in_help(help.out)) {
      EXPECT_TRUE(documents_option(man, option)) << option << " (fdtess " << sub << " --help)";
      ++checked;
    }
  }
  EXPECT_GT(checked, 30u) << "the help's option lines were not recognised";
}

// The parser above must see what it is meant to: a known option is found, a made-up one is not.
TEST_F(ManPage, TheOptionCheckCanFail) {
  const std::set<std::string> names = options_in_help(fdtess("tessellate --help").out);
  EXPECT_TRUE(names.count("-d") && names.count("--depth") && names.count("--no-progress"));
  EXPECT_TRUE(documents_option(page(), "--depth"));
  EXPECT_TRUE(documents_option(page(), "-d"));
  EXPECT_FALSE(documents_option(page(), "--dept"));
  EXPECT_FALSE(documents_option(page(), "--frobnicate"));
}

TEST_F(ManPage, MandocLintFindsNothing) {
  const CliRun r = sh("mandoc -T lint -W warning " + testing::source_word("man/fdtess.1"));
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(r.out + r.err, "");
}

}  // namespace
}  // namespace fdtess
