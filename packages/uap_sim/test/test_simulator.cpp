// The closed loop on generated scenarios: the witness succeeds, and injected faults are detected
// (collision at the right step with the right obstacle, off-road, timeout, late).
#include "scenes.hpp"
#include "uap_scenario/io.hpp"
#include "uap_sim/generator.hpp"
#include "uap_sim/replay_planner.hpp"
#include "uap_sim/simulator.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace uap;

struct Case {
  scenario::Scenario sc;
  sim::Solution sol;
};

Case generated(sim::ScenarioKind kind, std::uint64_t seed) {
  const auto g = sim::generate_scenario(kind, seed, "ZAM_UAPTest-1_1_T-1");
  // Through the file formats, as the evaluation sees them.
  Case c{scenario::read_scenario_string(scenario::write_scenario_string(g.scenario), "generated"),
         sim::read_solution_string(sim::write_solution_string(g.solution), "generated.solution")};
  return c;
}

sim::SimulationResult replay(const Case& c, const core::Trajectory& t) {
  sim::ClosedLoop loop(c.sc, c.sc.planning_problems.front().id);
  sim::ReplayPlanner p(t, c.sol.first_step);
  return loop.run(p, nullptr, nullptr, sim::PerceptionConfig{});
}

TEST(Outcome, NamesRoundTrip) {
  for (const auto o : {sim::Outcome::success, sim::Outcome::late, sim::Outcome::collision, sim::Outcome::off_road,
                       sim::Outcome::timeout}) {
    EXPECT_EQ(sim::parse_outcome(sim::to_string(o)), o);
  }
  EXPECT_THROW((void)sim::parse_outcome("crash"), std::invalid_argument);
}

TEST(ClosedLoop, WitnessReachesTheGoalInTime) {
  const Case c = generated(sim::ScenarioKind::highway, 7);
  const auto r = replay(c, c.sol.trajectory);
  EXPECT_EQ(r.outcome, sim::Outcome::success);
  const auto& g = c.sc.planning_problems.front().goals.front();
  EXPECT_TRUE(g.time_step.contains(r.outcome_step));
  EXPECT_GT(r.mean_speed_mps, 1.0);
  EXPECT_EQ(r.planned_steps, r.outcome_step);  // one plan per step before the outcome
  EXPECT_NEAR(r.time_to_goal_s, r.outcome_step * 0.1, 1e-9);
}

TEST(FaultInjection, WitnessShiftedIntoAnObstacleCollidesAtThatStep) {
  const Case c = generated(sim::ScenarioKind::highway, 11);
  const int k0 = 20;
  // An obstacle present at k0.
  const scenario::Obstacle* target = nullptr;
  for (const auto& o : c.sc.obstacles) {
    if (o.state_at(k0) && o.state_at(k0 + 5)) {
      target = &o;
      break;
    }
  }
  ASSERT_NE(target, nullptr);
  core::Trajectory t = c.sol.trajectory;
  for (int k = k0; k < static_cast<int>(t.states.size()); ++k) {
    const auto st = target->state_at(k);
    if (!st) break;
    auto& s = t.states[static_cast<std::size_t>(k)];
    s.x = st->position.x();
    s.y = st->position.y();
    s.yaw = st->orientation;
  }
  const auto r = replay(c, t);
  EXPECT_EQ(r.outcome, sim::Outcome::collision);
  EXPECT_EQ(r.outcome_step, k0);
  EXPECT_EQ(r.collision_obstacle, target->id);
}

TEST(FaultInjection, WitnessShiftedOffTheRoadIsOffRoad) {
  const Case c = generated(sim::ScenarioKind::intersection, 5);
  const int k0 = 15;
  core::Trajectory t = c.sol.trajectory;
  for (std::size_t k = k0; k < t.states.size(); ++k) {
    auto& s = t.states[k];
    s.x += -std::sin(s.yaw) * 40.0;  // 40 m to the left of where it drove
    s.y += std::cos(s.yaw) * 40.0;
  }
  const auto r = replay(c, t);
  EXPECT_EQ(r.outcome, sim::Outcome::off_road);
  EXPECT_EQ(r.outcome_step, k0);
}

TEST(FaultInjection, WitnessStoppedEarlyTimesOut) {
  const Case c = generated(sim::ScenarioKind::highway, 3);
  const int k0 = 5;
  core::Trajectory t = c.sol.trajectory;
  const core::State hold = t.states[k0];
  for (std::size_t k = k0; k < t.states.size(); ++k) {
    t.states[k] = hold;
    t.states[k].v = 0.0;
  }
  const auto r = replay(c, t);
  // Standing still it is hit from behind or times out; never a success.
  ASSERT_TRUE(r.outcome == sim::Outcome::timeout || r.outcome == sim::Outcome::collision) << sim::to_string(r.outcome);
  if (r.outcome == sim::Outcome::timeout) {
    EXPECT_EQ(r.outcome_step, r.limit_step);
    const auto& g = c.sc.planning_problems.front().goals.front();
    EXPECT_GE(r.limit_step, g.time_step.hi);
    EXPECT_LE(r.limit_step, g.time_step.hi + 20);
  }
}

