// The risk models: preparation of a PredictionSet into per-step, per-Gaussian hot-path records,
// the allocation-free candidate evaluation, the full breakdown and Algorithm 2's checks.
#include "uap_risk/risk_models.hpp"

#include "uap_risk/calibration.hpp"
#include "uap_risk/harm.hpp"

#include "collision_bound.hpp"
#include "plackett_kernel.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace uap::risk {

using core::Gaussian2;
using core::ObstaclePrediction;
using core::PredictionSet;
using core::Trajectory;
using core::VehicleParameters;

namespace {

constexpr double kMinMove = 0.01;  // below 1 cm the direction of motion of a mean is noise
// total() drops a step whose bound on P * H is below this: far below the accuracy of P (~1e-13),
// and it spares integrating every step of a component that never comes near.
constexpr double kNegligibleRisk = 1e-15;

struct Box {
  double minx = 0.0;
  double maxx = 0.0;
  double miny = 0.0;
  double maxy = 0.0;
  [[nodiscard]] bool overlaps(const Box& o) const {
    return minx <= o.maxx && o.minx <= maxx && miny <= o.maxy && o.miny <= maxy;
  }
  void expand(const Box& o) {
    minx = std::min(minx, o.minx);
    maxx = std::max(maxx, o.maxx);
    miny = std::min(miny, o.miny);
    maxy = std::max(maxy, o.maxy);
  }
};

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

/// Separating-axis test of two oriented boxes given by centre, heading (cos, sin), half sizes.
bool boxes_overlap(double ax, double ay, double ac, double as, double ahl, double ahw, double bx, double by,
                   double bc, double bs, double bhl, double bhw) {
  const double dx = bx - ax;
  const double dy = by - ay;
  const std::array<std::array<double, 2>, 4> axes{{{ac, as}, {-as, ac}, {bc, bs}, {-bs, bc}}};
  for (const auto& u : axes) {
    const double ra = ahl * std::abs(ac * u[0] + as * u[1]) + ahw * std::abs(-as * u[0] + ac * u[1]);
    const double rb = bhl * std::abs(bc * u[0] + bs * u[1]) + bhw * std::abs(-bs * u[0] + bc * u[1]);
    if (std::abs(dx * u[0] + dy * u[1]) > ra + rb) return false;
  }
  return true;
}

double aggregate_member(const double* r, const double* w, int K, Aleatoric a) {
  switch (a) {
    case Aleatoric::wR: {
      double s = 0.0;
      for (int k = 0; k < K; ++k) s += w[k] * r[k];
      return s;
    }
    case Aleatoric::mlR: {
      int best = 0;
      for (int k = 1; k < K; ++k) {
        if (w[k] > w[best]) best = k;
      }
      return r[best];
    }
    case Aleatoric::maxR: {
      double s = 0.0;
      for (int k = 0; k < K; ++k) s = std::max(s, r[k]);
      return s;
    }
  }
  return 0.0;
}

/// g_epi(g_ale(r_m,1..K) for m) over members x modes risks r; per_member optional (size M).
double aggregate(const double* r, const double* w, int M, int K, Aleatoric a, Epistemic e, double* per_member) {
  double out = 0.0;
  for (int m = 0; m < M; ++m) {
    const double v = aggregate_member(r + m * K, w + m * K, K, a);
    if (per_member) per_member[m] = v;
    out = e == Epistemic::avgR ? out + v / M : std::max(out, v);
  }
  return out;
}

}  // namespace

std::string_view to_string(Aleatoric a) {
  switch (a) {
    case Aleatoric::wR: return "wR";
    case Aleatoric::mlR: return "mlR";
    case Aleatoric::maxR: return "maxR";
  }
  return "unknown";
}

std::string_view to_string(Epistemic e) { return e == Epistemic::avgR ? "avgR" : "maxR"; }

std::string_view to_string(Components c) {
  switch (c) {
    case Components::all: return "all";
    case Components::first_member: return "first_member";
    case Components::most_likely_modes: return "most_likely_modes";
    case Components::single: return "single";
    case Components::integrated: return "integrated";
    case Components::calibrated: return "calibrated";
    case Components::calibrated_sau: return "calibrated_sau";
    case Components::eu_only: return "eu_only";
  }
  return "unknown";
}

