// Preparation of the risk models: a PredictionSet into the model's components (selected or derived:
// integrated, calibrated, ...) and per-step, per-Gaussian hot-path records, the components of
// Algorithm 2's check, the by-value cache test of the RiskModel interface; a candidate into per-step
// ego records (ego_steps, shared by C_r and the checks); ground_truth_predictions.
#include "uap_risk/risk_models.hpp"

#include "uap_risk/calibration.hpp"
#include "uap_risk/harm.hpp"

#include "risk_models_internal.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace uap::risk {

using core::Gaussian2;
using core::ObstaclePrediction;
using core::PredictionSet;
using core::Trajectory;
using core::VehicleParameters;
using detail::Box;
using detail::CheckObstacle;
using detail::PreparedGaussian;
using detail::PreparedObstacle;

namespace {

constexpr double kMinMove = 0.01;  // below 1 cm the direction of motion of a mean is noise

constexpr Box kEmptyBox{1e300, -1e300, 1e300, -1e300};

/// Components of one obstacle selected / derived from its prediction: members' x modes' x steps.
struct ComponentSet {
  int members = 0;
  int modes = 0;
  int steps = 0;
  std::vector<double> weights;  // [m * modes + k]
  std::vector<Gaussian2> g;     // [(m * modes + k) * steps + t]
  std::vector<double> yaw;      // same index
  [[nodiscard]] std::size_t idx(int c, int t) const { return static_cast<std::size_t>(c * steps + t); }
};

int most_likely_mode(const ObstaclePrediction& op, int m) {
  int best = 0;
  for (int k = 1; k < op.modes(); ++k) {
    if (op.weight(m, k) > op.weight(m, best)) best = k;
  }
  return best;
}

/// Headings of a derived mean sequence from its motion; `fallback(t)` where it does not move.
template <class Fallback>
void headings_from_motion(ComponentSet& cs, int c, Fallback fallback) {
  for (int t = 0; t < cs.steps; ++t) {
    double yaw = fallback(t);
    for (int i = std::max(t, 1); i >= 1; --i) {
      if (i >= cs.steps) continue;
      const core::Vec2 dp = cs.g[cs.idx(c, i)].mean - cs.g[cs.idx(c, i - 1)].mean;
      if (dp.norm() >= kMinMove) {
        yaw = std::atan2(dp.y(), dp.x());
        break;
      }
    }
    cs.yaw[cs.idx(c, t)] = yaw;
  }
}

ComponentSet build_components(const ObstaclePrediction& op, Components sel) {
  ComponentSet cs;
  cs.steps = op.steps();
  const int M = op.members();
  const int K = op.modes();
  const auto raw = [&](std::vector<std::pair<int, int>> picks, int members, int modes, bool unit_weight) {
    cs.members = members;
    cs.modes = modes;
    cs.weights.resize(picks.size());
    cs.g.resize(picks.size() * static_cast<std::size_t>(cs.steps));
    cs.yaw.resize(cs.g.size());
    for (std::size_t c = 0; c < picks.size(); ++c) {
      const auto [m, k] = picks[c];
      cs.weights[c] = unit_weight ? 1.0 : op.weight(m, k);
      for (int t = 0; t < cs.steps; ++t) {
        cs.g[cs.idx(static_cast<int>(c), t)] = op.at(m, k, t);
        cs.yaw[cs.idx(static_cast<int>(c), t)] = op.heading(m, k, t);
      }
    }
  };
  switch (sel) {
    case Components::all: {
      std::vector<std::pair<int, int>> picks;
      for (int m = 0; m < M; ++m) {
        for (int k = 0; k < K; ++k) picks.emplace_back(m, k);
      }
      raw(picks, M, K, false);
      return cs;
    }
    case Components::first_member: {
      std::vector<std::pair<int, int>> picks;
      for (int k = 0; k < K; ++k) picks.emplace_back(0, k);
      raw(picks, 1, K, false);
      return cs;
    }
    case Components::most_likely_modes: {
      std::vector<std::pair<int, int>> picks;
      for (int m = 0; m < M; ++m) picks.emplace_back(m, most_likely_mode(op, m));
      raw(picks, M, 1, true);
      return cs;
    }
    case Components::single:
      raw({{0, most_likely_mode(op, 0)}}, 1, 1, true);
      return cs;
    case Components::integrated: {
      cs.members = 1;
      cs.modes = K;
      cs.weights.assign(static_cast<std::size_t>(K), 0.0);
      cs.g.resize(static_cast<std::size_t>(K * cs.steps));
      cs.yaw.resize(cs.g.size());
      for (int k = 0; k < K; ++k) {
        for (int m = 0; m < M; ++m) cs.weights[static_cast<std::size_t>(k)] += op.weight(m, k) / M;
        for (int t = 0; t < cs.steps; ++t) {
          Gaussian2 avg{core::Vec2::Zero(), core::Mat2::Zero()};
          for (int m = 0; m < M; ++m) {
            avg.mean += op.at(m, k, t).mean / M;
            avg.cov += op.at(m, k, t).cov / M;
          }
          cs.g[cs.idx(k, t)] = avg;
        }
        headings_from_motion(cs, k, [&](int t) { return op.heading(0, k, t); });
      }
      return cs;
    }
    case Components::calibrated:
    case Components::calibrated_sau:
    case Components::eu_only: {
      cs.members = 1;
      cs.modes = 1;
      cs.weights = {1.0};
      cs.g.resize(static_cast<std::size_t>(cs.steps));
      cs.yaw.resize(cs.g.size());
      std::vector<MixtureComponent> mix(static_cast<std::size_t>(M * K));
      for (int t = 0; t < cs.steps; ++t) {
        for (int m = 0; m < M; ++m) {
          for (int k = 0; k < K; ++k) {
            const Gaussian2& g = op.at(m, k, t);
            mix[static_cast<std::size_t>(m * K + k)] = {op.weight(m, k) / M, g.mean, g.cov};
          }
        }
        cs.g[cs.idx(0, t)] = sel == Components::calibrated       ? moment_match(mix)
                             : sel == Components::calibrated_sau ? calibrated_sau(mix)
                                                                 : eu_only_fit(mix);
      }
      const int k0 = most_likely_mode(op, 0);
      headings_from_motion(cs, 0, [&](int t) { return op.heading(0, k0, t); });
      return cs;
    }
  }
  return cs;
}

}  // namespace

