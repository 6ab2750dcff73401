// Candidate generation: counts, velocity range, Frenet -> Cartesian continuity, curvature on a
// circle, low-speed mode and emergency profiles.
#include "uap_sampling_planner/candidates.hpp"

#include "test_doubles.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace uap::planning {

namespace {

struct Generated {
  std::vector<core::Candidate> candidates;
  std::vector<CandidateInfo> info;
};

Generated generate(const core::ReferencePath& ref, const core::State& ego, const SamplingPlannerConfig& cfg = {},
                   const GoalTarget& goal = {}) {
  CandidateGenerator gen(cfg);
  Generated g;
  const FrenetStart start = FrenetStart::from(ref.to_frenet(ego));
  gen.generate(ref, start, ego, core::VehicleParameters{}, goal, g.candidates, g.info);
  return g;
}

core::State ego_at(double x, double y, double yaw, double v) {
  core::State s;
  s.t_s = 1.0;
  s.x = x;
  s.y = y;
  s.yaw = yaw;
  s.v = v;
  return s;
}

}  // namespace

TEST(EndVelocities, RangeFromTheFactsFileWithCurrentSpeed) {
  std::vector<double> v;
  const SamplingConfig cfg;
  end_velocities(10.0, std::nullopt, 50.8, 11.5, cfg.horizon_s, cfg.velocity_samples, cfg.include_current_speed, v);
  ASSERT_EQ(v.size(), 15u);
  EXPECT_DOUBLE_EQ(v.front(), 0.01);                    // max(0.01, 10 - 11.5 * 3)
  EXPECT_DOUBLE_EQ(v[13], 10.0 + 0.5 * 11.5 * 3.0);   // min(v + a/2 T, v_max)
  EXPECT_DOUBLE_EQ(v.back(), 10.0);                     // the current speed
  end_velocities(49.0, std::nullopt, 50.8, 11.5, cfg.horizon_s, cfg.velocity_samples, cfg.include_current_speed, v);
  EXPECT_DOUBLE_EQ(v[13], 50.8);
  EXPECT_DOUBLE_EQ(v.front(), 49.0 - 34.5);
  end_velocities(40.0, core::Interval{5.0, 60.0}, 50.8, 2.0, cfg.horizon_s, cfg.velocity_samples, cfg.include_current_speed,
                 v);  // a goal interval widens the range
  EXPECT_DOUBLE_EQ(v.front(), 5.0);
  EXPECT_DOUBLE_EQ(v[13], 50.8);
}

TEST(Candidates, SharedFrameConversionMatchesReferencePath) {
  // The generator converts in frames looked up once per profile; they must agree with the core's
  // own state conversion wherever that is defined, on a curved path (kappa and dkappa nonzero).
  std::vector<core::Vec2> pts;
  for (int i = 0; i <= 300; ++i) {
    const double x = 0.5 * i;
    pts.emplace_back(x, 8.0 * std::sin(x / 25.0));
  }
  const core::ReferencePath ref(pts);
  int compared = 0;
  for (double s = 1.0; s < ref.length() - 1.0; s += 3.7) {
    for (const double d : {-3.0, -0.7, 0.0, 1.2, 3.3}) {
      core::FrenetState f;
      f.s = s;
      f.s_dot = 11.0 - 0.02 * s;
      f.s_ddot = -1.5 + 0.01 * s;
      f.d = d;
      f.d_prime = 0.08 * std::sin(s);
      f.d_pprime = 0.01 * std::cos(s);
      const core::State want = ref.to_cartesian(f, 2.5);
      core::State got;
      ASSERT_TRUE(frenet_to_cartesian(path_frame(ref, s), f, 2.5, got));
      EXPECT_NEAR(got.x, want.x, 1e-9);
      EXPECT_NEAR(got.y, want.y, 1e-9);
      EXPECT_NEAR(core::wrap_angle(got.yaw - want.yaw), 0.0, 1e-9);
      EXPECT_NEAR(got.v, want.v, 1e-9);
      EXPECT_NEAR(got.a, want.a, 1e-8);
      EXPECT_NEAR(got.curvature, want.curvature, 1e-9);
      EXPECT_DOUBLE_EQ(got.t_s, 2.5);
      ++compared;
    }
  }
  EXPECT_GT(compared, 100);
  // Beyond the centre of curvature the frame folds: refused, as ReferencePath refuses it.
  PathFrame bend = path_frame(ref, 10.0);
  bend.kappa = 0.5;
  core::FrenetState beyond;
  beyond.s = 10.0;
  beyond.d = 2.5;
  core::State out;
  EXPECT_FALSE(frenet_to_cartesian(bend, beyond, 0.0, out));
  // Past the end the frame continues straight along the end heading.
  const PathFrame past = path_frame(ref, ref.length() + 10.0);
  const PathFrame end = path_frame(ref, ref.length());
  EXPECT_NEAR((past.p - end.p - 10.0 * end.t).norm(), 0.0, 1e-9);
  EXPECT_EQ(past.kappa, 0.0);
}

