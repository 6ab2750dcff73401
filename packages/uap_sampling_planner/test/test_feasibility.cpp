// Feasibility: constructed over-speed / over-curvature / over-acceleration trajectories are
// rejected for the right reason, the rest is kept.
#include "uap_sampling_planner/candidates.hpp"
#include "uap_sampling_planner/feasibility.hpp"

#include "test_doubles.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace uap::planning {

namespace {

const core::VehicleParameters kVehicle;  // BMW 320i: v_max 50.8, a_max 11.5, v_s 7.319, kappa_max ~0.70

FeasibilityLimits limits() { return FeasibilityLimits::from(kVehicle, FeasibilityConfig{}); }

/// Straight line along x at constant speed v and acceleration a (a only recorded, not integrated).
core::Trajectory straight(double v, double a = 0.0, int steps = 30) {
  core::Trajectory tr;
  for (int k = 0; k <= steps; ++k) {
    core::State s;
    s.t_s = k * 0.1;
    s.x = v * k * 0.1;
    s.v = v;
    s.a = a;
    tr.states.push_back(s);
  }
  return tr;
}

}  // namespace

TEST(Feasibility, LimitsFollowTheVehicle) {
  const auto l = limits();
  EXPECT_NEAR(l.kappa_max_pm, std::tan(1.066) / 2.579, 1e-12);
  EXPECT_DOUBLE_EQ(l.v_max_mps, 50.8);
  EXPECT_DOUBLE_EQ(l.max_acceleration(5.0), 11.5);
  EXPECT_NEAR(l.max_acceleration(20.0), 11.5 * 7.319 / 20.0, 1e-12);
  FeasibilityConfig c;
  c.max_speed_mps = 20.0;
  EXPECT_DOUBLE_EQ(FeasibilityLimits::from(kVehicle, c).v_max_mps, 20.0);
}

TEST(Feasibility, KeepsALegalTrajectory) {
  EXPECT_EQ(check_feasibility(straight(10.0), limits()), Rejection::none);
  EXPECT_EQ(check_feasibility(straight(50.0), limits()), Rejection::none);
  EXPECT_EQ(check_feasibility(straight(20.0, 4.0), limits()), Rejection::none);    // < 11.5 * 7.319 / 20 = 4.21
  EXPECT_EQ(check_feasibility(straight(20.0, -11.5), limits()), Rejection::none);  // exactly -a_max
  EXPECT_EQ(check_feasibility(straight(5.0, 11.5), limits()), Rejection::none);    // below v_s: a_max
}

TEST(Feasibility, RejectsOverSpeed) {
  auto tr = straight(30.0);
  tr.states[17].v = 51.0;
  EXPECT_EQ(check_feasibility(tr, limits()), Rejection::velocity);
  EXPECT_EQ(check_feasibility(straight(-1.0), limits()), Rejection::velocity);  // never reversing
  FeasibilityConfig c;
  c.max_speed_mps = 25.0;
  EXPECT_EQ(check_feasibility(straight(30.0), FeasibilityLimits::from(kVehicle, c)), Rejection::velocity);
}

TEST(Feasibility, RejectsOverAccelerationWithTheSwitchingSpeedRule) {
  EXPECT_EQ(check_feasibility(straight(20.0, 4.5), limits()), Rejection::acceleration);  // above 4.21 at 20 m/s
  EXPECT_EQ(check_feasibility(straight(5.0, 12.0), limits()), Rejection::acceleration);  // above a_max
  EXPECT_EQ(check_feasibility(straight(10.0, -12.0), limits()), Rejection::acceleration);
}

TEST(Feasibility, RejectsOverCurvature) {
  auto tr = straight(1.0);
  tr.states[5].curvature = 0.75;  // kappa_max ~0.70
  EXPECT_EQ(check_feasibility(tr, limits()), Rejection::curvature);
  tr.states[5].curvature = -0.69;
  EXPECT_EQ(check_feasibility(tr, limits()), Rejection::none);
}

TEST(Feasibility, RejectsYawRateAboveKappaMaxTimesSpeed) {
  auto tr = straight(2.0);
  for (std::size_t k = 10; k < tr.states.size(); ++k) tr.states[k].yaw = 0.2;  // 2 rad/s > 0.70 * 2
  EXPECT_EQ(check_feasibility(tr, limits()), Rejection::yaw_rate);
  for (std::size_t k = 10; k < tr.states.size(); ++k) tr.states[k].yaw = 0.1;  // 1 rad/s <= 1.40
  EXPECT_EQ(check_feasibility(tr, limits()), Rejection::none);
}

TEST(Feasibility, RejectsLateralAcceleration) {
  auto tr = straight(20.0);
  tr.states[3].curvature = 0.05;  // 0.05 * 400 = 20 m/s^2 > 10
  EXPECT_EQ(check_feasibility(tr, limits()), Rejection::lateral_acceleration);
  FeasibilityConfig off;
  off.max_lateral_acceleration_mps2 = 0.0;
  EXPECT_EQ(check_feasibility(tr, FeasibilityLimits::from(kVehicle, off)), Rejection::none);
}

TEST(Feasibility, SkipsTheCurrentStateByDefault) {
  auto tr = straight(10.0);
  tr.states[0].a = 30.0;
  EXPECT_EQ(check_feasibility(tr, limits()), Rejection::none);
  EXPECT_EQ(check_feasibility(tr, limits(), 0), Rejection::acceleration);
}

TEST(Feasibility, OnTheLatticeRejectsWhatItMustAndKeepsTheRest) {
  const auto ref = testing::straight_path();
  core::State ego;
  ego.x = 10.0;
  ego.v = 15.0;
  CandidateGenerator gen(SamplingPlannerConfig{});
  std::vector<core::Candidate> cands;
  std::vector<CandidateInfo> info;
  gen.generate(ref, FrenetStart::from(ref.to_frenet(ego)), ego, kVehicle, {}, cands, info);
  const auto l = limits();
  int kept = 0, rejected = 0;
  for (std::size_t i = 0; i < cands.size(); ++i) {
    const Rejection r = check_feasibility(cands[i].trajectory, l);
    // independent re-check of the kept ones
    bool ok = true;
    for (std::size_t k = 1; k < cands[i].trajectory.states.size(); ++k) {
      const auto& s = cands[i].trajectory.states[k];
      ok = ok && s.v <= 50.8 + 1e-3 && s.v >= -1e-3 && s.a <= l.max_acceleration(s.v) + 0.05 && s.a >= -11.55 &&
           std::abs(s.curvature) <= l.kappa_max_pm + 1e-6 && std::abs(s.curvature) * s.v * s.v <= 10.0;
    }
    if (r == Rejection::none) {
      ++kept;
      EXPECT_TRUE(ok) << "candidate " << i;
    } else {
      ++rejected;
    }
  }
  EXPECT_GT(kept, 50);
  EXPECT_GT(rejected, 10);  // the hard accelerations at 15 m/s exceed the switching-speed rule
  // the lane-keeping candidate at the current speed is kept
  EXPECT_EQ(check_feasibility(cands[7 * 15 + 14].trajectory, l), Rejection::none);
}

}  // namespace uap::planning
