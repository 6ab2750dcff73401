// Determinism through the binary (issue 21, item 5): the same command gives the same numbers with
// one worker and with two — `uap evaluate` on generated scenarios, the shipped default suite and
// real scenarios, `uap generate`, `uap experiments --quick` on a small plan — and `uap train` twice
// with one seed trains the same model. Only the timing columns (plan_ms*, wall times) may differ.
#include "cli_run.hpp"

#include <algorithm>
#include <set>
#include <sstream>
#include <vector>

namespace {

namespace fs = std::filesystem;
using uap::tools::testing::CliRun;
using uap::tools::testing::read_file;
using uap::tools::testing::run;
using uap::tools::testing::without_csv_columns;
using uap::tools::testing::without_md_column;
const auto& kTiming = uap::tools::testing::kTimingColumns;

/// Every regular file below `dir` by its path relative to it, with its content.
std::vector<std::pair<std::string, std::string>> files_below(const fs::path& dir) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) out.emplace_back(fs::relative(e.path(), dir).string(), read_file(e.path()));
  }
  std::sort(out.begin(), out.end());
  return out;
}

class Determinism : public uap::tools::testing::GeneratedDataset<Determinism> {
 public:
  static constexpr const char* kStem = "uap_determinism";
  static constexpr const char* kGenerateArgs = "--count 8 --seed 31 --jobs 2";
};

TEST_F(Determinism, GenerateWritesTheSameFilesWithOneAndTwoWorkers) {
  const fs::path one = *dir_ / "gen_one";
  const CliRun r = run("generate --out " + one.string() + " --count 8 --seed 31 --jobs 1");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto a = files_below(gen()), b = files_below(one);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GE(a.size(), 16u);  // 8 scenarios, 8 solutions, split.json, manifest.csv
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].first, b[i].first);
    EXPECT_TRUE(a[i].second == b[i].second) << a[i].first << " differs";
  }
}

/// `uap evaluate` with 2 and with 1 worker: the same results.csv and steps.csv but for the timing columns.
void expect_same_evaluation(const fs::path& root, const std::string& scenarios, const std::string& methods) {
  const fs::path two = root / "two", one = root / "one";
  const CliRun a = run("evaluate --scenarios " + scenarios + " --method " + methods + " --jobs 2 --out " + two.string());
  ASSERT_EQ(a.status, 0) << a.out;
  const CliRun b = run("evaluate --scenarios " + scenarios + " --method " + methods + " --jobs 1 --out " + one.string());
  ASSERT_EQ(b.status, 0) << b.out;
  const std::string ra = read_file(two / "results.csv"), rb = read_file(one / "results.csv");
  ASSERT_FALSE(ra.empty());
  EXPECT_NE(ra, rb) << "the timing columns were expected to differ (the comparison would prove nothing)";
  EXPECT_EQ(without_csv_columns(ra, kTiming), without_csv_columns(rb, kTiming));
  EXPECT_EQ(without_csv_columns(read_file(two / "steps.csv"), kTiming),
            without_csv_columns(read_file(one / "steps.csv"), kTiming));
}

TEST_F(Determinism, EvaluateOnGeneratedScenariosIsTheSameWithOneAndTwoWorkers) {
  expect_same_evaluation(*dir_ / "eval_gen", gen().string(), "cv,oracle,sau");
}

TEST_F(Determinism, EvaluateOnTheShippedDefaultSuiteIsTheSameWithOneAndTwoWorkers) {
  // The suite the README's main command runs (60 generated scenarios, 15 of each kind).
  const fs::path suite = fs::path(UAP_REPO_ROOT) / "scenarios/default";
  ASSERT_TRUE(fs::exists(suite / "split.json")) << suite;
  expect_same_evaluation(*dir_ / "eval_default", suite.string(), "cv,oracle");
}

TEST_F(Determinism, EvaluateOnRealScenariosIsTheSameWithOneAndTwoWorkers) {
  const fs::path shared(UAP_SHARED_SCENARIOS);
  if (!fs::exists(shared)) GTEST_SKIP() << shared << " (../shared) is not here";
  // Six real files of different kinds (highway, urban, several planning problems, an OSC file).
  const fs::path list = *dir_ / "real.txt";
  {
    std::ofstream out(list);
    for (const char* f : {"USA_US101-2_1_T-1.xml", "DEU_Muc-2_1_T-1__2018a.xml", "C-NGSIM_US101_1.xml",
                          "ZAM_OpenDrive-1__OSC_Overtake-1_1_T-1.xml", "USA_Peach-1_1_T-1__2018b.xml",
                          "ZAM_Tjunction-1_1_T-1.xml"}) {
      ASSERT_TRUE(fs::exists(shared / f)) << f;
      out << (shared / f).string() << "\n";
    }
  }
  expect_same_evaluation(*dir_ / "eval_real", list.string(), "cv,oracle");
}