TEST(Candidates, CountsShapesAndStartState) {
  const auto ref = testing::straight_path();
  const core::State ego = ego_at(10.0, 0.3, 0.0, 12.0);
  const Generated g = generate(ref, ego);
  ASSERT_EQ(g.candidates.size(), 241u);
  int emergency = 0;
  for (std::size_t i = 0; i < g.candidates.size(); ++i) {
    const auto& tr = g.candidates[i].trajectory;
    ASSERT_EQ(tr.states.size(), 31u);
    EXPECT_DOUBLE_EQ(tr.dt_s, 0.1);
    EXPECT_DOUBLE_EQ(tr.states[0].x, ego.x);
    EXPECT_NEAR(tr.states.back().t_s, ego.t_s + 3.0, 1e-9);
    emergency += g.candidates[i].emergency ? 1 : 0;
    EXPECT_EQ(g.info[i].rejection, Rejection::none);
  }
  EXPECT_EQ(emergency, 16);
}

TEST(Candidates, PrimaryEndAtTheirOffsetAndVelocity) {
  const auto ref = testing::straight_path();
  const Generated g = generate(ref, ego_at(10.0, 0.0, 0.0, 12.0));
  for (std::size_t i = 0; i < 225; ++i) {
    const core::State& end = g.candidates[i].trajectory.states.back();
    EXPECT_NEAR(end.y, g.info[i].lateral_target_m, 1e-6);
    EXPECT_NEAR(end.v, g.info[i].end_speed_mps, 1e-6);
    EXPECT_NEAR(end.yaw, 0.0, 1e-6);
  }
}

TEST(Candidates, ShortLateralRowsReachTheirOffsetAtTheirTimeAndHoldIt) {
  const auto ref = testing::straight_path();
  SamplingPlannerConfig cfg;
  cfg.sampling.short_lateral_offsets = 8;
  cfg.sampling.short_lateral_time_s = 1.5;
  const Generated g = generate(ref, ego_at(10.0, 0.0, 0.0, 12.0), cfg);
  ASSERT_EQ(g.candidates.size(), static_cast<std::size_t>((15 + 8) * 15 + 16));
  const std::size_t nv = 15;
  int short_rows = 0;
  for (std::size_t i = 15 * nv; i < 23 * nv; ++i) {
    const auto& states = g.candidates[i].trajectory.states;
    const double d = g.info[i].lateral_target_m;
    // At 0.8 s the quintic (rest to rest) is at 10x^3 - 15x^4 + 6x^5 of its offset, x = 0.8 / 1.5;
    // from 1.5 s (step 15) on it holds the offset parallel to the path.
    EXPECT_NEAR(states[8].y, d * (10 * std::pow(0.8 / 1.5, 3) - 15 * std::pow(0.8 / 1.5, 4) + 6 * std::pow(0.8 / 1.5, 5)), 1e-6);
    for (std::size_t k = 15; k < states.size(); ++k) {
      EXPECT_NEAR(states[k].y, d, 1e-6) << "candidate " << i << " step " << k;
      EXPECT_NEAR(states[k].yaw, 0.0, 1e-6);
    }
    short_rows += std::abs(d) > 1.0 ? 1 : 0;
  }
  EXPECT_GT(short_rows, 0);
  // The normal rows are as without the short ones: still at 3 s.
  const Generated plain = generate(ref, ego_at(10.0, 0.0, 0.0, 12.0));
  for (std::size_t i = 0; i < 15 * nv; ++i) {
    EXPECT_NEAR(g.candidates[i].trajectory.states[15].y, plain.candidates[i].trajectory.states[15].y, 1e-12);
  }
}

