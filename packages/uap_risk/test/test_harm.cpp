// Tests of harm.hpp: the facts file's check values, symmetry and monotonicity in Delta v, angles,
// masses, the combination of the two parties' harms and the trigonometry-free form.
#include "uap_risk/harm.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace uap::risk {
namespace {

using core::ObstacleType;
constexpr double kPi = std::numbers::pi;

TEST(Harm, IgnoreAngleCheckValues) {
  // The model ignores the area: every area gives the check values.
  for (const auto area : {ImpactArea::front, ImpactArea::left, ImpactArea::right, ImpactArea::rear}) {
    EXPECT_NEAR(occupant_injury(10.0, area, HarmModel::ignore_angle), 0.061, 5e-4);
    EXPECT_NEAR(occupant_injury(20.0, area, HarmModel::ignore_angle), 0.291, 5e-4);
    EXPECT_NEAR(occupant_injury(30.0, area, HarmModel::ignore_angle), 0.723, 5e-4);
  }
}

TEST(Harm, AreaCoefficients) {
  const double z = -4.457 + 0.177 * 15.0;
  const auto logistic = [](double x) { return 1.0 / (1.0 + std::exp(-x)); };
  EXPECT_NEAR(occupant_injury(15.0, ImpactArea::front, HarmModel::reduced_symmetric), logistic(z), 1e-15);
  EXPECT_NEAR(occupant_injury(15.0, ImpactArea::left, HarmModel::reduced_symmetric), logistic(z + 0.244), 1e-15);
  EXPECT_NEAR(occupant_injury(15.0, ImpactArea::right, HarmModel::reduced_symmetric), logistic(z + 0.244), 1e-15);
  EXPECT_NEAR(occupant_injury(15.0, ImpactArea::rear, HarmModel::reduced_symmetric), logistic(z - 0.431), 1e-15);
  const double za = -4.476 + 0.179 * 15.0;
  EXPECT_NEAR(occupant_injury(15.0, ImpactArea::left, HarmModel::reduced_asymmetric), logistic(za + 0.250), 1e-15);
  EXPECT_NEAR(occupant_injury(15.0, ImpactArea::right, HarmModel::reduced_asymmetric), logistic(za + 0.259), 1e-15);
  EXPECT_NEAR(occupant_injury(15.0, ImpactArea::rear, HarmModel::reduced_asymmetric), logistic(za - 0.445), 1e-15);
  EXPECT_NEAR(unprotected_injury(10.0), 1.0 / (1.0 + std::exp(3.164 - 2.88)), 1e-15);
}

TEST(Harm, ImpactAreas) {
  EXPECT_EQ(impact_area(0.0), ImpactArea::front);
  EXPECT_EQ(impact_area(0.7), ImpactArea::front);
  EXPECT_EQ(impact_area(kPi / 2.0), ImpactArea::left);
  EXPECT_EQ(impact_area(-kPi / 2.0), ImpactArea::right);
  EXPECT_EQ(impact_area(kPi), ImpactArea::rear);
  EXPECT_EQ(impact_area(3.0 * kPi / 2.0), ImpactArea::right);  // wraps
  EXPECT_EQ(impact_area(-2.5), ImpactArea::rear);
}

TEST(Harm, MonotoneInDeltaV) {
  for (const auto model : {HarmModel::reduced_symmetric, HarmModel::reduced_asymmetric, HarmModel::ignore_angle}) {
    for (const auto area : {ImpactArea::front, ImpactArea::left, ImpactArea::right, ImpactArea::rear}) {
      double last = -1.0;
      for (double dv = 0.0; dv <= 60.0; dv += 0.5) {
        const double h = occupant_injury(dv, area, model);
        EXPECT_GT(h, last);
        EXPECT_GE(h, 0.0);
        EXPECT_LE(h, 1.0);
        last = h;
      }
    }
  }
  double last = -1.0;
  for (double dv = 0.0; dv <= 40.0; dv += 0.5) {
    EXPECT_GT(unprotected_injury(dv), last);
    last = unprotected_injury(dv);
  }
}

TEST(Harm, RelativeSpeedIsSymmetric) {
  EXPECT_NEAR(relative_speed(10.0, 0.3, 7.0, 1.1), relative_speed(7.0, 1.1, 10.0, 0.3), 1e-14);
  EXPECT_NEAR(relative_speed(10.0, 0.0, 10.0, 0.0), 0.0, 1e-12);
  EXPECT_NEAR(relative_speed(10.0, 0.0, 5.0, kPi), 15.0, 1e-12);
  EXPECT_NEAR(relative_speed(3.0, 0.0, 4.0, kPi / 2.0), 5.0, 1e-12);
}

CollisionState head_on(double v_ego, double v_obs) {
  CollisionState s;
  s.ego_x = 0.0;
  s.ego_yaw = 0.0;
  s.ego_v = v_ego;
  s.ego_mass_kg = 1093.3;
  s.obs_x = 4.0;
  s.obs_yaw = kPi;
  s.obs_v = v_obs;
  s.obs_mass_kg = 1093.3;
  return s;
}

/// `s` with another obstacle: of type `type` and mass `mass_kg`.
CollisionState with_obstacle(CollisionState s, ObstacleType type, double mass_kg) {
  s.obs_type = type;
  s.obs_mass_kg = mass_kg;
  return s;
}

HarmParameters combined_by(HarmCombination c) {
  HarmParameters p;
  p.combination = c;
  return p;
}

TEST(Harm, CollisionHarmSymmetricForEqualVehicles) {
  HarmParameters p = combined_by(HarmCombination::sum);
  const CollisionHarm h = collision_harm(head_on(10.0, 6.0), p);
  // Equal masses, both frontal: each party gets half of Delta v = 16 m/s.
  EXPECT_NEAR(h.ego, occupant_injury(8.0, ImpactArea::front, HarmModel::reduced_symmetric), 1e-15);
  EXPECT_NEAR(h.obstacle, h.ego, 1e-15);
  EXPECT_NEAR(h.combined, 2.0 * h.ego, 1e-15);
  // Swapping the speeds gives the same Delta v and the same harm.
  EXPECT_NEAR(collision_harm(head_on(6.0, 10.0), p).combined, h.combined, 1e-15);
  // Monotone in the closing speed.
  EXPECT_GT(collision_harm(head_on(12.0, 6.0), p).combined, h.combined);
  p.combination = HarmCombination::max;
  EXPECT_NEAR(collision_harm(head_on(10.0, 6.0), p).combined, h.ego, 1e-15);
}

TEST(Harm, MassSplitsDeltaV) {
  const HarmParameters p = combined_by(HarmCombination::ego);
  const CollisionState s = head_on(10.0, 0.0);
  EXPECT_GT(collision_harm(with_obstacle(s, ObstacleType::truck, 25000.0), p).combined, collision_harm(s, p).combined);
}

TEST(Harm, VulnerableAndStatic) {
  const HarmParameters p = combined_by(HarmCombination::obstacle);
  const double dv_obs = 1093.3 / (1093.3 + 75.0) * 11.0;
  const CollisionState s = head_on(10.0, 1.0);
  EXPECT_NEAR(collision_harm(with_obstacle(s, ObstacleType::pedestrian, 75.0), p).combined, unprotected_injury(dv_obs),
              1e-14);
  EXPECT_EQ(collision_harm(with_obstacle(s, ObstacleType::pillar, 75.0), p).combined, 1.0);
  EXPECT_NEAR(boundary_harm(20.0), 0.291, 5e-4);
}

TEST(Harm, ObstacleMasses) {
  EXPECT_EQ(obstacle_mass_kg(ObstacleType::truck, 10.0, 2.5), 25000.0);
  EXPECT_EQ(obstacle_mass_kg(ObstacleType::bus, 12.0, 2.5), 13000.0);
  EXPECT_EQ(obstacle_mass_kg(ObstacleType::motorcycle, 2.0, 0.8), 250.0);
  EXPECT_EQ(obstacle_mass_kg(ObstacleType::bicycle, 2.0, 0.8), 90.0);
  EXPECT_EQ(obstacle_mass_kg(ObstacleType::pedestrian, 0.5, 0.5), 75.0);
  EXPECT_NEAR(obstacle_mass_kg(ObstacleType::car, 4.5, 1.8), -1333.5 + 526.9 * std::pow(8.1, 0.8), 1e-9);
  EXPECT_EQ(obstacle_mass_kg(ObstacleType::car, 0.5, 0.5), HarmParameters{}.min_obstacle_mass_kg);
}

TEST(Harm, NamesRoundTrip) {
  for (const auto m : {HarmModel::reduced_symmetric, HarmModel::reduced_asymmetric, HarmModel::ignore_angle}) {
    EXPECT_EQ(parse_harm_model(to_string(m)), m);
  }
  EXPECT_FALSE(parse_harm_model("symmetric").has_value());
  EXPECT_EQ(parse_harm_combination("max"), HarmCombination::max);
}

TEST(Harm, HeadingFormEqualsCollisionHarm) {
  // The trigonometry-free form of the risk hot path against collision_harm, every model,
  // combination and party type, random poses (the 45-degree boundaries have measure zero).
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int n = 0;
  for (const auto model : {HarmModel::reduced_symmetric, HarmModel::reduced_asymmetric, HarmModel::ignore_angle}) {
    for (const auto comb : {HarmCombination::sum, HarmCombination::max, HarmCombination::ego, HarmCombination::obstacle}) {
      for (const auto type : {ObstacleType::car, ObstacleType::pedestrian, ObstacleType::truck, ObstacleType::pillar}) {
        HarmParameters p;
        p.model = model;
        p.combination = comb;
        for (int i = 0; i < 200; ++i, ++n) {
          CollisionState s;
          s.ego_x = 5.0 * u(rng);
          s.ego_y = 5.0 * u(rng);
          s.ego_yaw = 4.0 * u(rng);
          s.ego_v = 15.0 + 15.0 * u(rng);
          s.ego_mass_kg = 1093.3;
          s.obs_x = 5.0 * u(rng);
          s.obs_y = 5.0 * u(rng);
          s.obs_yaw = 4.0 * u(rng);
          s.obs_v = 10.0 + 10.0 * u(rng);
          s.obs_mass_kg = obstacle_mass_kg(type, 4.5, 1.8);
          s.obs_type = type;
          HeadingCollisionState h{s.ego_x, s.ego_y, std::cos(s.ego_yaw), std::sin(s.ego_yaw), s.ego_v, s.ego_mass_kg,
                                  s.obs_x, s.obs_y, std::cos(s.obs_yaw), std::sin(s.obs_yaw), s.obs_v, s.obs_mass_kg,
                                  type};
          EXPECT_NEAR(collision_harm_combined(h, p), collision_harm(s, p).combined, 1e-12) << n;
        }
      }
    }
  }
}

}  // namespace
}  // namespace uap::risk
