// Case studies (the paper's case figures, `uap compare`): several methods in closed loop on one
// scenario, their outcomes side by side, and the pictures of speed, risk (ground truth) and risk
// (prediction) over time plus the scene with every driven path.
#pragma once

#include "uap_sim/methods.hpp"
#include "uap_experiments/metrics.hpp"
#include "uap_sim/perception.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace uap::experiments {

struct CaseRun {
  std::string label;    ///< shown in the table and the legends
  std::string method;   ///< a name from the methods file
  std::string planner;  ///< "" = the method's own
};

struct CaseRequest {
  std::filesystem::path scenario;
  std::vector<CaseRun> runs;
  std::string perception = "ideal";
  std::filesystem::path methods_file;  ///< "" = MethodRegistry::default_file()
  std::filesystem::path out;           ///< timeseries.png, scene.png, case.json, case.md
  std::string title;                   ///< "" = "<benchmark id> · <perception>"
};

struct CaseRow {
  std::string label;
  ScenarioResult result;
  double max_risk_ground_truth = -1.0;   ///< over the planned steps; -1 = not computed
  double mean_risk_ground_truth = -1.0;
  double max_risk_prediction = -1.0;
};

struct CaseReport {
  std::vector<CaseRow> rows;
  std::vector<std::filesystem::path> files;
};

/// Runs every method on the scenario and writes the pictures and tables into `out`. Throws
/// std::runtime_error naming the scenario or method on bad input (unknown method, unreadable file,
/// a run that ends in "error") before anything is written.
[[nodiscard]] CaseReport run_case(const CaseRequest& request);

/// The rows as a Markdown table (label, outcome, step, time to goal, mean speed, max / mean risk).
[[nodiscard]] std::string case_markdown(const CaseReport& report, const std::string& title);

}  // namespace uap::experiments
