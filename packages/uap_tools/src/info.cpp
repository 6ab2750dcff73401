// `uap info`: scenario summaries.
#include "info.hpp"

#include "uap_scenario/goal.hpp"
#include "uap_scenario/io.hpp"
#include "uap_scenario/routing.hpp"

#include <algorithm>
#include <cstdio>
#include <numeric>

namespace uap::tools {

bool ScenarioSummary::route_found() const {
  return !routes.empty() && std::all_of(routes.begin(), routes.end(), [](const ProblemRoute& r) { return r.found; });
}

std::optional<double> ScenarioSummary::route_length_m() const {
  if (routes.empty() || !routes.front().found) return std::nullopt;
  return routes.front().length_m;
}

ScenarioSummary summarize(const std::filesystem::path& file) {
  const scenario::Scenario sc = scenario::read_scenario(file);
  ScenarioSummary s;
  s.file = file.string();
  s.id = sc.benchmark_id;
  s.version = sc.version;
  s.dt = sc.dt;
  s.lanelets = sc.lanelets.size();
  s.dynamic_obstacles = sc.count(scenario::ObstacleRole::dynamic_obstacle);
  s.static_obstacles = sc.count(scenario::ObstacleRole::static_obstacle);
  s.planning_problems = sc.planning_problems.size();
  s.goal_kinds = scenario::goal_kinds(sc);
  for (const auto& pp : sc.planning_problems) {
    ProblemRoute r;
    r.planning_problem_id = pp.id;
    if (const auto route = scenario::find_route(sc, pp)) {
      r.found = true;
      r.length_m = route->length_m;
      r.lanelets = static_cast<int>(route->lanelets.size());
    }
    s.routes.push_back(r);
  }
  return s;
}

nlohmann::json to_json(const ScenarioSummary& s) {
  nlohmann::json j;
  j["file"] = s.file;
  j["id"] = s.id;
  j["version"] = s.version;
  j["dt"] = s.dt;
  j["lanelets"] = s.lanelets;
  j["dynamic_obstacles"] = s.dynamic_obstacles;
  j["static_obstacles"] = s.static_obstacles;
  j["planning_problems"] = s.planning_problems;
  j["goal_kinds"] = s.goal_kinds;
  j["route_found"] = s.route_found();
  if (const auto len = s.route_length_m()) {
    j["route_length_m"] = *len;
  } else {
    j["route_length_m"] = nullptr;
  }
  nlohmann::json routes = nlohmann::json::array();
  for (const auto& r : s.routes) {
    nlohmann::json jr;
    jr["planning_problem"] = r.planning_problem_id;
    jr["found"] = r.found;
    jr["length_m"] = r.found ? nlohmann::json(r.length_m) : nlohmann::json(nullptr);
    jr["lanelets"] = r.lanelets;
    routes.push_back(jr);
  }
  j["routes"] = routes;
  return j;
}

namespace {
std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) out += sep;
    out += v[i];
  }
  return out.empty() ? "-" : out;
}
}  // namespace

void print_table(std::ostream& out, const std::vector<ScenarioSummary>& rows) {
  std::size_t id_w = 2;
  for (const auto& r : rows) id_w = std::max(id_w, r.id.size());
  char buf[512];
  std::snprintf(buf, sizeof buf, "%-*s  %-7s %5s %8s %5s %6s %3s  %-34s %-6s %9s\n", static_cast<int>(id_w), "id",
                "version", "dt", "lanelets", "dyn", "static", "pp", "goal kinds", "route", "length_m");
  out << buf;
  for (const auto& r : rows) {
    const auto len = r.route_length_m();
    char len_s[32];
    if (len) {
      std::snprintf(len_s, sizeof len_s, "%.1f", *len);
    } else {
      std::snprintf(len_s, sizeof len_s, "-");
    }
    std::string route = r.planning_problems == 0 ? "none" : (r.route_found() ? "yes" : "no");
    if (r.planning_problems > 1 && !r.route_found()) {
      const auto n = std::count_if(r.routes.begin(), r.routes.end(), [](const ProblemRoute& p) { return p.found; });
      route = std::to_string(n) + "/" + std::to_string(r.planning_problems);
    }
    std::snprintf(buf, sizeof buf, "%-*s  %-7s %5.2f %8zu %5zu %6zu %3zu  %-34s %-6s %9s\n", static_cast<int>(id_w),
                  r.id.c_str(), r.version.c_str(), r.dt, r.lanelets, r.dynamic_obstacles, r.static_obstacles,
                  r.planning_problems, join(r.goal_kinds, ",").c_str(), route.c_str(), len_s);
    out << buf;
  }
}

}  // namespace uap::tools
