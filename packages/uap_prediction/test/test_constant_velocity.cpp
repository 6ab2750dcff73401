#include "uap_prediction/constant_velocity.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace core = uap::core;
using uap::prediction::ConstantVelocityPredictor;

namespace {

core::ObservedObstacle moving(int id, double x, double y, double yaw, double v, int step, bool observed = true) {
  core::ObservedObstacle o;
  o.id = id;
  o.type = core::ObstacleType::car;
  o.length_m = 4.5;
  o.width_m = 1.8;
  core::ObservedSample s;
  s.step = step;
  s.observed = observed;
  s.state.t_s = step * 0.1;
  s.state.x = x;
  s.state.y = y;
  s.state.yaw = yaw;
  s.state.v = v;
  o.history.push_back(s);
  return o;
}

}  // namespace

TEST(ConstantVelocity, ExtrapolatesAlongTheHeadingWithTheFixedCovariance) {
  ConstantVelocityPredictor cv;
  const auto set = cv.predict({moving(7, 10.0, 5.0, std::numbers::pi / 2, 4.0, 20)}, 2.0, 30, 0.1);
  ASSERT_EQ(set.obstacles.size(), 1u);
  const auto& p = set.obstacles[0];
  EXPECT_EQ(p.obstacle_id(), 7);
  EXPECT_EQ(p.members(), 1);
  EXPECT_EQ(p.modes(), 1);
  EXPECT_EQ(p.steps(), 30);
  EXPECT_DOUBLE_EQ(p.weight(0, 0), 1.0);
  for (int t = 0; t < 30; ++t) {
    EXPECT_NEAR(p.at(0, 0, t).mean.x(), 10.0, 1e-9);
    EXPECT_NEAR(p.at(0, 0, t).mean.y(), 5.0 + 4.0 * 0.1 * (t + 1), 1e-9);
    EXPECT_TRUE(p.at(0, 0, t).cov.isApprox(core::default_deterministic_covariance()));
  }
  EXPECT_NO_THROW(p.validate());
}

TEST(ConstantVelocity, StartsFromTheLatestObservedSampleAcrossAGap) {
  ConstantVelocityPredictor cv;
  auto o = moving(3, 0.0, 0.0, 0.0, 10.0, 10);
  core::ObservedSample gap = o.history.back();
  gap.step = 11;
  gap.observed = false;
  gap.state.x = 1000.0;  // must be ignored
  o.history.push_back(gap);
  const auto set = cv.predict({o}, 1.1, 5, 0.1);
  ASSERT_EQ(set.obstacles.size(), 1u);
  // seen at t = 1.0 s; step 0 is at 1.2 s: 0.2 s of travel
  EXPECT_NEAR(set.obstacles[0].at(0, 0, 0).mean.x(), 2.0, 1e-9);
}

TEST(ConstantVelocity, LeavesOutNeverObservedObstaclesAndRejectsBadInput) {
  ConstantVelocityPredictor cv;
  EXPECT_TRUE(cv.predict({moving(1, 0, 0, 0, 1, 0, false)}, 0.0, 10, 0.1).obstacles.empty());
  EXPECT_THROW((void)cv.predict({}, 0.0, 0, 0.1), std::invalid_argument);
  EXPECT_THROW((void)cv.predict({}, 0.0, 10, 0.0), std::invalid_argument);
  EXPECT_THROW((void)cv.predict({moving(1, std::numeric_limits<double>::quiet_NaN(), 0, 0, 1, 0)}, 0.0, 10, 0.1),
               std::invalid_argument);
  core::Mat2 bad;
  bad << 1.0, 2.0, 2.0, 1.0;  // indefinite
  EXPECT_THROW(ConstantVelocityPredictor{bad}, std::invalid_argument);
}
