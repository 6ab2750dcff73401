// The evaluation harness (`uap evaluate`): scenarios x methods x planner x perception, spread over
// worker processes, deterministic shards, a progress bar with ETA.
#pragma once

#include "uap_core/progress.hpp"  // the harness's progress bar (core::ProgressBar), used by callers too
#include "uap_scenario/model.hpp"
#include "uap_sim/methods.hpp"
#include "uap_experiments/metrics.hpp"
#include "uap_sim/perception.hpp"
#include "uap_sim/prediction_memo.hpp"
#include "uap_sim/simulator.hpp"

#include <filesystem>
#include <map>
#include <iosfwd>
#include <chrono>
#include <string>
#include <vector>

namespace uap::experiments {

/// A folder (every `*.xml` that is not a `*.solution.xml`, sorted by name), one scenario file
/// (`*.xml`, or a file whose first character is `<`) or a list file (one path per line, a relative
/// one read against the list's folder, not the working directory; `#` comments). Throws
/// std::runtime_error.
[[nodiscard]] std::vector<std::filesystem::path> list_scenarios(const std::filesystem::path& dir_or_list);

/// The scenarios of one split ("train", "validation" or "test") of a generated dataset folder, as
/// its `split.json` lists them, sorted by name. Throws std::runtime_error naming `split.json` and
/// the problem (unreadable, not JSON, no such list, a listed file missing).
[[nodiscard]] std::vector<std::filesystem::path> split_scenarios(const std::filesystem::path& folder,
                                                                 const std::string& split);

/// The i-th (1-based) of n disjoint parts: every n-th scenario starting at i-1. Throws
/// std::invalid_argument unless 1 <= i <= n.
[[nodiscard]] std::vector<std::filesystem::path> shard(const std::vector<std::filesystem::path>& all, int i, int n);

/// Parses "i/n". Throws std::invalid_argument.
void parse_shard(const std::string& text, int& i, int& n);

/// One method with one planner ("" = the method's own).
struct EvaluationRun {
  std::string method;
  std::string planner;
};

struct EvaluationRequest {
  std::vector<std::filesystem::path> scenarios;
  std::vector<std::string> methods;
  std::string planner;               ///< "" = each method's own
  /// When not empty: these (method, planner) runs instead of every method with `planner`.
  std::vector<EvaluationRun> runs;
  /// Runs of a scenario whose methods have the same predictor share its predictions (one worker
  /// runs every run of a scenario, with a PredictionMemo). Results are the same either way.
  bool share_predictions = true;
  std::string perception = "ideal";
  int jobs = 1;                      ///< worker processes
  std::filesystem::path methods_file;  ///< "" = MethodRegistry::default_file()
  bool progress = true;              ///< progress bar with ETA on `progress_out`
  int planning_problem = -1;         ///< -1: every planning problem of each file as its own row
  /// Parameters added to every method's (e.g. {"lattice", "paper"}: the sampling planner's preset).
  std::map<std::string, std::string> method_params;
  /// When not empty: each run's driven trajectory as a CommonRoad solution file here
  /// (<benchmark id>_<planning problem>_<method>_<planner>.solution.xml).
  std::filesystem::path solutions_dir;
};

struct EvaluationOutput {
  std::vector<ScenarioResult> results;  ///< canonical order (sort_results)
  std::vector<StepTime> steps;
};

/// Runs one scenario file with one method. Failures to load or instantiate become outcome "error".
/// `record_plans_every` > 0 keeps plans and predictions in `full` for renders (SimulationConfig).
/// `memo`: predictions shared with the other runs of this scenario (see prediction_memo.hpp); the
/// caller clears it before the next scenario. `planning_problem`: the problem's id, -1 = the first.
[[nodiscard]] ScenarioResult evaluate_one(const std::filesystem::path& file, const sim::MethodSpec& method,
                                          const std::string& planner, const sim::PerceptionConfig& perception,
                                          std::vector<StepTime>* steps = nullptr,
                                          sim::SimulationResult* full = nullptr, const sim::StepObserver& observer = {},
                                          int record_plans_every = 0, sim::PredictionMemo* memo = nullptr,
                                          int planning_problem = -1);

/// Every planning problem of a file as its own row (one row "skipped" when it has none); with
/// `planning_problem` >= 0 only that one (an error row when the file does not hold it).
[[nodiscard]] std::vector<ScenarioResult> evaluate_file(const std::filesystem::path& file, const sim::MethodSpec& method,
                                                        const std::string& planner, const sim::PerceptionConfig& perception,
                                                        std::vector<StepTime>* steps = nullptr,
                                                        sim::PredictionMemo* memo = nullptr, int planning_problem = -1,
                                                        const std::filesystem::path& solutions_dir = {});

/// Files that an earlier file (in the given order) already holds: the same benchmark ID, the same
/// planning problems' initial states and the same obstacle count, i.e. the same scenario in several
/// format versions, counts once; distinct scenarios sharing an ID (the OSC files) are kept. Returns the kept files; `dropped` gets "file: duplicate of
/// file" lines. A file that cannot be read is kept (its run reports the error).
[[nodiscard]] std::vector<std::filesystem::path> drop_duplicate_benchmarks(const std::vector<std::filesystem::path>& files,
                                                                           std::vector<std::string>* dropped);

/// Runs everything; with jobs > 1 forks that many worker processes, each taking whole scenarios
/// (every run of a scenario in one worker). Throws std::runtime_error on bad input (unknown method
/// or preset, unreadable methods file).
[[nodiscard]] EvaluationOutput evaluate(const EvaluationRequest& request, std::ostream& progress_out);

/// Noise seed of a scenario: the preset's seed mixed with a hash of the benchmark id, so the same
/// scenario sees the same noise whatever shard or worker runs it.
[[nodiscard]] std::uint64_t scenario_seed(std::uint64_t base, const std::string& benchmark_id);

}  // namespace uap::experiments
