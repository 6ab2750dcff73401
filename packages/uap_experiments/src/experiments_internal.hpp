// What the experiment runner's translation units share (plan.cpp, tables.cpp, runner.cpp): path
// and number helpers and the table writers. Private to uap_experiments.
#pragma once

#include "uap_experiments/experiments.hpp"

#include <filesystem>
#include <iosfwd>
#include <map>
#include <string>
#include <vector>

namespace uap::experiments::detail {

/// A path of the plan: absolute, else relative to the plan file's folder.
[[nodiscard]] std::filesystem::path relative_to(const std::filesystem::path& base_file, const std::string& p);
/// Evenly spread pick of q of the n scenarios (all when q >= n).
[[nodiscard]] std::vector<std::filesystem::path> spread(const std::vector<std::filesystem::path>& all, int q);
/// printf-formatted number; paper_cell: "–" for a figure the paper does not give (< 0).
[[nodiscard]] std::string fmt(double v, const char* f = "%.3f");
[[nodiscard]] std::string paper_cell(double v, const char* f = "%.3f");

/// tables/<name>.md and .csv (tables-quick/ under --quick), atomically; both are added to the report.
void save_table(const ExperimentOptions& o, const std::string& name, const std::string& md, const std::string& csv,
                ExperimentReport& report);
/// One of Tables 2-7 from its finished cells, beside the paper's figures.
void write_table(const ExperimentPlan& plan, const ExperimentTable& t, const ExperimentOptions& o,
                 const std::map<std::string, bool>& suite_present, ExperimentReport& report);
/// Table 1: CV and every model on each suite (uap eval-prediction's metrics); each suite's rows are
/// kept in prediction/<suite>.json and reused.
void write_prediction_table(const PredictionTableSpec& t, const ExperimentOptions& o,
                            const std::map<std::string, std::vector<std::filesystem::path>>& scenarios,
                            const std::map<std::string, bool>& present, std::ostream& log, ExperimentReport& report);
/// tables/timing.md and .csv: the wall time each finished cell recorded (timing.json), their sum,
/// and how many cells have no record or are not run yet.
void write_timing_table(const std::vector<ExperimentCell>& cells, const ExperimentOptions& o,
                        const std::map<std::string, bool>& present, ExperimentReport& report);

}  // namespace uap::experiments::detail
