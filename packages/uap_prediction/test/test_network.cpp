// The network: closed-form NLL, output shapes and bounds, a tiny training run (loss falls, save /
// reload gives identical predictions, same seed gives the same weights), model-file errors and the
// NetworkPredictor's world-frame output.
#include "network_impl.hpp"
#include "scene.hpp"
#include "uap_prediction/network_predictor.hpp"
#include "uap_prediction/training.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include <unistd.h>

namespace uap::prediction {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("uap_net_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// -log N(d; 0, S) from the matrix form, independent of the parametrisation.
double reference_nll(double dx, double dy, double sx, double sy, double rho) {
  core::Mat2 s;
  s << sx * sx, rho * sx * sy, rho * sx * sy, sy * sy;
  const core::Vec2 d(dx, dy);
  const double density = std::exp(-0.5 * d.dot(s.inverse() * d)) / (2.0 * std::numbers::pi * std::sqrt(s.determinant()));
  return -std::log(density);
}

TEST(BivariateNll, EqualsTheClosedFormDensity) {
  for (const auto& c : {std::array<double, 5>{0.3, -0.2, 0.5, 1.2, 0.4}, std::array<double, 5>{-1.0, 2.0, 2.0, 0.7, -0.8},
                        std::array<double, 5>{0.0, 0.0, 1.0, 1.0, 0.0}}) {
    EXPECT_NEAR(bivariate_nll(c[0], c[1], c[2], c[3], c[4]), reference_nll(c[0], c[1], c[2], c[3], c[4]), 1e-10);
  }
  // The standard normal at its mean: log(2 pi) (Wale-Net's loss would give 0 here).
  EXPECT_NEAR(bivariate_nll(0, 0, 1, 1, 0), std::log(2.0 * std::numbers::pi), 1e-12);
}

TEST(BivariateNll, TheTrainingLossMatchesTheReference) {
  NetOutput o;
  o.mu = torch::tensor({0.1F, 0.2F}).view({1, 1, 1, 2});
  o.sx = torch::tensor({0.5F}).view({1, 1, 1});
  o.sy = torch::tensor({1.2F}).view({1, 1, 1});
  o.rho = torch::tensor({0.4F}).view({1, 1, 1});
  const torch::Tensor y = torch::tensor({0.4F, 0.0F}).view({1, 1, 2});
  EXPECT_NEAR(nll_per_step(o, y).item<double>(), reference_nll(0.3, -0.2, 0.5, 1.2, 0.4), 1e-5);
  // Near-degenerate rho stays finite (1 - rho^2 floored at 1e-5).
  o.rho = torch::tensor({1.0F}).view({1, 1, 1});
  EXPECT_TRUE(std::isfinite(nll_per_step(o, y).item<double>()));
}

NetworkConfig small_net(HeadKind head, int modes) {
  NetworkConfig c;
  c.head = head;
  c.modes = modes;
  c.encoder = 16;
  c.decoder = 16;
  c.social_channels = 8;
  c.features.future_steps = 20;
  return c;
}

Dataset scene_data(int cars, double yaw, int stride) {
  DatasetConfig dc;
  dc.features = small_net(HeadKind::sau, 1).features;
  dc.stride_steps = stride;
  Dataset d;
  add_scenario_samples(test::straight_road(cars, 90, yaw), 0, dc, {}, d);
  return d;
}

TEST(PredictionNetwork, OutputShapesAndBounds) {
  const Dataset d = scene_data(4, 0.3, 10);
  ASSERT_GT(d.size(), 4U);
  for (const auto head : {HeadKind::deterministic, HeadKind::sau, HeadKind::lau}) {
    const NetworkConfig c = small_net(head, head == HeadKind::lau ? 3 : 1);
    const PredictionNetwork n(c, 3);
    const RawPrediction r = n.predict(d, 0, 4);
    EXPECT_EQ(r.n, 4);
    EXPECT_EQ(r.modes, c.modes);
    EXPECT_EQ(r.steps, 20);
    ASSERT_EQ(r.params.size(), static_cast<std::size_t>(4 * c.modes * 20 * 5));
    for (int i = 0; i < 4; ++i) {
      double w = 0;
      for (int k = 0; k < c.modes; ++k) w += r.weights[static_cast<std::size_t>(i * c.modes + k)];
      EXPECT_NEAR(w, 1.0, 1e-5);
      for (int k = 0; k < c.modes; ++k) {
        for (int t = 0; t < 20; ++t) {
          const float* q = r.at(i, k, t);
          if (head == HeadKind::deterministic) continue;
          EXPECT_GE(q[2], c.sigma_floor_m);
          EXPECT_GE(q[3], c.sigma_floor_m);
          EXPECT_GE(1.0 - q[4] * q[4], 1e-5);
        }
      }
    }
  }
}

TEST(PredictionNetwork, AKinematicHistoryNetworkPredictsFromADatasetAsFromFeatures) {
  DatasetConfig dc;
  dc.features = small_net(HeadKind::sau, 1).features;
  dc.features.kinematics = true;
  dc.stride_steps = 10;
  const scenario::Scenario s = test::straight_road(4, 90, 0.3);
  Dataset d;
  add_scenario_samples(s, 0, dc, {}, d);
  ASSERT_GT(d.size(), 2U);
  NetworkConfig c = small_net(HeadKind::sau, 1);
  c.features = dc.features;
  const PredictionNetwork n(c, 3);
  const RawPrediction from_data = n.predict(d, 0, 1);
  const auto obs = observe_recorded(s, d.step[0], c.features.history_steps);
  std::size_t target = 0;
  while (target < obs.size() && obs[target].id != d.obstacle_id[0]) ++target;
  ASSERT_LT(target, obs.size());
  const RawPrediction from_features = n.predict({encode_agent(obs, target, MapSegments::from_scenario(s), c.features)});
  ASSERT_EQ(from_data.params.size(), from_features.params.size());
  for (std::size_t i = 0; i < from_data.params.size(); ++i) EXPECT_NEAR(from_data.params[i], from_features.params[i], 1e-4);
}

TEST(PredictionNetwork, JointEnsembleDecodingEqualsMemberByMember) {
  const scenario::Scenario s = test::straight_road(6, 60, 0.2);
  for (const bool kinematics : {false, true}) {
  SCOPED_TRACE(kinematics ? "history with velocity and acceleration" : "history of positions");
  NetworkConfig c = small_net(HeadKind::lau, 3);
  c.features.kinematics = kinematics;
  std::vector<PredictionNetwork> members;
  for (int m = 0; m < 3; ++m) members.emplace_back(c, 40 + m);
  const auto obs = observe_recorded(s, 30, c.features.history_steps);
  std::vector<AgentFeatures> agents;
  const MapSegments map = MapSegments::from_scenario(s);
  for (std::size_t i = 0; i < obs.size(); ++i) agents.push_back(encode_agent(obs, i, map, c.features));
  const auto joint = predict_ensemble(members, agents);
  ASSERT_EQ(joint.size(), 3U);
  for (int m = 0; m < 3; ++m) {
    const RawPrediction one = members[static_cast<std::size_t>(m)].predict(agents);
    ASSERT_EQ(one.params.size(), joint[static_cast<std::size_t>(m)].params.size());
    for (std::size_t i = 0; i < one.params.size(); ++i) EXPECT_NEAR(one.params[i], joint[static_cast<std::size_t>(m)].params[i], 1e-4);
    for (std::size_t i = 0; i < one.weights.size(); ++i) EXPECT_NEAR(one.weights[i], joint[static_cast<std::size_t>(m)].weights[i], 1e-6);
  }
  }
}

ModelConfig tiny_config(HeadKind head, int modes, Strategy s) {
  ModelConfig m;
  m.name = "tiny";
  m.network = small_net(head, modes);
  m.training.strategy = s;
  m.training.mse_epochs = 1;
  m.training.nll_epochs = 1;
  m.training.batch_size = 32;
  m.training.learning_rate = 3e-3;
  m.training.seed = 5;
  return m;
}

TEST(Training, TinyRunLowersTheLossSavesReloadsAndIsDeterministic) {
  const Dataset train = scene_data(10, 0.0, 2);
  const Dataset val = scene_data(6, 0.5, 7);
  ASSERT_GT(train.size(), 200U);
  ModelConfig cfg = tiny_config(HeadKind::lau, 2, Strategy::two_phase);
  const fs::path dir = temp_dir("tiny");
  // The untrained network's phase-2 loss, for comparison.
  PredictionNetwork(cfg.network, member_seed(cfg.training.seed, 0)).save(dir / "init.pt");
  const double before = evaluate_loss(cfg, dir / "init.pt", val, true);
  const MemberResult r = train_member(cfg, 0, train, val, member_dir(dir, 0));
  ASSERT_FALSE(r.already_done);
  ASSERT_EQ(r.epochs.size(), 2U);
  EXPECT_EQ(r.epochs[0].phase, "mse");
  EXPECT_EQ(r.epochs[1].phase, "nll");
  const double after = evaluate_loss(cfg, member_dir(dir, 0) / "weights.pt", val, true);
  EXPECT_LT(after, before);
  EXPECT_TRUE(member_finished(member_dir(dir, 0)));
  EXPECT_TRUE(train_member(cfg, 0, train, val, member_dir(dir, 0)).already_done);  // resumable: skipped

  // Reload -> identical predictions, also after saving the reloaded network again.
  const PredictionNetwork a = PredictionNetwork::load(member_dir(dir, 0) / "weights.pt", cfg.network);
  a.save(dir / "again.pt");
  const PredictionNetwork b = PredictionNetwork::load(dir / "again.pt", cfg.network);
  const RawPrediction pa = a.predict(val, 0, val.size()), pb = b.predict(val, 0, val.size());
  EXPECT_EQ(pa.params, pb.params);
  EXPECT_EQ(pa.weights, pb.weights);

  // The same seed trains the same weights.
  train_member(cfg, 0, train, val, dir / "twin");
  const RawPrediction pt = PredictionNetwork::load(dir / "twin" / "weights.pt", cfg.network).predict(val, 0, val.size());
  EXPECT_EQ(pa.params, pt.params);
  fs::remove_all(dir);
}

TEST(Training, AnInterruptedMemberResumesToTheSameWeights) {
  const Dataset train = scene_data(8, 0.0, 4);
  const Dataset val = scene_data(4, 0.5, 9);
  ModelConfig cfg = tiny_config(HeadKind::sau, 1, Strategy::two_phase);
  cfg.training.mse_epochs = 2;  // the interruption falls inside a phase: model + Adam state restored
  const fs::path dir = temp_dir("resume");
  train_member(cfg, 0, train, val, dir / "straight");
  struct Interrupted {};
  EXPECT_THROW(train_member(cfg, 0, train, val, dir / "resumed",
                            [](const TrainProgress& p) {
                              if (p.epoch == 1 && p.batch == 2) throw Interrupted{};
                            }),
               Interrupted);
  EXPECT_FALSE(member_finished(dir / "resumed"));
  EXPECT_TRUE(fs::exists(dir / "resumed" / "checkpoint.json"));
  const MemberResult r = train_member(cfg, 0, train, val, dir / "resumed");
  EXPECT_EQ(r.epochs.size(), 3U);
  const auto a = PredictionNetwork::load(dir / "straight" / "weights.pt", cfg.network).predict(val, 0, val.size());
  const auto b = PredictionNetwork::load(dir / "resumed" / "weights.pt", cfg.network).predict(val, 0, val.size());
  EXPECT_EQ(a.params, b.params);
  EXPECT_FALSE(fs::exists(dir / "resumed" / "checkpoint.json"));  // cleaned up when finished
  fs::remove_all(dir);
}

TEST(Training, BootstrapDrawsWithReplacementShuffleKeepsAll) {
  ModelConfig cfg = tiny_config(HeadKind::sau, 1, Strategy::two_phase);
  cfg.ensemble.members = 3;
  cfg.ensemble.resample = Resample::bootstrap;
  const auto a = member_indices(cfg, 1, 1000), b = member_indices(cfg, 2, 1000);
  EXPECT_NE(a, b);
  std::vector<int> count(1000, 0);
  for (const auto i : a) ++count[i];
  const auto unique = std::count_if(count.begin(), count.end(), [](int c) { return c > 0; });
  EXPECT_NEAR(static_cast<double>(unique) / 1000.0, 1.0 - std::exp(-1.0), 0.05);  // ~63 % distinct
  cfg.ensemble.resample = Resample::shuffle;
  const auto s = member_indices(cfg, 1, 50);
  for (std::size_t i = 0; i < s.size(); ++i) EXPECT_EQ(s[i], i);
  EXPECT_NE(member_seed(1, 1), member_seed(1, 2));
  EXPECT_EQ(member_seed(7, 0), 7U);
}

TEST(ModelFiles, MissingOrCorruptFilesGiveClearErrors) {
  const fs::path dir = temp_dir("bad");
  const NetworkConfig c = small_net(HeadKind::sau, 1);
  try {
    (void)PredictionNetwork::load(dir / "nope.pt", c);
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("nope.pt"), std::string::npos);
  }
  {
    std::ofstream out(dir / "corrupt.pt", std::ios::binary);
    out << "this is not a torch archive";
  }
  try {
    (void)PredictionNetwork::load(dir / "corrupt.pt", c);
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("corrupt.pt"), std::string::npos);
  }
  // Weights of another shape.
  PredictionNetwork(small_net(HeadKind::lau, 3), 1).save(dir / "lau.pt");
  EXPECT_THROW((void)PredictionNetwork::load(dir / "lau.pt", c), ModelError);
  // A model folder without model.yaml / with a member missing.
  try {
    (void)Ensemble::load(dir);
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("model.yaml"), std::string::npos);
  }
  ModelConfig m = tiny_config(HeadKind::sau, 1, Strategy::two_phase);
  {
    std::ofstream out(dir / "model.yaml");
    out << to_yaml(m) << "members: [member_00]\n";
  }
  try {
    (void)Ensemble::load(dir);
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("member_00"), std::string::npos);
  }
  fs::remove_all(dir);
}