core::PredictionSet ground_truth_predictions(double t0_s, double dt_s, std::span<const ObstacleFuture> futures,
                                             const core::Mat2& cov) {
  PredictionSet set;
  set.t0_s = t0_s;
  set.dt_s = dt_s;
  for (const auto& f : futures) {
    ObstaclePrediction op(f.obstacle_id, f.type, f.length_m, f.width_m, 1, 1, static_cast<int>(f.states.size()));
    if (!f.states.empty()) {
      op.set_initial_heading(f.states.front().yaw);
      op.set_initial_speed(f.states.front().v);
    }
    for (std::size_t t = 0; t < f.states.size(); ++t) {
      op.at(0, 0, static_cast<int>(t)) = Gaussian2{core::Vec2(f.states[t].x, f.states[t].y), cov};
    }
    set.obstacles.push_back(std::move(op));
  }
  return set;
}

namespace {

/// Every number of a PredictionSet, in a fixed order, with the structure first.
template <class F>
bool visit_numbers(const PredictionSet& p, F&& f) {
  if (!f(p.t0_s) || !f(p.dt_s) || !f(static_cast<double>(p.obstacles.size()))) return false;
  for (const auto& o : p.obstacles) {
    if (!f(o.obstacle_id()) || !f(static_cast<double>(o.type())) || !f(o.length_m()) || !f(o.width_m()) ||
        !f(o.members()) || !f(o.modes()) || !f(o.steps()) || !f(o.initial_speed()) || !f(o.initial_heading())) {
      return false;
    }
    for (int m = 0; m < o.members(); ++m) {
      for (int k = 0; k < o.modes(); ++k) {
        if (!f(o.weight(m, k))) return false;
        for (int t = 0; t < o.steps(); ++t) {
          const Gaussian2& g = o.at(m, k, t);
          if (!f(g.mean.x()) || !f(g.mean.y()) || !f(g.cov(0, 0)) || !f(g.cov(0, 1)) || !f(g.cov(1, 0)) ||
              !f(g.cov(1, 1)) || !f(o.heading(m, k, t))) {
            return false;
          }
        }
      }
    }
  }
  return true;
}

Components check_components(CheckVariant v) {
  switch (v) {
    case CheckVariant::sau: return Components::single;
    case CheckVariant::lau: return Components::first_member;
    case CheckVariant::ic: return Components::integrated;
    default: return Components::all;
  }
}

}  // namespace

