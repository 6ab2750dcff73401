// Prediction metrics (Table 1) and the evaluation loop over recorded scenarios.
#include "uap_prediction/metrics.hpp"

#include "uap_prediction/features.hpp"
#include "uap_scenario/io.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>

namespace uap::prediction {

namespace {

double gaussian_nll(const core::Vec2& d, const core::Mat2& cov) {
  const double det = cov.determinant();
  const core::Mat2 inv = cov.inverse();
  return 0.5 * d.dot(inv * d) + std::log(2.0 * std::numbers::pi) + 0.5 * std::log(det);
}

}  // namespace

MetricsAccumulator::MetricsAccumulator(std::vector<double> probe_scales)
    : probe_1_(probe_scales.size(), 0.0), probe_2_(probe_scales.size(), 0.0) {
  for (const double v : probe_scales) {
    if (!std::isfinite(v) || v <= 0.0) throw std::invalid_argument("MetricsAccumulator: probe scales must be finite and > 0");
  }
  sum_.probe_scales = std::move(probe_scales);
}

void MetricsAccumulator::add(const core::ObstaclePrediction& p, const std::vector<core::Vec2>& truth) {
  const int T = static_cast<int>(truth.size());
  if (T < 1 || T > p.steps()) throw std::invalid_argument("MetricsAccumulator::add: truth length must be in [1, steps]");
  const int M = p.members(), K = p.modes(), C = M * K;
  std::vector<double> pi(static_cast<std::size_t>(C));
  for (int m = 0; m < M; ++m) {
    for (int k = 0; k < K; ++k) pi[static_cast<std::size_t>(m * K + k)] = p.weight(m, k) / M;
  }
  std::vector<double> c_ade(static_cast<std::size_t>(C), 0.0), c_nll(static_cast<std::size_t>(C), 0.0);
  double ade = 0, nll = 0;
  std::vector<double> lp(static_cast<std::size_t>(C));
  for (int t = 0; t < T; ++t) {
    const core::Vec2& y = truth[static_cast<std::size_t>(t)];
    core::Vec2 mean = core::Vec2::Zero();
    for (int c = 0; c < C; ++c) mean += pi[static_cast<std::size_t>(c)] * p.at(c / K, c % K, t).mean;
    core::Mat2 within = core::Mat2::Zero(), between = core::Mat2::Zero();
    double lmax = -std::numeric_limits<double>::infinity();
    for (int c = 0; c < C; ++c) {
      const core::Gaussian2& g = p.at(c / K, c % K, t);
      const core::Vec2 dm = g.mean - mean;
      within += pi[static_cast<std::size_t>(c)] * g.cov;
      between += pi[static_cast<std::size_t>(c)] * (dm * dm.transpose());
      const double n = gaussian_nll(y - g.mean, g.cov);
      c_ade[static_cast<std::size_t>(c)] += (y - g.mean).norm();
      c_nll[static_cast<std::size_t>(c)] += n;
      lp[static_cast<std::size_t>(c)] = pi[static_cast<std::size_t>(c)] > 0 ? std::log(pi[static_cast<std::size_t>(c)]) - n
                                                                             : -std::numeric_limits<double>::infinity();
      lmax = std::max(lmax, lp[static_cast<std::size_t>(c)]);
    }
    double s = 0;
    for (const double l : lp) s += std::exp(l - lmax);
    nll += -(lmax + std::log(s));
    ade += (y - mean).norm();
    if (t == T - 1) sum_.fde += (y - mean).norm();
    const core::Vec2 d = y - mean;
    const core::Mat2 cov = within + between;
    const double d2 = d.dot(cov.inverse() * d);
    sum_.inside_1sigma += d2 <= 1.0 ? 1.0 : 0.0;
    sum_.inside_2sigma += d2 <= 4.0 ? 1.0 : 0.0;
    for (std::size_t i = 0; i < probe_1_.size(); ++i) {
      const double s2 = sum_.probe_scales[i] * sum_.probe_scales[i];
      const core::Mat2 scaled = s2 * within + between;
      const double e2 = d.dot(scaled.inverse() * d);
      probe_1_[i] += e2 <= 1.0 ? 1.0 : 0.0;
      probe_2_[i] += e2 <= 4.0 ? 1.0 : 0.0;
    }
    steps_ += 1.0;
  }
  sum_.ade += ade / T;
  sum_.nll += nll / T;
  double wade = 0, wfde = 0, wnll = 0;
  double min_ade = std::numeric_limits<double>::infinity(), min_fde = min_ade, min_nll = min_ade;
  for (int c = 0; c < C; ++c) {
    const auto uc = static_cast<std::size_t>(c);
    const double a = c_ade[uc] / T, n = c_nll[uc] / T;
    const double f = (truth.back() - p.at(c / K, c % K, T - 1).mean).norm();
    wade += pi[uc] * a;
    wfde += pi[uc] * f;
    wnll += pi[uc] * n;
    min_ade = std::min(min_ade, a);
    min_fde = std::min(min_fde, f);
    min_nll = std::min(min_nll, n);
  }
  sum_.wade += wade;
  sum_.wfde += wfde;
  sum_.wnll += wnll;
  sum_.min_ade += min_ade;
  sum_.min_fde += min_fde;
  sum_.min_nll += min_nll;
  double h = 0;
  for (int m = 0; m < M; ++m) {
    for (int k = 0; k < K; ++k) {
      const double w = p.weight(m, k);
      if (w > 0) h -= w * std::log(w);
    }
  }
  sum_.mode_entropy += h / M;
  sum_.samples += 1;
}

void MetricsAccumulator::merge(const MetricsAccumulator& o) {
  if (sum_.probe_scales.empty() && steps_ == 0) {
    sum_.probe_scales = o.sum_.probe_scales;
    probe_1_.assign(o.probe_1_.size(), 0.0);
    probe_2_.assign(o.probe_2_.size(), 0.0);
  }
  if (o.steps_ > 0 && o.sum_.probe_scales != sum_.probe_scales) {
    throw std::invalid_argument("MetricsAccumulator::merge: different sigma-scale probes");
  }
  for (std::size_t i = 0; i < probe_1_.size() && o.steps_ > 0; ++i) {
    probe_1_[i] += o.probe_1_[i];
    probe_2_[i] += o.probe_2_[i];
  }
  implausible_samples += o.implausible_samples;
  sum_.samples += o.sum_.samples;
  sum_.ade += o.sum_.ade;
  sum_.fde += o.sum_.fde;
  sum_.nll += o.sum_.nll;
  sum_.wade += o.sum_.wade;
  sum_.wfde += o.sum_.wfde;
  sum_.wnll += o.sum_.wnll;
  sum_.min_ade += o.sum_.min_ade;
  sum_.min_fde += o.sum_.min_fde;
  sum_.min_nll += o.sum_.min_nll;
  sum_.inside_1sigma += o.sum_.inside_1sigma;
  sum_.inside_2sigma += o.sum_.inside_2sigma;
  sum_.mode_entropy += o.sum_.mode_entropy;
  steps_ += o.steps_;
}

PredictionMetrics MetricsAccumulator::finish() const {
  PredictionMetrics r = sum_;
  r.implausible_samples = implausible_samples;
  if (r.samples == 0) return r;
  const double n = static_cast<double>(r.samples);
  for (double* v : {&r.ade, &r.fde, &r.nll, &r.wade, &r.wfde, &r.wnll, &r.min_ade, &r.min_fde, &r.min_nll, &r.mode_entropy}) *v /= n;
  if (steps_ > 0) {
    r.inside_1sigma /= steps_;
    r.inside_2sigma /= steps_;
    for (std::size_t i = 0; i < probe_1_.size(); ++i) {
      r.probe_inside_1sigma.push_back(probe_1_[i] / steps_);
      r.probe_inside_2sigma.push_back(probe_2_[i] / steps_);
    }
  }
  return r;
}

std::size_t best_sigma_scale(const PredictionMetrics& m) {
  if (m.probe_scales.empty() || m.probe_inside_1sigma.size() != m.probe_scales.size()) {
    throw std::invalid_argument("best_sigma_scale: no calibration probe was measured");
  }
  const double g1 = 1.0 - std::exp(-0.5), g2 = 1.0 - std::exp(-2.0);
  std::size_t best = 0;
  double best_err = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < m.probe_scales.size(); ++i) {
    const double e1 = m.probe_inside_1sigma[i] - g1, e2 = m.probe_inside_2sigma[i] - g2;
    const double err = e1 * e1 + e2 * e2;
    if (err < best_err) {
      best_err = err;
      best = i;
    }
  }
  return best;
}

