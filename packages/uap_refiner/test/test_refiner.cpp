// Refiner: dynamics and limits of the refined trajectory, clearance from an obstacle beside the
// lane, and every fallback path.
#include "scenes.hpp"
#include "uap_refiner/refiner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <thread>

namespace uap::refiner {
namespace {

RefinerConfig test_config() {
  RefinerConfig c;
  c.ipopt_options_file = UAP_IPOPT_OPTIONS;
  c.max_cpu_time_s = 2.0;  // the tests judge convergence, not the per-cycle time cap
  return c;
}

bool same(const core::Trajectory& a, const core::Trajectory& b) {
  if (a.size() != b.size() || a.dt_s != b.dt_s) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const core::State &s = a.states[i], &t = b.states[i];
    if (s.t_s != t.t_s || s.x != t.x || s.y != t.y || s.yaw != t.yaw || s.v != t.v || s.a != t.a ||
        s.curvature != t.curvature) {
      return false;
    }
  }
  return true;
}

TEST(Refiner, RefinedTrajectorySatisfiesDynamicsAndLimits) {
  const core::ReferencePath ref = test::straight_path();
  const Refiner r(test_config());
  for (unsigned seed : {11U, 12U, 13U}) {
    std::mt19937 rng(seed);
    const core::PredictionSet preds = test::random_predictions(rng, 6, 30);
    core::PlanningContext ctx = test::context(ref, &preds, 9.0, 0.3);
    ctx.ego.t_s = 1.5;
    const core::Trajectory warm = test::straight_warm_start(9.0, 30, 0.3);
    const RefineResult res = r.refine(ctx, warm, 14.0);
    ASSERT_TRUE(res.accepted) << res.ipopt_status;
    EXPECT_TRUE(res.reason.empty());
    EXPECT_GT(res.iterations, 0);
    EXPECT_GT(res.solve_ms, 0.0);
    const auto& s = res.trajectory.states;
    ASSERT_EQ(s.size(), 31U);
    EXPECT_EQ(s[0].x, ctx.ego.x);
    EXPECT_EQ(s[0].y, ctx.ego.y);
    EXPECT_EQ(s[0].v, ctx.ego.v);
    const core::VehicleParameters& veh = ctx.vehicle;
    const double dt = 0.1;
    for (std::size_t k = 0; k + 1 < s.size(); ++k) {
      // state k's a / curvature are the inputs of step k (state 0 is the ego: inputs from state 1's
      // predecessor are not stored there, so check the step from the refined inputs from k = 1)
      EXPECT_NEAR(s[k + 1].t_s, s[k].t_s + dt, 1e-9);
      if (k == 0) continue;
      const double yaw_next = s[k].yaw + dt * s[k].v * s[k].curvature;
      EXPECT_NEAR(s[k + 1].x, s[k].x + dt * s[k].v * std::cos(s[k].yaw), 1e-4) << k;
      EXPECT_NEAR(s[k + 1].y, s[k].y + dt * s[k].v * std::sin(s[k].yaw), 1e-4) << k;
      EXPECT_NEAR(core::wrap_angle(s[k + 1].yaw - yaw_next), 0.0, 1e-4) << k;
      EXPECT_NEAR(s[k + 1].v, s[k].v + dt * s[k].a, 1e-4) << k;
    }
    for (std::size_t k = 1; k < s.size(); ++k) {
      EXPECT_GE(s[k].v, -1e-6);
      EXPECT_LE(std::abs(s[k].curvature), veh.max_curvature() + 1e-6);
      EXPECT_LE(s[k].a, veh.max_acceleration(s[k].v) + 1e-3);
      EXPECT_GE(s[k].a, -veh.a_max_mps2 - 1e-6);
      EXPECT_LE(std::abs(s[k].curvature) * s[k].v * s[k].v, 10.0 + 1e-3);
      EXPECT_LE(std::abs(s[k].y), 3.5 + 1e-4);  // corridor: d = y on the straight path
    }
    // it moved towards the desired speed
    EXPECT_GT(s.back().v, 9.5);
  }
}

TEST(Refiner, KeepsMoreClearanceFromAnObstacleBesideTheLaneAtEqualProgress) {
  const core::ReferencePath ref = test::straight_path();
  core::PredictionSet preds;
  const core::Vec2 obstacle(15.0, 2.5);
  preds.obstacles.push_back(test::static_obstacle(7, obstacle, 30));
  const core::PlanningContext ctx = test::context(ref, &preds, 10.0);
  const core::Trajectory warm = test::straight_warm_start(10.0, 30);
  const RefineResult res = Refiner(test_config()).refine(ctx, warm, 10.0);
  ASSERT_TRUE(res.accepted) << res.ipopt_status;
  double refined_min = 1e9, straight_min = 1e9;
  for (const core::State& s : res.trajectory.states) {
    refined_min = std::min(refined_min, (core::Vec2(s.x, s.y) - obstacle).norm());
    // the straight warm start at the same progress x
    straight_min = std::min(straight_min, (core::Vec2(s.x, 0.0) - obstacle).norm());
  }
  EXPECT_GT(refined_min, straight_min + 0.2) << "refined " << refined_min << " straight " << straight_min;
  EXPECT_LT(res.trajectory.states[15].y, -0.1);  // it swerved away (to the right) passing the obstacle
  EXPECT_NEAR(res.trajectory.states.back().x, warm.states.back().x, 1.5);  // progress kept
}

TEST(Refiner, ImpossibleCorridorFallsBackToTheWarmStart) {
  const core::ReferencePath ref = test::straight_path();
  const core::PlanningContext ctx = test::context(ref, nullptr, 10.0);
  const core::Trajectory warm = test::straight_warm_start(10.0, 30);
  const Refiner r(test_config());
  Corridor inverted(31, core::Interval{1.0, -1.0});  // d_min > d_max
  const RefineResult a = r.refine(ctx, warm, 10.0, &inverted);
  EXPECT_FALSE(a.accepted);
  EXPECT_EQ(a.reason, "nlp_failed") << a.ipopt_status;
  EXPECT_TRUE(same(a.trajectory, warm));

  Corridor beside(31, core::Interval{1.0, 2.0});  // the fixed initial state (d = 0) lies outside
  const RefineResult b = r.refine(ctx, warm, 10.0, &beside);
  EXPECT_FALSE(b.accepted);
  EXPECT_EQ(b.reason, "nlp_failed") << b.ipopt_status;
  EXPECT_TRUE(same(b.trajectory, warm));
}

TEST(Refiner, IterationCapOfOneFallsBackWithAValidTrajectory) {
  const core::ReferencePath ref = test::straight_path();
  std::mt19937 rng(5);
  const core::PredictionSet preds = test::random_predictions(rng, 6, 30);
  const core::PlanningContext ctx = test::context(ref, &preds, 10.0);
  const core::Trajectory warm = test::straight_warm_start(10.0, 30);
  RefinerConfig cfg = test_config();
  cfg.max_iter = 1;
  const RefineResult res = Refiner(cfg).refine(ctx, warm, 14.0);
  EXPECT_FALSE(res.accepted);
  EXPECT_EQ(res.reason, "nlp_failed") << res.ipopt_status;
  EXPECT_EQ(res.ipopt_status, "Maximum_Iterations_Exceeded");
  ASSERT_EQ(res.trajectory.size(), 31U);
  EXPECT_TRUE(same(res.trajectory, warm));
  for (const core::State& s : res.trajectory.states) EXPECT_TRUE(std::isfinite(s.x) && std::isfinite(s.y));
}

TEST(Refiner, CpuTimeCapReportsCpuLimit) {
  const core::ReferencePath ref = test::straight_path();
  std::mt19937 rng(6);
  const core::PredictionSet preds = test::random_predictions(rng, 10, 30);
  const core::PlanningContext ctx = test::context(ref, &preds, 10.0);
  const core::Trajectory warm = test::straight_warm_start(10.0, 30);
  RefinerConfig cfg = test_config();
  cfg.max_cpu_time_s = 1e-9;
  const RefineResult res = Refiner(cfg).refine(ctx, warm, 14.0);
  EXPECT_FALSE(res.accepted);
  EXPECT_EQ(res.reason, "cpu_limit") << res.ipopt_status;
  EXPECT_TRUE(same(res.trajectory, warm));
}

TEST(Refiner, ShortWarmStartIsExtendedAndConcurrentSolvesAreSafe) {
  const core::ReferencePath ref = test::straight_path();
  const core::PlanningContext ctx = test::context(ref, nullptr, 8.0);
  const core::Trajectory warm = test::straight_warm_start(8.0, 10);  // 1 s only
  const Refiner r(test_config());
  RefineResult a, b;
  std::thread t1([&] { a = r.refine(ctx, warm, 12.0); });
  std::thread t2([&] { b = r.refine(ctx, warm, 12.0); });
  t1.join();
  t2.join();
  ASSERT_TRUE(a.accepted && b.accepted) << a.ipopt_status << " " << b.ipopt_status;
  ASSERT_EQ(a.trajectory.size(), 31U);
  for (std::size_t k = 0; k < 31; ++k) EXPECT_DOUBLE_EQ(a.trajectory.states[k].x, b.trajectory.states[k].x);
  EXPECT_GT(a.trajectory.states.back().v, 9.0);
}

TEST(Refiner, RefusesAContextWithoutReferenceAndABadOptionsFile) {
  const Refiner r(test_config());
  core::PlanningContext ctx;
  EXPECT_THROW((void)r.refine(ctx, test::straight_warm_start(5.0, 30), 5.0), std::invalid_argument);
  RefinerConfig bad;
  bad.ipopt_options_file = "/nonexistent/ipopt.opt";
  EXPECT_THROW(Refiner{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace uap::refiner
