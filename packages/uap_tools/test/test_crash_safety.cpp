// Crash-safe long runs (issue 21, item 6): `uap experiments` killed with SIGKILL in the middle of
// its run resumes to the tables of an uninterrupted run, and no half-written file or folder is
// left behind once it has finished.
#include "cli_run.hpp"

#include <chrono>
#include <csignal>
#include <thread>
#include <vector>

#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using uap::tools::testing::CliRun;
using uap::tools::testing::read_file;
using uap::tools::testing::run;
using uap::tools::testing::without_csv_columns;
using uap::tools::testing::without_md_column;

class CrashSafety : public uap::tools::testing::GeneratedDataset<CrashSafety> {
 public:
  static constexpr const char* kStem = "uap_crash_safety";
  static constexpr const char* kGenerateArgs = "--count 8 --seed 41 --jobs 2";
};

/// Starts `uap ARGS` in a process group of its own (its workers included), output discarded.
pid_t start(const std::string& args) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setpgid(0, 0);
    if (std::freopen("/dev/null", "w", stdout) == nullptr || std::freopen("/dev/null", "w", stderr) == nullptr) _exit(126);
    const std::string cmd = std::string(UAP_BINARY) + " " + args;
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  if (pid > 0) ::setpgid(pid, pid);
  return pid;
}

TEST_F(CrashSafety, ExperimentsKilledMidRunResumeToTheTablesOfAnUninterruptedRun) {
  // Two groups (one per perception preset), the second one slow enough to be killed in.
  const fs::path plan = *dir_ / "plan.yaml";
  uap::tools::testing::write_small_plan(plan, gen(), 8, "[ideal, noise_0.1]");
  const fs::path killed = *dir_ / "killed", straight = *dir_ / "straight";
  const std::string args = "experiments " + plan.string() + " --quick --quiet --jobs 2 --out ";

  // Kill the whole process group as soon as the first group's cells are written.
  const pid_t pid = start(args + killed.string());
  ASSERT_GT(pid, 0);
  const fs::path first_cell = killed / "cells-quick/gen/ideal/sampling/cv/results.csv";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  while (!fs::exists(first_cell) && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_TRUE(fs::exists(first_cell)) << "the first group did not finish in 300 s";
  ASSERT_EQ(::kill(-pid, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status));
  ASSERT_FALSE(fs::exists(killed / "tables-quick/t.md")) << "the run finished before the kill: nothing was tested";
  ASSERT_FALSE(fs::exists(killed / "cells-quick/gen/noise_0.1/refined/oracle/results.csv"));

  // What a kill during a write leaves (the kill above may fall between writes): a cell folder in
  // the making and the temporary file of an atomic write.
  fs::create_directories(killed / "cells-quick/gen/noise_0.1/sampling/cv.partial");
  std::ofstream(killed / "cells-quick/gen/noise_0.1/sampling/cv.partial/results.csv") << "scenario,fi";
  fs::create_directories(killed / "tables-quick");
  std::ofstream(killed / "tables-quick/.t.md.tmp-Ab12Cd") << "# t\n| half";

  const CliRun resumed = run(args + killed.string(), false);
  ASSERT_EQ(resumed.status, 0) << resumed.out;
  const CliRun whole = run(args + straight.string(), false);
  ASSERT_EQ(whole.status, 0) << whole.out;

  const std::string t = read_file(killed / "tables-quick/t.md");
  ASSERT_NE(t.find("| Oracle | refined |"), std::string::npos) << t;
  EXPECT_EQ(without_md_column(t, "plan ms"), without_md_column(read_file(straight / "tables-quick/t.md"), "plan ms"));
  int cells = 0;
  for (const auto& e : fs::recursive_directory_iterator(straight / "cells-quick")) {
    if (e.path().filename() != "results.csv") continue;
    const fs::path rel = fs::relative(e.path(), straight);
    const auto& timing = uap::tools::testing::kTimingColumns;
    EXPECT_EQ(without_csv_columns(read_file(killed / rel), timing), without_csv_columns(read_file(e.path()), timing)) << rel;
    ++cells;
  }
  EXPECT_EQ(cells, 8);  // 2 methods x 2 planners x 2 perception presets
  // Nothing half-written survives: no cell folder in the making, no temporary file of an atomic write.
  for (const auto& e : fs::recursive_directory_iterator(killed)) {
    const std::string name = e.path().filename().string();
    EXPECT_EQ(name.find(".partial"), std::string::npos) << e.path();
    EXPECT_EQ(name.find(".tmp-"), std::string::npos) << e.path();
  }
}

}  // namespace
