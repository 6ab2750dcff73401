// Benchmarks of uap_risk: one ego step against one obstacle Gaussian (target < 0.5 us), and the
// headline: comprehensive risk (K = 4, M = 5) of 241 candidates x 30 steps against 10 obstacles,
// 3 of them near the ego (target < 20 ms on one core).
#include "uap_risk/collision_probability.hpp"
#include "uap_risk/risk_models.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

namespace {

using namespace uap;
using core::Gaussian2;
using core::Mat2;
using core::ObstaclePrediction;
using core::PredictionSet;
using core::Trajectory;
using core::Vec2;

constexpr int kSteps = 30;
constexpr double kDt = 0.1;

Mat2 cov(double sx, double sy, double rho) {
  Mat2 c;
  c << sx * sx, rho * sx * sy, rho * sx * sy, sy * sy;
  return c;
}

/// Near pairs: ego footprints overlapping or touching the obstacle's Gaussians, mixed correlations.
struct PairSet {
  std::vector<risk::EgoBox> ego;
  std::vector<risk::ObstacleGaussian> obs;
  std::vector<core::OrientedBox> ego_boxes;
  std::vector<Vec2> centers;
  std::vector<double> yaws;
  std::vector<Mat2> covs;
  PairSet() {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int i = 0; i < 256; ++i) {
      core::OrientedBox b;
      b.center = Vec2(2.0 * u(rng), 1.0 * u(rng));
      b.yaw = 0.3 * u(rng);
      b.length = 4.508;
      b.width = 1.61;
      const Vec2 c(3.0 * u(rng), 1.5 * u(rng));
      const double yaw = 0.5 * u(rng);
      const Mat2 s = cov(0.4 + 0.3 * std::abs(u(rng)), 0.3 + 0.2 * std::abs(u(rng)), 0.6 * u(rng));
      ego_boxes.push_back(b);
      centers.push_back(c);
      yaws.push_back(yaw);
      covs.push_back(s);
      ego.push_back(risk::EgoBox::of(b));
      obs.push_back(risk::ObstacleGaussian::from(c, yaw, 4.5, s));
    }
  }
};

/// Times `probability(pairs, i)` over the 256 pairs in turn.
template <class Probability>
void over_pairs(benchmark::State& state, Probability probability) {
  const PairSet pairs;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(probability(pairs, i));
    i = (i + 1) & 255;
  }
}

void BM_CollisionProbability_OneStepOneGaussian(benchmark::State& state) {
  over_pairs(state, [](const PairSet& p, std::size_t i) { return risk::collision_probability(p.ego[i], p.obs[i]); });
}
BENCHMARK(BM_CollisionProbability_OneStepOneGaussian);

void BM_CollisionProbabilityBound_OneStepOneGaussian(benchmark::State& state) {
  // The screening bound total() computes for every pair within the cut-off.
  over_pairs(state,
             [](const PairSet& p, std::size_t i) { return risk::collision_probability_bound(p.ego[i], p.obs[i]); });
}
BENCHMARK(BM_CollisionProbabilityBound_OneStepOneGaussian);

void BM_CollisionProbability_Literal3x3(benchmark::State& state) {
  over_pairs(state, [](const PairSet& p, std::size_t i) {
    return risk::collision_probability_reference(p.ego_boxes[i], p.centers[i], p.yaws[i], 4.5, p.covs[i]);
  });
}
BENCHMARK(BM_CollisionProbability_Literal3x3);

/// An obstacle driving along x at speed v from (x0, y0), K = 4 modes (keep, left, right, brake),
/// M = 5 members perturbed by a few decimetres, Sigma growing with time.
ObstaclePrediction vehicle(int id, double x0, double y0, double v, double yaw, std::mt19937_64& rng) {
  constexpr int M = 5;
  constexpr int K = 4;
  ObstaclePrediction op(id, core::ObstacleType::car, 4.5, 1.8, M, K, kSteps);
  std::normal_distribution<double> n(0.0, 0.2);
  const double weights[K] = {0.55, 0.2, 0.15, 0.1};
  const double c = std::cos(yaw);
  const double s = std::sin(yaw);
  for (int m = 0; m < M; ++m) {
    const double dx = n(rng);
    const double dy = n(rng);
    for (int k = 0; k < K; ++k) {
      op.set_weight(m, k, weights[k]);
      for (int t = 0; t < kSteps; ++t) {
        const double time = (t + 1) * kDt;
        double along = v * time;
        double lateral = 0.0;
        if (k == 1) lateral = 3.5 * std::min(1.0, time / 3.0);
        if (k == 2) lateral = -3.5 * std::min(1.0, time / 3.0);
        if (k == 3) along = v * time - 1.5 * time * time;
        const double x = x0 + c * along - s * lateral + dx * time;
        const double y = y0 + s * along + c * lateral + dy * time;
        const double sl = 0.3 + 0.4 * time;
        const double sw = 0.2 + 0.15 * time;
        Mat2 local = cov(sl, sw, 0.1);
        Mat2 R;
        R << c, -s, s, c;
        op.at(m, k, t) = Gaussian2{Vec2(x, y), R * local * R.transpose()};
      }
    }
  }
  op.set_initial_heading(yaw);
  return op;
}

