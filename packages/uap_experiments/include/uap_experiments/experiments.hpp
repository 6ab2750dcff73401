// The paper's experiments as one plan (scenarios/experiments/paper.yaml): suites, tables of named
// methods with the paper's own figures, perception presets and planners; run cell by cell
// (resumable, shardable) and written as one Markdown + CSV table per paper table.
#pragma once

#include "uap_experiments/metrics.hpp"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace uap::experiments {

/// Where a suite's scenarios come from: a folder / list file, or a generated dataset's split.
struct ExperimentSuite {
  std::string name;
  std::filesystem::path scenarios;   ///< folder or list file ("" when generated)
  bool generate = false;             ///< generate `count` scenarios with `seed` into DIR/suites/<name>
  int count = 0;
  std::uint64_t seed = 0;
  std::string split;                 ///< with generate: train | validation | test | "" (all)
  bool optional = false;             ///< a missing folder skips the suite (e.g. ../shared absent)
  int quick_count = 4;               ///< scenarios of the suite under --quick (evenly spread)
  int every = 1;                     ///< every n-th scenario of the sorted list (1 = all): sample plans
};

/// The paper's figures of one row (negative = not reported).
struct PaperFigures {
  double sr = -1.0;
  double cr = -1.0;
  double as_mps = -1.0;
};

struct ExperimentRow {
  std::string label;   ///< the paper's row name, e.g. "SAU&LAU (maxR)"
  std::string method;  ///< methods.yaml entry
  PaperFigures paper;  ///< under the table's first perception preset
  std::vector<PaperFigures> paper_by_perception;  ///< one per perception (tables with several)
};

struct ExperimentTable {
  std::string name;    ///< output stem, e.g. table2
  std::string title;
  std::vector<std::string> suites;
  std::vector<std::string> planners;     ///< e.g. [sampling] or [sampling, refined]
  std::vector<std::string> perceptions;  ///< e.g. [ideal]
  std::vector<ExperimentRow> rows;
  std::string paper_suite;  ///< the suite the paper's figures are shown beside (default: the first)
  bool in_quick = true;  ///< part of --quick
};

/// Table 1: prediction metrics (uap eval-prediction) of CV and each model on some suites.
struct PredictionSuiteSpec {
  std::string suite;
  int stride_steps = 20;
  int max_samples_per_scenario = 0;  ///< 0 = no cap
};

struct PredictionTableSpec {
  std::string name = "table1";
  std::string title = "Table 1: prediction";
  std::vector<std::filesystem::path> models;  ///< model folders (relative to the plan file)
  std::vector<PredictionSuiteSpec> suites;
  /// The paper's figures by row name ("CV" or a model's name) and metric (ade, fde, nll, wade,
  /// wfde, wnll, min_ade, min_fde, min_nll), shown beside the first suite.
  std::vector<std::pair<std::string, std::vector<std::pair<std::string, double>>>> paper;
};

/// A case figure: several methods on one scenario (uap compare), the paper's Figs. 7-10.
struct ExperimentCase {
  std::string name;   ///< output folder cases/<name>
  std::string title;
  std::string suite;
  std::string scenario;  ///< benchmark id in the suite; under --quick: the suite's first scenario
  /// Instead of `scenario`: the first scenario of the suite (by name) where the cell of
  /// `succeeds` (sampling planner, the case's perception) reached the goal and every cell of
  /// `fails` did not.
  std::string succeeds;
  std::vector<std::string> fails;
  std::vector<std::string> methods;
  std::string planner = "sampling";
  std::string perception = "ideal";  ///< the preset the case runs (and selects its scenario) with
};

struct ExperimentPlan {
  std::filesystem::path file;          ///< the YAML it came from
  std::filesystem::path methods_file;  ///< "" = MethodRegistry::default_file()
  std::vector<ExperimentSuite> suites;
  std::vector<ExperimentTable> tables;
  std::optional<PredictionTableSpec> prediction;
  std::vector<ExperimentCase> cases;
  int bootstrap_samples = 1000;
  std::uint64_t bootstrap_seed = 2024;
  std::string lattice;  ///< the sampling lattice preset of every cell ("" = each method's, else the product default)
};

/// Reads and checks a plan: every table's suites, planners and perception presets exist and every
/// row's method is in the methods file. Throws std::invalid_argument naming the file, the table
/// and the entry.
[[nodiscard]] ExperimentPlan load_experiment_plan(const std::filesystem::path& file);

struct ExperimentOptions {
  std::filesystem::path out;  ///< cells/, suites/, tables/
  bool quick = false;
  int jobs = 1;
  int shard_index = 1;        ///< run the groups i, i + n, ... of experiment_groups
  int shard_count = 1;
  bool progress = true;
  bool tables_only = false;   ///< compute nothing: write the tables from the cells present
  std::vector<std::string> suites;  ///< run only these suites (empty = all); the others count as absent
};

/// One evaluation of the plan: suite x method x planner x perception.
struct ExperimentCell {
  std::string suite, method, planner, perception;
  [[nodiscard]] std::filesystem::path dir(const std::filesystem::path& out, bool quick) const;
};

/// Every distinct cell of the plan, in a fixed order (tables, rows, suites, planners, perceptions).
[[nodiscard]] std::vector<ExperimentCell> experiment_cells(const ExperimentPlan& plan);

/// Cells that share a predictor (same suite, perception and predictor_identity) form one group of
/// at most kMaxExperimentGroup cells, in the order of their first cell; a group is evaluated in
/// one go, so its runs of a scenario share the scenario's predictions, and `--shard i/n` takes
/// every n-th group. A cell without a predictor is a group of its own. Returns indices into
/// `cells`. Throws std::runtime_error when the methods file cannot be read.
inline constexpr std::size_t kMaxExperimentGroup = 8;
[[nodiscard]] std::vector<std::vector<std::size_t>> experiment_groups(const ExperimentPlan& plan,
                                                                      const std::vector<ExperimentCell>& cells);

struct ExperimentReport {
  int cells_total = 0;
  int cells_run = 0;       ///< evaluated now
  int cells_reused = 0;    ///< finished before (resumed)
  int cells_missing = 0;   ///< other shards' (not here yet)
  std::vector<std::filesystem::path> tables;  ///< the files written
  std::vector<std::filesystem::path> cases;   ///< case folders written or found finished
};

/// Runs the cells of this shard that are not finished yet (a cell is finished when its
/// results.csv exists; written atomically), then writes tables/<name>.md and .csv for every table
/// from the cells present; shard 1 also computes Table 1 (prediction/<suite>.json, reused when
/// present) and the case figures (cases/<name>/, reused when case.json exists). Throws
/// std::runtime_error on bad input.
ExperimentReport run_experiments(const ExperimentPlan& plan, const ExperimentOptions& options, std::ostream& log);

}  // namespace uap::experiments