TEST(FaultInjection, StoppedEarlyOnAnEmptyRoadTimesOutAtGoalEndPlusTwoSeconds) {
  auto sc = sim::testing::straight_road(2, 300.0, {}, 0, 10.0, 1.75, 0.0, 40, 60, 200.0, 1.75);
  sim::ClosedLoop loop(sc, 9000);
  sim::testing::ConstantVelocityPlanner p;  // v = 0: stays
  const auto r = loop.run(p, nullptr, nullptr, {});
  EXPECT_EQ(r.outcome, sim::Outcome::timeout);
  EXPECT_EQ(r.outcome_step, 80);
}

TEST(ClosedLoop, ArrivingAfterTheIntervalIsLate) {
  // 10 m/s from x = 10; the goal box (10 m long) at x = 110 is entered at step 95, after [40, 80].
  auto sc = sim::testing::straight_road(2, 300.0, {}, 0, 10.0, 1.75, 10.0, 40, 80, 110.0, 1.75);
  sim::ClosedLoop loop(sc, 9000);
  sim::testing::ConstantVelocityPlanner p;
  const auto r = loop.run(p, nullptr, nullptr, {});
  EXPECT_EQ(r.outcome, sim::Outcome::late);
  EXPECT_EQ(r.outcome_step, 95);
  EXPECT_NEAR(r.mean_speed_mps, 10.0, 1e-9);
}

TEST(ClosedLoop, RearEndCollisionNamesTheObstacleAndStep) {
  // A parked car 50 m ahead in the ego's lane: at 10 m/s the boxes touch after (50 - 4.5) / 10 s.
  std::vector<sim::testing::MovingObstacle> obs = {{1234, core::ObstacleType::car, 4.5, 1.8, 60.0, 1.75, 0.0},
                                                   {1300, core::ObstacleType::car, 4.5, 1.8, 60.0, 5.25, 0.0}};
  auto sc = sim::testing::straight_road(2, 300.0, obs, 200, 10.0, 1.75, 10.0, 40, 80, 250.0, 1.75);
  sim::ClosedLoop loop(sc, 9000);
  sim::testing::ConstantVelocityPlanner p;
  const auto r = loop.run(p, nullptr, nullptr, {});
  EXPECT_EQ(r.outcome, sim::Outcome::collision);
  EXPECT_EQ(r.collision_obstacle, 1234);
  // Ego front at 10 + 2.254 + k; obstacle rear at 57.75: first overlap at k = 46 (x = 55.5).
  EXPECT_EQ(r.outcome_step, 46);
}

TEST(ClosedLoop, CandidatesAreAskedForOnlyOnTheRecordedSteps) {
  // Candidates are only drawn: the loop asks for them on the steps it snapshots (and when an
  // observer sees every plan), so planners may skip the copy elsewhere.
  struct Probe : sim::testing::ConstantVelocityPlanner {
    std::vector<bool> keep;
    core::PlanResult plan(const core::PlanningContext& c) override {
      keep.push_back(c.keep_candidates);
      return ConstantVelocityPlanner::plan(c);
    }
  };
  auto sc = sim::testing::straight_road(2, 300.0, {}, 200, 10.0, 1.75, 10.0, 40, 80, 250.0, 1.75);
  sim::SimulationConfig config;
  config.record_plans_every = 3;
  sim::ClosedLoop loop(sc, 9000, config);
  Probe p;
  const auto r = loop.run(p, nullptr, nullptr, {});
  ASSERT_GT(p.keep.size(), 10u);
  int recorded = 0;
  for (std::size_t i = 0; i < p.keep.size(); ++i) {
    EXPECT_EQ(p.keep[i], i % 3 == 0) << "planned step " << i;
    const bool snap = r.steps[i].snapshot != nullptr;
    EXPECT_EQ(snap, i % 3 == 0) << "planned step " << i;
    recorded += snap ? 1 : 0;
  }
  EXPECT_GT(recorded, 3);
  Probe watched;
  sim::ClosedLoop plain(sc, 9000);
  (void)plain.run(watched, nullptr, nullptr, {}, [](const sim::StepRecord&, const std::vector<core::ObservedObstacle>&,
                                                    const core::PlanResult*) {});
  ASSERT_FALSE(watched.keep.empty());
  for (const bool k : watched.keep) EXPECT_TRUE(k);
}

TEST(ClosedLoop, UnknownPlanningProblemIsAnError) {
  auto sc = sim::testing::straight_road(1, 100.0, {}, 0, 10.0, 1.75, 0.0, 10, 20, 50.0, 1.75);
  EXPECT_THROW(sim::ClosedLoop(sc, 1), std::invalid_argument);
}

}  // namespace