namespace detail {

void ego_steps(const Trajectory& traj, const VehicleParameters& ego, double t0, double dt, int steps,
               std::vector<EgoStep>& out) {
  const double hl = ego.length_m / 2.0;
  const double hw = ego.width_m / 2.0;
  const bool usable = !traj.states.empty() && traj.dt_s > 0.0;
  for (int t = 0; t < steps; ++t) {
    EgoStep& e = out[static_cast<std::size_t>(t)];
    e.valid = false;
    if (!usable) continue;
    const double time = t0 + (t + 1) * dt;
    const long j = std::lround((time - traj.states.front().t_s) / traj.dt_s);
    if (j < 0 || j >= static_cast<long>(traj.states.size())) continue;
    const core::State& s = traj.states[static_cast<std::size_t>(j)];
    e.valid = true;
    e.box = {s.x, s.y, std::cos(s.yaw), std::sin(s.yaw), hl, hw};
    const double ex = std::abs(e.box.c) * hl + std::abs(e.box.s) * hw;
    const double ey = std::abs(e.box.s) * hl + std::abs(e.box.c) * hw;
    e.aabb = {s.x - ex, s.x + ex, s.y - ey, s.y + ey};
    e.v = s.v;
    e.yaw = s.yaw;
  }
}

}  // namespace detail

UncertaintyRiskModel::UncertaintyRiskModel(RiskModelSpec spec, RiskParameters parameters)
    : spec_(std::move(spec)), params_(std::move(parameters)), workspace_(new Workspace) {
  params_.validate();
}

UncertaintyRiskModel::~UncertaintyRiskModel() = default;

bool UncertaintyRiskModel::prepared() const {
  std::lock_guard lock(mutex_);
  return prepared_ != nullptr;
}

void UncertaintyRiskModel::WorkspaceDeleter::operator()(Workspace* w) const { delete w; }

UncertaintyRiskModel::WorkspacePtr UncertaintyRiskModel::make_workspace() const { return WorkspacePtr(new Workspace); }

void UncertaintyRiskModel::prepare(const PredictionSet& predictions, const VehicleParameters& ego) {
  prepare(predictions, ego, {});
}

