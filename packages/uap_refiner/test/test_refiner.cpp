// Refiner: dynamics and limits of the refined trajectory, clearance from an obstacle beside the
// lane, and every fallback path.
#include "scenes.hpp"
#include "uap_refiner/refiner.hpp"

#include "uap_core/occupancy.hpp"

#include <IpUtils.hpp>
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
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
      // state k + 1 carries the inputs of step k (the ones that led to it), state 0 is the ego
      const core::State& u = s[k + 1];
      EXPECT_NEAR(u.t_s, s[k].t_s + dt, 1e-9);
      const double yaw_next = s[k].yaw + dt * s[k].v * u.curvature;
      EXPECT_NEAR(u.x, s[k].x + dt * s[k].v * std::cos(s[k].yaw), 1e-4) << k;
      EXPECT_NEAR(u.y, s[k].y + dt * s[k].v * std::sin(s[k].yaw), 1e-4) << k;
      EXPECT_NEAR(core::wrap_angle(u.yaw - yaw_next), 0.0, 1e-4) << k;
      EXPECT_NEAR(u.v, s[k].v + dt * u.a, 1e-4) << k;
      // limits on the inputs of step k at the speed they were applied at
      EXPECT_LE(std::abs(u.curvature), veh.max_curvature() + 1e-6);
      EXPECT_LE(u.a, veh.max_acceleration(s[k].v) + 1e-3);
      EXPECT_GE(u.a, -veh.a_max_mps2 - 1e-6);
      EXPECT_LE(std::abs(u.curvature) * s[k].v * s[k].v, 10.0 + 1e-3);
    }
    for (std::size_t k = 1; k < s.size(); ++k) {
      EXPECT_GE(s[k].v, -1e-6);
      EXPECT_LE(std::abs(s[k].y), 3.5 + 1e-4);  // corridor: d = y on the straight path
    }
    // it moved towards the desired speed
    EXPECT_GT(s.back().v, 9.5);
  }
}

