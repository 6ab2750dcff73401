// Tests of risk_models.hpp: the identities between the models (K = 1 and M = 1 collapse every
// aggregate onto SAU; maxR >= wR >= min; mlR; comprehensive = g_epi of g_ale), the cut-off, the
// PredictionSet cache of the RiskModel interface, that C_r's fast path (total()) equals its full
// path (detail()), Algorithm 2's checks, bad input, and that the per-candidate hot path does not
// allocate.
#include "uap_risk/risk_models.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <random>
#include <cstdlib>
#include <limits>
#include <new>

// Counts every allocation of the process: the hot-path test asserts that none happens.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace uap::risk {
namespace {

using core::Gaussian2;
using core::Mat2;
using core::ObstaclePrediction;
using core::ObstacleType;
using core::PredictionSet;
using core::State;
using core::Trajectory;
using core::Vec2;
using core::VehicleParameters;

constexpr int kSteps = 30;
constexpr double kDt = 0.1;

/// Ego driving along +x at 10 m/s from the origin, states 0..30.
Trajectory ego_trajectory(double y = 0.0, double v = 10.0) {
  Trajectory t;
  t.dt_s = kDt;
  for (int i = 0; i <= kSteps; ++i) {
    State s;
    s.t_s = i * kDt;
    s.x = v * s.t_s;
    s.y = y;
    s.v = v;
    t.states.push_back(s);
  }
  return t;
}

Mat2 cov(double sx, double sy, double rho = 0.0) {
  Mat2 c;
  c << sx * sx, rho * sx * sy, rho * sx * sy, sy * sy;
  return c;
}

/// An oncoming obstacle whose mode k drifts laterally by lateral[k] and member m by 0.3 m * m.
ObstaclePrediction oncoming(int id, int members, int modes, const std::vector<double>& weights) {
  ObstaclePrediction op(id, ObstacleType::car, 4.5, 1.8, members, modes, kSteps);
  for (int m = 0; m < members; ++m) {
    for (int k = 0; k < modes; ++k) {
      op.set_weight(m, k, weights[static_cast<std::size_t>(k)]);
      for (int t = 0; t < kSteps; ++t) {
        const double time = (t + 1) * kDt;
        const double lateral = (k - 1.0) * 1.2 * time / 3.0 + 0.3 * m;
        op.at(m, k, t) = Gaussian2{Vec2(40.0 - 8.0 * time, 0.5 + lateral), cov(0.4 + 0.1 * time, 0.3 + 0.05 * k, 0.2)};
      }
    }
  }
  op.set_initial_heading(M_PI);
  return op;
}

PredictionSet scene(int members, int modes, const std::vector<double>& weights) {
  PredictionSet p;
  p.t0_s = 0.0;
  p.dt_s = kDt;
  p.obstacles.push_back(oncoming(7, members, modes, weights));
  return p;
}

double total_of(const std::string& name, const PredictionSet& p, const Trajectory& ego = ego_trajectory(),
                const RiskParameters& params = {}) {
  auto model = make_risk_model(name, params);
  model->prepare(p, VehicleParameters{});
  return model->total(ego);
}

TEST(RiskModels, EveryAggregateEqualsSauWithOneMemberAndOneMode) {
  const PredictionSet p = scene(1, 1, {1.0});
  const double sau = total_of("sau", p);
  ASSERT_GT(sau, 1e-3);  // the scene must collide, or the identity is vacuous
  for (const auto& name : risk_model_names()) {
    // eu_only fits the spread of the means only (zero for one member): it discards Sigma by design.
    // deterministic and ground_truth replace Sigma.
    if (name == "eu_only" || name == "deterministic" || name == "ground_truth") continue;
    EXPECT_NEAR(total_of(name, p), sau, 1e-12) << name;
  }
}

TEST(RiskModels, MaxRAboveWRAboveMinimumOverModes) {
  const PredictionSet p = scene(1, 3, {0.2, 0.5, 0.3});
  auto wr = make_risk_model("wR");
  wr->prepare(p, VehicleParameters{});
  const RiskDetail d = wr->detail(ego_trajectory());
  ASSERT_EQ(d.obstacles.size(), 1u);
  const auto& modes = d.obstacles[0].per_mode;
  ASSERT_EQ(modes.size(), 3u);
  const double lo = *std::min_element(modes.begin(), modes.end());
  const double hi = *std::max_element(modes.begin(), modes.end());
  ASSERT_LT(lo + 1e-3, hi);  // distinct modes
  const double w = total_of("wR", p);
  const double mx = total_of("maxR", p);
  EXPECT_NEAR(w, 0.2 * modes[0] + 0.5 * modes[1] + 0.3 * modes[2], 1e-14);
  EXPECT_NEAR(mx, hi, 1e-14);
  EXPECT_GE(mx, w);
  EXPECT_GE(w, lo);
}

TEST(RiskModels, MlRPicksTheHighestWeight) {
  for (int best = 0; best < 3; ++best) {
    std::vector<double> w{0.25, 0.25, 0.25};
    w[static_cast<std::size_t>(best)] = 0.5;
    const PredictionSet p = scene(1, 3, w);
    auto wr = make_risk_model("wR");
    wr->prepare(p, VehicleParameters{});
    const auto modes = wr->detail(ego_trajectory()).obstacles[0].per_mode;
    EXPECT_NEAR(total_of("mlR", p), modes[static_cast<std::size_t>(best)], 1e-14) << best;
    EXPECT_NEAR(total_of("sau", p), modes[static_cast<std::size_t>(best)], 1e-14) << best;
  }
}

TEST(RiskModels, ComprehensiveIsGEpiOfGAleOverMembers) {
  const std::vector<double> weights{0.2, 0.5, 0.3};
  const PredictionSet p = scene(5, 3, weights);
  for (const auto& [ale, epi] : std::vector<std::pair<std::string, std::string>>{
           {"wR", "avgR"}, {"maxR", "avgR"}, {"mlR", "maxR"}, {"wR", "maxR"}}) {
    std::vector<double> member_risks;
    for (int m = 0; m < 5; ++m) {
      // Member m alone, through the LAU model with the same g_ale.
      PredictionSet one = p;
      ObstaclePrediction op(7, ObstacleType::car, 4.5, 1.8, 1, 3, kSteps);
      for (int k = 0; k < 3; ++k) {
        op.set_weight(0, k, weights[static_cast<std::size_t>(k)]);
        for (int t = 0; t < kSteps; ++t) op.at(0, k, t) = p.obstacles[0].at(m, k, t);
      }
      op.set_initial_heading(M_PI);
      one.obstacles = {op};
      member_risks.push_back(total_of(ale, one));
    }
    double expected = 0.0;
    for (double r : member_risks) expected = epi == "avgR" ? expected + r / 5.0 : std::max(expected, r);
    ASSERT_GT(expected, 1e-4);
    EXPECT_NEAR(total_of("comprehensive_" + ale + "_" + epi, p), expected, 1e-13) << ale << " " << epi;
  }
  EXPECT_GE(total_of("comprehensive_maxR_maxR", p), total_of("comprehensive_wR_avgR", p));
}

TEST(RiskModels, EpistemicModelsUseEachMembersMostLikelyMode) {
  const PredictionSet p = scene(5, 3, {0.2, 0.5, 0.3});
  auto cm = make_risk_model("comprehensive_mlR_avgR");
  cm->prepare(p, VehicleParameters{});
  const double cmp = cm->total(ego_trajectory());
  EXPECT_NEAR(total_of("avgR", p), cmp, 1e-13);
  EXPECT_GE(total_of("eu_maxR", p), total_of("avgR", p));
}

TEST(RiskModels, CalibratedModelsDifferFromSauWithSpread) {
  const PredictionSet p = scene(5, 1, {1.0});
  const double calib = total_of("calib", p);
  const double calib_sau = total_of("calib_sau", p);
  const double eu = total_of("eu_only", p);
  EXPECT_GT(calib, 0.0);
  EXPECT_GT(calib_sau, 0.0);
  EXPECT_GT(eu, 0.0);
  EXPECT_NE(calib, calib_sau);
}

TEST(RiskModels, CutOffSkipsFarPairs) {
  PredictionSet p = scene(1, 1, {1.0});
  // Move the obstacle 6 m beside the ego's path (footprints ~4.3 m apart) with a wide Sigma.
  for (int t = 0; t < kSteps; ++t) {
    Gaussian2& g = p.obstacles[0].at(0, 0, t);
    g.mean.y() = 8.0;
    g.cov = cov(3.0, 3.0);
  }
  RiskParameters near;
  near.cutoff_m = 2.0;
  EXPECT_EQ(total_of("sau", p, ego_trajectory(), near), 0.0);
  RiskParameters wide;
  wide.cutoff_m = 10.0;
  EXPECT_GT(total_of("sau", p, ego_trajectory(), wide), 1e-4);
}

TEST(RiskModels, InterfaceMatchesTheFastPathAndTracksChanges) {
  PredictionSet p = scene(5, 3, {0.2, 0.5, 0.3});
  auto model = make_risk_model("comprehensive_wR_avgR");
  const core::RiskModel& iface = *model;
  const core::RiskResult r = iface.evaluate(ego_trajectory(), VehicleParameters{}, p);
  ASSERT_EQ(r.per_obstacle.size(), 1u);
  EXPECT_EQ(r.per_obstacle[0].obstacle_id, 7);
  EXPECT_EQ(r.per_obstacle[0].per_member.size(), 5u);
  EXPECT_EQ(r.per_obstacle[0].per_mode.size(), 3u);
  EXPECT_EQ(r.per_obstacle[0].per_step.size(), static_cast<std::size_t>(kSteps));
  EXPECT_NEAR(r.total, model->total(ego_trajectory()), 1e-15);
  const double max_step = *std::max_element(r.per_obstacle[0].per_step.begin(), r.per_obstacle[0].per_step.end());
  EXPECT_GT(max_step, 0.0);
  // A changed set in the same object is noticed.
  for (int m = 0; m < 5; ++m) {
    for (int k = 0; k < 3; ++k) {
      for (int t = 0; t < kSteps; ++t) p.obstacles[0].at(m, k, t).mean.y() += 30.0;
    }
  }
  EXPECT_EQ(iface.evaluate(ego_trajectory(), VehicleParameters{}, p).total, 0.0);
}

TEST(RiskModels, SkippingTotalEqualsTheFullBreakdown) {
  // total() integrates only the steps whose bound can raise a component's maximum; detail()
  // integrates every step. Random scenes (several obstacles crossing, following, alongside, with
  // rotated and strongly correlated Sigma) and candidates (lateral offsets, yaw, speeds).
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int nonzero = 0;
  for (int scene_i = 0; scene_i < 6; ++scene_i) {
    PredictionSet p;
    p.dt_s = kDt;
    for (int o = 0; o < 4; ++o) {
      const int M = 3;
      const int K = 2;
      ObstaclePrediction op(10 + o, ObstacleType::car, 4.5, 1.8, M, K, kSteps);
      const double x0 = 30.0 * u(rng);
      const double y0 = 4.0 * u(rng);
      const double yaw = M_PI * u(rng);
      const double v = 5.0 + 10.0 * std::abs(u(rng));
      const double rho = 0.95 * u(rng);
      for (int m = 0; m < M; ++m) {
        for (int k = 0; k < K; ++k) {
          op.set_weight(m, k, k == 0 ? 0.7 : 0.3);
          for (int t = 0; t < kSteps; ++t) {
            const double time = (t + 1) * kDt;
            const double lateral = (k == 0 ? 0.0 : 1.5 * time) + 0.2 * m;
            const Vec2 mean(x0 + std::cos(yaw) * v * time - std::sin(yaw) * lateral,
                            y0 + std::sin(yaw) * v * time + std::cos(yaw) * lateral);
            op.at(m, k, t) = Gaussian2{mean, cov(0.2 + 0.3 * time, 0.1 + 0.1 * time, rho)};
          }
        }
      }
      op.set_initial_heading(yaw);
      p.obstacles.push_back(op);
    }
    for (const char* name : {"comprehensive_wR_avgR", "comprehensive_maxR_maxR", "sau", "calib"}) {
      auto model = make_risk_model(name);
      model->prepare(p, VehicleParameters{});
      for (int c = 0; c < 10; ++c) {
        Trajectory t = ego_trajectory(3.0 * u(rng), 8.0 + 6.0 * std::abs(u(rng)));
        const double yaw = 0.2 * u(rng);
        for (auto& s : t.states) s.yaw = yaw;
        const double fast = model->total(t);
        const double full = model->detail(t).total;
        EXPECT_NEAR(fast, full, 1e-12 + 1e-12 * full) << name << " scene " << scene_i << " candidate " << c;
        nonzero += full > 1e-6 ? 1 : 0;
      }
    }
  }
  EXPECT_GT(nonzero, 20);  // the scenes do collide
}

TEST(RiskModels, GroundTruthUsesTheRealFutureWithConstantSigma) {
  const PredictionSet p = scene(1, 1, {1.0});
  ObstacleFuture f;
  f.obstacle_id = 7;
  f.length_m = 4.5;
  f.width_m = 1.8;
  for (int t = 0; t < kSteps; ++t) {
    State s;
    s.x = p.obstacles[0].at(0, 0, t).mean.x();
    s.y = p.obstacles[0].at(0, 0, t).mean.y();
    s.yaw = M_PI;
    s.v = 8.0;
    f.states.push_back(s);
  }
  RiskParameters params;
  const PredictionSet gt = ground_truth_predictions(0.0, kDt, std::span(&f, 1), params.ground_truth_covariance);
  auto model = make_risk_model("ground_truth", params);
  ObstacleMotion motion{7, f.states};
  model->prepare(gt, VehicleParameters{}, std::span(&motion, 1));
  const double g = model->total(ego_trajectory());
  // Same as SAU on the predicted means with Sigma replaced by the ground-truth Sigma.
  PredictionSet q = p;
  for (int t = 0; t < kSteps; ++t) q.obstacles[0].at(0, 0, t).cov = params.ground_truth_covariance;
  auto sau = make_risk_model("sau", params);
  sau->prepare(q, VehicleParameters{}, std::span(&motion, 1));
  EXPECT_NEAR(g, sau->total(ego_trajectory()), 1e-14);
  EXPECT_GT(g, 0.0);
}

TEST(RiskModels, NoAllocationPerCandidate) {
  const PredictionSet p = scene(5, 4, {0.1, 0.2, 0.3, 0.4});
  auto model = make_risk_model("comprehensive_wR_avgR");
  model->prepare(p, VehicleParameters{});
  auto ws = model->make_workspace();
  const Trajectory a = ego_trajectory(0.0);
  const Trajectory b = ego_trajectory(1.5, 12.0);
  double sum = model->total(a, *ws);  // first call sizes the workspace
  const long before = g_allocations.load();
  for (int i = 0; i < 50; ++i) sum += model->total(i % 2 ? a : b, *ws);
  sum += model->total(a);
  EXPECT_EQ(g_allocations.load(), before);
  EXPECT_GT(sum, 0.0);
}

TEST(PreliminaryCheck, SauFailsOnlyWhenTheMeanTrajectoryHits) {
  const PredictionSet p = scene(1, 1, {1.0});
  auto model = make_risk_model("sau");
  model->prepare(p, VehicleParameters{});
  const auto hit = model->check(ego_trajectory(0.0));
  EXPECT_FALSE(hit.result.pass);
  EXPECT_EQ(hit.result.obstacle_id, 7);
  EXPECT_EQ(hit.result.collision_rate, 1.0);
  const auto miss = model->check(ego_trajectory(-6.0));
  EXPECT_TRUE(miss.result.pass);
  EXPECT_EQ(miss.result.obstacle_id, -1);
  // The interface form agrees.
  EXPECT_FALSE(model->preliminary_check(ego_trajectory(0.0), VehicleParameters{}, p).pass);
}

/// Modes: mode 0 drives into the ego's lane, mode 1 stays 10 m away.
PredictionSet two_modes(int members, double w0, int colliding_members) {
  PredictionSet p;
  p.dt_s = kDt;
  ObstaclePrediction op(3, ObstacleType::car, 4.5, 1.8, members, 2, kSteps);
  for (int m = 0; m < members; ++m) {
    op.set_weight(m, 0, w0);
    op.set_weight(m, 1, 1.0 - w0);
    for (int t = 0; t < kSteps; ++t) {
      const double x = 40.0 - 8.0 * (t + 1) * kDt;
      op.at(m, 0, t) = Gaussian2{Vec2(x, m < colliding_members ? 0.0 : 10.0), cov(0.5, 0.5)};
      op.at(m, 1, t) = Gaussian2{Vec2(x, 10.0), cov(0.5, 0.5)};
    }
  }
  op.set_initial_heading(M_PI);
  p.obstacles.push_back(op);
  return p;
}

TEST(PreliminaryCheck, LauComparesTheWeightedRateWithThreshold1) {
  RiskParameters params;
  params.cc_th1 = 0.3;
  auto model = make_risk_model("wR", params);
  model->prepare(two_modes(1, 0.2, 1), VehicleParameters{});
  auto c = model->check(ego_trajectory());
  EXPECT_TRUE(c.result.pass);
  EXPECT_NEAR(c.obstacles[0].member_rate[0], 0.2, 1e-15);
  model->prepare(two_modes(1, 0.4, 1), VehicleParameters{});
  EXPECT_FALSE(model->check(ego_trajectory()).result.pass);
}

TEST(PreliminaryCheck, LayeredAveragesMembersAgainstThreshold2) {
  RiskParameters params;
  params.cc_th1 = 0.3;
  params.cc_th2 = 0.5;
  auto model = make_risk_model("comprehensive_wR_avgR", params);
  model->prepare(two_modes(5, 0.6, 2), VehicleParameters{});  // 2 of 5 members fail -> 0.4 <= 0.5
  auto c = model->check(ego_trajectory());
  EXPECT_TRUE(c.result.pass);
  EXPECT_NEAR(c.result.collision_rate, 0.4, 1e-15);
  model->prepare(two_modes(5, 0.6, 3), VehicleParameters{});  // 3 of 5 -> 0.6 > 0.5
  c = model->check(ego_trajectory());
  EXPECT_FALSE(c.result.pass);
  EXPECT_NEAR(c.result.collision_rate, 0.6, 1e-15);
}

TEST(PreliminaryCheck, IntegratedTrajectoryAveragesTheMembers) {
  // Members at y = 0 and y = 10 (two each) and one at y = 5: the averaged mean sits at y = 5,
  // 5 m away from the ego lane: ic passes, while mc sees 2 of 5 hitting.
  PredictionSet p;
  p.dt_s = kDt;
  ObstaclePrediction op(4, ObstacleType::car, 4.5, 1.8, 5, 1, kSteps);
  const double ys[] = {0.0, 0.0, 10.0, 10.0, 5.0};
  for (int m = 0; m < 5; ++m) {
    for (int t = 0; t < kSteps; ++t) op.at(m, 0, t) = Gaussian2{Vec2(40.0 - 8.0 * (t + 1) * kDt, ys[m]), cov(0.5, 0.5)};
  }
  op.set_initial_heading(M_PI);
  p.obstacles.push_back(op);
  RiskParameters params;
  params.cc_th2 = 0.3;
  params.eu_check = CheckVariant::ic;
  auto ic = make_risk_model("avgR", params);
  ic->prepare(p, VehicleParameters{});
  EXPECT_TRUE(ic->check(ego_trajectory()).result.pass);
  params.eu_check = CheckVariant::mc;
  auto mc = make_risk_model("avgR", params);
  mc->prepare(p, VehicleParameters{});
  const auto r = mc->check(ego_trajectory());
  EXPECT_FALSE(r.result.pass);
  EXPECT_NEAR(r.result.collision_rate, 0.4, 1e-15);
}

TEST(RiskModels, BadInputIsRejectedAtPrepare) {
  auto model = make_risk_model("sau");
  PredictionSet p = scene(1, 2, {0.5, 0.5});
  p.obstacles[0].set_weight(0, 1, 0.4);
  EXPECT_THROW(model->prepare(p, VehicleParameters{}), std::invalid_argument);
  p = scene(1, 1, {1.0});
  p.obstacles[0].at(0, 0, 3).mean.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(model->prepare(p, VehicleParameters{}), std::invalid_argument);
  p = scene(1, 1, {1.0});
  p.obstacles[0].at(0, 0, 3).cov = cov(1.0, 1.0, 0.0) - 2.0 * Mat2::Identity();
  EXPECT_THROW(model->prepare(p, VehicleParameters{}), std::invalid_argument);
  EXPECT_THROW((void)make_risk_model("fancy"), std::invalid_argument);
  EXPECT_THROW((void)model->total(ego_trajectory()), std::logic_error);
}

}  // namespace
}  // namespace uap::risk
