// Cost terms of eq. 4: boundary harm, desired speed, target and global-path terms.
#include "uap_sampling_planner/cost.hpp"

#include "uap_core/reference_path.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace uap::planning {

TEST(Cost, BoundaryHarmIsTheIgnoreAngleLogistic) {
  const CostConfig c;
  EXPECT_NEAR(boundary_harm(10.0, c), 0.061, 1e-3);
  EXPECT_NEAR(boundary_harm(20.0, c), 0.291, 1e-3);
  EXPECT_NEAR(boundary_harm(30.0, c), 0.723, 1e-3);
  EXPECT_LT(boundary_harm(0.0, c), 0.011);
}

GoalTarget target(double s_entry, double s_exit, double t_lo, double t_hi) {
  GoalTarget g;
  g.has_goal = true;
  g.has_position = true;
  g.goal_index = 0;
  g.s_entry_m = s_entry;
  g.s_exit_m = s_exit;
  g.t_lo_s = t_lo;
  g.t_hi_s = t_hi;
  return g;
}

TEST(Cost, DesiredSpeedWindowMiddleAimsAtTheAreasMiddleAtTheWindowsMiddle) {
  const CostConfig c;  // window_middle
  EXPECT_NEAR(desired_speed(target(105, 115, 8, 12), 10.0, 5.0, 0.0, 50.0, c), 10.0, 1e-12);  // 100 m in 10 s
  EXPECT_NEAR(desired_speed(target(105, 115, 8, 12), 10.0, 5.0, 11.0, 50.0, c), 50.0, 1e-12);  // 100 m in 1 s: the limit
  EXPECT_NEAR(desired_speed(target(105, 115, 8, 12), 120.0, 7.0, 0.0, 50.0, c), 7.0, 1e-12);   // past: keep
}

TEST(Cost, DesiredSpeedArrivesInsideTheWindowAtThePreferredSpeedWhereItCan) {
  CostConfig c;  // preferred 13.9 m/s, braking 2 m/s^2
  c.desired_speed = DesiredSpeedModel::arrive_in_window;
  const double vmax = 50.0;
  // 100 m to the entry, window [8, 12] s: any speed in [100/12, 110/8] arrives inside; 13.75 < 13.9.
  EXPECT_NEAR(desired_speed(target(110, 120, 8, 12), 10.0, 5.0, 0.0, vmax, c), 110.0 / 8.0, 1e-12);
  // a wide window: the preferred speed, or the current one when faster
  EXPECT_NEAR(desired_speed(target(110, 120, 0, 100), 10.0, 5.0, 0.0, vmax, c), 13.9, 1e-12);
  EXPECT_NEAR(desired_speed(target(110, 120, 0, 100), 10.0, 20.0, 0.0, vmax, c), 20.0, 1e-12);
  // a window closing soon: at least distance / time left (the old 30 m/s cap is gone)
  EXPECT_NEAR(desired_speed(target(110, 120, 0, 2.5), 10.0, 5.0, 0.0, vmax, c), 40.0, 1e-12);
  // inside the area before the window opens: slow enough to be inside when it opens (hold)
  EXPECT_NEAR(desired_speed(target(0, 20, 10, 11), 10.0, 5.0, 0.0, vmax, c), 1.0, 1e-12);
  // a velocity interval [0, 0.5]: the braking curve to its upper end at the entry, inside it the interval
  GoalTarget stop = target(50, 60, 0, 30);
  stop.velocity = core::Interval{0.0, 0.5};
  EXPECT_NEAR(desired_speed(stop, 10.0, 10.0, 0.0, vmax, c), std::sqrt(0.25 + 2.0 * 2.0 * 40.0), 1e-12);
  EXPECT_NEAR(desired_speed(stop, 55.0, 3.0, 0.0, vmax, c), 0.5, 1e-12);
  // no goal: the no-goal speed
  EXPECT_NEAR(desired_speed(GoalTarget{}, 0.0, 3.0, 0.0, vmax, c), c.no_goal_speed_mps, 1e-12);
}

TEST(Cost, GoalTargetSkipsClosedAndUnreachableGoalStates) {
  const core::ReferencePath path({{0, 0}, {500, 0}});
  core::PlanningGoal goal = core::PlanningGoal::on_path(path, 200, 210, -2, 2, 1.0, 2.0);  // 200 m in 2 s: no
  const core::PlanningGoal second = core::PlanningGoal::on_path(path, 80, 90, -2, 2, 6.0, 12.0);
  goal.states.push_back(second.states[0]);
  goal.project(path);
  const CostConfig c;
  const GoalTarget t = select_goal_target(goal, 0.0, 10.0, 0.0, 50.0, 3.0, c);
  EXPECT_EQ(t.goal_index, 1);
  EXPECT_TRUE(t.reachable);
  EXPECT_NEAR(t.s_entry_m, 80.5, 1e-6);
  EXPECT_NEAR(t.s_exit_m, 89.5, 1e-6);
  EXPECT_EQ(t.d_m, 0.0);
  // at t = 13 s both windows have closed: no goal to aim at
  EXPECT_FALSE(select_goal_target(goal, 0.0, 10.0, 13.0, 50.0, 3.0, c).has_goal);
}

