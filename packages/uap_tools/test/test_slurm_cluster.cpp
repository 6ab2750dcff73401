// `uap experiments --slurm` on a real one-node Slurm cluster (ci/slurm-local run starts it; ctest
// runs this test under it): the paper's plan (scenarios/experiments/paper.yaml) under --quick as an
// sbatch array of 2 shards and a merge job gives the tables and case tables of a local `--jobs 2`
// run, a resubmission recomputes nothing, and sbatch's own refusal reaches the user (about 4-5 min
// on the 2-core machine, two thirds of it the local run). Without a cluster (no SLURM_CONF) every test is skipped and the program
// exits 77, which ctest reports as skipped (SKIP_RETURN_CODE), never as passed.
#include "cli_run.hpp"

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <string>
#include <thread>
#include <unistd.h>

namespace fs = std::filesystem;
using uap::tools::testing::read_file;
using uap::tools::testing::run;
using uap::tools::testing::without_csv_columns;
using uap::tools::testing::without_md_column;

namespace {

constexpr int kSkipped = 77;

/// stdout and stderr of a shell command.
std::string shell(const std::string& cmd) {
  std::string out;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (p == nullptr) return out;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  pclose(p);
  return out;
}

/// The job ids `uap experiments --slurm` printed ("array job N", "merge job M").
std::string job_id(const std::string& out, const std::string& which) {
  std::smatch m;
  return std::regex_search(out, m, std::regex(which + " job ([0-9]+) ")) ? m[1].str() : "";
}

/// Waits until every job of `id` (an array: each task) is in a final state, at most `limit` times
/// UAP_TIME_SCALE; returns their states, space separated ("" on time out). A merge whose
/// dependency failed stays pending with reason DependencyNeverSatisfied: reported as that.
std::string wait_for_job(const std::string& id, std::chrono::seconds limit) {
  static const std::regex state(R"(JobState=([A-Z_]+))");
  static const std::regex never("Reason=DependencyNeverSatisfied");
  const auto until = std::chrono::steady_clock::now() + limit * UAP_TIME_SCALE;  // 3 in a sanitized build
  while (std::chrono::steady_clock::now() < until) {
    const std::string text = shell("scontrol -o show job " + id);
    std::string states;
    bool done = !text.empty();
    for (auto it = std::sregex_iterator(text.begin(), text.end(), state); it != std::sregex_iterator(); ++it) {
      const std::string s = (*it)[1];
      states += (states.empty() ? "" : " ") + s;
      done = done && s != "PENDING" && s != "RUNNING" && s != "CONFIGURING" && s != "COMPLETING";
    }
    if (std::regex_search(text, never)) return "DependencyNeverSatisfied";
    if (done && !states.empty()) return states;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  return "";
}

/// The jobs' logs, for a failure message.
std::string logs(const fs::path& out) {
  std::string text;
  if (!fs::exists(out / "slurm")) return "(no " + (out / "slurm").string() + ")";
  for (const auto& e : fs::directory_iterator(out / "slurm")) {
    if (e.path().extension() == ".log") text += "--- " + e.path().string() + "\n" + read_file(e.path());
  }
  return text;
}

/// "cells: T in the plan, R run now, ..." of a run's log: R (-1 when the line is missing).
int cells_run_now(const std::string& log) {
  std::smatch m;
  return std::regex_search(log, m, std::regex(R"(cells: [0-9]+ in the plan, ([0-9]+) run now)")) ? std::stoi(m[1]) : -1;
}

/// Every table of `a` (Markdown and CSV, the timing table left out: measured times) equals the one
/// in `b`, the measured plan-time column removed from both; at least `least` files.
void expect_same_tables(const fs::path& a, const fs::path& b, int least) {
  int compared = 0;
  for (const auto& e : fs::directory_iterator(a)) {
    const fs::path& f = e.path();
    if (f.stem() == "timing") continue;
    const fs::path other = b / f.filename();
    ASSERT_TRUE(fs::exists(other)) << other << " missing (the local run wrote " << f << ")";
    const std::string x = read_file(f), y = read_file(other);
    if (f.extension() == ".csv") {
      EXPECT_EQ(without_csv_columns(x, uap::tools::testing::kTimingColumns),
                without_csv_columns(y, uap::tools::testing::kTimingColumns))
          << f.filename();
    } else {
      EXPECT_EQ(without_md_column(x, "plan ms"), without_md_column(y, "plan ms")) << f.filename();
      EXPECT_EQ(y.find("not run yet"), std::string::npos) << other;
    }
    ++compared;
  }
  EXPECT_GE(compared, least) << a;
}

class SlurmCluster : public ::testing::Test {
 protected:
  void SetUp() override {
    if (std::getenv("SLURM_CONF") == nullptr) GTEST_SKIP() << "no cluster: run under ci/slurm-local run (ctest does)";
    if (shell("command -v sbatch").empty()) GTEST_SKIP() << "sbatch is not installed";
    dir_ = fs::temp_directory_path() / ("uap_slurm_cluster_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  fs::path dir_;
};

TEST_F(SlurmCluster, QuickPlanAsTwoShardsAndAMergeGivesTheLocalTables) {
  // The paper's plan without the refiner's CPU-time budget: the local and the cluster runs then
  // differ only in where their cells ran, even on a slow build (the sanitizers' one).
  const fs::path plan = uap::tools::testing::plan_without_cpu_budget(
      fs::path(UAP_REPO_ROOT) / "scenarios/experiments/paper.yaml", dir_ / "plan");
  const fs::path local = dir_ / "local", cluster = dir_ / "cluster";
  const auto local_run = run("experiments " + plan.string() + " --quick --jobs 2 --quiet --out " + local.string());
  ASSERT_EQ(local_run.status, 0) << local_run.out;

  const std::string submit = "experiments " + plan.string() + " --quick --quiet --out " + cluster.string() + " --slurm --array-size 2";
  const auto first = run(submit);
  ASSERT_EQ(first.status, 0) << first.out;
  const std::string array = job_id(first.out, "array"), merge = job_id(first.out, "merge");
  ASSERT_FALSE(array.empty()) << first.out;
  ASSERT_FALSE(merge.empty()) << first.out;
  EXPECT_NE(first.out.find(cluster.string() + "/tables-quick/"), std::string::npos) << first.out;
  EXPECT_EQ(wait_for_job(merge, std::chrono::seconds(400)), "COMPLETED") << logs(cluster);
  EXPECT_EQ(wait_for_job(array, std::chrono::seconds(10)), "COMPLETED COMPLETED") << logs(cluster);

  // each task computed its shard's cells; the merge, started after both, had nothing left to compute
  const fs::path slurm = cluster / "slurm";
  for (const std::string task : {"1", "2"}) {
    const std::string log = read_file(slurm / ("shard-" + array + "_" + task + ".log"));
    EXPECT_GT(cells_run_now(log), 0) << "task " << task << ":\n" << log;
  }
  const std::string merge_log = read_file(slurm / ("merge-" + merge + ".log"));
  EXPECT_EQ(cells_run_now(merge_log), 0) << merge_log;
  expect_same_tables(local / "tables-quick", cluster / "tables-quick", 3);
  // the case tables too, the selected case included: the merge found its cells from both shards
  int cases = 0;
  for (const auto& e : fs::directory_iterator(local / "cases-quick")) {
    const fs::path theirs = cluster / "cases-quick" / e.path().filename() / "case.md";
    ASSERT_TRUE(fs::exists(theirs)) << theirs;
    EXPECT_EQ(without_md_column(read_file(e.path() / "case.md"), "plan ms"), without_md_column(read_file(theirs), "plan ms"))
        << theirs;
    ++cases;
  }
  EXPECT_GT(cases, 0);

  // the same command again resubmits; every cell is finished, so the shards skip them all
  const auto again = run(submit);
  ASSERT_EQ(again.status, 0) << again.out;
  const std::string array2 = job_id(again.out, "array"), merge2 = job_id(again.out, "merge");
  ASSERT_NE(array2, array) << again.out;
  EXPECT_EQ(wait_for_job(merge2, std::chrono::seconds(180)), "COMPLETED") << logs(cluster);
  for (const std::string task : {"1", "2"}) {
    const std::string log = read_file(slurm / ("shard-" + array2 + "_" + task + ".log"));
    EXPECT_EQ(cells_run_now(log), 0) << "task " << task << " of the resubmission:\n" << log;
  }
  expect_same_tables(local / "tables-quick", cluster / "tables-quick", 3);
}

TEST_F(SlurmCluster, SbatchsRefusalIsTheErrorAndLeavesNothing) {
  const fs::path plan = fs::path(UAP_REPO_ROOT) / "scenarios/experiments/demo.yaml";
  const fs::path out = dir_ / "refused";
  const auto r = run("experiments " + plan.string() + " --quick --out " + out.string() + " --slurm --partition no_such_partition");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("uap experiments: sbatch --parsable"), std::string::npos) << r.out;
  // sbatch's own words, after the command that failed
  EXPECT_NE(r.out.find("failed (exit status 1): sbatch: error:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Invalid partition name specified"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out)) << "a refused submission left " << out;
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  const int rc = RUN_ALL_TESTS();
  const ::testing::UnitTest& u = *::testing::UnitTest::GetInstance();
  // skipped (no cluster) and nothing failed: tell ctest it was skipped, not passed
  if (rc == 0 && u.skipped_test_count() > 0) return kSkipped;
  return rc;
}