std::vector<std::string> risk_model_names() {
  std::vector<std::string> names{"sau", "deterministic", "ground_truth", "wR", "mlR", "maxR", "calib",
                                 "calib_sau", "eu_only", "avgR", "eu_maxR"};
  for (const char* a : {"wR", "mlR", "maxR"}) {
    for (const char* e : {"avgR", "maxR"}) names.push_back(std::string("comprehensive_") + a + "_" + e);
  }
  return names;
}

RiskModelSpec risk_model_spec(std::string_view name, const RiskParameters& parameters) {
  RiskModelSpec s;
  s.name = std::string(name);
  const CheckVariant eu = parameters.eu_check;
  if (name == "sau" || name == "deterministic" || name == "ground_truth") {
    s.components = Components::single;
    s.check = CheckVariant::sau;
    if (name == "deterministic") s.covariance_override = core::default_deterministic_covariance();
    if (name == "ground_truth") s.covariance_override = parameters.ground_truth_covariance;
    return s;
  }
  for (const auto a : {Aleatoric::wR, Aleatoric::mlR, Aleatoric::maxR}) {
    if (name == to_string(a)) {
      s.components = Components::first_member;
      s.aleatoric = a;
      s.check = CheckVariant::lau;
      return s;
    }
    for (const auto e : {Epistemic::avgR, Epistemic::maxR}) {
      if (name == "comprehensive_" + std::string(to_string(a)) + "_" + std::string(to_string(e))) {
        s.components = Components::all;
        s.aleatoric = a;
        s.epistemic = e;
        s.check = eu == CheckVariant::ic ? CheckVariant::ic : CheckVariant::layered;
        return s;
      }
    }
  }
  if (name == "calib" || name == "calib_sau" || name == "eu_only") {
    s.components = name == "calib"       ? Components::calibrated
                   : name == "calib_sau" ? Components::calibrated_sau
                                         : Components::eu_only;
    s.check = CheckVariant::ic;
    return s;
  }
  if (name == "avgR" || name == "eu_maxR") {
    s.components = Components::most_likely_modes;
    s.epistemic = name == "avgR" ? Epistemic::avgR : Epistemic::maxR;
    s.check = eu;
    return s;
  }
  std::string valid;
  for (const auto& n : risk_model_names()) valid += (valid.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown risk model '" + std::string(name) + "' (valid: " + valid + ")");
}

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

core::RiskResult RiskDetail::to_result() const {
  core::RiskResult r;
  r.total = total;
  for (const auto& o : obstacles) r.per_obstacle.push_back({o.obstacle_id, o.risk, o.per_step, o.per_member, o.per_mode});
  return r;
}

// ---------------------------------------------------------------------------------------------
// Prepared predictions

namespace {

struct PreparedGaussian {
  ObstacleGaussian g;  // centre mean, front offset, covariance
  Box tail;            // the three centres +- tail_sigma sigma
  double harm_yaw = 0.0;
  double harm_cos = 1.0;  // cos / sin of harm_yaw
  double harm_sin = 0.0;
  double speed = 0.0;
};

struct PreparedObstacle {
  int id = -1;
  core::ObstacleType type = core::ObstacleType::car;
  double length = 0.0;
  double width = 0.0;
  double mass = 0.0;
  double radius = 0.0;
  bool unit_harm = false;
  int members = 0;
  int modes = 0;
  int steps = 0;
  std::size_t gaussians = 0;  // offset: gaussians[gaussians + t * C + c]
  std::size_t weights = 0;    // offset: weights[weights + c]
  std::size_t boxes = 0;      // offset: step_boxes[boxes + t]
  [[nodiscard]] int components() const { return members * modes; }
};

struct CheckPose {
  double x, y, c, s;
};

struct CheckObstacle {
  int id = -1;
  double half_length = 0.0;
  double half_width = 0.0;
  double radius = 0.0;
  int members = 0;
  int modes = 0;
  int steps = 0;
  std::vector<double> weights;
  std::vector<CheckPose> poses;  // [c * steps + t]
};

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

struct EgoStep {
  bool valid = false;
  EgoBox box;
  Box aabb;
  double v = 0.0;
  double yaw = 0.0;
};

}  // namespace

struct UncertaintyRiskModel::Prepared {
  VehicleParameters ego;
  double t0 = 0.0;
  double dt = 0.1;
  int max_steps = 0;
  int max_components = 0;
  std::vector<PreparedObstacle> obstacles;
  std::vector<PreparedGaussian> gaussians;
  std::vector<double> weights;
  std::vector<Box> step_boxes;
  std::vector<CheckObstacle> checks;
  std::vector<double> snapshot;  // visit_numbers of the set it was prepared from
};

/// A step of one component that total() may have to integrate: B * H (B >= P), H and the step.
struct BoundedStep {
  double bound;  // B * H >= P * H
  double harm;
  int step;
};

struct UncertaintyRiskModel::Workspace {
  std::vector<EgoStep> ego;
  std::vector<double> acc;
  std::vector<double> step_risk;
  std::vector<BoundedStep> pending;  // [c * steps + i]: component c's steps with a non-zero bound
  std::vector<int> pending_count;    // [c]
  int pending_stride = 0;
  std::vector<double> bound_z;    // per step: the bound arguments of every live component (3 each)
  std::vector<double> bound_phi;  // their Phi
  std::vector<int> bound_comp;    // per live component: its index
  std::vector<double> harm_x;     // per live component: the two logistic arguments of its harm
  std::vector<double> harm_p;     // and the injury probabilities
  void reserve(int steps, int components) {
    if (bound_comp.size() < static_cast<std::size_t>(components)) {
      harm_x.resize(2 * static_cast<std::size_t>(components));
      harm_p.resize(2 * static_cast<std::size_t>(components));
      bound_comp.resize(static_cast<std::size_t>(components));
      bound_z.resize(3 * static_cast<std::size_t>(components));
      bound_phi.resize(3 * static_cast<std::size_t>(components));
    }
    if (ego.size() < static_cast<std::size_t>(steps)) ego.resize(static_cast<std::size_t>(steps));
    if (acc.size() < static_cast<std::size_t>(components)) {
      acc.resize(static_cast<std::size_t>(components));
      step_risk.resize(static_cast<std::size_t>(components));
      pending_count.resize(static_cast<std::size_t>(components));
    }
    if (pending.size() < static_cast<std::size_t>(steps) * static_cast<std::size_t>(components) ||
        pending_stride < steps) {
      pending_stride = std::max(pending_stride, steps);
      pending.resize(static_cast<std::size_t>(pending_stride) * pending_count.size());
    }
  }
};

namespace {

Components check_components(CheckVariant v) {
  switch (v) {
    case CheckVariant::sau: return Components::single;
    case CheckVariant::lau: return Components::first_member;
    case CheckVariant::ic: return Components::integrated;
    default: return Components::all;
  }
}

/// Fills the per-step ego records: prediction step t (time t0 + (t+1) dt) meets the ego state
/// nearest in time; steps outside the trajectory are marked invalid (no risk, no collision).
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
    const double ex = std::abs(e.box.cos_yaw) * hl + std::abs(e.box.sin_yaw) * hw;
    const double ey = std::abs(e.box.sin_yaw) * hl + std::abs(e.box.cos_yaw) * hw;
    e.aabb = {s.x - ex, s.x + ex, s.y - ey, s.y + ey};
    e.v = s.v;
    e.yaw = s.yaw;
  }
}

}  // namespace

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

