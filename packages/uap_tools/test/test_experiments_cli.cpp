// `uap experiments scenarios/experiments/paper.yaml --quick`: every paper table as Markdown and
// CSV, with a line for every row x suite x planner x perception of the plan (issue 9's CI check).
#include "cli_run.hpp"

#include "uap_experiments/experiments.hpp"
#include "uap_experiments/slurm.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>
#include <utility>
#include <vector>
#include <unistd.h>

namespace fs = std::filesystem;
using uap::tools::testing::read_file;
using uap::tools::testing::run;

namespace {

TEST(ExperimentsCli, QuickPaperPlanWritesEveryTableWithItsRowsAndColumns) {
  const fs::path plan_file = fs::path(UAP_REPO_ROOT) / "scenarios/experiments/paper.yaml";
  const fs::path out = fs::temp_directory_path() / ("uap_paper_quick_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const auto r = run("experiments " + plan_file.string() + " --quick --jobs 2 --quiet --out " + out.string(), false);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("cells: "), std::string::npos) << r.out;

  const uap::experiments::ExperimentPlan plan = uap::experiments::load_experiment_plan(plan_file);
  const bool real_present = fs::exists(UAP_SHARED_SCENARIOS);
  for (const std::string name : {"table2", "table3", "table4", "table5", "table6", "table7"}) {
    const auto t = std::find_if(plan.tables.begin(), plan.tables.end(), [&](const auto& x) { return x.name == name; });
    ASSERT_NE(t, plan.tables.end()) << name << " missing from paper.yaml";
    const fs::path md = out / "tables-quick" / (name + ".md");
    const fs::path csv = out / "tables-quick" / (name + ".csv");
    ASSERT_TRUE(fs::exists(md)) << md;
    ASSERT_TRUE(fs::exists(csv)) << csv;
    const std::string text = read_file(csv);
    EXPECT_EQ(text.substr(0, text.find('\n')),
              "table,row,method,suite,planner,perception,n,sr,sr_lo,sr_hi,cr,cr_lo,cr_hi,as_mps,as_lo,as_hi,"
              "plan_ms_mean,paper_sr,paper_cr,paper_as");
    const std::string mdtext = read_file(md);
    for (const auto& row : t->rows) {
      for (const auto& suite : t->suites) {
        if (suite == "real" && !real_present) continue;
        for (const auto& planner : t->planners) {
          for (const auto& perception : t->perceptions) {
            const std::string key = name + ",\"" + row.label + "\"," + row.method + "," + suite + "," + planner + "," +
                                    perception + ",";
            EXPECT_NE(text.find(key), std::string::npos) << key << " not in " << csv;
          }
        }
      }
      EXPECT_NE(mdtext.find("| " + row.label + " | "), std::string::npos) << row.label << " not in " << md;
    }
    EXPECT_EQ(mdtext.find("not run yet"), std::string::npos) << md;
  }
  // the paper's own figures stand beside ours: Table 6's comprehensive row
  EXPECT_NE(read_file(out / "tables-quick/table6.csv").find(",0.914,0.078,5.816"), std::string::npos);
  // Table 1: CV and every model of the plan on the generated suite, the paper's rows beside
  ASSERT_TRUE(plan.prediction.has_value());
  const std::string t1 = read_file(out / "tables-quick/table1.csv");
  const std::string t1md = read_file(out / "tables-quick/table1.md");
  EXPECT_EQ(t1.substr(0, t1.find('\n')),
            "table,suite,row,members,modes,samples,ade,fde,nll,wade,wfde,wnll,min_ade,min_fde,min_nll,inside_1sigma,"
            "inside_2sigma,mode_entropy");
  EXPECT_NE(t1.find("table1,generated,CV,1,1,"), std::string::npos) << t1;
  for (const auto& m : plan.prediction->models) {
    EXPECT_NE(t1.find("table1,generated," + m.filename().string() + ","), std::string::npos) << m << " not in Table 1";
  }
  EXPECT_NE(t1md.find("| paper: sau_eu | | | "), std::string::npos) << t1md;
  // the case figures: named cases drawn, selected ones drawn or saying why not
  ASSERT_FALSE(plan.cases.empty());
  for (const auto& c : plan.cases) {
    const fs::path dir = out / "cases-quick" / c.name;
    ASSERT_TRUE(fs::exists(dir / "case.json")) << dir;
    const std::string md = read_file(dir / "case.md");
    if (!c.scenario.empty() || md.find("No scenario") == std::string::npos) {
      EXPECT_TRUE(fs::exists(dir / "timeseries.png")) << dir;
      EXPECT_TRUE(fs::exists(dir / "scene.png")) << dir;
      for (const auto& m : c.methods) EXPECT_NE(md.find("| " + m + " | "), std::string::npos) << m << " not in " << dir;
    }
  }
  fs::remove_all(out);
}

// --slurm's usage errors: each names the problem, exit 2, nothing written.
TEST(ExperimentsCli, SlurmOptionsRefuseBadInputNamingIt) {
  const fs::path plan = fs::path(UAP_REPO_ROOT) / "scenarios/experiments/paper.yaml";
  const fs::path out = fs::temp_directory_path() / ("uap_slurm_usage_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string base = "experiments " + plan.string() + " --quick --out " + out.string() + " ";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--slurm --dry-run --time 90", "--time '90': expected HH:MM:SS"},
      {"--slurm --dry-run --time 01:75:00", "--time '01:75:00': expected HH:MM:SS"},
      {"--slurm --dry-run --array-size 0", "--array-size: must be a whole number >= 1 (array tasks = shards), got '0'"},
      {"--slurm --dry-run --array-size x", "got 'x'"},
      {"--slurm --shard 1/2", "--shard excludes --slurm"},
      {"--slurm --tables-only", "--tables-only excludes --slurm"},
      {"--array-size 2", "--array-size requires --slurm"},
      {"--dry-run", "--dry-run requires --slurm"},
      {"--slurm --dry-run --partition 'a b'", "--partition 'a b': a partition name is"},
      {"--slurm --dry-run --suites nosuch", "--suites names 'nosuch', which the plan does not have"},
  };
  for (const auto& [args, message] : cases) {
    const auto r = run(base + args);
    EXPECT_EQ(r.status, 2) << args << ":\n" << r.out;
    EXPECT_NE(r.out.find(message), std::string::npos) << args << ":\n" << r.out;
    EXPECT_FALSE(fs::exists(out)) << args << " left " << out;
  }
  // no sbatch on PATH: said so, with the way out
  const std::string saved = std::getenv("PATH") != nullptr ? std::getenv("PATH") : "";
  ::setenv("PATH", "/nonexistent", 1);
  const auto r = run(base + "--slurm");
  ::setenv("PATH", saved.c_str(), 1);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("uap experiments: sbatch not found on PATH"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--dry-run writes the job scripts"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
}

// --dry-run: the two scripts with absolute paths, the commands to submit them, nothing submitted.
TEST(ExperimentsCli, SlurmDryRunWritesTheScriptsAndPrintsTheCommands) {
  const fs::path plan = fs::path(UAP_REPO_ROOT) / "scenarios/experiments/paper.yaml";
  const fs::path out = fs::temp_directory_path() / ("uap_slurm_dry_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string rel_out = "uap_slurm_dry_" + std::to_string(::getpid());
  // run from the temporary folder: the relative plan and DIR become absolute in the scripts
  const std::string cmd = "cd " + fs::temp_directory_path().string() + " && " + std::string(UAP_BINARY) + " experiments " +
                          fs::relative(plan, fs::temp_directory_path()).string() + " --quick --jobs 2 --out " + rel_out +
                          " --slurm --dry-run --array-size 3 --time 02:00:00 --partition batch --suites generated 2>&1";
  std::string text;
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::array<char, 4096> buf{};
  for (std::size_t n; (n = fread(buf.data(), 1, buf.size(), p)) > 0;) text.append(buf.data(), n);
  ASSERT_EQ(pclose(p), 0) << text;
  const std::string array = read_file(out / "slurm/experiments.sbatch");
  const std::string merge = read_file(out / "slurm/merge.sbatch");
  EXPECT_NE(array.find("#SBATCH --array=1-3\n"), std::string::npos) << array;
  EXPECT_NE(array.find("#SBATCH --partition=batch\n#SBATCH --time=02:00:00\n"), std::string::npos) << array;
  EXPECT_NE(array.find("#SBATCH --cpus-per-task=2\n"), std::string::npos) << array;
  EXPECT_NE(array.find("#SBATCH --output=" + out.string() + "/slurm/shard-%A_%a.log\n"), std::string::npos) << array;
  EXPECT_NE(array.find(fs::canonical(UAP_BINARY).string() + " experiments " + plan.lexically_normal().string() + " --out " +
                       out.string() + " --quick --jobs 2 --suites generated --shard \"${SLURM_ARRAY_TASK_ID}/3\"\n"),
            std::string::npos)
      << array;
  EXPECT_NE(merge.find(" --out " + out.string() + " --quick --jobs 2 --suites generated\n"), std::string::npos) << merge;
  EXPECT_EQ(merge.find("--shard"), std::string::npos) << merge;
  EXPECT_NE(text.find("dry run, nothing submitted"), std::string::npos) << text;
  EXPECT_NE(text.find("array=$(sbatch --parsable " + out.string() + "/slurm/experiments.sbatch)"), std::string::npos) << text;
  EXPECT_NE(text.find("sbatch --parsable \"--dependency=afterok:${array%%;*}\" " + out.string() + "/slurm/merge.sbatch"),
            std::string::npos)
      << text;
  EXPECT_FALSE(fs::exists(out / "cells-quick")) << "a dry run computes nothing";
  // without --array-size: one task per cell group of the quick plan
  fs::remove_all(out);
  const auto d = run("experiments " + plan.string() + " --quick --out " + out.string() + " --slurm --dry-run");
  ASSERT_EQ(d.status, 0) << d.out;
  const uap::experiments::ExperimentPlan loaded = uap::experiments::load_experiment_plan(plan);
  const int groups = uap::experiments::experiment_group_count(loaded, true);
  EXPECT_GT(groups, 1);
  EXPECT_NE(read_file(out / "slurm/experiments.sbatch").find("#SBATCH --array=1-" + std::to_string(groups) + "\n"),
            std::string::npos);
  fs::remove_all(out);
}

}  // namespace