TEST_F(Determinism, ExperimentsQuickWritesTheSameTablesWithOneAndTwoWorkers) {
  const fs::path plan = *dir_ / "plan.yaml";
  uap::tools::testing::write_small_plan(plan, gen(), 4);
  const fs::path two = *dir_ / "exp_two", one = *dir_ / "exp_one";
  const CliRun a = run("experiments " + plan.string() + " --quick --quiet --jobs 2 --out " + two.string(), false);
  ASSERT_EQ(a.status, 0) << a.out;
  const CliRun b = run("experiments " + plan.string() + " --quick --quiet --jobs 1 --out " + one.string(), false);
  ASSERT_EQ(b.status, 0) << b.out;
  const std::string ta = read_file(two / "tables-quick" / "t.md");
  ASSERT_NE(ta.find("| CV |"), std::string::npos) << ta;
  ASSERT_NE(ta.find("| plan ms |"), std::string::npos) << ta;
  // The table's plan ms column is the one timing figure in it.
  EXPECT_EQ(without_md_column(ta, "plan ms"), without_md_column(read_file(one / "tables-quick" / "t.md"), "plan ms"));
  EXPECT_EQ(without_md_column(ta, "plan ms").find("| plan ms |"), std::string::npos);
  for (const char* cell : {"cells-quick/gen/ideal/sampling/cv", "cells-quick/gen/ideal/refined/oracle"}) {
    EXPECT_EQ(without_csv_columns(read_file(two / cell / "results.csv"), kTiming),
              without_csv_columns(read_file(one / cell / "results.csv"), kTiming))
        << cell;
  }
}

TEST_F(Determinism, TrainTwiceWithOneSeedGivesTheSameModel) {
  // The shipped SAU config, shrunk to a few hundred samples and one epoch per phase.
  std::string config = read_file(fs::path(UAP_REPO_ROOT) / "packages/uap_prediction/config/models/sau.yaml");
  ASSERT_FALSE(config.empty());
  const auto set = [&](const std::string& key, const std::string& value) {
    std::size_t at = 0;
    bool any = false;
    while ((at = config.find("  " + key + ": ", at)) != std::string::npos) {
      const std::size_t end = config.find('\n', at);
      config.replace(at, end - at, "  " + key + ": " + value);
      at += key.size() + value.size() + 4;
      any = true;
    }
    ASSERT_TRUE(any) << key;
  };
  set("max_samples", "150");
  set("mse_epochs", "1");
  set("nll_epochs", "1");
  const fs::path cfg = *dir_ / "sau_tiny.yaml";
  std::ofstream(cfg) << config;
  const std::string data = " --data " + gen().string();
  for (const char* out : {"train_a", "train_b"}) {
    const CliRun r = run("train --quiet --config " + cfg.string() + data + " --out " + (*dir_ / out).string());
    ASSERT_EQ(r.status, 0) << r.out;
  }
  const std::string scen = " --scenarios " + gen().string();
  const CliRun a = run("eval-prediction --quiet --json --no-cv --model " + (*dir_ / "train_a" / "sau").string() + scen, false);
  const CliRun b = run("eval-prediction --quiet --json --no-cv --model " + (*dir_ / "train_b" / "sau").string() + scen, false);
  ASSERT_EQ(a.status, 0) << a.out;
  ASSERT_EQ(b.status, 0) << b.out;
  ASSERT_NE(a.out.find("\"ade\""), std::string::npos) << a.out;
  // The model folder's name differs in the report; every metric must be the same.
  const auto metrics = [](std::string s, const std::string& folder) {
    for (std::size_t at; (at = s.find(folder)) != std::string::npos;) s.replace(at, folder.size(), "MODEL");
    return s;
  };
  EXPECT_EQ(metrics(a.out, (*dir_ / "train_a").string()), metrics(b.out, (*dir_ / "train_b").string()));
}

}  // namespace