MetricsAccumulator evaluate_scenario(const scenario::Scenario& s, core::Predictor& predictor, const PredictionEvalConfig& cfg) {
  MetricsAccumulator acc(cfg.sigma_scale_probe);
  std::size_t& implausible_ = acc.implausible_samples;
  int last = 0;
  for (const auto& ob : s.obstacles) {
    if (ob.role == scenario::ObstacleRole::dynamic_obstacle) last = std::max(last, ob.last_step());
  }
  std::vector<int> steps;
  for (int step = cfg.min_history_steps - 1; step + cfg.horizon_steps <= last; step += cfg.stride_steps) steps.push_back(step);
  // Keep the samples under the cap by thinning time steps evenly (deterministic).
  std::size_t budget = cfg.max_samples_per_scenario > 0 ? static_cast<std::size_t>(cfg.max_samples_per_scenario) : 0;
  if (budget > 0 && !steps.empty()) {
    std::size_t per_step = 0;
    for (const auto& ob : s.obstacles) per_step += ob.role == scenario::ObstacleRole::dynamic_obstacle ? 1 : 0;
    const std::size_t est = per_step * steps.size();
    if (est > budget) {
      const std::size_t keep = std::max<std::size_t>(1, steps.size() * budget / std::max<std::size_t>(1, est));
      std::vector<int> thin;
      for (std::size_t i = 0; i < keep; ++i) thin.push_back(steps[i * steps.size() / keep]);
      steps = thin;
    }
  }
  std::size_t added = 0;
  for (const int step : steps) {
    const std::vector<core::ObservedObstacle> obs = observe_recorded(s, step, cfg.history_steps);
    if (obs.empty()) continue;
    const core::PredictionSet set = predictor.predict(obs, step * s.dt, cfg.horizon_steps, s.dt);
    for (const core::ObstaclePrediction& p : set.obstacles) {
      const scenario::Obstacle* ob = nullptr;
      for (const auto& x : s.obstacles) {
        if (x.id == p.obstacle_id()) ob = &x;
      }
      if (ob == nullptr) continue;
      int hist = 0;
      for (int k = step - cfg.min_history_steps + 1; k <= step; ++k) hist += ob->state_at(k) ? 1 : 0;
      if (hist < cfg.min_history_steps) continue;
      bool plausible = true;
      std::optional<core::Vec2> last_seen;
      for (int k = step - cfg.history_steps + 1; k <= step; ++k) {
        const auto st = ob->state_at(k);
        if (!st) continue;
        if (last_seen) plausible = plausible && (st->position - *last_seen).norm() <= kMaxStepJumpM;
        last_seen = st->position;
      }
      std::vector<core::Vec2> truth;
      core::Vec2 prev = ob->state_at(step)->position;
      for (int t = 1; t <= cfg.horizon_steps; ++t) {
        const auto st = ob->state_at(step + t);
        if (!st) break;
        // Some real files park vanished obstacles at 1e10 m: a jump no vehicle makes is no ground truth.
        plausible = plausible && (st->position - prev).norm() <= kMaxStepJumpM;
        prev = st->position;
        truth.push_back(st->position);
      }
      if (static_cast<int>(truth.size()) != cfg.horizon_steps || !plausible) {
        if (!plausible) ++implausible_;
        continue;
      }
      acc.add(p, truth);
      ++added;
    }
    if (budget > 0 && added >= budget) break;
  }
  return acc;
}

PredictionMetrics evaluate_predictions(const std::vector<std::filesystem::path>& files, const PredictorForScenario& make,
                                       const PredictionEvalConfig& cfg, std::vector<std::string>* skipped,
                                       const std::function<void(std::size_t, std::size_t)>& progress) {
  MetricsAccumulator total(cfg.sigma_scale_probe);
  for (std::size_t i = 0; i < files.size(); ++i) {
    const scenario::Scenario s = scenario::read_scenario(files[i]);
    if (std::abs(s.dt - kFeatureStepS) > 1e-9) {
      if (skipped) skipped->push_back(files[i].filename().string() + " (dt " + std::to_string(s.dt) + " s)");
    } else {
      const std::unique_ptr<core::Predictor> p = make(s);
      total.merge(evaluate_scenario(s, *p, cfg));
    }
    if (progress) progress(i + 1, files.size());
  }
  return total.finish();
}

}  // namespace uap::prediction
