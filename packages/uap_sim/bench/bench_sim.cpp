// Benchmarks: closed-loop overhead per step without the planner (20 obstacles, occlusion on), and
// scenario generation per kind.
#include "../test/scenes.hpp"
#include "uap_generator/generator.hpp"
#include "uap_sim/perception.hpp"
#include "uap_sim/simulator.hpp"

#include <benchmark/benchmark.h>

namespace {

using namespace uap;

scenario::Scenario twenty_obstacles() {
  std::vector<sim::testing::MovingObstacle> obs;
  for (int i = 0; i < 20; ++i) {
    const int lane = i % 3;
    obs.push_back({1000 + i, i % 5 == 0 ? core::ObstacleType::truck : core::ObstacleType::car, i % 5 == 0 ? 12.0 : 4.5,
                   i % 5 == 0 ? 2.5 : 1.8, 20.0 + 22.0 * (i / 3) + 7.0 * lane, 1.75 + 3.5 * lane, 20.0});
  }
  // Ego in the middle lane among them; the goal is out of reach, so the run lasts until timeout.
  return sim::testing::straight_road(3, 2000.0, obs, 121, 80.0, 5.25, 20.0, 90, 100, 1900.0, 5.25);
}

void BM_ClosedLoopStepOverhead(benchmark::State& state) {
  const auto sc = twenty_obstacles();
  sim::ClosedLoop loop(sc, 9000);
  sim::PerceptionConfig pc;
  pc.name = "occlusion";
  pc.occlusion = true;
  pc.sensor_range_m = 80;
  pc.noise_sigma_m = 0.0;
  sim::testing::ConstantVelocityPlanner planner;
  double planner_ms = 0.0;
  std::int64_t steps = 0;
  for (auto _ : state) {
    const auto r = loop.run(planner, nullptr, nullptr, pc);
    for (const double ms : r.plan_ms) planner_ms += ms;
    steps += static_cast<std::int64_t>(r.steps.size());
    benchmark::DoNotOptimize(r.outcome);
  }
  // Time per executed step; `plan_ms` (perception + the trivial planner) is reported separately.
  state.SetItemsProcessed(steps);
  state.counters["steps_per_run"] = static_cast<double>(steps) / static_cast<double>(state.iterations());
  state.counters["perceive_plan_ms_per_step"] = planner_ms / static_cast<double>(std::max<std::int64_t>(steps, 1));
}
BENCHMARK(BM_ClosedLoopStepOverhead)->Unit(benchmark::kMillisecond);

void BM_PerceptionOcclusion20(benchmark::State& state) {
  std::vector<sim::WorldObstacle> world;
  for (int i = 0; i < 20; ++i) {
    sim::WorldObstacle w;
    w.id = i;
    w.state.x = 20.0 + 22.0 * (i / 3) + 7.0 * (i % 3);
    w.state.y = 1.75 + 3.5 * (i % 3);
    w.length_m = i % 5 == 0 ? 12.0 : 4.5;
    w.width_m = i % 5 == 0 ? 2.5 : 1.8;
    world.push_back(w);
  }
  sim::PerceptionConfig pc;
  pc.occlusion = true;
  pc.sensor_range_m = 80;
  pc.noise_sigma_m = 0.2;
  sim::Perception p(pc);
  core::State ego;
  ego.x = 80.0;
  ego.y = 5.25;
  int k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(p.observe(k++, ego, world));
}
BENCHMARK(BM_PerceptionOcclusion20)->Unit(benchmark::kMicrosecond);

void BM_GenerateScenario(benchmark::State& state) {
  const auto kind = static_cast<generator::ScenarioKind>(state.range(0));
  std::uint64_t seed = 1;
  for (auto _ : state) {
    auto g = generator::generate_scenario(kind, seed++, "ZAM_UAPBench-1_1_T-1");
    benchmark::DoNotOptimize(g.scenario.obstacles.size());
  }
  state.SetLabel(std::string(generator::to_string(kind)));
}
BENCHMARK(BM_GenerateScenario)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
