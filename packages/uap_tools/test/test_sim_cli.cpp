// `uap generate | run | evaluate | merge-results` end to end through the binary.
#include "cli_run.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

using uap::tools::testing::CliRun;
using uap::tools::testing::read_file;
using uap::tools::testing::run;

/// One generated dataset for the whole file (12 scenarios, every kind).
class SimCli : public uap::tools::testing::GeneratedDataset<SimCli> {
 public:
  static constexpr const char* kStem = "uap_sim_cli";
  static constexpr const char* kGenerateArgs = "--count 12 --seed 5 --jobs 2";

 protected:
  static std::vector<std::string> scenario_files() {
    std::vector<std::string> f;
    for (const auto& e : fs::directory_iterator(gen())) {
      const auto n = e.path().filename().string();
      if (e.path().extension() == ".xml" && n.find(".solution.") == std::string::npos) f.push_back(e.path().string());
    }
    std::sort(f.begin(), f.end());
    return f;
  }
};

TEST_F(SimCli, GenerateWritesScenariosSolutionsSplitAndManifest) {
  const auto files = scenario_files();
  ASSERT_EQ(files.size(), 12u);
  for (const auto& f : files) {
    EXPECT_TRUE(fs::exists(fs::path(f).parent_path() / (fs::path(f).stem().string() + ".solution.xml"))) << f;
  }
  const auto split = nlohmann::json::parse(read_file(gen() / "split.json"));
  EXPECT_EQ(split["train"].size() + split["validation"].size() + split["test"].size(), 12u);
  EXPECT_NE(read_file(gen() / "manifest.csv").find("file,kind,seed,split,attempts,rare_behaviours"), std::string::npos);
  // The same seed gives the same files.
  const fs::path again = *dir_ / "again";
  ASSERT_EQ(run("generate --out " + again.string() + " --count 12 --seed 5").status, 0);
  for (const auto& f : files) EXPECT_EQ(read_file(f), read_file(again / fs::path(f).filename())) << f;
}

TEST_F(SimCli, EveryGeneratedFilePassesInfo) {
  std::string args = "info --json";
  for (const auto& f : scenario_files()) args += " " + f;
  const CliRun r = run(args, false);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.size(), 12u);
  for (const auto& s : j) {
    EXPECT_EQ(s["version"], "2020a");
    EXPECT_TRUE(s["route_found"].get<bool>()) << s["file"];
    EXPECT_GT(s["dynamic_obstacles"].get<int>(), 0);
  }
}

