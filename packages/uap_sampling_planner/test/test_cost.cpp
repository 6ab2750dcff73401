// Cost terms of eq. 4: boundary harm, desired speed, target and global-path terms.
#include "uap_sampling_planner/cost.hpp"

#include <gtest/gtest.h>

namespace uap::planning {

TEST(Cost, BoundaryHarmIsTheIgnoreAngleLogistic) {
  const CostConfig c;
  EXPECT_NEAR(boundary_harm(10.0, c), 0.061, 1e-3);
  EXPECT_NEAR(boundary_harm(20.0, c), 0.291, 1e-3);
  EXPECT_NEAR(boundary_harm(30.0, c), 0.723, 1e-3);
  EXPECT_LT(boundary_harm(0.0, c), 0.011);
}

TEST(Cost, DesiredSpeedReachesTheGoalInTheMiddleOfItsWindow) {
  const CostConfig c;
  core::PlanningGoal g;
  g.s_goal_m = 110.0;
  g.time_s = {8.0, 12.0};
  EXPECT_NEAR(desired_speed(g, 10.0, 5.0, 0.0, 3.0, c), 10.0, 1e-12);  // 100 m in 10 s
  EXPECT_NEAR(desired_speed(g, 10.0, 5.0, 11.0, 3.0, c), 30.0, 1e-12);  // 100 m in 1 s: capped
  EXPECT_NEAR(desired_speed(g, 10.0, 5.0, 13.0, 3.0, c), 30.0, 1e-12);  // late: the cap
  EXPECT_NEAR(desired_speed(g, 120.0, 7.0, 0.0, 3.0, c), 7.0, 1e-12);   // past the entry: keep
  g.velocity = core::Interval{4.0, 6.0};
  EXPECT_NEAR(desired_speed(g, 100.0, 8.0, 0.0, 3.0, c), 4.0, 1e-12);  // within reach: 1 m/s, into the interval
  EXPECT_NEAR(desired_speed(core::PlanningGoal{}, 0.0, 3.0, 0.0, 3.0, c), c.no_goal_speed_mps, 1e-12);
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
}

}  // namespace uap::planning