// The smooth |steering rate| term: on scenes whose obstacles bend the path, it lowers the total
// variation of the curvature, which the squared term alone leaves to small weaves.
TEST(Refiner, SmoothAbsoluteSteeringRateLowersTheCurvatureVariation) {
  const core::ReferencePath ref = test::straight_path();
  RefinerConfig with_abs = test_config();
  with_abs.weights.steering_rate_abs = 30.0;
  const Refiner plain(test_config()), abs(with_abs);
  const auto variation = [](const core::Trajectory& t) {
    double tv = 0.0;
    for (std::size_t k = 1; k < t.states.size(); ++k) tv += std::abs(t.states[k].curvature - t.states[k - 1].curvature);
    return tv;
  };
  double tv_plain = 0.0, tv_abs = 0.0;
  for (unsigned seed : {11U, 12U, 13U, 14U}) {
    std::mt19937 rng(seed);
    const core::PredictionSet preds = test::random_predictions(rng, 6, 30);
    const core::PlanningContext ctx = test::context(ref, &preds, 9.0, 0.3);
    const core::Trajectory warm = test::straight_warm_start(9.0, 30, 0.3);
    const RefineResult a = plain.refine(ctx, warm, 14.0), b = abs.refine(ctx, warm, 14.0);
    ASSERT_TRUE(a.accepted && b.accepted) << a.ipopt_status << " / " << b.ipopt_status;
    tv_plain += variation(a.trajectory);
    tv_abs += variation(b.trajectory);
  }
  EXPECT_GT(tv_plain, 0.0);
  EXPECT_LT(tv_abs, 0.8 * tv_plain) << tv_abs << " vs " << tv_plain;
  std::printf("curvature variation: %.5f plain, %.5f with the smooth |steering rate|\n", tv_plain, tv_abs);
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

TEST(Refiner, ProbesTheCorridorInTheDrivableArea) {
  // a straight road from y = -2 to y = +5: the footprint (width 1.674 m) fits for centre offsets
  // in about [-1.16, 4.16]; the fixed half-width would allow [-3.5, 3.5]
  const core::ReferencePath ref = test::straight_path();
  const core::DrivableArea road(std::vector<core::Polygon2>{{{-60.0, -2.0}, {400.0, -2.0}, {400.0, 5.0}, {-60.0, 5.0}}});
  core::PlanningContext ctx = test::context(ref, nullptr, 10.0);
  ctx.drivable = &road;
  const core::Trajectory warm = test::straight_warm_start(10.0, 30);
  RefinerConfig cfg = test_config();
  cfg.corridor_half_width_m = 6.0;
  const RefinerProblem p = build_problem(ctx, warm, 10.0, cfg);
  const double half_width = ctx.vehicle.width_m / 2.0;
  for (int k = 1; k <= p.N; ++k) {
    const CorridorRow& row = p.corridor[static_cast<std::size_t>(k)];
    EXPECT_LE(row.d_hi, 5.0 - half_width - cfg.corridor_margin_m + 1e-9) << k;
    EXPECT_GE(row.d_hi, 5.0 - half_width - cfg.corridor_margin_m - cfg.corridor_probe_step_m - 1e-9) << k;
    EXPECT_GE(row.d_lo, -2.0 + half_width + cfg.corridor_margin_m - 1e-9) << k;
    EXPECT_LE(row.d_lo, -2.0 + half_width + cfg.corridor_margin_m + cfg.corridor_probe_step_m + 1e-9) << k;
  }
  // switched off (or without a drivable area): the fixed half-width
  cfg.corridor_from_drivable_area = false;
  const RefinerProblem fixed = build_problem(ctx, warm, 10.0, cfg);
  EXPECT_DOUBLE_EQ(fixed.corridor[5].d_lo, -6.0);
  EXPECT_DOUBLE_EQ(fixed.corridor[5].d_hi, 6.0);
}

TEST(Refiner, TracksTheLateralTargetAndTheMeanSpeed) {
  const core::ReferencePath ref = test::straight_path();
  const core::PlanningContext ctx = test::context(ref, nullptr, 10.0);
  const core::Trajectory warm = test::straight_warm_start(10.0, 30);
  const Refiner r(test_config());
  const RefineResult res = r.refine(ctx, warm, 12.0, nullptr, [](double s) { return s > 10.0 ? 1.0 : 0.0; });
  ASSERT_TRUE(res.accepted) << res.ipopt_status;
  EXPECT_GT(res.trajectory.states.back().y, 0.5);   // moved towards d* = 1 beyond s = 10 m
  EXPECT_LT(res.trajectory.states.back().y, 1.2);
  double v_sum = 0.0;
  for (std::size_t k = 1; k < res.trajectory.states.size(); ++k) v_sum += res.trajectory.states[k].v;
  EXPECT_GT(v_sum / 30.0, 11.0);  // the mean speed moved most of the way to 12 m/s
  // without a target it stays on the reference line
  const RefineResult plain = r.refine(ctx, warm, 12.0);
  ASSERT_TRUE(plain.accepted);
  EXPECT_NEAR(plain.trajectory.states.back().y, 0.0, 1e-3);
}

TEST(Refiner, ReSolvingGivesTheSameTrajectoryAsAFreshRefiner) {
  // the second and later solves of a Refiner reuse Ipopt's structure (ReOptimizeTNLP); they must
  // give what a fresh Refiner gives, and the same sequence twice must give identical numbers
  const core::ReferencePath ref = test::straight_path();
  std::mt19937 rng(11);
  std::vector<core::PredictionSet> scenes;
  for (int i = 0; i < 4; ++i) scenes.push_back(test::random_predictions(rng, 6, 30));
  const core::Trajectory warm = test::straight_warm_start(9.0, 30);
  const Refiner reused(test_config());
  const Refiner again(test_config());
  for (const core::PredictionSet& preds : scenes) {
    const core::PlanningContext ctx = test::context(ref, &preds, 9.0);
    const RefineResult a = reused.refine(ctx, warm, 11.0);
    const RefineResult b = Refiner(test_config()).refine(ctx, warm, 11.0);
    const RefineResult c = again.refine(ctx, warm, 11.0);
    ASSERT_TRUE(a.accepted && b.accepted) << a.ipopt_status << " " << b.ipopt_status;
    EXPECT_TRUE(same(a.trajectory, c.trajectory));
    for (std::size_t k = 0; k < a.trajectory.states.size(); ++k) {
      EXPECT_NEAR(a.trajectory.states[k].x, b.trajectory.states[k].x, 1e-6) << k;
      EXPECT_NEAR(a.trajectory.states[k].y, b.trajectory.states[k].y, 1e-6) << k;
      EXPECT_NEAR(a.trajectory.states[k].v, b.trajectory.states[k].v, 1e-6) << k;
    }
  }
}

/// Constant speed along the ego's heading (+x) from the ego, `steps` steps.
core::Trajectory straight_from(const core::State& ego, int steps) {
  core::Trajectory t;
  for (int k = 0; k <= steps; ++k) {
    core::State s = ego;
    s.t_s = ego.t_s + k * 0.1;
    s.x = ego.x + ego.v * k * 0.1;
    s.a = s.curvature = 0.0;
    t.states.push_back(s);
  }
  return t;
}

TEST(Refiner, WarmStartFromThePreviousSolutionReachesTheSameTrajectoryInFewerIterations) {
  // A receding horizon of 8 cycles, each from the state the previous cycle's plan reached: a
  // refiner started from its previous solution shifted by one step (primal and dual) converges to
  // what the cold one finds, in fewer Ipopt iterations over the run.
  const core::ReferencePath ref = test::straight_path();
  const core::PredictionSet none;
  RefinerConfig cold_cfg = test_config(), warm_cfg = test_config();
  cold_cfg.warm_start_previous = false;
  warm_cfg.warm_start_previous = true;
  const Refiner cold(cold_cfg), warm(warm_cfg);
  core::PlanningContext ctx = test::context(ref, &none, 8.0, 1.0);  // 1 m beside the reference, slow
  int cold_iterations = 0, warm_iterations = 0;
  for (int cycle = 0; cycle < 8; ++cycle) {
    const core::Trajectory start = straight_from(ctx.ego, 30);
    const RefineResult c = cold.refine(ctx, start, 12.0);
    const RefineResult w = warm.refine(ctx, start, 12.0);
    ASSERT_TRUE(c.accepted && w.accepted) << cycle << ": " << c.ipopt_status << " " << w.ipopt_status;
    EXPECT_FALSE(c.warm_started);
    EXPECT_EQ(w.warm_started, cycle > 0) << cycle;
    cold_iterations += c.iterations;
    warm_iterations += w.iterations;
    for (std::size_t k = 0; k < c.trajectory.states.size(); ++k) {
      EXPECT_NEAR(c.trajectory.states[k].x, w.trajectory.states[k].x, 2e-3) << cycle << " " << k;
      EXPECT_NEAR(c.trajectory.states[k].y, w.trajectory.states[k].y, 2e-3) << cycle << " " << k;
      EXPECT_NEAR(c.trajectory.states[k].v, w.trajectory.states[k].v, 2e-3) << cycle << " " << k;
    }
    ctx.ego = c.trajectory.states[1];  // the ego executes the plan's first step
  }
  EXPECT_LT(warm_iterations, cold_iterations);
  // A cycle that does not follow the last solve by one step starts cold.
  ctx.ego.t_s += 0.5;
  EXPECT_FALSE(warm.refine(ctx, straight_from(ctx.ego, 30), 12.0).warm_started);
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

// refiner.cpp replaces Ipopt 3.11's getrusage-based CpuTime / SysTime: libipopt's calls must bind
// to those definitions (the executable exports them), and CpuTime must be the steady clock, which
// advances while the thread sleeps (process CPU time would not)
TEST(IpoptClock, IpoptsTimingReadsTheSteadyClock) {
  void* bound = ::dlsym(RTLD_DEFAULT, "_ZN5Ipopt7CpuTimeEv");
  ASSERT_NE(bound, nullptr);
  EXPECT_EQ(bound, reinterpret_cast<void*>(&Ipopt::CpuTime)) << "libipopt binds to its own CpuTime";
  EXPECT_EQ(::dlsym(RTLD_DEFAULT, "_ZN5Ipopt7SysTimeEv"), reinterpret_cast<void*>(&Ipopt::SysTime));
  const double t0 = Ipopt::CpuTime();
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  EXPECT_GE(Ipopt::CpuTime() - t0, 0.029);
  EXPECT_EQ(Ipopt::SysTime(), 0.0);
  // a solve still converges (the refiner's own CPU limit: CpuTimeCapReportsCpuLimit)
  const core::ReferencePath ref = test::straight_path();
  const core::PlanningContext ctx = test::context(ref, nullptr, 8.0);
  EXPECT_TRUE(Refiner(test_config()).refine(ctx, test::straight_warm_start(8.0, 30), 12.0).accepted);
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
