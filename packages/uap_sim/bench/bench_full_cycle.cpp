// A full uncertainty-aware cycle as the closed loop runs it (issue 22's target: <= 8 ms on one core):
// the method `sau_lau_eu_avgr` of scenarios/experiments/methods.yaml built by the method registry
// (the shipped ensemble, M = 5 members x K = 4 modes; comprehensive risk; the sampling planner's
// default lattice) on a two-lane curved road, 20 obstacles with 3 s of observed history; one
// iteration = NetworkPredictor::predict + SamplingPlanner::plan, one LibTorch thread.
// Counters: predict_ms, plan_ms (means over the iterations).
#include "uap_prediction/network.hpp"
#include "uap_scenario/model.hpp"
#include "uap_sim/methods.hpp"
#include "uap_sim/simulator.hpp"

#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <numbers>
#include <vector>

using namespace uap;

namespace {

constexpr double kRadius = 150.0, kLane = 3.5, kSweep = 1.6;
constexpr int kHistory = 30, kObstacles = 20;

std::vector<core::Vec2> arc(double r, int points = 160) {
  std::vector<core::Vec2> out;
  for (int i = 0; i <= points; ++i) {
    const double a = kSweep * i / points;
    out.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  return out;
}

/// Two lanes counter-clockwise around the origin (lane 1 outer, lane 2 inner), one planning problem:
/// the ego at 0.2 rad in lane 1 at 12 m/s, the goal lane 1 within 10 s.
scenario::Scenario road() {
  scenario::Scenario sc;
  sc.benchmark_id = "BENCH_FullCycle-1_1_T-1";
  sc.version = "2020a";
  sc.dt = 0.1;
  scenario::Lanelet outer, inner;
  outer.id = 1;
  outer.right_bound = arc(kRadius + 0.5 * kLane);
  outer.left_bound = arc(kRadius - 0.5 * kLane);
  outer.adjacent_left = scenario::Adjacency{2, scenario::DrivingDirection::same};
  inner.id = 2;
  inner.right_bound = outer.left_bound;
  inner.left_bound = arc(kRadius - 1.5 * kLane);
  inner.adjacent_right = scenario::Adjacency{1, scenario::DrivingDirection::same};
  sc.lanelets.emplace(1, outer);
  sc.lanelets.emplace(2, inner);
  scenario::PlanningProblem pp;
  pp.id = 1;
  pp.initial_state.position = core::Vec2(kRadius * std::cos(0.2), kRadius * std::sin(0.2));
  pp.initial_state.orientation = 0.2 + std::numbers::pi / 2;
  pp.initial_state.velocity = 12.0;
  scenario::GoalState g;
  g.time_step = {0, 100};
  g.position = scenario::GoalPosition{};
  g.position->lanelets = {1};
  pp.goals.push_back(g);
  sc.planning_problems.push_back(pp);
  return sc;
}

/// 20 cars in both lanes from 40 m behind to 100 m ahead of the ego, each with 3 s of history at
/// its own constant speed (8-14 m/s) along its lane.
std::vector<core::ObservedObstacle> traffic(int now_step) {
  std::vector<core::ObservedObstacle> out;
  for (int i = 0; i < kObstacles; ++i) {
    const double r = kRadius - (i % 2 == 0 ? 0.0 : kLane);
    const double v = 8.0 + 0.3 * i;
    const double a_now = 0.2 + (-40.0 + 7.0 * i) / r;
    core::ObservedObstacle o;
    o.id = 100 + i;
    o.type = core::ObstacleType::car;
    o.length_m = 4.5;
    o.width_m = 1.8;
    for (int k = now_step - kHistory; k <= now_step; ++k) {
      const double a = a_now - v * (now_step - k) * 0.1 / r;
      core::ObservedSample s;
      s.step = k;
      s.observed = true;
      s.state.t_s = k * 0.1;
      s.state.x = r * std::cos(a);
      s.state.y = r * std::sin(a);
      s.state.yaw = a + std::numbers::pi / 2;
      s.state.v = v;
      o.history.push_back(s);
    }
    out.push_back(std::move(o));
  }
  return out;
}

void BM_FullCycle(benchmark::State& state) {
  prediction::use_single_torch_thread();
  const scenario::Scenario sc = road();
  const sim::MethodRegistry registry = sim::MethodRegistry::load(sim::MethodRegistry::default_file());
  sim::MethodInstance m = sim::instantiate(registry.spec("sau_lau_eu_avgr"), sim::MethodContext{&sc, {}, 1});
  const sim::ClosedLoop loop(sc, 1);
  if (!loop.setup_error().empty() || loop.reference() == nullptr) {
    state.SkipWithError(("the bench road has no route: " + loop.setup_error()).c_str());
    return;
  }
  const int now = 40;
  const auto observed = traffic(now);
  core::PlanningContext ctx;
  ctx.ego = sim::initial_ego_state(sc, sc.planning_problems.front());
  ctx.ego.t_s = now * sc.dt;
  ctx.reference = loop.reference();
  ctx.drivable = &loop.drivable();
  ctx.goal = &loop.goal();
  ctx.risk = m.risk.get();
  ctx.keep_candidates = false;
  double predict_ms = 0.0, plan_ms = 0.0;
  std::size_t predicted = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const core::PredictionSet p = m.predictor->predict(observed, ctx.ego.t_s, 30, sc.dt);
    const auto t1 = std::chrono::steady_clock::now();
    ctx.predictions = &p;
    const core::PlanResult plan = m.planner->plan(ctx);
    const auto t2 = std::chrono::steady_clock::now();
    predict_ms += std::chrono::duration<double, std::milli>(t1 - t0).count();
    plan_ms += std::chrono::duration<double, std::milli>(t2 - t1).count();
    predicted = p.obstacles.size();
    benchmark::DoNotOptimize(plan.trajectory.states.data());
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["predict_ms"] = predict_ms / n;
  state.counters["plan_ms"] = plan_ms / n;
  state.counters["obstacles"] = static_cast<double>(predicted);
}
BENCHMARK(BM_FullCycle)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