namespace {

/// The collision state of ego step e with prepared Gaussian pg.
HeadingCollisionState harm_state(const PreparedObstacle& po, const PreparedGaussian& pg, const EgoStep& e,
                                 const VehicleParameters& ego) {
  HeadingCollisionState cs;
  cs.ego_x = e.box.cx;
  cs.ego_y = e.box.cy;
  cs.ego_cos = e.box.cos_yaw;
  cs.ego_sin = e.box.sin_yaw;
  cs.ego_v = e.v;
  cs.ego_mass_kg = ego.mass_kg;
  cs.obs_x = pg.g.mx;
  cs.obs_y = pg.g.my;
  cs.obs_cos = pg.harm_cos;
  cs.obs_sin = pg.harm_sin;
  cs.obs_v = pg.speed;
  cs.obs_mass_kg = po.mass;
  cs.obs_type = po.type;
  return cs;
}

/// H of the collision of ego step e with prepared Gaussian pg (the trigonometry-free form).
double harm_of(const PreparedObstacle& po, const PreparedGaussian& pg, const EgoStep& e, const VehicleParameters& ego,
               const HarmParameters& harm) {
  if (po.unit_harm) return 1.0;
  return collision_harm_combined(harm_state(po, pg, e, ego), harm);
}

/// The shared core of total() and detail(): C_r per component of every obstacle; with `detail`
/// also the per-step traces.
template <bool Detail>
double evaluate_prepared(const UncertaintyRiskModel::Prepared& p, const RiskModelSpec& spec,
                         const RiskParameters& params, const Trajectory& traj, const VehicleParameters& ego,
                         std::vector<EgoStep>& steps, std::vector<double>& acc, std::vector<double>& step_risk,
                         RiskDetail* out) {
  ego_steps(traj, ego, p.t0, p.dt, p.max_steps, steps);
  const double r_ego = std::hypot(ego.length_m, ego.width_m) / 2.0;
  const double floor = params.sigma_floor_m;
  double total = 0.0;
  for (const PreparedObstacle& po : p.obstacles) {
    const int C = po.components();
    std::fill(acc.begin(), acc.begin() + C, 0.0);
    const double reach = params.cutoff_m + r_ego + po.radius;
    const double reach2 = reach * reach;
    const double* w = p.weights.data() + po.weights;
    ObstacleDetail* od = nullptr;
    if constexpr (Detail) {
      out->obstacles.emplace_back();
      od = &out->obstacles.back();
      od->obstacle_id = po.id;
      od->members = po.members;
      od->modes = po.modes;
      od->components.resize(static_cast<std::size_t>(C));
      for (int c = 0; c < C; ++c) {
        ComponentTrace& ct = od->components[static_cast<std::size_t>(c)];
        ct.member = c / po.modes;
        ct.mode = c % po.modes;
        ct.weight = w[c];
        ct.p_collision.assign(static_cast<std::size_t>(po.steps), 0.0);
        ct.harm.assign(static_cast<std::size_t>(po.steps), 0.0);
        ct.risk.assign(static_cast<std::size_t>(po.steps), 0.0);
      }
      od->per_step.assign(static_cast<std::size_t>(po.steps), 0.0);
    }
    for (int t = 0; t < po.steps; ++t) {
      const EgoStep& e = steps[static_cast<std::size_t>(t)];
      if (!e.valid || !e.aabb.overlaps(p.step_boxes[po.boxes + static_cast<std::size_t>(t)])) continue;
      const PreparedGaussian* row = p.gaussians.data() + po.gaussians + static_cast<std::size_t>(t * C);
      bool any = false;
      for (int c = 0; c < C; ++c) {
        const PreparedGaussian& pg = row[c];
        if constexpr (Detail) step_risk[static_cast<std::size_t>(c)] = 0.0;
        if (!e.aabb.overlaps(pg.tail)) continue;
        const double dx = pg.g.mx - e.box.cx;
        const double dy = pg.g.my - e.box.cy;
        if (dx * dx + dy * dy > reach2) continue;
        const double pc = collision_probability(e.box, pg.g, floor, params.tail_sigma);
        if (!(pc > 0.0)) continue;
        const double h = harm_of(po, pg, e, ego, params.harm);
        const double r = pc * h;
        acc[static_cast<std::size_t>(c)] = std::max(acc[static_cast<std::size_t>(c)], r);
        if constexpr (Detail) {
          ComponentTrace& ct = od->components[static_cast<std::size_t>(c)];
          ct.p_collision[static_cast<std::size_t>(t)] = pc;
          ct.harm[static_cast<std::size_t>(t)] = h;
          ct.risk[static_cast<std::size_t>(t)] = r;
          step_risk[static_cast<std::size_t>(c)] = r;
          any = true;
        }
      }
      if constexpr (Detail) {
        if (any) {
          od->per_step[static_cast<std::size_t>(t)] =
              aggregate(step_risk.data(), w, po.members, po.modes, spec.aleatoric, spec.epistemic, nullptr);
        }
      }
    }
    double risk = 0.0;
    if constexpr (Detail) {
      od->per_member.assign(static_cast<std::size_t>(po.members), 0.0);
      risk = aggregate(acc.data(), w, po.members, po.modes, spec.aleatoric, spec.epistemic, od->per_member.data());
      od->per_mode.assign(static_cast<std::size_t>(po.modes), 0.0);
      for (int c = 0; c < C; ++c) {
        od->components[static_cast<std::size_t>(c)].max_risk = acc[static_cast<std::size_t>(c)];
        od->per_mode[static_cast<std::size_t>(c % po.modes)] += acc[static_cast<std::size_t>(c)] / po.members;
      }
      od->risk = risk;
    } else {
      risk = aggregate(acc.data(), w, po.members, po.modes, spec.aleatoric, spec.epistemic, nullptr);
    }
    total += risk;
  }
  if constexpr (Detail) out->total = total;
  return total;
}

/// total(): the same C_r as evaluate_prepared, with skipping. A component's C_r is max_t P_t H_t;
/// per component the steps that pass the tail-box and cut-off tests get H_t and the cheap bound
/// B_t >= P_t (collision_probability_bound's, batched over the step's components) and are visited
/// in decreasing B_t H_t; P_t is integrated until B_t H_t <= the running maximum. Every skipped
/// step has P_t H_t <= B_t H_t <= maximum (the bound's margin covers rounding), so the result
/// equals the unskipped one up to the accuracy of P (~1e-13) and the kNegligibleRisk floor.
double total_prepared(const UncertaintyRiskModel::Prepared& p, const RiskModelSpec& spec, const RiskParameters& params,
                      const Trajectory& traj, UncertaintyRiskModel::Workspace& ws) {
  const VehicleParameters& ego = p.ego;
  ego_steps(traj, ego, p.t0, p.dt, p.max_steps, ws.ego);
  const double r_ego = std::hypot(ego.length_m, ego.width_m) / 2.0;
  const double floor = params.sigma_floor_m;
  const double tail = params.tail_sigma;
  const std::size_t stride = static_cast<std::size_t>(ws.pending_stride);
  double total = 0.0;
  for (const PreparedObstacle& po : p.obstacles) {
    const int C = po.components();
    const double reach = params.cutoff_m + r_ego + po.radius;
    const double reach2 = reach * reach;
    std::fill(ws.pending_count.begin(), ws.pending_count.begin() + C, 0);
    bool any = false;
    for (int t = 0; t < po.steps; ++t) {
      const EgoStep& e = ws.ego[static_cast<std::size_t>(t)];
      if (!e.valid || !e.aabb.overlaps(p.step_boxes[po.boxes + static_cast<std::size_t>(t)])) continue;
      const PreparedGaussian* row = p.gaussians.data() + po.gaussians + static_cast<std::size_t>(t * C);
      // The bounds of every component of this step: distances first, then one batched Phi.
      int live = 0;
      int args = 0;
      for (int c = 0; c < C; ++c) {
        const PreparedGaussian& pg = row[c];
        if (!e.aabb.overlaps(pg.tail)) continue;
        const double dx = pg.g.mx - e.box.cx;
        const double dy = pg.g.my - e.box.cy;
        if (dx * dx + dy * dy > reach2) continue;
        if (detail::bound_arguments(e.box, pg.g, floor, tail, ws.bound_z.data() + args) == 0) continue;
        ws.bound_comp[static_cast<std::size_t>(live)] = c;
        ++live;
        args += 3;
      }
      if (live == 0) continue;
      detail::tail_mass_batch(ws.bound_z.data(), args, ws.bound_phi.data());
      // The harms of the live components, their exponentials batched as well.
      if (!po.unit_harm) {
        for (int l = 0; l < live; ++l) {
          const PreparedGaussian& pg = row[ws.bound_comp[static_cast<std::size_t>(l)]];
          collision_harm_logits(harm_state(po, pg, e, ego), params.harm, ws.harm_x.data() + 2 * static_cast<std::size_t>(l));
        }
        detail::logistic_batch(ws.harm_x.data(), 2 * live, ws.harm_p.data());
      }
      const double* phi = ws.bound_phi.data();
      for (int l = 0; l < live; ++l) {
        const int c = ws.bound_comp[static_cast<std::size_t>(l)];
        const double bp = detail::bound_from_masses(phi[0] + phi[1] + phi[2]);
        phi += 3;
        const double h = po.unit_harm ? 1.0
                                      : combine_harm(ws.harm_p[2 * static_cast<std::size_t>(l)],
                                                     ws.harm_p[2 * static_cast<std::size_t>(l) + 1],
                                                     params.harm.combination);
        const double b = bp * h;
        if (!(b > kNegligibleRisk)) continue;
        int& count = ws.pending_count[static_cast<std::size_t>(c)];
        // Insertion into the component's list, kept sorted by decreasing bound.
        BoundedStep* list = ws.pending.data() + static_cast<std::size_t>(c) * stride;
        int i = count++;
        while (i > 0 && list[i - 1].bound < b) {
          list[i] = list[i - 1];
          --i;
        }
        list[i] = {b, h, t};
        any = true;
      }
    }
    if (!any) continue;  // every component risk is 0
    for (int c = 0; c < C; ++c) {
      const BoundedStep* list = ws.pending.data() + static_cast<std::size_t>(c) * stride;
      const int n = ws.pending_count[static_cast<std::size_t>(c)];
      double best = 0.0;
      for (int i = 0; i < n; ++i) {
        if (list[i].bound <= best) break;
        const int t = list[i].step;
        const double h = list[i].harm;
        const EgoStep& e = ws.ego[static_cast<std::size_t>(t)];
        const PreparedGaussian& pg = p.gaussians[po.gaussians + static_cast<std::size_t>(t * C + c)];
        const double pc = collision_probability(e.box, pg.g, floor, tail);
        if (!(pc > 0.0)) continue;
        best = std::max(best, pc * h);
      }
      ws.acc[static_cast<std::size_t>(c)] = best;
    }
    total += aggregate(ws.acc.data(), p.weights.data() + po.weights, po.members, po.modes, spec.aleatoric,
                       spec.epistemic, nullptr);
  }
  return total;
}

}  // namespace