TEST(NetworkPredictor, WorldOutputFollowsARotatedAndShiftedScene) {
  // The agent frame makes the network invariant to where the scene lies: rotating and shifting
  // the whole scene must rotate and shift every predicted mean and covariance the same way.
  ModelConfig m = tiny_config(HeadKind::lau, 2, Strategy::two_phase);
  std::vector<PredictionNetwork> members;
  members.emplace_back(m.network, 11);
  members.emplace_back(m.network, 12);
  const auto model = std::make_shared<const Ensemble>(m, std::move(members));
  const double yaw = 1.1;
  const core::Vec2 shift(50.0, -20.0);
  const scenario::Scenario a = test::straight_road(5, 60, 0.0);
  const scenario::Scenario b = test::straight_road(5, 60, yaw, shift);
  NetworkPredictor pa(model, MapSegments::from_scenario(a)), pb(model, MapSegments::from_scenario(b));
  const auto sa = pa.predict(observe_recorded(a, 20, 30), 2.0, 25, 0.1);
  const auto sb = pb.predict(observe_recorded(b, 20, 30), 2.0, 25, 0.1);
  ASSERT_EQ(sa.obstacles.size(), 5U);
  ASSERT_EQ(sb.obstacles.size(), 5U);
  AgentFrame rot{shift, yaw};
  for (std::size_t i = 0; i < 5; ++i) {
    const auto& x = sa.obstacles[i];
    const auto& y = sb.obstacles[i];
    ASSERT_EQ(x.members(), 2);
    ASSERT_EQ(x.modes(), 2);
    ASSERT_EQ(x.steps(), 25);  // 20 network steps, then extrapolated
    x.validate();
    for (int mm = 0; mm < 2; ++mm) {
      for (int k = 0; k < 2; ++k) {
        EXPECT_NEAR(x.weight(mm, k), y.weight(mm, k), 1e-4);
        for (int t = 0; t < 25; ++t) {
          const core::Vec2 expect = rot.to_world(x.at(mm, k, t).mean);
          EXPECT_NEAR((y.at(mm, k, t).mean - expect).norm(), 0.0, 2e-3);
          EXPECT_NEAR((y.at(mm, k, t).cov - rot.cov_to_world(x.at(mm, k, t).cov)).norm(), 0.0, 2e-3);
        }
      }
    }
  }
  EXPECT_THROW((void)pa.predict(observe_recorded(a, 20, 30), 2.0, 25, 0.2), std::invalid_argument);
}