void UncertaintyRiskModel::prepare(const PredictionSet& predictions, const VehicleParameters& ego,
                                   std::span<const ObstacleMotion> motion) {
  if (!(predictions.dt_s > 0.0) || !std::isfinite(predictions.dt_s) || !std::isfinite(predictions.t0_s)) {
    throw std::invalid_argument("PredictionSet: dt_s must be > 0 and t0_s finite");
  }
  if (!(ego.length_m > 0.0) || !(ego.width_m > 0.0) || !(ego.mass_kg > 0.0) || !std::isfinite(ego.length_m) ||
      !std::isfinite(ego.width_m) || !std::isfinite(ego.mass_kg)) {
    throw std::invalid_argument("VehicleParameters '" + ego.name + "': length_m, width_m and mass_kg must be finite and > 0");
  }
  for (const auto& o : predictions.obstacles) o.validate();
  auto p = std::make_unique<Prepared>();
  p->ego = ego;
  p->t0 = predictions.t0_s;
  p->dt = predictions.dt_s;
  const double zero_var = params_.zero_covariance_m2;
  const double ts = params_.tail_sigma;
  for (const auto& op : predictions.obstacles) {
    ComponentSet cs = build_components(op, spec_.components);
    const ObstacleMotion* mo = nullptr;
    for (const auto& m : motion) {
      if (m.obstacle_id == op.obstacle_id()) mo = &m;
    }
    PreparedObstacle po;
    po.id = op.obstacle_id();
    po.type = op.type();
    po.length = op.length_m();
    po.width = op.width_m();
    po.mass = obstacle_mass_kg(op.type(), op.length_m(), op.width_m(), params_.harm);
    po.radius = std::hypot(op.length_m(), op.width_m()) / 2.0;
    po.unit_harm = has_unit_harm(op.type());
    po.members = cs.members;
    po.modes = cs.modes;
    po.steps = cs.steps;
    po.gaussians = p->gaussians.size();
    po.weights = p->weights.size();
    po.boxes = p->step_boxes.size();
    const int C = po.components();
    p->weights.insert(p->weights.end(), cs.weights.begin(), cs.weights.end());
    p->gaussians.resize(p->gaussians.size() + static_cast<std::size_t>(C * cs.steps));
    p->step_boxes.resize(p->step_boxes.size() + static_cast<std::size_t>(cs.steps), kEmptyBox);
    for (int t = 0; t < cs.steps; ++t) {
      Box& step_box = p->step_boxes[po.boxes + static_cast<std::size_t>(t)];
      for (int c = 0; c < C; ++c) {
        Gaussian2 g = cs.g[cs.idx(c, t)];
        if (spec_.covariance_override) g.cov = *spec_.covariance_override;
        if (g.cov.trace() < 1e-12) g.cov = core::Mat2::Identity() * zero_var;
        const double yaw = cs.yaw[cs.idx(c, t)];
        PreparedGaussian& pg = p->gaussians[po.gaussians + static_cast<std::size_t>(t * C + c)];
        pg.g = ObstacleGaussian::from(g.mean, yaw, op.length_m(), g.cov);
        const double ex = std::abs(pg.g.fx) + ts * std::sqrt(std::max(0.0, g.cov(0, 0)));
        const double ey = std::abs(pg.g.fy) + ts * std::sqrt(std::max(0.0, g.cov(1, 1)));
        pg.tail = {g.mean.x() - ex, g.mean.x() + ex, g.mean.y() - ey, g.mean.y() + ey};
        step_box.expand(pg.tail);
        if (mo && static_cast<std::size_t>(t) < mo->states.size()) {
          pg.speed = mo->states[static_cast<std::size_t>(t)].v;
          pg.harm_yaw = mo->states[static_cast<std::size_t>(t)].yaw;
        } else {
          // Step t's speed from the motion of the mean into it (backward difference); step 0 has no
          // predecessor in the set: the observed speed at prediction time when the predictor set it,
          // else the forward difference to step 1.
          if (t > 0) {
            pg.speed = (cs.g[cs.idx(c, t)].mean - cs.g[cs.idx(c, t - 1)].mean).norm() / predictions.dt_s;
          } else if (op.initial_speed() != 0.0 || cs.steps < 2) {
            pg.speed = std::abs(op.initial_speed());
          } else {
            pg.speed = (cs.g[cs.idx(c, 1)].mean - cs.g[cs.idx(c, 0)].mean).norm() / predictions.dt_s;
          }
          pg.harm_yaw = yaw;
        }
      }
    }
    for (int i = 0; i < C * cs.steps; ++i) {
      PreparedGaussian& pg = p->gaussians[po.gaussians + static_cast<std::size_t>(i)];
      pg.harm_cos = std::cos(pg.harm_yaw);
      pg.harm_sin = std::sin(pg.harm_yaw);
    }
    p->max_steps = std::max(p->max_steps, cs.steps);
    p->max_components = std::max(p->max_components, C);
    p->obstacles.push_back(po);

    if (spec_.check != CheckVariant::none) {
      const ComponentSet cc = spec_.components == check_components(spec_.check)
                                  ? std::move(cs)
                                  : build_components(op, check_components(spec_.check));
      CheckObstacle co;
      co.id = op.obstacle_id();
      co.half_length = op.length_m() / 2.0;
      co.half_width = op.width_m() / 2.0;
      co.radius = po.radius;
      co.members = cc.members;
      co.modes = cc.modes;
      co.steps = cc.steps;
      co.weights = cc.weights;
      co.poses.resize(cc.g.size());
      for (std::size_t i = 0; i < cc.g.size(); ++i) {
        co.poses[i] = {cc.g[i].mean.x(), cc.g[i].mean.y(), std::cos(cc.yaw[i]), std::sin(cc.yaw[i])};
      }
      p->max_components = std::max(p->max_components, co.members * co.modes);
      p->checks.push_back(std::move(co));
    }
  }
  p->snapshot = {ego.length_m, ego.width_m, ego.mass_kg};
  visit_numbers(predictions, [&](double v) {
    p->snapshot.push_back(v);
    return true;
  });
  std::lock_guard lock(mutex_);
  prepared_ = std::move(p);
  workspace_->reserve(prepared_->max_steps, prepared_->max_components);
}

void UncertaintyRiskModel::ensure_prepared(const PredictionSet& predictions, const VehicleParameters& ego) const {
  if (prepared_) {
    const auto& snap = prepared_->snapshot;
    std::size_t i = 0;
    const auto same_number = [&](double v) { return i < snap.size() && snap[i++] == v; };
    const bool same = same_number(ego.length_m) && same_number(ego.width_m) && same_number(ego.mass_kg) &&
                      visit_numbers(predictions, same_number) && i == snap.size();
    if (same) return;
  }
  // Re-preparing replaces the cache; prepare() takes the lock itself, so release it around the call.
  mutex_.unlock();
  try {
    const_cast<UncertaintyRiskModel*>(this)->prepare(predictions, ego);
  } catch (...) {
    mutex_.lock();
    throw;
  }
  mutex_.lock();
}

const VehicleParameters& UncertaintyRiskModel::ego() const {
  std::lock_guard lock(mutex_);
  if (!prepared_) throw std::logic_error("UncertaintyRiskModel::ego: prepare() was not called");
  return prepared_->ego;
}

}  // namespace uap::risk