double UncertaintyRiskModel::total(const Trajectory& trajectory, Workspace& workspace) const {
  const Prepared* p = prepared_.get();
  if (!p) throw std::logic_error("UncertaintyRiskModel::total: prepare() was not called");
  workspace.reserve(p->max_steps, p->max_components);
  return total_prepared(*p, spec_, params_, trajectory, workspace);
}

double UncertaintyRiskModel::total(const Trajectory& trajectory) const {
  std::lock_guard lock(mutex_);
  return total(trajectory, *workspace_);
}

const VehicleParameters& UncertaintyRiskModel::ego() const {
  std::lock_guard lock(mutex_);
  if (!prepared_) throw std::logic_error("UncertaintyRiskModel::ego: prepare() was not called");
  return prepared_->ego;
}

RiskDetail UncertaintyRiskModel::detail(const Trajectory& trajectory) const {
  std::lock_guard lock(mutex_);
  if (!prepared_) throw std::logic_error("UncertaintyRiskModel::detail: prepare() was not called");
  workspace_->reserve(prepared_->max_steps, prepared_->max_components);
  RiskDetail d;
  evaluate_prepared<true>(*prepared_, spec_, params_, trajectory, prepared_->ego, workspace_->ego, workspace_->acc,
                          workspace_->step_risk, &d);
  return d;
}

