// Prediction metrics on hand-made predictions and on the CV predictor over a recorded scene.
#include "scene.hpp"
#include "uap_prediction/constant_velocity.hpp"
#include "uap_prediction/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace uap::prediction {
namespace {

core::ObstaclePrediction line_prediction(int members, int modes, int steps, const std::vector<double>& offsets_y,
                                         const std::vector<double>& weights, double var = 1.0) {
  core::ObstaclePrediction p(1, core::ObstacleType::car, 4.5, 1.8, members, modes, steps);
  for (int m = 0; m < members; ++m) {
    for (int k = 0; k < modes; ++k) {
      const auto c = static_cast<std::size_t>(m * modes + k);
      p.set_weight(m, k, weights[c]);
      for (int t = 0; t < steps; ++t) {
        p.at(m, k, t).mean = core::Vec2(t + 1.0, offsets_y[c]);
        p.at(m, k, t).cov = core::Mat2::Identity() * var;
      }
    }
  }
  return p;
}

std::vector<core::Vec2> line_truth(int steps, double y) {
  std::vector<core::Vec2> v;
  for (int t = 0; t < steps; ++t) v.emplace_back(t + 1.0, y);
  return v;
}

TEST(Metrics, UnimodalErrorsAndGaussianNll) {
  MetricsAccumulator acc;
  acc.add(line_prediction(1, 1, 10, {0.0}, {1.0}), line_truth(10, 2.0));
  const PredictionMetrics m = acc.finish();
  EXPECT_EQ(m.samples, 1U);
  EXPECT_NEAR(m.ade, 2.0, 1e-12);
  EXPECT_NEAR(m.fde, 2.0, 1e-12);
  EXPECT_NEAR(m.nll, 0.5 * 4.0 + std::log(2.0 * std::numbers::pi), 1e-12);
  EXPECT_NEAR(m.wade, m.ade, 1e-12);
  EXPECT_NEAR(m.min_nll, m.nll, 1e-12);
  EXPECT_EQ(m.inside_1sigma, 0.0);  // Mahalanobis distance 2
  EXPECT_EQ(m.inside_2sigma, 1.0);
  EXPECT_EQ(m.mode_entropy, 0.0);
}

TEST(Metrics, MixturesWeightedAndBestOfN) {
  // Modes at y = 0 (w 0.75) and y = 4 (w 0.25); truth at y = 4.
  MetricsAccumulator acc;
  acc.add(line_prediction(1, 2, 5, {0.0, 4.0}, {0.75, 0.25}), line_truth(5, 4.0));
  const PredictionMetrics m = acc.finish();
  EXPECT_NEAR(m.ade, 3.0, 1e-12);     // mixture mean at y = 1
  EXPECT_NEAR(m.wade, 3.0, 1e-12);    // 0.75 * 4 + 0.25 * 0
  EXPECT_NEAR(m.min_ade, 0.0, 1e-12);
  EXPECT_NEAR(m.min_fde, 0.0, 1e-12);
  const double l2pi = std::log(2.0 * std::numbers::pi);
  EXPECT_NEAR(m.min_nll, l2pi, 1e-12);
  EXPECT_NEAR(m.wnll, 0.75 * (8.0 + l2pi) + 0.25 * l2pi, 1e-12);
  const double mix = -std::log(0.75 * std::exp(-8.0 - l2pi) + 0.25 * std::exp(-l2pi));
  EXPECT_NEAR(m.nll, mix, 1e-12);
  EXPECT_NEAR(m.mode_entropy, -(0.75 * std::log(0.75) + 0.25 * std::log(0.25)), 1e-12);
  // Two members of one mode each form the same mixture with weights 1/M.
  MetricsAccumulator ens;
  ens.add(line_prediction(2, 1, 5, {0.0, 4.0}, {1.0, 1.0}), line_truth(5, 4.0));
  const PredictionMetrics e = ens.finish();
  EXPECT_NEAR(e.ade, 2.0, 1e-12);  // averaged trajectory at y = 2
  EXPECT_NEAR(e.min_ade, 0.0, 1e-12);
  EXPECT_EQ(e.mode_entropy, 0.0);
}

TEST(Metrics, CalibrationOfACorrectGaussianIsTheChiSquareMass) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  MetricsAccumulator acc;
  const double sx = 2.0, sy = 0.5;
  for (int i = 0; i < 4000; ++i) {
    core::ObstaclePrediction p(1, core::ObstacleType::car, 4.5, 1.8, 1, 1, 1);
    p.set_weight(0, 0, 1.0);
    p.at(0, 0, 0).mean = core::Vec2::Zero();
    p.at(0, 0, 0).cov << sx * sx, 0.0, 0.0, sy * sy;
    acc.add(p, {core::Vec2(sx * n(rng), sy * n(rng))});
  }
  const PredictionMetrics m = acc.finish();
  EXPECT_NEAR(m.inside_1sigma, 1.0 - std::exp(-0.5), 0.02);
  EXPECT_NEAR(m.inside_2sigma, 1.0 - std::exp(-2.0), 0.02);
}

