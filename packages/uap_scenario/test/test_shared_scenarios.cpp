// Every shared real CommonRoad file: it loads, its counts match INDEX.tsv, its planning problems
// route, and it survives read -> write (2020a) -> read unchanged. Skipped without the folder.
#include "scenario_equal.hpp"
#include "uap_scenario/goal.hpp"
#include "uap_scenario/io.hpp"
#include "uap_scenario/routing.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

namespace uap::scenario {
namespace {

namespace fs = std::filesystem;
const fs::path kShared = UAP_SHARED_SCENARIOS;

std::vector<fs::path> shared_files() {
  std::vector<fs::path> files;
  if (!fs::is_directory(kShared)) return files;
  for (const auto& e : fs::directory_iterator(kShared)) {
    if (e.path().extension() == ".xml") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// INDEX.tsv: file name -> column name -> value.
std::map<std::string, std::map<std::string, std::string>> read_index() {
  std::map<std::string, std::map<std::string, std::string>> rows;
  std::ifstream in(kShared / "INDEX.tsv");
  std::string line;
  std::vector<std::string> header;
  const auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    for (std::string f; std::getline(ss, f, '\t');) out.push_back(f);
    return out;
  };
  if (!std::getline(in, line)) return rows;
  header = split(line);
  while (std::getline(in, line)) {
    const auto f = split(line);
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size() && i < f.size(); ++i) row[header[i]] = f[i];
    rows[row["file"]] = row;
  }
  return rows;
}

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ",") + s;
  return out;
}

TEST(SharedScenarios, EveryFileLoadsMatchesIndexAndRoutes) {
  const auto files = shared_files();
  if (files.empty()) GTEST_SKIP() << "no shared scenarios at " << kShared;
  const auto index = read_index();
  ASSERT_FALSE(index.empty()) << "INDEX.tsv missing or empty";
  int loaded = 0;
  int problems = 0;
  int routed = 0;
  for (const fs::path& f : files) {
    const std::string name = f.filename().string();
    SCOPED_TRACE(name);
    Scenario sc;
    try {
      sc = read_scenario(f);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "load error: " << e.what();
      continue;
    }
    ++loaded;
    const auto it = index.find(name);
    if (it == index.end()) {
      ADD_FAILURE() << "not listed in INDEX.tsv";
      continue;
    }
    const auto& row = it->second;
    EXPECT_EQ(sc.version, row.at("commonRoadVersion"));
    EXPECT_DOUBLE_EQ(sc.dt, std::stod(row.at("timeStepSize")));
    EXPECT_EQ(sc.lanelets.size(), std::stoul(row.at("n_lanelets")));
    // INDEX counts dynamicObstacle elements plus, before 2020a, <obstacle role=dynamic>: the
    // same as our dynamic role. environment / phantom obstacles are counted in neither column.
    EXPECT_EQ(sc.count(ObstacleRole::dynamic_obstacle), std::stoul(row.at("n_dynamic_obstacles")));
    EXPECT_EQ(sc.count(ObstacleRole::static_obstacle), std::stoul(row.at("n_static_obstacles")));
    EXPECT_EQ(sc.planning_problems.size(), std::stoul(row.at("n_planning_problems")));
    const std::string kinds = row.at("goal_kinds");
    EXPECT_EQ(join(goal_kinds(sc)), kinds == "-" ? "" : kinds);
    std::size_t occupancy_only = 0;
    for (const Obstacle& o : sc.obstacles) {
      if (o.role == ObstacleRole::dynamic_obstacle && o.trajectory.empty() && !o.occupancy_set.empty()) {
        ++occupancy_only;
      }
    }
    EXPECT_EQ(occupancy_only, std::stoul(row.at("n_dyn_occupancy_only")));
    if (!sc.lanelets.empty()) {
      EXPECT_GT(drivable_area(sc).area(), 0.0);
    }
    for (const PlanningProblem& pp : sc.planning_problems) {
      ++problems;
      // Every planning problem of the real suite routes and its goal builds: a failure here is a
      // failure of the product on public data, not a note.
      try {
        (void)planning_goal(sc, pp);
      } catch (const std::exception& e) {
        ADD_FAILURE() << "goal of planning problem " << pp.id << ": " << e.what();
      }
      const auto route = find_route(sc, pp);
      // The one documented exception: its initial state lies 59 m from every lanelet (the closed
      // loop skips it as an impossible start, docs/results.md).
      const bool documented = name == "DEU_TestIntersectionInteract-3_1_T-1.xml";
      if (!route) {
        if (!documented) ADD_FAILURE() << "no route: planning problem " << pp.id;
        continue;
      }
      ++routed;
      EXPECT_FALSE(route->lanelets.empty());
      EXPECT_GE(route->center_line.size(), 2u);
      EXPECT_NO_THROW((void)reference_path(*route));
    }
  }
  std::cout << "shared scenarios: " << loaded << " of " << files.size() << " loaded; " << routed << " of "
            << problems << " planning problems routed\n";
  EXPECT_EQ(loaded, static_cast<int>(files.size()));
}

TEST(SharedScenarios, RoundTripThroughTheWriter) {
  const auto files = shared_files();
  if (files.empty()) GTEST_SKIP() << "no shared scenarios at " << kShared;
  int same = 0;
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.filename().string());
    try {
      const Scenario a = read_scenario(f);
      const std::string xml = write_scenario_string(a);
      const Scenario b = read_scenario_string(xml, f.filename().string() + " (rewritten)");
      EXPECT_EQ(b.version, "2020a");
      const auto eq = testing::equal(a, b);
      EXPECT_TRUE(eq);
      if (eq) ++same;
    } catch (const std::exception& e) {
      ADD_FAILURE() << e.what();
    }
  }
  std::cout << "round trip: " << same << " of " << files.size() << " files identical after read -> write -> read\n";
}

}  // namespace
}  // namespace uap::scenario