namespace {

CheckDetail check_prepared(const UncertaintyRiskModel::Prepared& p, const RiskParameters& params,
                           const Trajectory& traj, const VehicleParameters& ego, std::vector<EgoStep>& steps) {
  CheckDetail out;
  ego_steps(traj, ego, p.t0, p.dt, p.max_steps, steps);
  const double r_ego = std::hypot(ego.length_m, ego.width_m) / 2.0;
  double worst_rate = 0.0;
  for (const CheckObstacle& co : p.checks) {
    CheckDetail::Obstacle ob;
    ob.obstacle_id = co.id;
    const int C = co.members * co.modes;
    ob.collides.assign(static_cast<std::size_t>(C), 0);
    const double reach = r_ego + co.radius;
    for (int c = 0; c < C; ++c) {
      for (int t = 0; t < co.steps; ++t) {
        const EgoStep& e = steps[static_cast<std::size_t>(t)];
        if (!e.valid) continue;
        const CheckPose& q = co.poses[static_cast<std::size_t>(c * co.steps + t)];
        const double dx = q.x - e.box.cx;
        const double dy = q.y - e.box.cy;
        if (dx * dx + dy * dy > reach * reach) continue;
        if (boxes_overlap(e.box.cx, e.box.cy, e.box.cos_yaw, e.box.sin_yaw, e.box.half_length, e.box.half_width, q.x,
                          q.y, q.c, q.s, co.half_length, co.half_width)) {
          ob.collides[static_cast<std::size_t>(c)] = 1;
          break;
        }
      }
    }
    ob.member_rate.assign(static_cast<std::size_t>(co.members), 0.0);
    int failed_members = 0;
    for (int m = 0; m < co.members; ++m) {
      double rate = 0.0;
      for (int k = 0; k < co.modes; ++k) {
        rate += co.weights[static_cast<std::size_t>(m * co.modes + k)] * ob.collides[static_cast<std::size_t>(m * co.modes + k)];
      }
      ob.member_rate[static_cast<std::size_t>(m)] = rate;
      if (rate > params.cc_th1) ++failed_members;
    }
    ob.rate = static_cast<double>(failed_members) / co.members;
    ob.pass = !(ob.rate > params.cc_th2);
    if (!ob.pass && out.result.pass) {
      out.result.pass = false;
      out.result.collision_rate = ob.rate;
      out.result.obstacle_id = co.id;
    }
    worst_rate = std::max(worst_rate, ob.rate);
    out.obstacles.push_back(std::move(ob));
  }
  if (out.result.pass) out.result.collision_rate = worst_rate;
  return out;
}

}  // namespace