TEST(NetworkPredictor, TheCalibratedSigmaScaleScalesEveryCovarianceAndNoMean) {
  ModelConfig m = tiny_config(HeadKind::sau, 1, Strategy::two_phase);
  ModelConfig scaled = m;
  scaled.calibration.sigma_scale = 0.6;
  std::vector<PredictionNetwork> a, b;
  a.emplace_back(m.network, 5);
  b.emplace_back(m.network, 5);
  const auto plain = std::make_shared<const Ensemble>(m, std::move(a));
  const auto calibrated = std::make_shared<const Ensemble>(scaled, std::move(b));
  const scenario::Scenario sc = test::straight_road(3, 60, 0.4);
  NetworkPredictor pp(plain, MapSegments::from_scenario(sc)), pc(calibrated, MapSegments::from_scenario(sc));
  const auto x = pp.predict(observe_recorded(sc, 20, 30), 2.0, 20, 0.1);
  const auto y = pc.predict(observe_recorded(sc, 20, 30), 2.0, 20, 0.1);
  ASSERT_EQ(x.obstacles.size(), 3U);
  for (std::size_t i = 0; i < 3; ++i) {
    for (int t = 0; t < 20; ++t) {
      EXPECT_EQ(x.obstacles[i].at(0, 0, t).mean, y.obstacles[i].at(0, 0, t).mean);
      EXPECT_NEAR((y.obstacles[i].at(0, 0, t).cov - 0.36 * x.obstacles[i].at(0, 0, t).cov).norm(), 0.0,
                  1e-9 * (1.0 + x.obstacles[i].at(0, 0, t).cov.norm()));
    }
  }
}

