// docs/cli.md against the binary: every sub-command `uap --help` lists has a section in the
// reference, and every option its `--help` prints appears in that section.
#include "cli_run.hpp"

#include <gtest/gtest.h>

#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

using uap::tools::testing::read_file;
using uap::tools::testing::run;

/// The sub-commands of `uap --help` (the lines after "Subcommands:").
std::vector<std::string> subcommands() {
  const auto r = run("--help");
  std::vector<std::string> out;
  std::istringstream in(r.out);
  std::string line;
  bool in_list = false;
  const std::regex entry(R"(^  ([a-z][a-z-]*)\s)");
  while (std::getline(in, line)) {
    if (line.rfind("Subcommands:", 0) == 0) {
      in_list = true;
      continue;
    }
    std::smatch m;
    if (in_list && std::regex_search(line, m, entry)) out.push_back(m[1]);
  }
  return out;
}

/// The long options of `uap CMD --help`, --help itself left out.
std::set<std::string> options_of(const std::string& cmd) {
  const auto r = run(cmd + " --help");
  std::set<std::string> out;
  std::istringstream in(r.out);
  std::string line;
  const std::regex option(R"(^\s+(?:-[a-zA-Z],)?(--[a-z][a-z0-9-]*))");
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_search(line, m, option) && m[1] != "--help") out.insert(m[1]);
  }
  return out;
}

/// The section of docs/cli.md whose heading is "## `uap CMD ..." (up to the next "## ").
std::string section(const std::string& doc, const std::string& cmd) {
  std::istringstream in(doc);
  std::string line, out;
  bool inside = false;
  while (std::getline(in, line)) {
    if (line.rfind("## ", 0) == 0) {
      inside = line.find("`uap " + cmd + " ") != std::string::npos || line.find("`uap " + cmd + "`") != std::string::npos;
      if (inside) out += line + "\n";
      continue;
    }
    if (inside) out += line + "\n";
  }
  return out;
}

TEST(CliDocs, EverySubCommandAndOptionOfTheHelpIsInTheReference) {
  const std::string doc = read_file(std::filesystem::path(UAP_REPO_ROOT) / "docs/cli.md");
  ASSERT_FALSE(doc.empty()) << "docs/cli.md not found";
  const auto commands = subcommands();
  ASSERT_GE(commands.size(), 10u) << "`uap --help` lists too few sub-commands";
  for (const auto& cmd : commands) {
    const std::string s = section(doc, cmd);
    EXPECT_FALSE(s.empty()) << "docs/cli.md has no section \"## `uap " << cmd << " ...`\"";
    if (s.empty()) continue;
    const auto opts = options_of(cmd);
    EXPECT_FALSE(opts.empty()) << cmd;
    for (const auto& o : opts) {
      const std::regex word(std::regex_replace(o, std::regex("-"), "\\-") + "(?![a-z0-9-])");
      EXPECT_TRUE(std::regex_search(s, word)) << "docs/cli.md, `uap " << cmd << "`: option " << o << " is not documented";
    }
  }
}

// The check itself can fail: an option the section does not name is reported.
TEST(CliDocs, AMissingOptionIsFound) {
  const std::string s = "## `uap info FILE... [--json]`\nreads files\n";
  const std::regex word("\\-\\-jobs(?![a-z0-9-])");
  EXPECT_FALSE(std::regex_search(s, word));
  EXPECT_TRUE(std::regex_search(s, std::regex("\\-\\-json(?![a-z0-9-])")));
  EXPECT_EQ(section("## `uap info FILE`\nx --json\n## `uap run FILE`\ny\n", "info"), "## `uap info FILE`\nx --json\n");
}

}  // namespace