// C_goal reads the closed loop's own goal check: a planned state counts when it is inside an area,
// inside the window and inside the velocity / orientation intervals at its own time step.
TEST(Cost, GoalReachIsTheGoalCheckOnEachPlannedState) {
  core::PlanningGoal goal;
  goal.dt_s = 0.1;
  core::GoalState g;
  g.step_lo = 12;
  g.step_hi = 14;
  g.areas.push_back(core::GoalArea::from_polygon({{20, -1}, {24, -1}, {24, 1}, {20, 1}}));
  g.velocity = core::Interval{5.0, 15.0};
  g.orientation = core::Interval{-0.2, 0.2};
  goal.states.push_back(g);
  const auto line = [](double v, double y, double yaw, double x0 = 19.0) {
    core::Trajectory tr;
    for (int k = 0; k <= 30; ++k) {
      core::State s;
      s.t_s = 1.0 + 0.1 * k;  // the cycle starts at step 10
      s.x = x0 + v * 0.1 * k;
      s.y = y;
      s.yaw = yaw;
      s.v = v;
      tr.states.push_back(s);
    }
    return tr;
  };
  GoalReach reach;
  reach.prepare(&goal);
  EXPECT_EQ(reach.first_state(line(10.0, 0.0, 0.0)), 2);   // x = 20 at step 11 (early), 21 at step 12
  EXPECT_EQ(reach.first_state(line(10.0, 1.5, 0.0)), -1);  // 0.5 m beside the area
  EXPECT_EQ(reach.first_state(line(10.0, 0.0, 0.3)), -1);  // heading outside the interval
  EXPECT_EQ(reach.first_state(line(20.0, 0.0, 0.0)), -1);  // too fast
  EXPECT_EQ(reach.first_state(line(10.0, 0.0, 0.0, 0.0)), -1);  // x = 2 .. 4 while the window is open
  EXPECT_EQ(reach.first_state(line(10.0, 0.0, 0.0, 18.0)), 2);   // x = 20 at step 12: on the edge counts
  core::PlanningGoal second = goal;
  second.states.push_back(g);
  second.states.back().step_lo = 40;
  second.states.back().step_hi = 50;
  reach.prepare(&second);
  EXPECT_EQ(reach.first_state(line(10.0, 0.0, 0.0)), 2);  // any one goal state
  reach.prepare(nullptr);
  EXPECT_FALSE(reach.active());
  EXPECT_EQ(reach.first_state(line(10.0, 0.0, 0.0)), -1);
}

TEST(Cost, GoalCostPrefersAnEarlierArrivalAndCountsNothingWhenNoneArrives) {
  EXPECT_EQ(goal_cost(false, -1, 30), 0.0);  // nobody reaches it this cycle: no term
  EXPECT_EQ(goal_cost(false, 5, 30), 0.0);
  EXPECT_EQ(goal_cost(true, -1, 30), 1.0);
  EXPECT_NEAR(goal_cost(true, 30, 30), 0.5, 1e-12);
  EXPECT_NEAR(goal_cost(true, 3, 30), 0.05, 1e-12);
  EXPECT_LT(goal_cost(true, 3, 30), goal_cost(true, 4, 30));
}

TEST(Cost, TargetAndTotal) {
  core::Trajectory tr;
  for (int k = 0; k <= 3; ++k) {
    core::State s;
    s.v = 10.0 + k;  // planned 11, 12, 13 -> mean 12
    tr.states.push_back(s);
  }
  EXPECT_NEAR(target_cost(tr, 10.0), 2.0, 1e-12);
  CostConfig c;
  core::CostTerms t{0.1, 0.2, 2.0, 1.0, 0.0};
  total_cost(t, c);
  EXPECT_NEAR(t.total, 50 * 0.1 + 50 * 0.2 + 1.0 * 2.0 + 0.5 * 1.0, 1e-12);
  t.goal = 1.0;
  total_cost(t, c);
  EXPECT_NEAR(t.total, 50 * 0.1 + 50 * 0.2 + 1.0 * 2.0 + 0.5 * 1.0 + 10.0 * 1.0, 1e-12);
}

}  // namespace uap::planning