TEST(Candidates, FrenetToCartesianIsContinuous) {
  const auto ref = testing::circle_path(40.0, std::numbers::pi);
  const core::State ego = ego_at(40.0, 0.0, std::numbers::pi / 2, 10.0);
  const Generated g = generate(ref, ego);
  const auto limits = FeasibilityLimits::from(core::VehicleParameters{}, FeasibilityConfig{});
  int checked = 0, feasible = 0;
  for (const auto& c : g.candidates) {
    const auto& st = c.trajectory.states;
    // Heading and speed are continuous on the executable candidates; lateral motion at ~0 m/s
    // (d(t) while stopping) swings the heading and is what feasibility rejects.
    const bool ok = check_feasibility(c.trajectory, limits) == Rejection::none;
    feasible += ok ? 1 : 0;
    for (std::size_t k = 1; k < st.size(); ++k) {
      const double step = std::hypot(st[k].x - st[k - 1].x, st[k].y - st[k - 1].y);
      // positions move by about the mean speed of the step (trapezoid), never jump
      EXPECT_NEAR(step, 0.5 * (std::abs(st[k].v) + std::abs(st[k - 1].v)) * 0.1, 0.05 + 0.02 * step);
      if (ok) {
        EXPECT_LE(std::abs(core::wrap_angle(st[k].yaw - st[k - 1].yaw)), 0.1);
        EXPECT_LE(std::abs(st[k].v - st[k - 1].v), 11.5 * 0.1 + 0.1);
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 7000);
  EXPECT_GT(feasible, 100);
}

TEST(Candidates, CurvatureOnACircleMatchesOneOverR) {
  const double R = 50.0;
  const auto ref = testing::circle_path(R, std::numbers::pi);
  // Ego on the path at angle 0.5 rad, moving counter-clockwise along it at 10 m/s.
  const double a0 = 0.5;
  core::State ego = ego_at(R * std::cos(a0), R * std::sin(a0), a0 + std::numbers::pi / 2, 10.0);
  ego.curvature = 1.0 / R;
  const Generated g = generate(ref, ego);
  // The centre lane candidate at the current speed: constant offset 0, curvature 1/R.
  for (std::size_t i = 0; i < 225; ++i) {
    if (std::abs(g.info[i].lateral_target_m) > 1e-9 || std::abs(g.info[i].end_speed_mps - 10.0) > 1e-9) continue;
    for (std::size_t k = 1; k < g.candidates[i].trajectory.states.size(); ++k) {
      const auto& s = g.candidates[i].trajectory.states[k];
      EXPECT_NEAR(s.curvature, 1.0 / R, 2e-3 / R);
      EXPECT_NEAR(std::hypot(s.x, s.y), R, 1e-2);
    }
  }
  // Two metres to the left (towards the centre) the curvature is 1 / (R - 2).
  core::State inner = ego_at((R - 2) * std::cos(a0), (R - 2) * std::sin(a0), a0 + std::numbers::pi / 2, 10.0);
  inner.curvature = 1.0 / (R - 2.0);
  const Generated gi = generate(ref, inner);
  int found = 0;
  for (std::size_t i = 0; i < 225; ++i) {
    // the current-speed end velocity (index 14) at d = 2: s' = v / (1 - kappa d) stays constant
    if (std::abs(gi.info[i].lateral_target_m - 2.0) > 1e-9 || i % 15 != 14) continue;
    ++found;
    for (std::size_t k = 1; k < gi.candidates[i].trajectory.states.size(); ++k) {
      EXPECT_NEAR(gi.candidates[i].trajectory.states[k].curvature, 1.0 / (R - 2.0), 1e-2 / (R - 2.0));  // 1 %: polyline path
    }
  }
  EXPECT_EQ(found, 1);
}

TEST(Candidates, LowSpeedPlansLateralOverArcLength) {
  const auto ref = testing::straight_path();
  const Generated g = generate(ref, ego_at(10.0, 0.5, 0.0, 1.5));
  for (std::size_t i = 0; i < 225; ++i) {
    EXPECT_TRUE(g.info[i].low_speed);
    const auto& st = g.candidates[i].trajectory.states;
    if (st.back().x - st.front().x > 0.5) {
      EXPECT_NEAR(st.back().y, g.info[i].lateral_target_m, 1e-6);
    }
    for (const auto& s : st) EXPECT_TRUE(std::isfinite(s.curvature));
  }
  // Standing still: the stay-stopped candidate is finite and does not move.
  const Generated g0 = generate(ref, ego_at(10.0, 0.0, 0.0, 0.0));
  const auto& still = g0.candidates[7 * 15 + 14].trajectory.states;  // d = 0, current speed 0
  EXPECT_NEAR(still.back().x, 10.0, 1e-9);
  EXPECT_NEAR(still.back().v, 0.0, 1e-9);
}

TEST(Candidates, EmergencyProfilesUseTheLimits) {
  const auto ref = testing::straight_path();
  const core::VehicleParameters veh;
  const Generated g = generate(ref, ego_at(10.0, 0.0, 0.0, 20.0));
  for (std::size_t i = 225; i < 241; ++i) {
    const auto& st = g.candidates[i].trajectory.states;
    if (g.info[i].kind == CandidateKind::emergency_brake) {
      EXPECT_NEAR(st[1].v, 20.0 - 0.9 * 11.5 * 0.1, 0.05);  // 0.9 a_max; sqrt(1 + d'^2) more while shifting
      EXPECT_NEAR(st.back().v, 0.0, 1e-6);  // 20 m/s stops within 1.93 s
    } else {
      ASSERT_EQ(g.info[i].kind, CandidateKind::emergency_accelerate);
      EXPECT_GT(st.back().v, 20.0);
      for (std::size_t k = 1; k < st.size(); ++k) EXPECT_LE(st[k].a, veh.max_acceleration(st[k].v) + 0.05);
    }
  }
  // Lateral targets: the current offset and 0.5 m steps around it.
  std::vector<double> targets;
  for (std::size_t i = 225; i < 233; ++i) targets.push_back(g.info[i].lateral_target_m);
  EXPECT_DOUBLE_EQ(targets.front(), -2.0);
  EXPECT_DOUBLE_EQ(targets[4], 0.0);
  EXPECT_DOUBLE_EQ(targets.back(), 1.5);
}

// Off the centre of a curved path, braking at the full a_max along the path is more than a_max in
// the plane, and feasibility threw the whole braking set away exactly when it was needed: the
// emergency profiles keep a margin to the limits.
TEST(Candidates, EmergencyBrakingStaysFeasibleOffCentreOnACurve) {
  const double R = 60.0;
  const auto ref = testing::circle_path(R, std::numbers::pi);
  const double a0 = 0.5, d0 = 1.0;  // 1 m left of the path, i.e. inside the curve
  core::State ego = ego_at((R - d0) * std::cos(a0), (R - d0) * std::sin(a0), a0 + std::numbers::pi / 2, 17.0);
  ego.curvature = 1.0 / (R - d0);
  const SamplingPlannerConfig cfg;
  const core::VehicleParameters veh;
  const FeasibilityLimits limits = FeasibilityLimits::from(veh, cfg.feasibility);
  CandidateGenerator gen(cfg);
  std::vector<core::Candidate> candidates;
  std::vector<CandidateInfo> info;
  gen.generate(ref, FrenetStart::from(ref.to_frenet(ego)), ego, veh, {}, candidates, info, &limits);
  int braking = 0, feasible = 0;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (info[i].kind != CandidateKind::emergency_brake) continue;
    ++braking;
    feasible += info[i].rejection == Rejection::none ? 1 : 0;
    if (std::abs(info[i].lateral_target_m - d0) < 1e-9) {
      EXPECT_EQ(info[i].rejection, Rejection::none) << "brake in lane";
    }
  }
  EXPECT_EQ(braking, 8);
  EXPECT_GE(feasible, 3);
}

TEST(Candidates, PastTheEndOfThePathContinuesStraight) {
  const auto ref = testing::straight_path(-20.0, 30.0);
  const Generated g = generate(ref, ego_at(20.0, 0.0, 0.0, 15.0));
  for (std::size_t i = 0; i < 225; ++i) {
    EXPECT_EQ(g.info[i].rejection, Rejection::none);
    EXPECT_NEAR(g.candidates[i].trajectory.states.back().y, g.info[i].lateral_target_m, 1e-6);
  }
}

}  // namespace uap::planning