TEST_F(SimCli, EvaluateWitnessIsPerfect) {
  const fs::path out = *dir_ / "eval";
  const CliRun r = run("evaluate --scenarios " + gen().string() + " --method witness --jobs 2 --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("| witness |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("12/12"), std::string::npos) << "progress bar on stderr: " << r.out;
  const auto s = nlohmann::json::parse(read_file(out / "summary.json"))["summaries"][0];
  EXPECT_EQ(s["n"], 12);
  EXPECT_DOUBLE_EQ(s["sr"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(s["cr"].get<double>(), 0.0);
  for (const char* k : {"sr_incl_late", "off_road_rate", "timeout_rate", "as_mps", "plan_ms_mean", "plan_ms_p99"}) {
    EXPECT_TRUE(s.contains(k)) << k;
  }
  EXPECT_TRUE(fs::exists(out / "results.csv"));
  EXPECT_TRUE(fs::exists(out / "summary.md"));
}

TEST_F(SimCli, EvaluateSplitRunsTheFilesSplitJsonLists) {
  const auto split = nlohmann::json::parse(read_file(gen() / "split.json"));
  std::set<std::string> expected;
  for (const auto& f : split["test"]) expected.insert(f.get<std::string>());
  ASSERT_FALSE(expected.empty());
  const fs::path out = *dir_ / "eval_split";
  const CliRun r = run("evaluate --quiet --scenarios " + gen().string() + " --split test --method witness --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.out;
  std::set<std::string> ran;
  std::istringstream csv(read_file(out / "results.csv"));
  std::string line;
  std::getline(csv, line);  // header
  const std::size_t file_column = 1;  // scenario,file,...
  while (std::getline(csv, line)) {
    std::vector<std::string> f;
    std::istringstream ls(line);
    for (std::string x; std::getline(ls, x, ',');) f.push_back(x);
    ASSERT_GT(f.size(), file_column) << line;
    ran.insert(fs::path(f[file_column]).filename().string());
  }
  EXPECT_EQ(ran, expected);
  // Not a dataset folder, or no such split: exit 2 naming split.json.
  const fs::path plain = *dir_ / "plain";
  fs::create_directories(plain);
  fs::copy_file(gen() / *expected.begin(), plain / *expected.begin());
  const CliRun bad = run("evaluate --quiet --scenarios " + plain.string() + " --split test --method witness --out " + (*dir_ / "x").string());
  EXPECT_EQ(bad.status, 2) << bad.out;
  EXPECT_NE(bad.out.find("split.json"), std::string::npos) << bad.out;
  EXPECT_FALSE(fs::exists(*dir_ / "x" / "results.csv"));
  std::ofstream(plain / "split.json") << R"({"train": [")" << *expected.begin() << R"("]})";
  const CliRun no_list = run("evaluate --quiet --scenarios " + plain.string() + " --split test --method witness --out " + (*dir_ / "x").string());
  EXPECT_EQ(no_list.status, 2) << no_list.out;
  EXPECT_NE(no_list.out.find("no list 'test'"), std::string::npos) << no_list.out;
  EXPECT_NE(run("evaluate --quiet --scenarios " + gen().string() + " --split tests --method witness").status, 0);
}

// Drops the timing columns (plan_ms_mean, plan_ms_max) of results.csv.
std::string without_timing(const std::string& csv) {
  std::stringstream in(csv), out;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string x; std::getline(ls, x, ',');) f.push_back(x);
    for (std::size_t i = 0; i < f.size(); ++i) {
      if (i != 11 && i != 12) out << f[i] << ',';
    }
    out << '\n';
  }
  return out.str();
}

TEST_F(SimCli, ShardsMergeToTheUnshardedRun) {
  const fs::path whole = *dir_ / "whole";
  ASSERT_EQ(run("evaluate --quiet --scenarios " + gen().string() + " --method witness --perception occlusion_noise_0.2 --out " + whole.string()).status, 0);
  std::string merge = "merge-results";
  for (int i = 1; i <= 3; ++i) {
    const fs::path part = *dir_ / ("shard" + std::to_string(i));
    const CliRun r = run("evaluate --quiet --scenarios " + gen().string() + " --method witness --perception occlusion_noise_0.2 --shard " +
                      std::to_string(i) + "/3 --out " + part.string());
    ASSERT_EQ(r.status, 0) << r.out;
    merge += " " + part.string();
  }
  const fs::path merged = *dir_ / "merged";
  const CliRun m = run(merge + " --out " + merged.string());
  ASSERT_EQ(m.status, 0) << m.out;
  EXPECT_EQ(without_timing(read_file(merged / "results.csv")), without_timing(read_file(whole / "results.csv")));
  auto a = nlohmann::json::parse(read_file(merged / "summary.json"))["summaries"][0];
  auto b = nlohmann::json::parse(read_file(whole / "summary.json"))["summaries"][0];
  for (auto* j : {&a, &b}) {
    j->erase("plan_ms_mean");
    j->erase("plan_ms_p99");
  }
  EXPECT_EQ(a, b);
  // The same shard twice is refused.
  EXPECT_EQ(run("merge-results " + (*dir_ / "shard1").string() + " " + (*dir_ / "shard1").string() + " --out " +
                (*dir_ / "bad").string()).status, 2);
}

TEST_F(SimCli, RunWritesLogFramesAndPlots) {
  const auto f = scenario_files().front();
  const fs::path out = *dir_ / "render";
  const CliRun r = run("run " + f + " --method witness --perception occlusion --render " + out.string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("success"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(out / "timeseries.png"));
  EXPECT_TRUE(fs::exists(out / "frame_0000.png"));
  std::ifstream log(out / "steps.jsonl");
  int lines = 0;
  std::string last;
  for (std::string l; std::getline(log, l); ++lines) {
    const auto j = nlohmann::json::parse(l);
    if (!j.contains("outcome")) {
      for (const char* k : {"step", "x", "y", "v", "plan_ms", "observed", "risk_prediction", "risk_ground_truth"}) EXPECT_TRUE(j.contains(k)) << k;
    }
    last = l;
  }
  EXPECT_GT(lines, 10);
  EXPECT_EQ(nlohmann::json::parse(last)["outcome"]["outcome"], "success");
  const CliRun js = run("run " + f + " --method witness --json", false);
  ASSERT_EQ(js.status, 0);
  EXPECT_NE(js.out.find("\"outcome\":\"success\""), std::string::npos);
}

TEST_F(SimCli, CompareRunsEveryMethodWithEveryPlannerAndDrawsTheCase) {
  const auto f = scenario_files().front();
  const fs::path out = *dir_ / "compare";
  const CliRun r = run("compare " + f + " --method cv,non_uap --planner sampling,refined --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.out;
  for (const char* label : {"| cv / sampling | ", "| cv / refined | ", "| non_uap / sampling | ", "| non_uap / refined | "}) {
    EXPECT_NE(r.out.find(label), std::string::npos) << label << " not in\n" << r.out;
  }
  for (const char* file : {"timeseries.png", "scene.png", "case.md", "case.json"}) EXPECT_TRUE(fs::exists(out / file)) << file;
  const auto j = nlohmann::json::parse(read_file(out / "case.json"));
  ASSERT_EQ(j["runs"].size(), 4U);
  const std::set<std::string> outcomes{"success", "late", "collision", "off_road", "timeout"};
  for (const auto& run_j : j["runs"]) EXPECT_TRUE(outcomes.count(run_j["outcome"].get<std::string>())) << run_j.dump();
  EXPECT_EQ(j["runs"][0]["method"], "cv");
  EXPECT_EQ(j["runs"][2]["planner"], "sampling");
  EXPECT_EQ(j["runs"][3]["planner"], "refined");
  // An unknown method: exit 2 naming it, and nothing written.
  const fs::path none = *dir_ / "compare_bad";
  const CliRun bad = run("compare " + f + " --method cv,nosuchmethod --out " + none.string());
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.out.find("nosuchmethod"), std::string::npos) << bad.out;
  EXPECT_FALSE(fs::exists(none));
}

TEST_F(SimCli, BadInputExitsTwo) {
  const auto f = scenario_files().front();
  EXPECT_EQ(run("run " + f + " --method nosuchmethod").status, 2);
  EXPECT_EQ(run("run " + f + " --method witness --perception fog").status, 2);
  EXPECT_EQ(run("run /nonexistent.xml --method witness").status, 2);
  EXPECT_EQ(run("evaluate --scenarios /nonexistent --method witness").status, 2);
  EXPECT_EQ(run("evaluate --scenarios " + gen().string() + " --method witness --shard 4/3").status, 2);
  EXPECT_EQ(run("generate --out " + (*dir_ / "x").string()).status, 2) << "--count is required";
  EXPECT_EQ(run("generate --out " + (*dir_ / "x").string() + " --count 2 --kinds roundabout").status, 2);
  // The witness needs a solution file: a hand-built sample has none -> a clear error, exit 2.
  const std::string sample = std::string(UAP_REPO_ROOT) + "/scenarios/samples/ZAM_UAPSample-1_1_T-1.xml";
  if (fs::exists(sample)) {
    EXPECT_EQ(run("run " + sample + " --method witness").status, 2);
  }
}

}  // namespace
