// The closed loop on generated scenarios: the witness succeeds, and injected faults are detected
// (collision at the right step with the right obstacle, off-road, timeout, late).
#include "scenes.hpp"
#include "uap_scenario/io.hpp"
#include "uap_generator/generator.hpp"
#include "uap_sim/prediction_memo.hpp"
#include "uap_sim/replay_planner.hpp"
#include "uap_sim/simulator.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

namespace {

using namespace uap;

struct Case {
  scenario::Scenario sc;
  generator::Solution sol;
};

Case generated(generator::ScenarioKind kind, std::uint64_t seed) {
  const auto g = generator::generate_scenario(kind, seed, "ZAM_UAPTest-1_1_T-1");
  // Through the file formats, as the evaluation sees them.
  Case c{scenario::read_scenario_string(scenario::write_scenario_string(g.scenario), "generated"),
         generator::read_solution_string(generator::write_solution_string(g.solution), "generated.solution")};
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
  const Case c = generated(generator::ScenarioKind::highway, 7);
  const auto r = replay(c, c.sol.trajectory);
  EXPECT_EQ(r.outcome, sim::Outcome::success);
  const auto& g = c.sc.planning_problems.front().goals.front();
  EXPECT_TRUE(g.time_step.contains(r.outcome_step));
  EXPECT_GT(r.mean_speed_mps, 1.0);
  EXPECT_EQ(r.planned_steps, r.outcome_step);  // one plan per step before the outcome
  EXPECT_NEAR(r.time_to_goal_s, r.outcome_step * 0.1, 1e-9);
}

TEST(FaultInjection, WitnessShiftedIntoAnObstacleCollidesAtThatStep) {
  const Case c = generated(generator::ScenarioKind::highway, 11);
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
  const Case c = generated(generator::ScenarioKind::intersection, 5);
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
  const Case c = generated(generator::ScenarioKind::highway, 3);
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

/// Predicts every observed obstacle standing still; counts its calls and takes `sleep_ms` each.
struct CountingPredictor final : core::Predictor {
  int* calls;
  int sleep_ms;
  CountingPredictor(int* c, int s) : calls(c), sleep_ms(s) {}
  [[nodiscard]] std::string_view name() const override { return "counting"; }
  core::PredictionSet predict(const std::vector<core::ObservedObstacle>& observed, double t0, int n, double dt) override {
    ++*calls;
    if (sleep_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(sleep_ms));
    core::PredictionSet p;
    p.t0_s = t0;
    p.dt_s = dt;
    for (const auto& o : observed) {
      core::ObstaclePrediction op(o.id, o.type, o.length_m, o.width_m, 1, 1, n);
      op.set_weight(0, 0, 1.0);
      for (int t = 0; t < n; ++t) op.at(0, 0, t).mean = core::Vec2(o.history.back().state.x, o.history.back().state.y);
      p.obstacles.push_back(std::move(op));
    }
    return p;
  }
};

std::vector<core::ObservedObstacle> one_observed(double x) {
  core::ObservedObstacle o;
  o.id = 7;
  o.type = core::ObstacleType::car;
  o.length_m = 4.5;
  o.width_m = 1.8;
  for (int k = 0; k < 3; ++k) {
    core::ObservedSample s;
    s.step = k;
    s.observed = k != 1;  // a gap
    s.state.x = x + k;
    s.state.y = 1.75;
    o.history.push_back(s);
  }
  return {o};
}

TEST(PredictionMemo, TheSameInputIsComputedOnceAndAnyDifferenceIsComputedAgain) {
  int calls = 0;
  sim::PredictionMemo memo;
  sim::MemoizedPredictor a(std::make_unique<CountingPredictor>(&calls, 0), "model A", memo);
  sim::MemoizedPredictor b(std::make_unique<CountingPredictor>(&calls, 0), "model A", memo);
  sim::MemoizedPredictor other(std::make_unique<CountingPredictor>(&calls, 0), "model B", memo);
  const auto p1 = a.predict(one_observed(10.0), 1.0, 30, 0.1);
  EXPECT_FALSE(a.last_reused_ms().has_value());
  const auto p2 = b.predict(one_observed(10.0), 1.0, 30, 0.1);  // another run, the same predictor
  EXPECT_EQ(calls, 1);
  ASSERT_TRUE(b.last_reused_ms().has_value());
  EXPECT_GE(*b.last_reused_ms(), 0.0);
  ASSERT_EQ(p2.obstacles.size(), 1u);
  EXPECT_EQ(p2.obstacles[0].at(0, 0, 29).mean, p1.obstacles[0].at(0, 0, 29).mean);
  (void)other.predict(one_observed(10.0), 1.0, 30, 0.1);  // another predictor identity
  EXPECT_EQ(calls, 2);
  (void)a.predict(one_observed(10.0 + 1e-12), 1.0, 30, 0.1);  // one coordinate differs
  EXPECT_EQ(calls, 3);
  (void)a.predict(one_observed(10.0), 1.0, 20, 0.1);  // another horizon
  (void)a.predict(one_observed(10.0), 1.1, 30, 0.1);  // another time
  auto hidden = one_observed(10.0);
  hidden[0].history[2].observed = false;  // the same states, one sample unobserved
  (void)a.predict(hidden, 1.0, 30, 0.1);
  EXPECT_EQ(calls, 6);
  EXPECT_EQ(memo.hits(), 1u);
  EXPECT_EQ(memo.misses(), 6u);
  memo.clear();
  (void)b.predict(one_observed(10.0), 1.0, 30, 0.1);
  EXPECT_EQ(calls, 7) << "cleared between scenarios";
}

TEST(PredictionMemo, IdentityIsThePredictorAndItsParametersNotTheRiskOrPlanner) {
  sim::MethodSpec a;
  a.name = "a";
  a.predictor = "network";
  a.risk = "wR";
  a.params = {{"model", "models/sau_lau"}, {"risk_config", "r1.yaml"}, {"planner_config", "p1.yaml"}};
  sim::MethodSpec b = a;
  b.name = "b";
  b.risk = "maxR";
  b.planner = "refined";
  b.params["risk_config"] = "r2.yaml";
  b.params["planner_config"] = "p2.yaml";
  EXPECT_EQ(sim::predictor_identity(a), sim::predictor_identity(b));
  sim::MethodSpec fewer = a;
  fewer.params["members"] = "2";
  EXPECT_NE(sim::predictor_identity(a), sim::predictor_identity(fewer));
  sim::MethodSpec fixed = a;
  fixed.params["covariance"] = "fixed";
  EXPECT_NE(sim::predictor_identity(a), sim::predictor_identity(fixed));
  sim::MethodSpec cv = a;
  cv.predictor = "cv";
  EXPECT_NE(sim::predictor_identity(a), sim::predictor_identity(cv));
  sim::MethodSpec none;
  none.predictor = "none";
  EXPECT_TRUE(sim::predictor_identity(none).empty());
}

TEST(ClosedLoop, AReusedPredictionIsChargedTheTimeItTookToCompute) {
  // A predictor that takes 20 ms: the second run takes every prediction from the memo, and its
  // cycle times still include the 20 ms, so plan_ms means the same with and without the memo.
  std::vector<sim::testing::MovingObstacle> obs = {{1234, core::ObstacleType::car, 4.5, 1.8, 150.0, 5.25, 8.0}};
  auto sc = sim::testing::straight_road(2, 300.0, obs, 200, 10.0, 1.75, 10.0, 25, 40, 40.0, 1.75);
  sim::ClosedLoop loop(sc, 9000);
  int calls = 0;
  sim::PredictionMemo memo;
  sim::MemoizedPredictor first(std::make_unique<CountingPredictor>(&calls, 20), "slow", memo);
  sim::MemoizedPredictor second(std::make_unique<CountingPredictor>(&calls, 20), "slow", memo);
  sim::testing::ConstantVelocityPlanner p;
  const auto r1 = loop.run(p, &first, nullptr, {});
  const int computed = calls;
  ASSERT_GT(computed, 3);
  const auto r2 = loop.run(p, &second, nullptr, {});
  EXPECT_EQ(calls, computed) << "the second run computed predictions";
  ASSERT_EQ(r2.plan_ms.size(), r1.plan_ms.size());
  for (const double ms : r2.plan_ms) EXPECT_GE(ms, 20.0);
}

}  // namespace
