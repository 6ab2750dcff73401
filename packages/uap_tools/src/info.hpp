// `uap info`: one summary per scenario file (counts, goal kinds, route), as a table or JSON.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace uap::tools {

struct ProblemRoute {
  int planning_problem_id = -1;
  bool found = false;
  double length_m = 0.0;
  int lanelets = 0;
};

struct ScenarioSummary {
  std::string file;
  std::string id;
  std::string version;
  double dt = 0.0;
  std::size_t lanelets = 0;
  std::size_t dynamic_obstacles = 0;
  std::size_t static_obstacles = 0;
  std::size_t planning_problems = 0;
  std::vector<std::string> goal_kinds;
  std::vector<ProblemRoute> routes;

  /// True when every planning problem has a route (false without planning problems).
  [[nodiscard]] bool route_found() const;
  /// Length of the first planning problem's route, when found.
  [[nodiscard]] std::optional<double> route_length_m() const;
};

/// Reads and routes one file; throws uap::scenario::ScenarioError on bad input.
[[nodiscard]] ScenarioSummary summarize(const std::filesystem::path& file);

/// The stable JSON form (keys documented in docs/cli.md).
[[nodiscard]] nlohmann::json to_json(const ScenarioSummary& s);

/// A fixed-width table, one row per file.
void print_table(std::ostream& out, const std::vector<ScenarioSummary>& rows);

}  // namespace uap::tools
