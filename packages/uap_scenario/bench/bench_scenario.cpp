// Benchmarks: reading the largest shared CommonRoad file (target < 30 ms), writing it, and
// routing the planning problems of the shared files with the most lanelets.
#include "uap_scenario/io.hpp"
#include "uap_scenario/routing.hpp"

#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

namespace fs = std::filesystem;
using namespace uap::scenario;

std::vector<fs::path> shared_files() {
  std::vector<fs::path> out;
  const fs::path dir = UAP_SHARED_SCENARIOS;
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".xml") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

fs::path largest_file() {
  fs::path best;
  std::uintmax_t size = 0;
  for (const fs::path& p : shared_files()) {
    if (fs::file_size(p) > size) {
      size = fs::file_size(p);
      best = p;
    }
  }
  return best;
}

// A stand-in when the shared folder is absent: 200 lanelets in a row, 50 obstacles of 100 states.
Scenario synthetic() {
  Scenario sc;
  sc.benchmark_id = "ZAM_Bench-1_1_T-1";
  for (int i = 0; i < 200; ++i) {
    Lanelet l;
    l.id = i + 1;
    for (int k = 0; k <= 10; ++k) {
      l.left_bound.emplace_back(10.0 * i + k, 3.5);
      l.right_bound.emplace_back(10.0 * i + k, 0.0);
    }
    if (i > 0) l.predecessors.push_back(i);
    if (i < 199) l.successors.push_back(i + 2);
    sc.lanelets[l.id] = l;
  }
  for (int o = 0; o < 50; ++o) {
    Obstacle ob;
    ob.id = 1000 + o;
    ob.shape = Rectangle{4.5, 1.8, 0.0, Vec2::Zero()};
    ob.initial_state = ObstacleState{};
    for (int t = 1; t <= 100; ++t) {
      ObstacleState s;
      s.time_step = t;
      s.position = Vec2(t + o * 5.0, 1.75);
      s.velocity = 10.0;
      ob.trajectory.push_back(s);
    }
    sc.obstacles.push_back(ob);
  }
  PlanningProblem pp;
  pp.id = 5000;
  pp.initial_state.position = Vec2(1, 1.75);
  GoalState g;
  g.time_step = {0, 100};
  g.position = GoalPosition{{}, {200}};
  pp.goals.push_back(g);
  sc.planning_problems.push_back(pp);
  return sc;
}

void BM_ReadLargestSharedScenario(benchmark::State& state) {
  const fs::path file = largest_file();
  std::string xml;
  std::string name = "synthetic";
  if (file.empty()) {
    xml = write_scenario_string(synthetic());
  } else {
    std::ifstream in(file);
    std::stringstream ss;
    ss << in.rdbuf();
    xml = ss.str();
    name = file.filename().string();
  }
  for (auto _ : state) {
    Scenario sc = read_scenario_string(xml, name);
    benchmark::DoNotOptimize(sc);
  }
  state.SetLabel(name + " (" + std::to_string(xml.size() / 1024) + " KiB)");
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(xml.size()));
}
BENCHMARK(BM_ReadLargestSharedScenario)->Unit(benchmark::kMillisecond);

void BM_ReadFileLargestSharedScenario(benchmark::State& state) {
  const fs::path file = largest_file();
  if (file.empty()) {
    state.SkipWithError("no shared scenarios");
    return;
  }
  for (auto _ : state) {
    Scenario sc = read_scenario(file);
    benchmark::DoNotOptimize(sc);
  }
  state.SetLabel(file.filename().string());
}
BENCHMARK(BM_ReadFileLargestSharedScenario)->Unit(benchmark::kMillisecond);

void BM_WriteLargestSharedScenario(benchmark::State& state) {
  const fs::path file = largest_file();
  const Scenario sc = file.empty() ? synthetic() : read_scenario(file);
  for (auto _ : state) {
    std::string xml = write_scenario_string(sc);
    benchmark::DoNotOptimize(xml);
  }
}
BENCHMARK(BM_WriteLargestSharedScenario)->Unit(benchmark::kMillisecond);

// Routing every planning problem of the scenario with the most lanelets (a 368-lanelet city map
// with a time-only goal in the shared set: the longest-chain search) and of the largest file.
void BM_RouteProblems(benchmark::State& state, bool most_lanelets) {
  Scenario sc = synthetic();
  if (most_lanelets) {
    for (const fs::path& p : shared_files()) {
      Scenario s = read_scenario(p);
      if (s.lanelets.size() > sc.lanelets.size() && !s.planning_problems.empty()) sc = std::move(s);
    }
  } else if (const fs::path f = largest_file(); !f.empty()) {
    sc = read_scenario(f);
  }
  std::size_t routed = 0;
  for (auto _ : state) {
    for (const PlanningProblem& pp : sc.planning_problems) {
      const auto r = find_route(sc, pp);
      routed += r.has_value();
      benchmark::DoNotOptimize(r);
    }
  }
  state.SetLabel(sc.benchmark_id + ": " + std::to_string(sc.lanelets.size()) + " lanelets, " +
                 std::to_string(sc.planning_problems.size()) + " problems");
}
BENCHMARK_CAPTURE(BM_RouteProblems, most_lanelets, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RouteProblems, largest_file, false)->Unit(benchmark::kMillisecond);

void BM_LaneletsAt(benchmark::State& state) {
  const fs::path f = largest_file();
  const Scenario sc = f.empty() ? synthetic() : read_scenario(f);
  const Vec2 p = sc.planning_problems.empty() ? Vec2(0, 0) : sc.planning_problems.front().initial_state.position;
  for (auto _ : state) benchmark::DoNotOptimize(lanelets_at(sc, p));
}
BENCHMARK(BM_LaneletsAt)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