TEST(ModelFiles, CalibrationRoundTripsAndBadScalesAreRefused) {
  ModelConfig m = tiny_config(HeadKind::sau, 1, Strategy::two_phase);
  m.calibration.sigma_scale = 0.67;
  m.calibration.fitted_on = "data:validation";
  m.calibration.validation_inside_1sigma = 0.41;
  const ModelConfig back = parse_model_config(to_yaml(m), "m.yaml");
  EXPECT_DOUBLE_EQ(back.calibration.sigma_scale, 0.67);
  EXPECT_EQ(back.calibration.fitted_on, "data:validation");
  EXPECT_DOUBLE_EQ(back.calibration.validation_inside_1sigma, 0.41);
  EXPECT_DOUBLE_EQ(parse_model_config(to_yaml(tiny_config(HeadKind::sau, 1, Strategy::two_phase)), "m.yaml").calibration.sigma_scale,
                   1.0);
  for (const char* bad : {"0", "-1", ".nan", "11", "abc"}) {
    const std::string text = to_yaml(tiny_config(HeadKind::sau, 1, Strategy::two_phase)) + "calibration: {sigma_scale: " + bad + "}\n";
    try {
      (void)parse_model_config(text, "model.yaml");
      ADD_FAILURE() << bad;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("calibration.sigma_scale"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("model.yaml"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace uap::prediction