TEST(Metrics, TheSigmaScaleProbeRecoversTheScaleOfAnOverdispersedGaussian) {
  // Predicted sigmas 1.6 times the truth's: inside 1 sigma far too often, until scaled by ~1/1.6.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<double> grid;
  for (int i = 30; i <= 160; ++i) grid.push_back(i / 100.0);
  MetricsAccumulator acc(grid), other(grid);
  for (int i = 0; i < 6000; ++i) {
    core::ObstaclePrediction p(1, core::ObstacleType::car, 4.5, 1.8, 1, 1, 1);
    p.set_weight(0, 0, 1.0);
    p.at(0, 0, 0).mean = core::Vec2::Zero();
    p.at(0, 0, 0).cov = core::Mat2::Identity() * (1.6 * 1.6);
    (i % 2 == 0 ? acc : other).add(p, {core::Vec2(n(rng), n(rng))});
  }
  acc.merge(other);
  const PredictionMetrics m = acc.finish();
  ASSERT_EQ(m.probe_scales.size(), grid.size());
  EXPECT_GT(m.inside_1sigma, 0.7);
  const std::size_t best = best_sigma_scale(m);
  EXPECT_NEAR(m.probe_scales[best], 1.0 / 1.6, 0.04);
  EXPECT_NEAR(m.probe_inside_1sigma[best], 1.0 - std::exp(-0.5), 0.03);
  EXPECT_NEAR(m.probe_inside_2sigma[best], 1.0 - std::exp(-2.0), 0.03);
  // The probe at scale 1 is the unscaled calibration.
  EXPECT_DOUBLE_EQ(m.probe_inside_1sigma[70], m.inside_1sigma);
  EXPECT_THROW((void)best_sigma_scale(MetricsAccumulator().finish()), std::invalid_argument);
  EXPECT_THROW((void)MetricsAccumulator({0.5, -1.0}), std::invalid_argument);
  MetricsAccumulator different({0.5});
  different.add(line_prediction(1, 1, 3, {0.0}, {1.0}), line_truth(3, 0.5));
  EXPECT_THROW(acc.merge(different), std::invalid_argument);
}

TEST(Metrics, ConstantVelocityIsExactOnConstantSpeedAndWrongOnBraking) {
  const scenario::Scenario s = test::straight_road(6, 90);
  PredictionEvalConfig cfg;
  cfg.horizon_steps = 20;
  ConstantVelocityPredictor cv;
  const PredictionMetrics m = evaluate_scenario(s, cv, cfg).finish();
  ASSERT_GT(m.samples, 10U);
  // Cars 2 and 5 brake (1.5 m/s^2): after 2 s CV is off by about 0.5 * 1.5 * 4 = 3 m for them.
  EXPECT_GT(m.fde, 0.3);
  EXPECT_LT(m.fde, 3.0);
  EXPECT_LT(m.ade, m.fde);
  // Only the constant-speed cars: errors vanish.
  scenario::Scenario steady = s;
  std::erase_if(steady.obstacles, [](const scenario::Obstacle& o) { return (o.id - 100) % 3 == 2; });
  const PredictionMetrics z = evaluate_scenario(steady, cv, cfg).finish();
  EXPECT_NEAR(z.ade, 0.0, 1e-6);
}

}  // namespace
}  // namespace uap::prediction
