// Tests of the contracts: obstacle-type vocabulary, ObstaclePrediction, status names.
#include "uap_core/obstacle_type.hpp"
#include "uap_core/planner.hpp"
#include "uap_core/prediction.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>

using namespace uap::core;

TEST(ObstacleType, RoundTripsEveryCommonRoadSpelling) {
  std::set<std::string> seen;
  for (int i = 0; i <= static_cast<int>(ObstacleType::median_strip); ++i) {
    const auto t = static_cast<ObstacleType>(i);
    const auto name = to_string(t);
    EXPECT_TRUE(seen.insert(std::string(name)).second) << name;
    const auto back = parse_obstacle_type(name);
    ASSERT_TRUE(back.has_value()) << name;
    EXPECT_EQ(*back, t);
  }
  EXPECT_EQ(seen.size(), 16u);
  EXPECT_EQ(to_string(ObstacleType::priority_vehicle), "priorityVehicle");
  EXPECT_EQ(to_string(ObstacleType::median_strip), "median_strip");
  EXPECT_EQ(parse_obstacle_type("parkedVehicle"), ObstacleType::parked_vehicle);
  EXPECT_FALSE(parse_obstacle_type("Car").has_value());
  EXPECT_FALSE(parse_obstacle_type("spaceship").has_value());
  EXPECT_FALSE(parse_obstacle_type("").has_value());
}

TEST(ObstacleType, Vulnerable) {
  EXPECT_TRUE(is_vulnerable(ObstacleType::pedestrian));
  EXPECT_TRUE(is_vulnerable(ObstacleType::bicycle));
  EXPECT_FALSE(is_vulnerable(ObstacleType::car));
  EXPECT_FALSE(is_vulnerable(ObstacleType::truck));
}

TEST(Prediction, DefaultCovariance) {
  const Mat2 c = default_deterministic_covariance();
  EXPECT_DOUBLE_EQ(c(0, 0), 0.1);
  EXPECT_DOUBLE_EQ(c(1, 1), 0.1);
  EXPECT_DOUBLE_EQ(c(0, 1), 0.0);
  EXPECT_DOUBLE_EQ(c(1, 0), 0.0);
}

namespace {
ObstaclePrediction make(int members, int modes, int steps) {
  ObstaclePrediction p(7, ObstacleType::car, 4.5, 1.8, members, modes, steps);
  for (int m = 0; m < members; ++m) {
    for (int k = 0; k < modes; ++k) {
      for (int t = 0; t < steps; ++t) p.at(m, k, t).mean = Vec2(1.0 * (t + 1), 0.5 * k);
    }
  }
  return p;
}
}  // namespace

TEST(Prediction, DimensionsAndFreshValidity) {
  const auto p = make(3, 2, 5);
  EXPECT_EQ(p.members(), 3);
  EXPECT_EQ(p.modes(), 2);
  EXPECT_EQ(p.steps(), 5);
  EXPECT_EQ(p.obstacle_id(), 7);
  EXPECT_NEAR(p.weight(2, 1), 0.5, 1e-12);
  EXPECT_NO_THROW(p.validate());
  EXPECT_THROW(ObstaclePrediction(1, ObstacleType::car, 1, 1, 0, 1, 1), std::invalid_argument);
}

TEST(Prediction, IndexingIsDistinctPerEntry) {
  auto p = make(2, 3, 4);
  p.at(1, 2, 3).mean = Vec2(42.0, 43.0);
  EXPECT_EQ(p.at(1, 2, 3).mean, Vec2(42.0, 43.0));
  EXPECT_NE(p.at(1, 2, 2).mean, Vec2(42.0, 43.0));
  EXPECT_NE(p.at(0, 2, 3).mean, Vec2(42.0, 43.0));
}

TEST(Prediction, ValidateRejectsBadWeights) {
  auto p = make(2, 2, 3);
  p.set_weight(1, 0, 0.3);  // row 1 sums to 0.8
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p.set_weight(1, 0, 1.5);
  p.set_weight(1, 1, -0.5);  // sums to 1 but negative
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p.set_weight(1, 0, std::numeric_limits<double>::quiet_NaN());
  p.set_weight(1, 1, 0.5);
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p.set_weight(1, 0, 0.25);
  p.set_weight(1, 1, 0.75);
  EXPECT_NO_THROW(p.validate());
}

TEST(Prediction, ValidateRejectsNonFiniteAndBadCovariance) {
  auto p = make(1, 1, 3);
  p.at(0, 0, 1).mean.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p.at(0, 0, 1).mean.x() = 1.0;
  p.at(0, 0, 2).cov(0, 0) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p.at(0, 0, 2).cov << 1.0, 0.2, 0.3, 1.0;  // not symmetric
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p.at(0, 0, 2).cov << 1.0, 2.0, 2.0, 1.0;  // symmetric, indefinite
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p.at(0, 0, 2).cov << -0.1, 0.0, 0.0, 1.0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p.at(0, 0, 2).cov << 1.0, 1.0, 1.0, 1.0;  // singular: the risk models whiten with Sigma^-1/2
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p.at(0, 0, 2).cov << 1.0, 0.999, 0.999, 1.0;  // rho = 0.999 is still positive definite
  EXPECT_NO_THROW(p.validate());
}

TEST(Prediction, HeadingFollowsTheMotionOfTheMean) {
  ObstaclePrediction p(1, ObstacleType::car, 4, 2, 1, 1, 4);
  p.set_initial_heading(0.7);
  // Stands still: the observed heading.
  for (int t = 0; t < 4; ++t) p.at(0, 0, t).mean = Vec2(5.0, 5.0);
  EXPECT_DOUBLE_EQ(p.heading(0, 0, 2), 0.7);
  // Moves north from step 1 on.
  p.at(0, 0, 2).mean = Vec2(5.0, 6.0);
  p.at(0, 0, 3).mean = Vec2(5.0, 6.001);  // < 1 cm: keeps the last heading
  EXPECT_NEAR(p.heading(0, 0, 2), M_PI / 2, 1e-12);
  EXPECT_NEAR(p.heading(0, 0, 3), M_PI / 2, 1e-12);
  EXPECT_DOUBLE_EQ(p.heading(0, 0, 1), 0.7);
}

TEST(Planner, StatusNames) {
  EXPECT_EQ(to_string(PlanStatus::ok), "ok");
  EXPECT_EQ(to_string(PlanStatus::fallback), "fallback");
  EXPECT_EQ(to_string(PlanStatus::emergency), "emergency");
  EXPECT_EQ(to_string(PlanStatus::failed), "failed");
  EXPECT_EQ(to_string(CandidateTier::valid), "valid");
  EXPECT_EQ(to_string(CandidateTier::collision_check_failed), "collision_check_failed");
  EXPECT_EQ(to_string(CandidateTier::off_road), "off_road");
  EXPECT_EQ(to_string(CandidateTier::infeasible), "infeasible");
}
