// The ensemble's fast path against the unoptimised one (Ensemble::predict vs predict_reference) on
// feature sets built from shipped scenarios and the shipped models, and the predictor's reach
// filter (obstacles beyond it are absent, the others unchanged to float rounding: not bit-identical,
// because the batched products and convolutions round differently for another number of rows).
#include "scene.hpp"
#include "uap_prediction/network_predictor.hpp"
#include "uap_scenario/io.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

namespace uap::prediction {
namespace {

namespace fs = std::filesystem;

// Tolerances of the fast path: means and standard deviations [m], rho and weights [-].
constexpr double kMeanTolM = 1e-5, kSigmaTolM = 1e-5, kRhoTol = 1e-5, kWeightTol = 1e-5;
// World covariances [m^2]: sigma^2 of up to a few metres, so 1e-5 m on sigma is up to ~1e-4 m^2.
constexpr double kCovTolM2 = 1e-4;

/// Every obstacle's features at `step` (those with an observed sample), as NetworkPredictor builds them.
std::vector<AgentFeatures> features_at(const scenario::Scenario& s, int step, const FeatureConfig& f) {
  const auto observed = observe_recorded(s, step, f.history_steps);
  const MapSegments map = MapSegments::from_scenario(s);
  std::vector<AgentFeatures> agents;
  for (std::size_t i = 0; i < observed.size(); ++i) {
    if (!observed[i].history.empty() && observed[i].history.back().observed) {
      agents.push_back(encode_agent(observed, i, map, f));
    }
  }
  return agents;
}

/// Recorded inputs: the repository's scenarios (and, where present, dense real ones) at a few steps.
std::vector<std::vector<AgentFeatures>> recorded_inputs(const FeatureConfig& f) {
  std::vector<std::vector<AgentFeatures>> sets;
  const std::vector<fs::path> files{fs::path(UAP_SCENARIOS_DIR) / "default/ZAM_UAPHighway-10_1_T-1.xml",
                                    fs::path(UAP_SCENARIOS_DIR) / "samples/ZAM_UAPSample-1_1_T-1.xml",
                                    "/work/shared/scenarios/commonroad/C-USA_US101-30_1_T-1.xml"};
  for (const fs::path& file : files) {
    if (!fs::exists(file)) continue;
    const scenario::Scenario s = scenario::read_scenario(file);
    for (const int step : {5, 20, 40}) {
      auto agents = features_at(s, step, f);
      if (!agents.empty()) sets.push_back(std::move(agents));
    }
  }
  sets.push_back(features_at(test::straight_road(20, 60), 40, f));  // the benchmark's scene
  return sets;
}

/// Asserts the tolerances; `worst_mean_m` gets the largest mean difference seen.
void expect_equal(const std::vector<RawPrediction>& fast, const std::vector<RawPrediction>& ref, double& worst_mean_m) {
  ASSERT_EQ(fast.size(), ref.size());
  for (std::size_t m = 0; m < ref.size(); ++m) {
    const RawPrediction &a = fast[m], &b = ref[m];
    ASSERT_EQ(a.n, b.n);
    ASSERT_EQ(a.modes, b.modes);
    ASSERT_EQ(a.steps, b.steps);
    ASSERT_EQ(a.weights.size(), b.weights.size());
    ASSERT_EQ(a.params.size(), b.params.size());
    for (std::size_t i = 0; i < a.weights.size(); ++i) ASSERT_NEAR(a.weights[i], b.weights[i], kWeightTol) << "member " << m;
    for (int i = 0; i < a.n; ++i) {
      for (int k = 0; k < a.modes; ++k) {
        for (int t = 0; t < a.steps; ++t) {
          const float *p = a.at(i, k, t), *q = b.at(i, k, t);
          worst_mean_m = std::max({worst_mean_m, static_cast<double>(std::abs(p[0] - q[0])), static_cast<double>(std::abs(p[1] - q[1]))});
          ASSERT_NEAR(p[0], q[0], kMeanTolM) << "member " << m << " obstacle " << i << " mode " << k << " step " << t;
          ASSERT_NEAR(p[1], q[1], kMeanTolM) << "member " << m << " obstacle " << i << " mode " << k << " step " << t;
          ASSERT_NEAR(p[2], q[2], kSigmaTolM);
          ASSERT_NEAR(p[3], q[3], kSigmaTolM);
          ASSERT_NEAR(p[4], q[4], kRhoTol);
        }
      }
    }
  }
}

std::shared_ptr<const Ensemble> shipped(const std::string& name, int members = 0) {
  return Ensemble::load(fs::path(UAP_PREDICTION_MODELS_DIR) / name, members);
}

TEST(EnsembleFastPath, EqualsTheReferenceOnRecordedInputs_SauLauEu_M5) {
  const auto model = shipped("sau_lau_eu", 5);
  const auto sets = recorded_inputs(model->config().network.features);
  ASSERT_GE(sets.size(), 4U);
  double worst = 0.0;
  for (const auto& agents : sets) expect_equal(model->predict(agents), model->predict_reference(agents), worst);
  RecordProperty("worst_mean_difference_m", std::to_string(worst));
  std::cout << "sau_lau_eu M=5: " << sets.size() << " feature sets, largest mean difference " << worst << " m\n";
}

TEST(EnsembleFastPath, EqualsTheReferenceOnRecordedInputs_OtherHeads) {
  for (const char* name : {"sau", "sau_eu", "sau_lau", "deterministic"}) {
    SCOPED_TRACE(name);
    const auto model = shipped(name);
    double worst = 0.0;
    for (const auto& agents : recorded_inputs(model->config().network.features)) {
      expect_equal(model->predict(agents), model->predict_reference(agents), worst);
    }
    std::cout << name << ": largest mean difference " << worst << " m\n";
  }
}

TEST(Cvae, TheShippedModelGivesFourModesPerObstacleThatValidate) {
  // The Trajectron++-style baseline (head cvae, 8 latent values): its PredictionSet is the
  // network's format, 4 modes per obstacle with weights summing to 1, each passing validate().
  const auto model = shipped("trajectron");
  ASSERT_EQ(model->config().network.head, HeadKind::cvae);
  const scenario::Scenario s = test::straight_road(20, 60);
  const auto observed = observe_recorded(s, 40, model->config().network.features.history_steps);
  NetworkPredictor predictor(model, MapSegments::from_scenario(s), "trajectron");
  const core::PredictionSet set = predictor.predict(observed, 4.0, 30, 0.1);
  ASSERT_EQ(set.obstacles.size(), observed.size());
  for (const auto& p : set.obstacles) {
    EXPECT_NO_THROW(p.validate()) << "obstacle " << p.obstacle_id();
    ASSERT_EQ(p.modes(), 4);
    double w = 0.0;
    for (int k = 0; k < 4; ++k) w += p.weight(0, k);
    EXPECT_NEAR(w, 1.0, 1e-6);
  }
}

TEST(EnsembleFastPath, EmptyInputGivesEmptyPredictions) {
  const auto model = shipped("sau_lau_eu", 2);
  const auto r = model->predict({});
  ASSERT_EQ(r.size(), 2U);
  EXPECT_EQ(r[0].n, 0);
  EXPECT_EQ(r[0].modes, 4);
}

core::ObservedObstacle obstacle_at(double x, double y, double v) {
  core::ObservedObstacle o;
  o.length_m = 4.0;
  o.width_m = 3.0;  // half diagonal 2.5 m
  core::ObservedSample s;
  s.observed = true;
  s.state.x = x;
  s.state.y = y;
  s.state.v = v;
  o.history.push_back(s);
  return o;
}

TEST(PredictionReach, RadiusPlusFootprintPlusTravel) {
  PredictionReach r;
  r.ego_position = core::Vec2(10.0, 0.0);
  r.radius_m = 20.0;
  r.obstacle_accel_mps2 = 2.0;
  // Standing: 20 + 2.5 + 1/2 2 3^2 = 31.5 m.
  EXPECT_TRUE(within_reach(obstacle_at(10.0 + 31.4, 0.0, 0.0), r, 3.0));
  EXPECT_FALSE(within_reach(obstacle_at(10.0, -31.6, 0.0), r, 3.0));
  // At -5 m/s (reversing counts like forward): + 15 m.
  EXPECT_TRUE(within_reach(obstacle_at(10.0 + 46.4, 0.0, -5.0), r, 3.0));
  EXPECT_FALSE(within_reach(obstacle_at(10.0 + 46.6, 0.0, 5.0), r, 3.0));
  core::ObservedObstacle unseen = obstacle_at(10.0, 0.0, 0.0);
  unseen.history.back().observed = false;
  EXPECT_FALSE(within_reach(unseen, r, 3.0));
}

TEST(PredictionReach, ObstaclesBeyondAreAbsentTheOthersUnchanged) {
  const auto model = shipped("sau_lau_eu", 5);
  const scenario::Scenario s = test::straight_road(20, 60);
  const auto observed = observe_recorded(s, 40, model->config().network.features.history_steps);
  NetworkPredictor all(model, MapSegments::from_scenario(s)), near(model, MapSegments::from_scenario(s));
  PredictionReach reach;
  reach.ego_position = core::Vec2(0.0, 0.0);
  reach.radius_m = 30.0;
  reach.obstacle_accel_mps2 = 3.0;
  near.set_reach(reach);
  const core::PredictionSet a = all.predict(observed, 4.0, 30, 0.1), b = near.predict(observed, 4.0, 30, 0.1);
  ASSERT_EQ(a.obstacles.size(), observed.size());
  std::size_t kept = 0;
  for (std::size_t i = 0; i < observed.size(); ++i) {
    const bool inside = within_reach(observed[i], reach, 3.0);
    const core::ObstaclePrediction* pb = nullptr;
    for (const auto& p : b.obstacles) {
      if (p.obstacle_id() == observed[i].id) pb = &p;
    }
    ASSERT_EQ(pb != nullptr, inside) << "obstacle " << observed[i].id;
    if (!inside) continue;
    ++kept;
    const core::ObstaclePrediction& pa = a.obstacles[i];
    for (int m = 0; m < pa.members(); ++m) {
      for (int k = 0; k < pa.modes(); ++k) {
        ASSERT_NEAR(pa.weight(m, k), pb->weight(m, k), kWeightTol);
        for (int t = 0; t < pa.steps(); ++t) {
          ASSERT_LE((pa.at(m, k, t).mean - pb->at(m, k, t).mean).cwiseAbs().maxCoeff(), kMeanTolM);
          ASSERT_LE((pa.at(m, k, t).cov - pb->at(m, k, t).cov).cwiseAbs().maxCoeff(), kCovTolM2);
        }
      }
    }
  }
  // The scene spreads the cars over ~350 m: some are in, some out.
  EXPECT_GT(kept, 1U);
  EXPECT_LT(kept, observed.size());
  EXPECT_EQ(b.obstacles.size(), kept);
  near.set_reach(std::nullopt);
  EXPECT_EQ(near.predict(observed, 4.0, 30, 0.1).obstacles.size(), observed.size());
}

}  // namespace
}  // namespace uap::prediction