PredictionSet headline_scene() {
  std::mt19937_64 rng(42);
  PredictionSet p;
  p.dt_s = kDt;
  // Near the ego (at the origin, 15 m/s along +x on a three-lane road, lanes y = -3.5, 0, 3.5):
  p.obstacles.push_back(vehicle(1, 20.0, 0.0, 10.0, 0.0, rng));    // slower car ahead, same lane
  p.obstacles.push_back(vehicle(2, 3.0, 3.5, 15.0, 0.0, rng));     // alongside on the left
  p.obstacles.push_back(vehicle(3, -12.0, -3.5, 17.0, 0.0, rng));  // behind on the right
  // Far away: ahead, behind and on the opposite carriageway.
  p.obstacles.push_back(vehicle(4, 120.0, 0.0, 14.0, 0.0, rng));
  p.obstacles.push_back(vehicle(5, 150.0, 3.5, 16.0, 0.0, rng));
  p.obstacles.push_back(vehicle(6, -90.0, -3.5, 15.0, 0.0, rng));
  p.obstacles.push_back(vehicle(7, 160.0, 16.0, 15.0, M_PI, rng));
  p.obstacles.push_back(vehicle(8, 250.0, 19.5, 14.0, M_PI, rng));
  p.obstacles.push_back(vehicle(9, -60.0, 16.0, 15.0, M_PI, rng));
  p.obstacles.push_back(vehicle(10, 300.0, -3.5, 12.0, 0.0, rng));
  return p;
}

/// 225 primary (15 lateral offsets x 15 end speeds) + 16 emergency candidates, 31 states each.
std::vector<Trajectory> candidates() {
  std::vector<Trajectory> out;
  const double v0 = 15.0;
  const auto make = [&](double d_end, double v_end, double accel) {
    Trajectory tr;
    tr.dt_s = kDt;
    double x = 0.0;
    double v = v0;
    for (int i = 0; i <= kSteps; ++i) {
      const double t = i * kDt;
      const double tau = t / (kSteps * kDt);
      const double blend = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);  // quintic 0 -> 1
      const double dblend = (30.0 * tau * tau - 60.0 * tau * tau * tau + 30.0 * tau * tau * tau * tau) / (kSteps * kDt);
      core::State s;
      s.t_s = t;
      s.x = x;
      s.y = d_end * blend;
      s.v = v;
      s.yaw = std::atan2(d_end * dblend, std::max(v, 0.1));
      tr.states.push_back(s);
      const double vn = accel != 0.0 ? std::max(0.0, v + accel * kDt) : v0 + (v_end - v0) * std::min(1.0, (t + kDt) / 3.0);
      x += 0.5 * (v + vn) * kDt;
      v = vn;
    }
    return tr;
  };
  for (int i = 0; i < 15; ++i) {
    for (int j = 0; j < 15; ++j) out.push_back(make(-3.5 + 0.5 * i, 5.0 + 20.0 * j / 14.0, 0.0));
  }
  for (int e = 0; e < 16; ++e) out.push_back(make(-1.5 + 3.0 * (e % 8) / 7.0, 0.0, e < 8 ? -11.5 : 11.5));
  return out;
}

/// The headline's scene, its candidates and the comprehensive wR / avgR model (not prepared).
struct Headline {
  PredictionSet scene = headline_scene();
  std::vector<Trajectory> cands = candidates();
  std::unique_ptr<risk::UncertaintyRiskModel> model;
  explicit Headline(const risk::RiskParameters& params = {})
      : model(risk::make_risk_model("comprehensive_wR_avgR", params)) {}
};

void BM_Comprehensive_241Candidates(benchmark::State& state) {
  risk::RiskParameters params;
  params.tail_sigma = static_cast<double>(state.range(0));  // the argument: tail_sigma
  const Headline h(params);
  h.model->prepare(h.scene, core::VehicleParameters{});
  auto ws = h.model->make_workspace();
  double sum = 0.0;
  for (auto _ : state) {
    for (const auto& c : h.cands) sum += h.model->total(c, *ws);
  }
  benchmark::DoNotOptimize(sum);
  state.counters["candidates"] = static_cast<double>(h.cands.size());
}
BENCHMARK(BM_Comprehensive_241Candidates)->Arg(8)->Arg(6)->Unit(benchmark::kMillisecond);

void BM_Comprehensive_PrepareAnd241Candidates(benchmark::State& state) {
  const Headline h;
  auto ws = h.model->make_workspace();
  double sum = 0.0;
  for (auto _ : state) {
    h.model->prepare(h.scene, core::VehicleParameters{});
    for (const auto& c : h.cands) sum += h.model->total(c, *ws);
  }
  benchmark::DoNotOptimize(sum);
}
BENCHMARK(BM_Comprehensive_PrepareAnd241Candidates)->Unit(benchmark::kMillisecond);

void BM_Comprehensive_Interface241Candidates(benchmark::State& state) {
  // Through core::RiskModel::evaluate: cache check by value + the full RiskResult per candidate.
  const Headline h;
  const core::RiskModel& iface = *h.model;
  const core::VehicleParameters ego;
  double sum = 0.0;
  for (auto _ : state) {
    for (const auto& c : h.cands) sum += iface.evaluate(c, ego, h.scene).total;
  }
  benchmark::DoNotOptimize(sum);
}
BENCHMARK(BM_Comprehensive_Interface241Candidates)->Unit(benchmark::kMillisecond);

void BM_LayeredCheck_241Candidates(benchmark::State& state) {
  const Headline h;
  h.model->prepare(h.scene, core::VehicleParameters{});
  int passed = 0;
  for (auto _ : state) {
    for (const auto& c : h.cands) passed += h.model->check(c).result.pass ? 1 : 0;
  }
  benchmark::DoNotOptimize(passed);
}
BENCHMARK(BM_LayeredCheck_241Candidates)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
