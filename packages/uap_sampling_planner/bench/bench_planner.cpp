// Benchmarks of the sampling planner on a curved two-lane road (R = 150 m): generating and checking
// the 241 candidates (feasibility + road boundary; args: ego speed, checks.boundary_group_steps),
// and a full cycle with a SAU-like risk over 10 obstacles (arg: copy the candidates into the
// PlanResult or not). The risk is the test double of test/test_doubles.hpp (Gaussian bump per step and a
// box preliminary check), not uap_risk: the real risk benchmark lives with uap_risk.
#include "uap_sampling_planner/sampling_planner.hpp"

#include "test_doubles.hpp"

#include "uap_core/occupancy.hpp"

#include <benchmark/benchmark.h>

#include <cmath>

namespace {

using namespace uap;

struct Road {
  static constexpr double R = 150.0;
  core::ReferencePath reference = planning::testing::circle_path(R, 1.2);
  core::DrivableArea drivable;
  Road() {
    std::vector<core::Vec2> left, right;
    for (int i = 0; i <= 120; ++i) {
      const double a = 1.2 * i / 120;
      left.emplace_back((R - 5.25) * std::cos(a), (R - 5.25) * std::sin(a));
      right.emplace_back((R + 1.75) * std::cos(a), (R + 1.75) * std::sin(a));
    }
    drivable = core::DrivableArea({core::lanelet_polygon(left, right)});
  }
  [[nodiscard]] core::State ego(double v) const {
    const double a = 0.2;
    core::State s;
    s.x = R * std::cos(a);
    s.y = R * std::sin(a);
    s.yaw = a + M_PI / 2;
    s.v = v;
    s.curvature = 1.0 / R;
    return s;
  }
};

const Road& road() {
  static const Road r;
  return r;
}

void BM_GenerateAndCheck241(benchmark::State& state) {
  planning::SamplingPlannerConfig cfg;
  cfg.output.candidates = false;  // the copy into PlanResult is not part of generating and checking
  cfg.checks.boundary_group_steps = static_cast<int>(state.range(1));
  planning::SamplingPlanner planner(cfg);
  core::PlanningContext ctx;
  ctx.ego = road().ego(static_cast<double>(state.range(0)));
  ctx.reference = &road().reference;
  ctx.drivable = &road().drivable;
  double gen = 0.0, chk = 0.0;
  for (auto _ : state) {
    const core::PlanResult r = planner.plan(ctx);
    gen += r.timings.candidates_ms;
    chk += r.timings.checks_ms;
    benchmark::DoNotOptimize(r.trajectory.states.data());
  }
  state.counters["candidates"] = static_cast<double>(cfg.primary_count() + cfg.emergency_count());
  state.counters["gen_ms"] = gen / static_cast<double>(state.iterations());
  state.counters["check_ms"] = chk / static_cast<double>(state.iterations());
  state.counters["feasible"] = planner.last_details().rejections[planning::Rejection::none] +
                               planner.last_details().rejections[planning::Rejection::off_road];
}
BENCHMARK(BM_GenerateAndCheck241)->ArgNames({"v", "group"})->Args({10, 8})->Args({25, 8})->Args({10, 1})->Args({10, 4})->Args({10, 16})->Args({10, 32})->Args({25, 32})->Unit(benchmark::kMicrosecond);

void BM_FullCycleTestRisk10Obstacles(benchmark::State& state) {
  planning::SamplingPlannerConfig cfg;
  cfg.output.candidates = state.range(0) != 0;
  planning::SamplingPlanner planner(cfg);
  planning::testing::BumpRisk risk;
  // 10 cars from 27 m behind to 54 m ahead of the ego, alternating lanes (18 m apart within a
  // lane), driving along the road at 8..17 m/s (constant velocity prediction).
  std::vector<planning::testing::ObstacleSpec> obs;
  for (int i = 0; i < 10; ++i) {
    const double a = 0.2 + 0.06 * (i - 3);
    const double r = Road::R - ((i % 2) != 0 ? 3.5 : 0.0);
    obs.push_back({i, r * std::cos(a), r * std::sin(a), a + M_PI / 2, 8.0 + i, 4.5, 1.8});
  }
  const core::PredictionSet pred = planning::testing::predictions(obs, 0.0, 30);
  core::PlanningContext ctx;
  ctx.ego = road().ego(12.0);
  ctx.reference = &road().reference;
  ctx.drivable = &road().drivable;
  ctx.predictions = &pred;
  ctx.risk = &risk;
  static const core::PlanningGoal goal = core::PlanningGoal::on_path(road().reference, 150.0, 160.0, -1.75, 1.75, 10.0, 15.0);
  ctx.goal = &goal;
  double gen_ms = 0.0, check_ms = 0.0, risk_ms = 0.0;
  for (auto _ : state) {
    const core::PlanResult r = planner.plan(ctx);
    gen_ms += r.timings.candidates_ms;
    check_ms += r.timings.checks_ms;
    risk_ms += r.timings.risk_ms;
    benchmark::DoNotOptimize(r.trajectory.states.data());
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["gen_ms"] = gen_ms / n;
  state.counters["check_ms"] = check_ms / n;  // road boundary + preliminary collision checks
  state.counters["risk_cost_select_ms"] = risk_ms / n;  // prepare + C_r and the other terms + selection
  state.counters["valid"] = planner.last_details().rejections[planning::Rejection::none];
  state.counters["collision_check_failed"] = planner.last_details().rejections[planning::Rejection::collision_check];
}
BENCHMARK(BM_FullCycleTestRisk10Obstacles)->ArgName("output_candidates")->Arg(1)->Arg(0)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
