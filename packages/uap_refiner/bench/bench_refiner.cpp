// Refine time for a 30-step horizon with 10 obstacles (2 members x 2 modes each), warm start from a
// straight trajectory; one scene per seed so the figures cover easy and hard cycles.
#include "scenes.hpp"
#include "uap_refiner/refiner.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>
#include <vector>

namespace {

using namespace uap;

void BM_Refine30Steps10Obstacles(benchmark::State& state) {
  refiner::RefinerConfig cfg;
  cfg.ipopt_options_file = UAP_IPOPT_OPTIONS;
  const refiner::Refiner r(cfg);
  const core::ReferencePath ref = refiner::test::straight_path();
  std::mt19937 rng(42);
  std::vector<core::PredictionSet> scenes;
  for (int i = 0; i < 20; ++i) scenes.push_back(refiner::test::random_predictions(rng, 10, 30));
  const core::Trajectory warm = refiner::test::straight_warm_start(10.0, 30);
  std::size_t i = 0;
  int accepted = 0;
  int runs = 0;
  double iterations = 0.0;
  std::vector<double> ms;
  for (auto _ : state) {
    const core::PlanningContext ctx = refiner::test::context(ref, &scenes[i++ % scenes.size()], 10.0);
    const refiner::RefineResult res = r.refine(ctx, warm, 12.0);
    benchmark::DoNotOptimize(res.trajectory.states.data());
    accepted += res.accepted ? 1 : 0;
    iterations += res.iterations;
    ms.push_back(res.solve_ms);
    ++runs;
  }
  if (runs == 0) return;
  std::sort(ms.begin(), ms.end());
  const auto pct = [&](double q) { return ms[std::min(ms.size() - 1, static_cast<std::size_t>(q * ms.size()))]; };
  state.counters["accepted"] = static_cast<double>(accepted) / runs;
  state.counters["iters"] = iterations / runs;
  state.counters["p50_ms"] = pct(0.5);
  state.counters["p99_ms"] = pct(0.99);
  state.counters["max_ms"] = ms.back();
}
BENCHMARK(BM_Refine30Steps10Obstacles)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
