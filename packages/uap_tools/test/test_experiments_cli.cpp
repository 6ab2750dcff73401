// `uap experiments scenarios/experiments/paper.yaml --quick`: every paper table as Markdown and
// CSV, with a line for every row x suite x planner x perception of the plan (issue 9's CI check).
#include "cli_run.hpp"

#include "uap_experiments/experiments.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <string>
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

}  // namespace