CheckDetail UncertaintyRiskModel::check(const Trajectory& trajectory) const {
  std::lock_guard lock(mutex_);
  if (!prepared_) throw std::logic_error("UncertaintyRiskModel::check: prepare() was not called");
  workspace_->reserve(prepared_->max_steps, prepared_->max_components);
  return check_prepared(*prepared_, params_, trajectory, prepared_->ego, workspace_->ego);
}

core::RiskResult UncertaintyRiskModel::evaluate(const Trajectory& trajectory, const VehicleParameters& ego,
                                                const PredictionSet& predictions) const {
  std::unique_lock lock(mutex_);
  ensure_prepared(predictions, ego);
  workspace_->reserve(prepared_->max_steps, prepared_->max_components);
  RiskDetail d;
  evaluate_prepared<true>(*prepared_, spec_, params_, trajectory, prepared_->ego, workspace_->ego, workspace_->acc,
                          workspace_->step_risk, &d);
  return d.to_result();
}

core::PreliminaryCheckResult UncertaintyRiskModel::preliminary_check(const Trajectory& trajectory,
                                                                     const VehicleParameters& ego,
                                                                     const PredictionSet& predictions) const {
  std::unique_lock lock(mutex_);
  ensure_prepared(predictions, ego);
  workspace_->reserve(prepared_->max_steps, prepared_->max_components);
  return check_prepared(*prepared_, params_, trajectory, prepared_->ego, workspace_->ego).result;
}

std::unique_ptr<UncertaintyRiskModel> make_risk_model(std::string_view name, const RiskParameters& parameters) {
  return std::make_unique<UncertaintyRiskModel>(risk_model_spec(name, parameters), parameters);
}

std::unique_ptr<UncertaintyRiskModel> make_risk_model(const RiskParameters& parameters) {
  return make_risk_model(parameters.model, parameters);
}

}  // namespace uap::risk
