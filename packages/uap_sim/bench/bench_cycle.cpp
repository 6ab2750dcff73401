// One full planning cycle of the sampling planner with the real uap_risk models (the composition the
// closed loop runs): 241 candidates, 10 obstacles on a curved two-lane road; SAU (M = K = 1) and
// comprehensive (M = 5 members, K = 4 modes). Arg 1 copies every candidate into the PlanResult (as
// the closed loop does), 0 does not.
#include "uap_sampling_planner/sampling_planner.hpp"
#include "uap_risk/risk_models.hpp"
#include "uap_core/occupancy.hpp"
#include <benchmark/benchmark.h>
#include <cmath>
#include <numbers>
#include <vector>
using namespace uap;
namespace {
core::ReferencePath circle_path(double r, double sweep, int points = 400) {
  std::vector<core::Vec2> pts;
  for (int i = 0; i <= points; ++i) {
    const double a = sweep * i / points;
    pts.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  return core::ReferencePath(pts, {0.25, 3});
}
constexpr double R = 150.0;
struct Road {
  core::ReferencePath reference = circle_path(R, 1.2);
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
};
const Road& road() { static const Road r; return r; }
core::PredictionSet preds(int M, int K) {
  core::PredictionSet p;
  p.dt_s = 0.1;
  for (int i = 0; i < 10; ++i) {
    const double a0 = 0.2 + 0.06 * (i - 3);
    const double r = R - ((i % 2) != 0 ? 3.5 : 0.0);
    const double v = 8.0 + i;
    core::ObstaclePrediction o(i, core::ObstacleType::car, 4.5, 1.8, M, K, 30);
    o.set_initial_heading(a0 + std::numbers::pi / 2);
    o.set_initial_speed(v);
    for (int m = 0; m < M; ++m) {
      for (int k = 0; k < K; ++k) {
        o.set_weight(m, k, 1.0 / K);
        for (int t = 0; t < 30; ++t) {
          const double tt = (t + 1) * 0.1;
          const double a = a0 + (v * tt * (1.0 + 0.05 * (k - 1.5)) + 0.2 * m) / r;
          const double rr = r + 0.3 * (k - 1.5) * tt;
          o.at(m, k, t).mean = core::Vec2(rr * std::cos(a), rr * std::sin(a));
          o.at(m, k, t).cov = core::Mat2::Identity() * (0.1 + 0.05 * tt);
        }
      }
    }
    p.obstacles.push_back(std::move(o));
  }
  return p;
}
void run(benchmark::State& state, const char* model, int M, int K) {
  // range(0): copy the candidates into the result; range(1): the lattice preset (0 paper, 1 goal_directed).
  planning::SamplingPlannerConfig cfg = planning::sampling_planner_preset(state.range(1) != 0 ? "goal_directed" : "paper");
  cfg.output.candidates = state.range(0) != 0;
  planning::SamplingPlanner planner(cfg);
  auto risk = risk::make_risk_model(model);
  const core::PredictionSet p = preds(M, K);
  core::PlanningContext ctx;
  ctx.ego.x = R * std::cos(0.2); ctx.ego.y = R * std::sin(0.2); ctx.ego.yaw = 0.2 + std::numbers::pi / 2; ctx.ego.v = 12.0; ctx.ego.curvature = 1 / R;
  ctx.reference = &road().reference; ctx.drivable = &road().drivable; ctx.predictions = &p; ctx.risk = risk.get();
  static const core::PlanningGoal goal = core::PlanningGoal::on_path(road().reference, 150.0, 160.0, -1.75, 1.75, 10.0, 15.0);
  ctx.goal = &goal;
  double g = 0, c = 0, r = 0;
  for (auto _ : state) {
    const auto res = planner.plan(ctx);
    g += res.timings.candidates_ms; c += res.timings.checks_ms; r += res.timings.risk_ms;
    benchmark::DoNotOptimize(res.trajectory.states.data());
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["gen_ms"] = g / n; state.counters["check_ms"] = c / n; state.counters["risk_ms"] = r / n;
  state.counters["valid"] = planner.last_details().rejections[planning::Rejection::none];
  state.counters["cc_failed"] = planner.last_details().rejections[planning::Rejection::collision_check];
}
void BM_Sau(benchmark::State& s) { run(s, "sau", 1, 1); }
void BM_Comprehensive(benchmark::State& s) { run(s, "comprehensive_wR_avgR", 5, 4); }
BENCHMARK(BM_Sau)->Args({1, 0})->Args({0, 0})->Args({1, 1})->Args({0, 1})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Comprehensive)->Args({1, 0})->Args({0, 0})->Args({1, 1})->Args({0, 1})->Unit(benchmark::kMicrosecond);
}
BENCHMARK_MAIN();
