// Scenes built in the test, closed loop by executing the first step of every plan: an obstacle
// stopped in the ego's lane, an empty road to a goal, a road narrower than the car.
#include "uap_sampling_planner/sampling_planner.hpp"

#include "test_doubles.hpp"

#include "uap_core/collision.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>
#include <random>

namespace uap::planning {

namespace {

struct Scene {
  core::ReferencePath reference = testing::straight_path(-20.0, 400.0);  // s = x + 20
  core::DrivableArea drivable;
  std::vector<testing::ObstacleSpec> obstacles;
  core::PlanningGoal goal;
  core::VehicleParameters vehicle;
};

struct LoopRun {
  std::vector<core::State> executed;
  std::vector<core::PlanStatus> status;
  bool collided = false;
};

core::State start_state(double x, double v) {
  core::State s;
  s.x = x;
  s.v = v;
  return s;
}

/// The context of one cycle of `scene` with the ego at `ego`.
core::PlanningContext context_of(const Scene& scene, const core::PredictionSet& pred, core::RiskModel& risk,
                                 const core::State& ego) {
  core::PlanningContext ctx;
  ctx.ego = ego;
  ctx.vehicle = scene.vehicle;
  ctx.reference = &scene.reference;
  ctx.drivable = &scene.drivable;
  ctx.predictions = &pred;
  ctx.risk = &risk;
  ctx.goal = &scene.goal;
  return ctx;
}

/// A goal band on the scene's path: arc lengths [s_lo, s_hi], offsets [d_lo, d_hi], window [t_lo, t_hi] s.
/// A straight road from x = -30 to 400 m between the lateral offsets y_right and y_left [m].
Scene straight_road(double y_right, double y_left) {
  Scene scene;
  scene.drivable = testing::rectangle_area(-30.0, 400.0, y_right, y_left);
  return scene;
}

core::PlanningGoal band(const Scene& scene, double s_lo, double s_hi, double t_lo, double t_hi, double d_lo = -1.75,
                        double d_hi = 1.75) {
  return core::PlanningGoal::on_path(scene.reference, s_lo, s_hi, d_lo, d_hi, t_lo, t_hi);
}

/// Two lanes, a car stopped 30 m ahead in the ego's lane, a goal 200 m on in [10, 20] s.
Scene stopped_car_scene() {
  Scene scene = straight_road(-1.75, 5.25);
  scene.obstacles = {{1, 30.0, 0.0, 0.0, 0.0}};
  scene.goal = band(scene, 200.0, 210.0, 10.0, 20.0);
  return scene;
}

/// Closed loop: plan, execute states[1], repeat; stops early when `stop(state)` holds.
template <class Stop>
LoopRun simulate(SamplingPlanner& planner, const Scene& scene, core::State ego, int steps, Stop stop) {
  testing::BumpRisk risk;
  LoopRun run;
  run.executed.push_back(ego);
  for (int k = 0; k < steps && !stop(ego); ++k) {
    const core::PredictionSet pred = testing::predictions(scene.obstacles, ego.t_s, planner.config().horizon_steps());
    const core::PlanResult plan = planner.plan(context_of(scene, pred, risk, ego));
    EXPECT_EQ(plan.trajectory.states.size(), 31u);
    EXPECT_EQ(plan.candidates.size(),
              static_cast<std::size_t>(planner.config().primary_count() + planner.config().emergency_count()));
    run.status.push_back(plan.status);
    ego = plan.trajectory.states.at(1);
    run.executed.push_back(ego);
    const core::OrientedBox me = core::footprint(ego, scene.vehicle.length_m, scene.vehicle.width_m);
    for (const auto& o : scene.obstacles) {
      const core::OrientedBox box{core::Vec2(o.x, o.y), o.yaw, o.length, o.width};
      if (core::boxes_overlap(me, box)) run.collided = true;
    }
  }
  return run;
}

int count(const LoopRun& r, core::PlanStatus s) {
  int n = 0;
  for (auto x : r.status) n += x == s ? 1 : 0;
  return n;
}

}  // namespace

TEST(Scenes, ObstacleStoppedInTheLaneOnATwoLaneRoadIsPassedOrStoppedFor) {
  Scene scene;
  scene.drivable = testing::rectangle_area(-30.0, 400.0, -1.75, 5.25);  // ego lane + a left lane
  scene.obstacles = {{1, 60.0, 0.0, 0.0, 0.0}};
  scene.goal = band(scene, 220.0, 230.0, 14.0, 22.0);
  SamplingPlanner planner;
  const LoopRun run = simulate(planner, scene, start_state(0.0, 12.0), 120, [](const core::State&) { return false; });
  EXPECT_FALSE(run.collided);
  double max_y = 0.0;
  for (const auto& s : run.executed) max_y = std::max(max_y, s.y);
  const core::State& last = run.executed.back();
  const bool passed = last.x > 70.0;
  const bool stopped = last.x < 60.0 - 4.5 && std::abs(last.v) < 0.5;
  EXPECT_TRUE(passed || stopped) << "x " << last.x << " v " << last.v;
  if (passed) {
    EXPECT_GT(max_y, 1.5);  // it changed lane to get by
  }
  EXPECT_EQ(count(run, core::PlanStatus::failed), 0);
  std::cout << "[scene] two-lane: passed=" << passed << " max_y=" << max_y << " final x=" << last.x
            << " v=" << last.v << " ok=" << count(run, core::PlanStatus::ok) << "/" << run.status.size() << "\n";
}

TEST(Scenes, ObstacleStoppedInTheOnlyLaneMakesTheEgoStopWithoutCollision) {
  Scene scene = straight_road(-1.75, 1.75);
  scene.obstacles = {{1, 60.0, 0.0, 0.0, 0.0}};
  scene.goal = band(scene, 220.0, 230.0, 14.0, 22.0);
  SamplingPlanner planner;
  const LoopRun run = simulate(planner, scene, start_state(0.0, 12.0), 120, [](const core::State&) { return false; });
  EXPECT_FALSE(run.collided);
  const core::State& last = run.executed.back();
  EXPECT_LT(last.x, 60.0 - 4.5);
  EXPECT_LT(std::abs(last.v), 0.5);
  EXPECT_EQ(count(run, core::PlanStatus::failed), 0);
  std::cout << "[scene] one lane: final x=" << last.x << " v=" << last.v << "\n";
}

/// Closed loop until the scene's goal is reached (CommonRoad check at each executed step) or
/// `steps` steps have passed; returns the step it was reached at (-1: not reached).
struct GoalRun {
  LoopRun run;
  int reached_step = -1;
  int goal_index = -1;
};
GoalRun run_to_goal(SamplingPlanner& planner, const Scene& scene, const core::State& ego, int steps) {
  GoalRun g;
  int step = 0;
  g.run = simulate(planner, scene, ego, steps, [&](const core::State& s) {
    const core::GoalCheck c = scene.goal.check(s, step);
    if (c.reached) {
      g.reached_step = step;
      g.goal_index = c.goal_index;
      return true;
    }
    ++step;
    return false;
  });
  return g;
}

/// The goal-aware scenes hold for both lattice presets.
class GoalScenes : public ::testing::TestWithParam<std::string> {
 protected:
  SamplingPlanner planner{sampling_planner_preset(GetParam())};
};
INSTANTIATE_TEST_SUITE_P(Presets, GoalScenes, ::testing::Values("paper", "goal_directed"));

TEST_P(GoalScenes, EmptyRoadReachesTheGoalInItsWindowAtALegalSpeed) {
  Scene scene = straight_road(-1.75, 5.25);
  scene.goal = band(scene, 150.0, 156.0, 8.0, 14.0);  // x in [130, 136]
  scene.goal.states[0].velocity = core::Interval{8.0, 16.0};
  const GoalRun g = run_to_goal(planner, scene, start_state(0.0, 5.0), 300);
  ASSERT_GE(g.reached_step, 80) << "goal not reached in its window";
  EXPECT_LE(g.reached_step, 140);
  for (const auto& s : g.run.executed) {
    EXPECT_LE(s.v, scene.vehicle.v_max_mps);
    EXPECT_GE(s.v, 0.0);
    EXPECT_LE(std::abs(s.y), 1.75 - 0.5 * scene.vehicle.width_m + 1e-6);
  }
  EXPECT_EQ(count(g.run, core::PlanStatus::ok), static_cast<int>(g.run.status.size()));
}

TEST_P(GoalScenes, AGoalBesideThePathIsEnteredLaterally) {
  // Two lanes (y in [-1.75, 5.25]); the reference path runs along the right one (y = 0) and the
  // goal region covers only the left lane's centre, y in [2.8, 4.2], around x = 130.
  Scene scene = straight_road(-1.75, 5.25);
  scene.goal = band(scene, 147.0, 153.0, 8.0, 14.0, 2.8, 4.2);
  const GoalRun g = run_to_goal(planner, scene, start_state(0.0, 12.0), 300);
  ASSERT_GE(g.reached_step, 0) << "goal not reached; final y " << g.run.executed.back().y;
  // A goal across the path: the planner keeps to the path (the right lane).
  scene.goal = band(scene, 147.0, 153.0, 8.0, 14.0);
  SamplingPlanner plain(planner.config());
  const GoalRun straight = run_to_goal(plain, scene, start_state(0.0, 12.0), 300);
  ASSERT_GE(straight.reached_step, 0);
  EXPECT_LT(std::abs(straight.run.executed.back().y), 0.5);
}

TEST_P(GoalScenes, SmallRectangleWithAnOrientationIntervalAndATwoStepWindow) {
  // A 3 m x 2 m rectangle 60 m ahead, heading within +-0.1 rad, reachable only at steps 100-101
  // (10.0-10.1 s): at the ego's 8 m/s it would be there at 7.5 s, so it must arrive slower.
  Scene scene = straight_road(-1.75, 1.75);
  core::GoalState gs;
  gs.step_lo = 100;
  gs.step_hi = 101;
  gs.areas.push_back(core::GoalArea::from_polygon({{58.5, -1.0}, {61.5, -1.0}, {61.5, 1.0}, {58.5, 1.0}}));
  gs.orientation = core::Interval{-0.1, 0.1};
  scene.goal.states = {gs};
  scene.goal.project(scene.reference);
  const GoalRun g = run_to_goal(planner, scene, start_state(0.0, 8.0), 200);
  EXPECT_GE(g.reached_step, 100) << "final x " << g.run.executed.back().x << " t " << g.run.executed.back().t_s;
  EXPECT_LE(g.reached_step, 101);
}

TEST_P(GoalScenes, ALaneletGoalOpeningTenSecondsLaterMakesTheEgoSlowAndHold) {
  // A 20 m stretch 40 m ahead, open only in [10, 11] s: the ego (10 m/s) must slow, hold in it
  // and still be inside when the window opens.
  Scene scene = straight_road(-1.75, 1.75);
  scene.goal = band(scene, 60.0, 80.0, 10.0, 11.0);
  const GoalRun g = run_to_goal(planner, scene, start_state(0.0, 10.0), 200);
  EXPECT_GE(g.reached_step, 100) << "final x " << g.run.executed.back().x;
  EXPECT_LE(g.reached_step, 110);
}

TEST_P(GoalScenes, AShortGoalThatForbidsStandingIsEnteredAsItsWindowOpens) {
  // An 8 m stretch 42 m ahead, open in [12, 15] s, at 4.5-12 m/s. Reaching its end at the
  // opening means 4.2 m/s, under the interval: the ego (4 m/s) cannot wait inside, so it must be
  // inside, back at speed, when the window opens. (Before, the interval's lower bound won over
  // the window near the stretch, and the ego drove through it at 4.5 m/s just before the opening:
  // the generated junction conflicts of issue 20.)
  Scene scene = straight_road(-1.75, 1.75);
  scene.goal = band(scene, 62.0, 70.0, 12.0, 15.0);
  scene.goal.states[0].velocity = core::Interval{4.5, 12.0};
  const GoalRun g = run_to_goal(planner, scene, start_state(0.0, 4.0), 200);
  EXPECT_GE(g.reached_step, 120) << "final x " << g.run.executed.back().x << " v " << g.run.executed.back().v;
  EXPECT_LE(g.reached_step, 150);
}

TEST_P(GoalScenes, AGoalInTheAdjacentLaneFortyMetresAheadNeedsALaneChangeInTime) {
  Scene scene = straight_road(-1.75, 5.25);
  scene.goal = band(scene, 60.0, 70.0, 0.0, 6.0, 1.75, 5.25);  // x in [40, 50], the left lane
  const GoalRun g = run_to_goal(planner, scene, start_state(0.0, 10.0), 100);
  ASSERT_GE(g.reached_step, 0) << "final x " << g.run.executed.back().x << " y " << g.run.executed.back().y;
  EXPECT_LE(g.reached_step, 60);
}

TEST_P(GoalScenes, AStoppingGoalIsReachedAtStandstill) {
  // Velocity interval [0, 0.5] m/s inside a 10 m stretch 60 m ahead.
  Scene scene = straight_road(-1.75, 1.75);
  scene.goal = band(scene, 80.0, 90.0, 0.0, 30.0);
  scene.goal.states[0].velocity = core::Interval{0.0, 0.5};
  const GoalRun g = run_to_goal(planner, scene, start_state(0.0, 10.0), 300);
  ASSERT_GE(g.reached_step, 0) << "final x " << g.run.executed.back().x << " v " << g.run.executed.back().v;
  EXPECT_LE(g.run.executed.back().v, 0.5);
}

TEST_P(GoalScenes, OnlyTheSecondGoalStateIsReachable) {
  // Goal state 1: 200 m ahead within 2 s (out of reach); goal state 2: 80-90 m ahead in [6, 12] s.
  Scene scene = straight_road(-1.75, 1.75);
  const core::PlanningGoal first = band(scene, 220.0, 225.0, 1.0, 2.0);
  const core::PlanningGoal second = band(scene, 100.0, 110.0, 6.0, 12.0);
  scene.goal.states = {first.states[0], second.states[0]};
  const GoalRun g = run_to_goal(planner, scene, start_state(0.0, 10.0), 200);
  ASSERT_GE(g.reached_step, 60);
  EXPECT_LE(g.reached_step, 120);
  EXPECT_EQ(g.goal_index, 1);
  EXPECT_EQ(planner.last_details().target.goal_index, 1);
}

TEST_P(GoalScenes, AGoalJustBeforeTheMapsEndIsReachedAtItsSpeed) {
  // The road ends 16 m past the goal (x in [80, 84]), which asks for 14-20 m/s in [4.5, 6] s. A
  // trajectory ends where it meets the goal: the candidates that reach it at speed and leave the
  // road only after it are valid (before, every one at speed ran off the map's end and the ego
  // slowed below the interval: USA_US101-2_1_T-1).
  Scene scene;
  scene.drivable = testing::rectangle_area(-30.0, 100.0, -1.75, 1.75);
  scene.goal = band(scene, 100.0, 104.0, 4.5, 6.0);
  scene.goal.states[0].velocity = core::Interval{14.0, 20.0};
  const GoalRun g = run_to_goal(planner, scene, start_state(0.0, 16.0), 80);
  ASSERT_GE(g.reached_step, 45) << "final x " << g.run.executed.back().x << " v " << g.run.executed.back().v;
  EXPECT_LE(g.reached_step, 60);
  EXPECT_GE(g.run.executed.back().v, 14.0);
}

TEST(Scenes, AnOrientationIntervalOffThePathsHeadingIsMetByTheGoalHeadingRow) {
  // A 4 m x 2.5 m rectangle between the two lanes 60 m ahead that counts only with a heading of
  // 0.30-0.40 rad (the path's is 0): crossing it at that angle, not parallel to the path. The
  // lattice's lane changes cross at most ~0.2 rad at 10 m/s; the goal heading row ends at the
  // rectangle's middle with the heading inside the interval.
  Scene scene = straight_road(-1.75, 5.25);
  core::GoalState gs;
  gs.step_lo = 0;
  gs.step_hi = 100;
  gs.areas.push_back(core::GoalArea::from_polygon({{58.0, 0.5}, {62.0, 0.5}, {62.0, 3.0}, {58.0, 3.0}}));
  gs.orientation = core::Interval{0.30, 0.40};
  scene.goal.states = {gs};
  scene.goal.project(scene.reference);
  SamplingPlannerConfig with_row = sampling_planner_preset("goal_directed");
  ASSERT_TRUE(with_row.sampling.goal_heading_target);
  SamplingPlanner planner(with_row);
  const GoalRun g = run_to_goal(planner, scene, start_state(0.0, 10.0), 100);
  ASSERT_GE(g.reached_step, 0) << "final x " << g.run.executed.back().x << " y " << g.run.executed.back().y;
  const core::State& at = g.run.executed.back();
  EXPECT_TRUE(core::orientation_in(*gs.orientation, at.yaw)) << "yaw " << at.yaw;
  EXPECT_GE(at.x, 58.0 - 1e-6);
  EXPECT_LE(at.x, 62.0 + 1e-6);
  // The same lattice without the row never meets the interval.
  SamplingPlannerConfig without_row = with_row;
  without_row.sampling.goal_heading_target = false;
  SamplingPlanner plain(without_row);
  const GoalRun p = run_to_goal(plain, scene, start_state(0.0, 10.0), 100);
  EXPECT_EQ(p.reached_step, -1) << "reached at " << p.reached_step;
}

TEST(Scenes, RoadNarrowerThanTheCarGivesAnEmergencyTrajectory) {
  Scene scene;
  scene.drivable = testing::rectangle_area(-30.0, 400.0, -0.6, 0.6);  // 1.2 m < 1.61 m
  SamplingPlanner planner;
  testing::BumpRisk risk;
  const core::PredictionSet pred;
  core::PlanningContext ctx;
  ctx.ego = start_state(0.0, 10.0);
  ctx.reference = &scene.reference;
  ctx.drivable = &scene.drivable;
  ctx.predictions = &pred;
  ctx.risk = &risk;
  const core::PlanResult plan = planner.plan(ctx);
  EXPECT_EQ(plan.status, core::PlanStatus::emergency);
  EXPECT_EQ(plan.reason, "no_candidate_passed");
  ASSERT_EQ(plan.trajectory.states.size(), 31u);
  EXPECT_TRUE(plan.candidates.at(static_cast<std::size_t>(planner.last_details().selected)).emergency);
  for (const auto& c : plan.candidates) {
    EXPECT_TRUE(c.tier == core::CandidateTier::off_road || c.tier == core::CandidateTier::infeasible);
  }
  EXPECT_EQ(planner.last_details().rejections[Rejection::none], 0);
  EXPECT_GT(planner.last_details().rejections[Rejection::off_road], 0);
}

TEST(Planner, ResultCarriesTiersCostsCountsAndTimings) {
  const Scene scene = stopped_car_scene();
  SamplingPlannerConfig config;
  config.selection.lazy_risk = false;  // every candidate's cost, to check them all
  SamplingPlanner planner(config);
  testing::BumpRisk risk;
  const core::PredictionSet pred = testing::predictions(scene.obstacles, 0.0, 30);
  const core::PlanningContext ctx = context_of(scene, pred, risk, start_state(0.0, 12.0));
  const core::PlanResult plan = planner.plan(ctx);
  const SamplingPlanDetails& det = planner.last_details();
  ASSERT_EQ(plan.candidates.size(), 241u);
  ASSERT_EQ(det.info.size(), 241u);
  int total = 0;
  for (const int n : det.rejections.count) total += n;
  EXPECT_EQ(total, 241);
  EXPECT_GT(det.rejections[Rejection::collision_check], 0);  // straight on at speed hits it
  EXPECT_GT(det.rejections[Rejection::off_road], 0);         // d = -3.5 leaves the road
  EXPECT_GT(det.rejections[Rejection::none], 0);
  EXPECT_EQ(plan.status, core::PlanStatus::ok);
  const core::Candidate& chosen = plan.candidates[static_cast<std::size_t>(det.selected)];
  EXPECT_EQ(chosen.tier, core::CandidateTier::valid);
  for (const auto& c : plan.candidates) {
    if (c.tier == core::CandidateTier::valid && !c.emergency) {
      EXPECT_GE(c.cost.total, chosen.cost.total);
    }
    if (c.tier != core::CandidateTier::infeasible) {
      EXPECT_NEAR(c.cost.total, 50 * c.cost.risk + 50 * c.cost.boundary + c.cost.target + 0.5 * c.cost.global_path, 1e-9);
    }
    if (c.tier == core::CandidateTier::off_road) {
      EXPECT_GT(c.cost.boundary, 0.0);
    }
    if (c.tier != core::CandidateTier::valid) {
      EXPECT_EQ(c.cost.goal, 0.0);  // C_goal ranks valid candidates only
    }
  }
  EXPECT_GT(plan.timings.total_ms, 0.0);
  EXPECT_GE(plan.timings.total_ms, plan.timings.candidates_ms);
  // Same input, same plan (buffers reused across cycles).
  const core::PlanResult again = planner.plan(ctx);
  EXPECT_EQ(again.trajectory.states.back().x, plan.trajectory.states.back().x);
  std::cout << "[planner] timings ms: total " << plan.timings.total_ms << " candidates " << plan.timings.candidates_ms
            << " checks " << plan.timings.checks_ms << " cost+select " << plan.timings.risk_ms << "\n";
}

TEST(Planner, LazyRiskSelectsWhatEvaluatingEveryCandidateSelects) {
  // Random two-lane scenes with up to four obstacles (stopped, slower, oncoming), the ego at
  // random speeds and lateral offsets: the lazy selection must pick the same candidate with the
  // same cost and status as the exhaustive one, with fewer risk evaluations overall.
  SamplingPlannerConfig exhaustive_config;
  exhaustive_config.selection.lazy_risk = false;
  SamplingPlanner exhaustive(exhaustive_config);
  SamplingPlanner lazy;  // the default
  ASSERT_TRUE(lazy.config().selection.lazy_risk);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  long evaluated_lazy = 0, evaluated_all = 0;
  int fallbacks = 0, skipped_checked = 0;
  for (int trial = 0; trial < 60; ++trial) {
    Scene scene;
    scene.drivable = testing::rectangle_area(-30.0, 400.0, -1.75, 5.25);
    const int n = static_cast<int>(u(rng) * 5.0);
    for (int i = 0; i < n; ++i) {
      const double lane = u(rng) < 0.5 ? 0.0 : 3.5;
      const double v = u(rng) < 0.3 ? 0.0 : (u(rng) < 0.5 ? -8.0 : 4.0 + 6.0 * u(rng));
      scene.obstacles.push_back({i + 1, 10.0 + 50.0 * u(rng), lane, v < 0.0 ? std::numbers::pi : 0.0, std::abs(v)});
    }
    const double s_goal = 150.0 + 100.0 * u(rng);
    scene.goal = band(scene, s_goal, s_goal + 10.0, 8.0, 16.0);
    core::State ego = start_state(0.0, 3.0 + 12.0 * u(rng));
    ego.y = 0.6 * (u(rng) - 0.5);
    const core::PredictionSet pred = testing::predictions(scene.obstacles, 0.0, 30);
    testing::BumpRisk risk;
    const core::PlanningContext ctx = context_of(scene, pred, risk, ego);
    const core::PlanResult a = exhaustive.plan(ctx);
    const core::PlanResult b = lazy.plan(ctx);
    const SamplingPlanDetails& da = exhaustive.last_details();
    const SamplingPlanDetails& db = lazy.last_details();
    ASSERT_EQ(db.selected, da.selected) << "trial " << trial;
    EXPECT_EQ(b.status, a.status) << "trial " << trial;
    EXPECT_EQ(b.reason, a.reason) << "trial " << trial;
    ASSERT_EQ(b.trajectory.states.size(), a.trajectory.states.size());
    EXPECT_EQ(b.trajectory.states.back().x, a.trajectory.states.back().x) << "trial " << trial;
    EXPECT_EQ(b.trajectory.states.back().y, a.trajectory.states.back().y) << "trial " << trial;
    if (da.selected >= 0) {
      const auto i = static_cast<std::size_t>(da.selected);
      EXPECT_EQ(b.candidates[i].cost.total, a.candidates[i].cost.total) << "trial " << trial;
      EXPECT_EQ(b.candidates[i].cost.risk, a.candidates[i].cost.risk) << "trial " << trial;
    }
    fallbacks += a.status != core::PlanStatus::ok ? 1 : 0;
    evaluated_lazy += db.risk_evaluations;
    evaluated_all += da.risk_evaluations;
    // What the lazy planner skipped says so, and its other terms are those of the exhaustive one.
    for (std::size_t i = 0; i < b.candidates.size(); ++i) {
      if (b.candidates[i].tier == core::CandidateTier::infeasible || !std::isnan(b.candidates[i].cost.total)) continue;
      EXPECT_TRUE(std::isnan(b.candidates[i].cost.risk));
      EXPECT_EQ(b.candidates[i].cost.target, a.candidates[i].cost.target);
      EXPECT_EQ(b.candidates[i].cost.global_path, a.candidates[i].cost.global_path);
      const core::Candidate& chosen = a.candidates[static_cast<std::size_t>(da.selected)];
      if (a.candidates[i].tier == chosen.tier && a.candidates[i].emergency == chosen.emergency) {
        EXPECT_GE(a.candidates[i].cost.total, chosen.cost.total) << "trial " << trial << ", candidate " << i;
      }
      ++skipped_checked;
    }
  }
  EXPECT_GT(skipped_checked, 0);
  EXPECT_LT(evaluated_lazy, evaluated_all / 2);
  std::cout << "[lazy risk] risk evaluations " << evaluated_lazy << " of " << evaluated_all << ", " << fallbacks
            << " of 60 scenes without a valid candidate\n";
}

TEST(Planner, CandidatesAreCopiedOnlyWhenTheContextWantsThem) {
  const Scene scene = stopped_car_scene();
  SamplingPlanner planner;
  testing::BumpRisk risk;
  const core::PredictionSet pred = testing::predictions(scene.obstacles, 0.0, 30);
  core::PlanningContext ctx = context_of(scene, pred, risk, start_state(0.0, 12.0));
  const core::PlanResult with = planner.plan(ctx);
  ctx.keep_candidates = false;
  const core::PlanResult without = planner.plan(ctx);
  EXPECT_EQ(with.candidates.size(), 241u);
  EXPECT_TRUE(without.candidates.empty());
  EXPECT_EQ(without.status, with.status);
  ASSERT_EQ(without.trajectory.states.size(), with.trajectory.states.size());
  for (std::size_t k = 0; k < with.trajectory.states.size(); ++k) {
    EXPECT_EQ(without.trajectory.states[k].x, with.trajectory.states[k].x);
    EXPECT_EQ(without.trajectory.states[k].y, with.trajectory.states[k].y);
  }
}

TEST(Planner, NoFeasibleCandidateBrakesAlongTheHeadingInsteadOfHoldingAStateInPlace) {
  // An ego state no candidate can leave within the limits (here: far beyond the maximum
  // acceleration, as after a state the lattice never plans). An infeasible candidate holds its
  // last state from its first infeasible step on (position fixed, speed kept), which is no
  // motion: the planner brakes along the heading instead.
  const Scene scene = stopped_car_scene();
  SamplingPlanner planner;
  testing::BumpRisk risk;
  const core::PredictionSet pred = testing::predictions(scene.obstacles, 0.0, 30);
  core::State ego = start_state(0.0, 10.0);
  ego.a = 40.0;
  ego.curvature = 0.5;
  const core::PlanResult plan = planner.plan(context_of(scene, pred, risk, ego));
  for (const auto& c : plan.candidates) ASSERT_EQ(c.tier, core::CandidateTier::infeasible);
  EXPECT_EQ(plan.status, core::PlanStatus::emergency);
  EXPECT_EQ(plan.reason, "no_feasible_candidate: braking");
  EXPECT_EQ(planner.last_details().selected, -1);
  const auto& st = plan.trajectory.states;
  ASSERT_EQ(st.size(), 31u);
  for (std::size_t k = 1; k < st.size(); ++k) {
    // every step moves by what its speeds say: no state held in place with a speed
    const double ds = std::hypot(st[k].x - st[k - 1].x, st[k].y - st[k - 1].y);
    const double trapezoid = 0.5 * (st[k].v + st[k - 1].v) * 0.1;
    if (st[k].v > 0.0) {
      EXPECT_NEAR(ds, trapezoid, 1e-6) << "step " << k;
    } else {
      EXPECT_LE(ds, trapezoid + 1e-9) << "step " << k;  // stops within the step
    }
    EXPECT_LE(st[k].v, st[k - 1].v);
  }
  EXPECT_GT(st[1].x, st[0].x);
}

TEST(Planner, NoRiskModelAndNoDrivableAreaStillPlan) {
  Scene scene;
  SamplingPlanner planner;
  core::PlanningContext ctx;
  ctx.ego = start_state(0.0, 8.0);
  ctx.reference = &scene.reference;
  const core::PlanResult plan = planner.plan(ctx);
  EXPECT_EQ(plan.status, core::PlanStatus::ok);
  EXPECT_EQ(plan.trajectory.states.size(), 31u);
  ctx.reference = nullptr;
  EXPECT_THROW((void)planner.plan(ctx), std::invalid_argument);
}

TEST(Planner, EgoOutsideTheFrameGetsABrakingTrajectory) {
  SamplingPlanner planner;
  const core::ReferencePath ref = testing::straight_path(0.0, 50.0);
  core::PlanningContext ctx;
  ctx.ego = start_state(-30.0, 8.0);  // before the start of the path
  ctx.reference = &ref;
  const core::PlanResult plan = planner.plan(ctx);
  ASSERT_EQ(plan.trajectory.states.size(), 31u);
  if (plan.status == core::PlanStatus::failed) {
    EXPECT_NEAR(plan.trajectory.states.back().v, 0.0, 1e-9);
  }
}

}  // namespace uap::planning
