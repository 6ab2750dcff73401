// PlanningGoal: areas, every condition of the check, alternatives, the projection on a path.
#include "uap_core/goal.hpp"

#include "uap_core/reference_path.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace uap::core {
namespace {

Polygon2 box(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

/// A goal state: the step window [lo, hi] and a box area [x0, x1] x [y0, y1].
GoalState window_box(int lo, int hi, double x0, double y0, double x1, double y1) {
  GoalState g;
  g.step_lo = lo;
  g.step_hi = hi;
  g.areas.push_back(GoalArea::from_polygon(box(x0, y0, x1, y1)));
  return g;
}

State at(double x, double y, double yaw = 0.0, double v = 5.0) {
  State s;
  s.x = x;
  s.y = y;
  s.yaw = yaw;
  s.v = v;
  return s;
}

TEST(GoalArea, PolygonAndCircleContainmentAndDistance) {
  const GoalArea r = GoalArea::from_polygon(box(0, 0, 4, 2));
  EXPECT_TRUE(r.contains({1, 1}));
  EXPECT_FALSE(r.contains({5, 1}));
  EXPECT_DOUBLE_EQ(r.distance({1, 1}), 0.0);
  EXPECT_NEAR(r.distance({7, 1}), 3.0, 1e-12);
  EXPECT_NEAR(r.center.x(), 2.0, 1e-12);
  const GoalArea c = GoalArea::circle({10, 0}, 2.0);
  EXPECT_TRUE(c.contains({11.9, 0}));
  EXPECT_FALSE(c.contains({12.1, 0}));
  EXPECT_NEAR(c.distance({15, 0}), 3.0, 1e-12);
}

TEST(Orientation, IntervalsAreComparedModuloTwoPi) {
  constexpr double pi = std::numbers::pi;
  EXPECT_TRUE(orientation_in({-0.1, 0.1}, 2 * pi + 0.05));
  EXPECT_FALSE(orientation_in({-0.1, 0.1}, 0.2));
  EXPECT_TRUE(orientation_in({3.0, 3.5}, -3.0));  // -3.0 + 2 pi = 3.28
  EXPECT_NEAR(nearest_orientation({0.2, 0.4}, 0.0), 0.2, 1e-12);
  EXPECT_NEAR(nearest_orientation({0.2, 0.4}, 0.3), 0.3, 1e-12);
}

// One goal state with every field kind: each condition can fail alone, and the check names it.
TEST(PlanningGoal, EveryFieldKindIsCheckedAndNamed) {
  PlanningGoal goal;
  GoalState g = window_box(40, 42, 10, -1, 14, 1);
  g.areas.push_back(GoalArea::circle({30, 0}, 1.0));
  g.velocity = Interval{2.0, 4.0};
  g.orientation = Interval{-0.2, 0.2};
  goal.states.push_back(g);

  EXPECT_TRUE(goal.check(at(12, 0, 0.0, 3.0), 41).reached);
  EXPECT_TRUE(goal.check(at(30.5, 0, 0.1, 3.0), 40).reached);  // the second area
  EXPECT_EQ(failing_conditions(goal.conditions(0, at(20, 0, 0.0, 3.0), 41)), "position");
  EXPECT_EQ(failing_conditions(goal.conditions(0, at(12, 0, 0.5, 3.0), 41)), "orientation");
  EXPECT_EQ(failing_conditions(goal.conditions(0, at(12, 0, 0.0, 5.0), 41)), "velocity");
  EXPECT_EQ(failing_conditions(goal.conditions(0, at(12, 0, 0.0, 3.0), 43)), "time");
  const GoalCheck early = goal.check(at(12, 0, 0.0, 3.0), 39);
  EXPECT_FALSE(early.reached);
  EXPECT_TRUE(early.position_ok);
  EXPECT_EQ(goal.last_step(), 42);
}

TEST(PlanningGoal, AnyGoalStateReachedIsSuccessAndNamesWhichOne) {
  PlanningGoal goal;
  const GoalState first = window_box(10, 12, 0, -1, 2, 1);
  const GoalState second = window_box(50, 60, 40, -1, 44, 1);
  goal.states = {first, second};
  EXPECT_FALSE(goal.check(at(42, 0), 20).reached);
  const GoalCheck c = goal.check(at(42, 0), 55);
  EXPECT_TRUE(c.reached);
  EXPECT_EQ(c.goal_index, 1);
}

TEST(PlanningGoal, ProjectionGivesTheAreasArcLengthAndLateralRange) {
  const ReferencePath path({{0, 0}, {100, 0}});
  PlanningGoal goal;
  GoalState g;
  g.areas.push_back(GoalArea::from_polygon(box(40, -1, 44, 1)));  // across the path
  g.areas.push_back(GoalArea::from_polygon(box(60, 2, 64, 5)));   // beside it, on the left
  goal.states.push_back(g);
  goal.project(path);
  const auto& p = goal.states[0].projections;
  ASSERT_EQ(p.size(), 2u);
  ASSERT_TRUE(p[0].valid);
  EXPECT_TRUE(p[0].on_path);
  EXPECT_NEAR(p[0].s_m.lo, 40.0, 1e-6);
  EXPECT_NEAR(p[0].s_m.hi, 44.0, 1e-6);
  EXPECT_NEAR(p[0].on_path_s_m.lo, 40.0, 0.51);
  ASSERT_TRUE(p[1].valid);
  EXPECT_FALSE(p[1].on_path);
  EXPECT_NEAR(p[1].d_m.lo, 2.0, 1e-6);
  EXPECT_NEAR(p[1].d_m.hi, 5.0, 1e-6);
}

TEST(PlanningGoal, OnPathBandIsARealArea) {
  const ReferencePath path({{0, 0}, {100, 0}});
  const PlanningGoal goal = PlanningGoal::on_path(path, 50, 60, -2, 2, 3.0, 4.0);
  EXPECT_EQ(goal.states[0].step_lo, 30);
  EXPECT_EQ(goal.states[0].step_hi, 40);
  EXPECT_TRUE(goal.check(at(55, 1), 35).reached);
  EXPECT_FALSE(goal.check(at(61, 0), 35).reached);
  EXPECT_FALSE(goal.check(at(55, 2.5), 35).reached);
}

}  // namespace
}  // namespace uap::core
