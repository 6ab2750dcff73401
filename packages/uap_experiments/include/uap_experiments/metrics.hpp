// Per-scenario results and their summary (SR, SR incl. late, CR, off-road rate, timeout rate, AS,
// planning time per step) with their intervals (Wilson; bootstrap), the paired McNemar test of two
// cells, CSV / JSON / Markdown writers and the CSV reader merge uses.
#pragma once

#include "uap_core/atomic_file.hpp"

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace uap::experiments {

/// One scenario x method x planner x perception run (one row of results.csv).
struct ScenarioResult {
  std::string scenario;      ///< benchmarkID
  std::string file;          ///< the scenario file name (no folder)
  std::string method;
  std::string planner;
  std::string perception;
  std::string outcome;       ///< success | late | collision | off_road | timeout | error
  int outcome_step = -1;
  int collision_obstacle = -1;
  double time_to_goal_s = -1.0;
  double mean_speed_mps = 0.0;
  int steps = 0;             ///< planned steps
  double plan_ms_mean = 0.0;
  double plan_ms_max = 0.0;
  double mean_abs_jerk_mps3 = 0.0;            ///< mean |da/dt| of the driven speed profile
  double mean_abs_steering_rate_radps = 0.0;  ///< mean |d atan(L kappa)/dt| of the driven states
  int fallback_steps = 0;                     ///< planned steps whose plan came back with status fallback
  std::string fallback_reasons;               ///< "reason:count;..." of those steps (e.g. nlp_failed:2)
  std::string error;         ///< why the run failed (outcome "error" or "skipped")
  int planning_problem = -1; ///< the planning problem's id (-1 in rows written before it was recorded)
  /// Why a run did not succeed (SimulationResult::failure_cause): never_reached, orientation,
  /// velocity, missed_in_time (timeouts); rear_ended, hit_while_standing, ego_at_fault
  /// (collisions); off_road; late. Empty for successes.
  std::string failure_cause;
  double goal_distance_m = -1.0;  ///< closest distance of the ego's centre to a goal area (not success; -1 = none)
  std::string goal_failed;        ///< the goal conditions that failed at the closest step ("time", "orientation", ...)
  std::string note;               ///< what the set-up changed (obstacles dropped as copies of the ego, start tolerance)
};

/// Planning time of one step (one row of steps.csv): what the p99 is computed from.
struct StepTime {
  std::string scenario;
  std::string method;
  std::string planner;
  std::string perception;
  int step = 0;
  double plan_ms = 0.0;
};

/// Summary of one method x planner x perception group.
struct Summary {
  std::string method;
  std::string planner;
  std::string perception;
  int n = 0;                 ///< runs with an outcome (errors and skipped excluded)
  int errors = 0;
  int skipped = 0;           ///< scenarios the method cannot run (no planning problem, no route)
  int success = 0, late = 0, collision = 0, off_road = 0, timeout = 0;
  double sr = 0.0;           ///< success / n
  double sr_incl_late = 0.0; ///< (success + late) / n, the paper framework's SR
  double cr = 0.0;           ///< (collision + off_road) / n
  double collision_rate = 0.0;  ///< collision / n
  double off_road_rate = 0.0;
  double timeout_rate = 0.0;
  double as_mps = 0.0;       ///< mean over runs of the mean ego speed
  double sr_ci95_lo = 0.0, sr_ci95_hi = 0.0;  ///< Wilson 95 % interval of SR
  double cr_ci95_lo = 0.0, cr_ci95_hi = 0.0;
  double plan_ms_mean = 0.0; ///< over all planned steps
  double plan_ms_p99 = 0.0;  ///< over all planned steps (nearest rank)
  double mean_time_to_goal_s = 0.0;  ///< over success + late runs
  double mean_abs_jerk_mps3 = 0.0;            ///< mean over runs
  double mean_abs_steering_rate_radps = 0.0;  ///< mean over runs
  double fallback_rate = 0.0;                 ///< fallback steps / planned steps, over all runs
  std::string fallback_reasons;               ///< "reason:count;..." over all runs
  std::string failure_causes;                 ///< "cause:count;..." over the runs that did not succeed
};

/// "reason:count;..." (the fallback_reasons fields) to and from counts by reason. A reason may
/// itself contain ':' (the count follows the last one).
[[nodiscard]] std::string encode_counts(const std::map<std::string, int>& counts);
void add_counts(const std::string& encoded, std::map<std::string, int>& counts);

/// Groups by (method, planner, perception) in first-appearance order and summarises each.
[[nodiscard]] std::vector<Summary> summarize(const std::vector<ScenarioResult>& results,
                                             const std::vector<StepTime>& steps);

// The rates and their intervals, in one place. SR = success / n, CR = (collision + off_road) / n,
// AS = mean over runs of the mean speed, over the runs with an outcome (errors and skipped runs
// excluded). Two intervals are printed: `summary.md` / `summary.json` (uap evaluate, merge-results)
// give the Wilson 95 % score interval of SR and CR; the experiment tables (Tables 2-7, uap
// experiments) give percentile-bootstrap 95 % intervals of SR, CR and AS over scenarios.

/// Does the run count towards the rates (not an error, not skipped)?
[[nodiscard]] bool has_outcome(const ScenarioResult& r);
/// Outcomes that count as SR's successes / as CR's crashes (collision, off_road).
[[nodiscard]] bool counts_as_success(const std::string& outcome);
[[nodiscard]] bool counts_as_crash(const std::string& outcome);

/// Wilson score interval for k successes of n at 95 %.
void wilson_interval(int k, int n, double& lo, double& hi);

/// A cell's figures: SR, CR and AS with 95 % bootstrap intervals over scenarios, and the mean
/// planning cycle.
struct CellFigures {
  int n = 0;
  double sr = 0.0, sr_lo = 0.0, sr_hi = 0.0;
  double cr = 0.0, cr_lo = 0.0, cr_hi = 0.0;
  double as_mps = 0.0, as_lo = 0.0, as_hi = 0.0;
  double plan_ms_mean = 0.0;
};

/// Percentile bootstrap (resampling scenarios with replacement, fixed seed) of a cell's results.
[[nodiscard]] CellFigures cell_figures(const std::vector<ScenarioResult>& results, int samples,
                                       std::uint64_t seed);


/// Exact two-sided McNemar test on success: with b scenarios where only A succeeds and c where
/// only B does, p = min(1, 2 P(X <= min(b, c))) for X ~ Binomial(b + c, 1/2); 1 when b + c = 0.
[[nodiscard]] double mcnemar_exact_p(int only_a, int only_b);

/// Two cells compared on the scenarios both ran (paired by file and planning problem, runs with
/// an outcome only).
struct PairedSuccess {
  int pairs = 0;   ///< scenarios in both cells
  int only_a = 0;  ///< of them, A succeeds and B does not
  int only_b = 0;  ///< B succeeds and A does not
  double p = 1.0;  ///< mcnemar_exact_p(only_a, only_b)
};
[[nodiscard]] PairedSuccess paired_success(const std::vector<ScenarioResult>& a, const std::vector<ScenarioResult>& b);
/// The sentence above every table of paired tests (summary.md and the experiment tables).
inline constexpr const char* kPairedTestsNote =
    "Paired on the same scenarios (McNemar exact on success; only = scenarios where only that one succeeds; * = p < "
    "0.05):";

/// Rows sorted by (method, planner, perception, file): the canonical order of every output.
void sort_results(std::vector<ScenarioResult>& results);
void sort_steps(std::vector<StepTime>& steps);

void write_results_csv(std::ostream& out, const std::vector<ScenarioResult>& results);
void write_steps_csv(std::ostream& out, const std::vector<StepTime>& steps);
/// Throws std::runtime_error naming the file and line.
[[nodiscard]] std::vector<ScenarioResult> read_results_csv(const std::filesystem::path& file);
[[nodiscard]] std::vector<StepTime> read_steps_csv(const std::filesystem::path& file);

[[nodiscard]] nlohmann::json summary_json(const std::vector<Summary>& summaries);
/// With `results` (the rows summarised), also the paired McNemar tests of the groups (every pair
/// when there are at most 6 groups, else each against the first).
void write_summary_markdown(std::ostream& out, const std::vector<Summary>& summaries,
                            const std::vector<ScenarioResult>& results = {});
/// The per-failure-cause table: one row per group, one column per cause (timeouts: never reached,
/// orientation, velocity, missed in time; collisions: rear-ended, hit while standing, ego at
/// fault; off-road; late), counts over n.
void write_failure_table_markdown(std::ostream& out, const std::vector<Summary>& summaries);

/// Writes results.csv, steps.csv, summary.json and summary.md into `dir` (each atomically) and
/// returns the summaries.
std::vector<Summary> write_result_dir(const std::filesystem::path& dir, std::vector<ScenarioResult> results,
                                      std::vector<StepTime> steps);
/// Reads results.csv and steps.csv of a result folder (a shard). Throws std::runtime_error.
void read_result_dir(const std::filesystem::path& dir, std::vector<ScenarioResult>& results,
                     std::vector<StepTime>& steps);

/// The product's one atomic writer (temporary file + rename), used by every uap_sim output.
using core::write_file_atomically;

}  // namespace uap::experiments
