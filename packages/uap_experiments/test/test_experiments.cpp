// Experiment plans: validation with named errors, resumable and sharded runs giving the same
// tables, bootstrap intervals.
#include "uap_experiments/experiments.hpp"
#include "uap_sim/methods.hpp"
#include "uap_sim/prediction_memo.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

namespace fs = std::filesystem;
namespace sim = uap::sim;
namespace experiments = uap::experiments;

namespace {

fs::path methods_file() { return fs::path(UAP_REPO_ROOT) / "scenarios/experiments/methods.yaml"; }

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("uap_exp_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

fs::path write_plan(const fs::path& dir, const std::string& tables) {
  const fs::path p = dir / "plan.yaml";
  std::ofstream(p) << "experiments:\n"
                   << "  methods_file: " << methods_file().string() << "\n"
                   << "  bootstrap_samples: 200\n"
                   << "  suites:\n"
                   << "    gen: {generate: {count: 5, seed: 77}, split: '', quick_count: 3}\n"
                   << "    absent: {scenarios: does/not/exist, optional: true}\n"
                   << "  tables:\n"
                   << tables;
  return p;
}

const char* kTables =
    "    - name: t_a\n"
    "      title: Table A\n"
    "      suites: [gen]\n"
    "      rows:\n"
    "        - {label: CV, method: cv, paper: {sr: 0.732, cr: 0.260, as: 5.498}}\n"
    "        - {label: Oracle, method: oracle}\n"
    "    - name: t_b\n"
    "      suites: gen\n"
    "      perceptions: [ideal, noise_0.1]\n"
    "      rows:\n"
    "        - {label: CV, method: cv, paper: [{sr: 0.8}, {sr: 0.7}]}\n"
    "    - name: t_c\n"
    "      suites: absent\n"
    "      rows: [{label: CV, method: cv}]\n";

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Experiments, RefusesBadPlansNamingTheEntry) {
  const fs::path dir = temp_dir("bad");
  const auto refused = [&](const std::string& tables, const std::string& needle) {
    try {
      (void)experiments::load_experiment_plan(write_plan(dir, tables));
      ADD_FAILURE() << "accepted: " << tables;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  refused("    - {name: t, suites: gen, rows: [{method: no_such_method}]}\n", "tables.t.rows.no_such_method");
  refused("    - {name: t, suites: nowhere, rows: [{method: cv}]}\n", "unknown suite 'nowhere'");
  refused("    - {name: t, suites: gen, perceptions: [fog], rows: [{method: cv}]}\n", "unknown perception preset 'fog'");
  refused("    - {name: t, suites: gen, planners: [teleport], rows: [{method: cv}]}\n", "unknown planner 'teleport'");
  refused("    - {name: t, suites: gen, rows: [{method: cv, paper: {sr: .nan}}]}\n", "paper.sr");
  refused("    - {name: t, suites: gen, perceptions: [ideal, occlusion], rows: [{method: cv, paper: [{sr: 1}]}]}\n",
          "one {sr, cr, as} per perception preset");
  // cases and Table 1 (after the tables: the section follows the tables list)
  const std::string t = "    - {name: t, suites: gen, rows: [{method: cv}]}\n";
  refused(t + "  cases:\n    - {name: c, suite: nowhere, scenario: X, methods: [cv]}\n", "cases.c.suite: unknown suite 'nowhere'");
  refused(t + "  cases:\n    - {name: c, suite: gen, methods: [cv]}\n", "cases.c: needs exactly one of 'scenario' and 'select");
  refused(t + "  cases:\n    - {name: c, suite: gen, scenario: X, select: {succeeds: cv, fails: [cv]}, methods: [cv]}\n",
          "cases.c: needs exactly one");
  refused(t + "  cases:\n    - {name: c, suite: gen, scenario: X, methods: [no_such_method]}\n", "no_such_method");
  // Found by fuzz_experiment_plan: an unknown method of a case was reported against the methods
  // file only ("methods.yaml: unknown method '4 non_uap'"), not the plan and case that named it.
  const std::string plan_file = (dir / "plan.yaml").string();
  refused(t + "  cases:\n    - {name: c, suite: gen, scenario: X, methods: ['4 non_uap']}\n",
          plan_file + ": cases.c.methods: " + methods_file().string() + ": unknown method '4 non_uap'");
  refused(t + "  cases:\n    - {name: c, suite: gen, select: {succeeds: cv, fails: [nope]}, methods: [cv]}\n",
          plan_file + ": cases.c.select.fails: ");
  refused(t + "  cases:\n    - {name: c, suite: gen, scenario: X, perception: fog, methods: [cv]}\n",
          "cases.c.perception: unknown perception preset 'fog'");
  refused(t + "  prediction: {models: [nowhere], suites: [{suite: gen}]}\n", "prediction.models");
  refused(t + "  prediction: {models: [], suites: [{suite: nowhere}]}\n", "prediction.suites: unknown suite 'nowhere'");
  fs::remove_all(dir);
}

TEST(Experiments, TablesOnlyComputesNothing) {
  const fs::path dir = temp_dir("tables_only");
  const experiments::ExperimentPlan plan = experiments::load_experiment_plan(write_plan(dir, kTables));
  experiments::ExperimentOptions o;
  o.out = dir / "out";
  o.quick = true;
  o.progress = false;
  o.tables_only = true;
  std::ostringstream log;
  const experiments::ExperimentReport r = experiments::run_experiments(plan, o, log);
  EXPECT_EQ(r.cells_run, 0);
  EXPECT_FALSE(fs::exists(o.out / "cells-quick"));
  EXPECT_FALSE(fs::exists(o.out / "suites")) << "the generated suite was made";
  EXPECT_NE(read(o.out / "tables-quick/t_a.md").find("| CV | sampling | – | not run yet"), std::string::npos);
  fs::remove_all(dir);
}

TEST(Experiments, ABasedPlanOverridesOnlyWhatItNames) {
  const fs::path dir = temp_dir("based");
  (void)write_plan(dir, kTables);
  std::ofstream(dir / "sample.yaml") << "base: plan.yaml\n"
                                     << "experiments:\n"
                                     << "  bootstrap_samples: 300\n"
                                     << "  suites:\n"
                                     << "    gen: {every: 2}\n";
  const experiments::ExperimentPlan plan = experiments::load_experiment_plan(dir / "sample.yaml");
  EXPECT_EQ(plan.bootstrap_samples, 300);
  ASSERT_EQ(plan.suites.size(), 2u);
  const auto& gen = plan.suites[0].name == "gen" ? plan.suites[0] : plan.suites[1];
  EXPECT_EQ(gen.every, 2);
  EXPECT_TRUE(gen.generate);       // the base's keys of the suite stay
  EXPECT_EQ(gen.count, 5);
  EXPECT_EQ(plan.tables.size(), 3u);  // the base's tables
  EXPECT_EQ(plan.lattice, "");        // no lattice: each method's, else the product default
  std::ofstream(dir / "lattice.yaml") << "base: plan.yaml\nexperiments:\n  lattice: paper\n";
  EXPECT_EQ(experiments::load_experiment_plan(dir / "lattice.yaml").lattice, "paper");
  std::ofstream(dir / "no_lattice.yaml") << "base: plan.yaml\nexperiments:\n  lattice: spiral\n";
  try {
    (void)experiments::load_experiment_plan(dir / "no_lattice.yaml");
    ADD_FAILURE() << "lattice: spiral accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("experiments.lattice"), std::string::npos) << e.what();
  }
  // Found by fuzz_experiment_plan: `base: !aper.yaml` (a tag, so an empty name) named the folder,
  // and reading it threw a bare "basic_filebuf::underflow error" without the plan's name.
  for (const char* b : {"!aper.yaml", "''", "missing.yaml"}) {
    std::ofstream(dir / "bad_base.yaml") << "base: " << b << "\nexperiments:\n  lattice: paper\n";
    try {
      (void)experiments::load_experiment_plan(dir / "bad_base.yaml");
      ADD_FAILURE() << "base: " << b << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind((dir / "bad_base.yaml").string() + ": base: '", 0), 0u) << e.what();
      EXPECT_NE(std::string(e.what()).find("' is not a plan file in " + dir.string()), std::string::npos) << e.what();
    }
  }
  // The paper's plan pins the paper's lattice for its tables.
  EXPECT_EQ(experiments::load_experiment_plan(fs::path(UAP_REPO_ROOT) / "scenarios/experiments/paper.yaml").lattice, "paper");
  std::ofstream(dir / "bad.yaml") << "base: plan.yaml\nexperiments:\n  suites:\n    gen: {every: 0}\n";
  EXPECT_THROW((void)experiments::load_experiment_plan(dir / "bad.yaml"), std::invalid_argument);
  std::ofstream(dir / "loop.yaml") << "base: loop.yaml\nexperiments: {}\n";
  EXPECT_THROW((void)experiments::load_experiment_plan(dir / "loop.yaml"), std::invalid_argument);
  fs::remove_all(dir);
}

TEST(Experiments, EveryThinsASuiteAndSuitesSelectsSome) {
  const fs::path dir = temp_dir("every");
  (void)write_plan(dir, kTables);
  std::ofstream(dir / "sample.yaml") << "base: plan.yaml\nexperiments:\n  suites:\n    gen: {every: 2}\n";
  const experiments::ExperimentPlan plan = experiments::load_experiment_plan(dir / "sample.yaml");
  experiments::ExperimentOptions o;
  o.out = dir / "out";
  o.progress = false;
  o.suites = {"gen"};
  std::ostringstream log;
  const experiments::ExperimentReport r = experiments::run_experiments(plan, o, log);
  EXPECT_GT(r.cells_run, 0);
  // 5 generated, split '' (all 5), every 2nd: 3 runs per cell
  std::vector<experiments::ScenarioResult> rows;
  std::vector<experiments::StepTime> steps;
  experiments::read_result_dir(o.out / "cells/gen/ideal/sampling/cv", rows, steps);
  EXPECT_EQ(rows.size(), 3u);
  EXPECT_NE(log.str().find("suite absent not selected (--suites)"), std::string::npos) << log.str();
  o.suites = {"nope"};
  EXPECT_THROW((void)experiments::run_experiments(plan, o, log), std::invalid_argument);
  fs::remove_all(dir);
}

TEST(Experiments, QuickRunWritesEveryTableThenResumesAndShardsToTheSameTables) {
  const fs::path dir = temp_dir("run");
  const experiments::ExperimentPlan plan = experiments::load_experiment_plan(write_plan(dir, kTables));
  // cv·ideal, oracle·ideal, cv·noise_0.1 on gen; cv on the absent suite
  ASSERT_EQ(experiments::experiment_cells(plan).size(), 4U);
  experiments::ExperimentOptions o;
  o.out = dir / "out";
  o.quick = true;
  o.jobs = 2;
  o.progress = false;
  std::ostringstream log;
  const experiments::ExperimentReport first = experiments::run_experiments(plan, o, log);
  EXPECT_EQ(first.cells_run, 3);
  EXPECT_EQ(first.cells_reused, 0);
  EXPECT_EQ(first.cells_missing, 1);
  ASSERT_EQ(first.tables.size(), 11U);  // three tables (.md, .csv, _paired.csv) and the cells' wall times (.md, .csv)
  const std::string timing = read(o.out / "tables-quick/timing.md");
  EXPECT_NE(timing.find("| gen | cv | sampling | ideal | 3 | 2 | "), std::string::npos) << timing;
  EXPECT_NE(timing.find("| gen | oracle | sampling | ideal | 3 | 2 | "), std::string::npos) << timing;
  EXPECT_NE(timing.find("suite absent"), std::string::npos) << timing;
  EXPECT_NE(timing.find("Recorded: 3 of 4 cells"), std::string::npos) << timing;
  EXPECT_NE(read(o.out / "tables-quick/timing.csv").find("gen,cv,sampling,noise_0.1,3,2,"), std::string::npos);
  const std::string a = read(o.out / "tables-quick/t_a.md");
  EXPECT_NE(a.find("| CV | sampling | 3 | "), std::string::npos) << a;
  EXPECT_NE(a.find("| Oracle | sampling | 3 | "), std::string::npos) << a;
  EXPECT_NE(a.find("0.732"), std::string::npos);  // the paper's figure beside ours
  // Oracle against the first row (CV) on the same 3 scenarios, McNemar exact.
  EXPECT_NE(a.find("McNemar exact"), std::string::npos) << a;
  EXPECT_NE(a.find("| Oracle | sampling | CV | 3 | "), std::string::npos) << a;
  EXPECT_NE(read(o.out / "tables-quick/t_a_paired.csv").find("t_a,gen,ideal,\"Oracle\",sampling,\"CV\",sampling,3,"),
            std::string::npos);
  const std::string c = read(o.out / "tables-quick/t_c.md");
  EXPECT_NE(c.find("suite absent"), std::string::npos) << c;
  EXPECT_NE(c.find("not present"), std::string::npos) << c;
  const std::string b_csv = read(o.out / "tables-quick/t_b.csv");
  EXPECT_NE(b_csv.find("t_b,\"CV\",cv,gen,sampling,noise_0.1,3,"), std::string::npos) << b_csv;
  EXPECT_EQ(b_csv.substr(0, b_csv.find('\n')),
            "table,row,method,suite,planner,perception,n,sr,sr_lo,sr_hi,cr,cr_lo,cr_hi,as_mps,as_lo,as_hi,"
            "plan_ms_mean,paper_sr,paper_cr,paper_as");

  // resumed: nothing recomputed, the same tables
  const experiments::ExperimentReport again = experiments::run_experiments(plan, o, log);
  EXPECT_EQ(again.cells_run, 0);
  EXPECT_EQ(again.cells_reused, 3);
  EXPECT_EQ(read(o.out / "tables-quick/t_a.md"), a);
  EXPECT_EQ(read(o.out / "tables-quick/timing.md"), timing);  // the recorded times, not new ones

  // two shards into another folder give the same numbers (suites generated from the same seed)
  experiments::ExperimentOptions s = o;
  s.out = dir / "sharded";
  s.shard_count = 2;
  s.shard_index = 1;
  const experiments::ExperimentReport one = experiments::run_experiments(plan, s, log);
  EXPECT_EQ(one.cells_run, 2);     // cells 1 and 3 of 4
  EXPECT_EQ(one.cells_missing, 2);  // the other shard's and the absent suite's
  EXPECT_NE(read(s.out / "tables-quick/t_a.md").find("| Oracle | sampling | – | not run yet"), std::string::npos);
  EXPECT_NE(read(s.out / "tables-quick/timing.md").find("not run yet: 1."), std::string::npos);
  s.shard_index = 2;
  EXPECT_EQ(experiments::run_experiments(plan, s, log).cells_run, 1);
  const auto plan_ms_free = [](std::string t) {
    // the plan-time column is a measured time, not a result: blank it before comparing
    std::string out;
    std::istringstream in(t);
    for (std::string line; std::getline(in, line);) {
      int bars = 0;
      std::string kept;
      for (char ch : line) {
        if (ch == '|') ++bars;
        if (bars != 7 || ch == '|') kept += ch;
      }
      out += kept + "\n";
    }
    return out;
  };
  EXPECT_EQ(plan_ms_free(read(s.out / "tables-quick/t_a.md")), plan_ms_free(a));
  fs::remove_all(dir);
}

TEST(Experiments, BootstrapIntervalsBracketTheFigures) {
  std::vector<experiments::ScenarioResult> rs;
  for (int i = 0; i < 40; ++i) {
    experiments::ScenarioResult r;
    r.outcome = i < 30 ? "success" : (i < 36 ? "collision" : "timeout");
    r.mean_speed_mps = 5.0 + 0.1 * i;
    r.steps = 10;
    r.plan_ms_mean = 2.0;
    rs.push_back(r);
  }
  experiments::ScenarioResult err;
  err.outcome = "error";
  rs.push_back(err);  // excluded from n
  const experiments::CellFigures f = experiments::cell_figures(rs, 1000, 7);
  EXPECT_EQ(f.n, 40);
  EXPECT_DOUBLE_EQ(f.sr, 0.75);
  EXPECT_DOUBLE_EQ(f.cr, 0.15);
  EXPECT_NEAR(f.as_mps, 5.0 + 0.1 * 19.5, 1e-12);
  EXPECT_LT(f.sr_lo, 0.75);
  EXPECT_GT(f.sr_hi, 0.75);
  EXPECT_GT(f.sr_lo, 0.5);  // about ±0.13 for n = 40
  EXPECT_LT(f.sr_hi, 0.95);
  EXPECT_LT(f.cr_lo, 0.15);
  EXPECT_GT(f.cr_hi, 0.15);
  EXPECT_DOUBLE_EQ(f.plan_ms_mean, 2.0);
  const experiments::CellFigures g = experiments::cell_figures(rs, 1000, 7);
  EXPECT_EQ(g.sr_lo, f.sr_lo);  // the same seed gives the same interval
  EXPECT_EQ(g.sr_hi, f.sr_hi);
}

}  // namespace

TEST(Experiments, CellsSharingAPredictorAreGroupedAndEveryCellIsInOneGroup) {
  const experiments::ExperimentPlan plan =
      experiments::load_experiment_plan(fs::path(UAP_REPO_ROOT) / "scenarios/experiments/paper.yaml");
  const auto cells = experiments::experiment_cells(plan);
  const auto groups = experiments::experiment_groups(plan, cells);
  const auto reg = sim::MethodRegistry::load(plan.methods_file.empty() ? sim::MethodRegistry::default_file()
                                                                          : plan.methods_file);
  std::vector<int> seen(cells.size(), 0);
  std::size_t shared = 0;
  for (const auto& g : groups) {
    ASSERT_FALSE(g.empty());
    EXPECT_LE(g.size(), experiments::kMaxExperimentGroup);
    const auto& c0 = cells[g.front()];
    for (const std::size_t i : g) {
      ++seen[i];
      EXPECT_EQ(cells[i].suite, c0.suite);
      EXPECT_EQ(cells[i].perception, c0.perception);
      EXPECT_EQ(sim::predictor_identity(reg.spec(cells[i].method)), sim::predictor_identity(reg.spec(c0.method)));
    }
    if (g.size() > 1) shared += g.size();
  }
  for (std::size_t i = 0; i < cells.size(); ++i) EXPECT_EQ(seen[i], 1) << cells[i].method;
  EXPECT_GT(shared, cells.size() / 2) << "most cells share their predictions with another";
  const auto group_of = [&](const std::string& method, const std::string& planner) {
    for (std::size_t g = 0; g < groups.size(); ++g) {
      for (const std::size_t i : groups[g]) {
        if (cells[i].suite == "generated" && cells[i].perception == "ideal" && cells[i].method == method &&
            cells[i].planner == planner) {
          return g;
        }
      }
    }
    return groups.size();
  };
  // one model, two risk models, two planners: one group; another member count: another group
  EXPECT_EQ(group_of("sau_lau_eu_avgr", "sampling"), group_of("sau_lau_eu_maxr", "refined"));
  EXPECT_EQ(group_of("sau_lau_wr", "sampling"), group_of("sau_lau_maxr", "refined"));
  EXPECT_NE(group_of("sau_eu_maxr_mc_m2", "sampling"), group_of("sau_eu_maxr_mc_m3", "sampling"));
  EXPECT_NE(group_of("sau", "sampling"), groups.size());
}
