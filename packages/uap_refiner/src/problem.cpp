// build_problem: warm start resampling, corridor linearisation and risk terms from a PlanningContext.
#include "uap_refiner/problem.hpp"

#include "uap_core/occupancy.hpp"
#include "uap_core/reference_path.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace uap::refiner {

namespace {

// The warm start at time t after its first state: linear interpolation between states, constant
// speed and heading beyond its end.
core::State sample_warm(const core::Trajectory& w, double t) {
  const auto& s = w.states;
  const double dt = w.dt_s > 0.0 ? w.dt_s : 0.1;
  const double u = t / dt;
  const auto last = static_cast<double>(s.size() - 1);
  if (u >= last) {
    core::State e = s.back();
    const double ext = (u - last) * dt;
    e.x += ext * e.v * std::cos(e.yaw);
    e.y += ext * e.v * std::sin(e.yaw);
    if (ext > 0.0) e.a = 0.0, e.curvature = 0.0;
    return e;
  }
  const auto i = static_cast<std::size_t>(std::floor(u));
  const double f = u - static_cast<double>(i);
  const core::State& a = s[i];
  const core::State& b = s[i + 1];
  core::State r = a;
  r.x = a.x + f * (b.x - a.x);
  r.y = a.y + f * (b.y - a.y);
  r.yaw = a.yaw + f * core::wrap_angle(b.yaw - a.yaw);
  r.v = a.v + f * (b.v - a.v);
  r.a = a.a + f * (b.a - a.a);
  r.curvature = a.curvature + f * (b.curvature - a.curvature);
  return r;
}

double logistic(double z) { return 1.0 / (1.0 + std::exp(-z)); }

// The lateral interval [lo, hi] around d_from in which the ego footprint (heading yaw) stays in
// the drivable area, probed every `step` up to |d| <= limit; false when d_from itself does not fit.
bool probe_corridor(const core::DrivableArea& area, const core::VehicleParameters& veh, const core::Vec2& ref_point,
                    const core::Vec2& normal, double yaw, double d_from, double limit, double step, double& lo,
                    double& hi) {
  const auto fits = [&](double d) {
    const core::Vec2 c = ref_point + d * normal;
    core::State s;
    s.x = c.x(), s.y = c.y(), s.yaw = yaw;
    return area.contains(core::footprint(s, veh.length_m, veh.width_m));
  };
  if (!fits(d_from)) return false;
  lo = hi = d_from;
  while (hi + step <= limit && fits(hi + step)) hi += step;
  while (lo - step >= -limit && fits(lo - step)) lo -= step;
  return true;
}

}  // namespace

RefinerProblem build_problem(const core::PlanningContext& ctx, const core::Trajectory& warm_start,
                             double desired_speed_mps, const RefinerConfig& config, const Corridor* corridor,
                             const LateralTarget& lateral_target) {
  if (ctx.reference == nullptr) throw std::invalid_argument("refiner: PlanningContext.reference is null");
  if (warm_start.states.empty()) throw std::invalid_argument("refiner: the warm-start trajectory is empty");
  if (config.horizon_steps < 1 || !(config.dt_s > 0.0)) {
    throw std::invalid_argument("refiner: horizon_steps must be >= 1 and dt_s > 0");
  }
  if (corridor != nullptr && corridor->size() != static_cast<std::size_t>(config.horizon_steps + 1)) {
    throw std::invalid_argument("refiner: the corridor needs horizon_steps + 1 = " +
                                std::to_string(config.horizon_steps + 1) + " intervals, got " +
                                std::to_string(corridor->size()));
  }
  RefinerProblem p;
  p.N = config.horizon_steps;
  p.dt_s = config.dt_s;
  p.initial = ctx.ego;
  p.weights = config.weights;
  const core::VehicleParameters& veh = ctx.vehicle;
  p.wheelbase_m = veh.wheelbase_m();
  p.max_curvature = veh.max_curvature();
  p.a_max_mps2 = veh.a_max_mps2;
  p.a_min_mps2 = -veh.a_max_mps2;
  p.a_power_limit = veh.a_max_mps2 * veh.v_switch_mps;
  p.v_max_mps = config.max_speed_mps > 0.0 ? std::min(config.max_speed_mps, veh.v_max_mps) : veh.v_max_mps;
  p.max_lateral_acceleration_mps2 = config.max_lateral_acceleration_mps2;
  p.desired_speed_mps = std::clamp(desired_speed_mps, 0.0, p.v_max_mps);

  // warm start on the NLP's grid, headings unwrapped from the ego's
  const auto n1 = static_cast<std::size_t>(p.N + 1);
  p.warm.resize(n1);
  for (std::size_t k = 0; k < n1; ++k) p.warm[k] = sample_warm(warm_start, static_cast<double>(k) * p.dt_s);
  p.warm[0].t_s = ctx.ego.t_s;
  p.warm[0].x = ctx.ego.x, p.warm[0].y = ctx.ego.y, p.warm[0].yaw = ctx.ego.yaw, p.warm[0].v = ctx.ego.v;
  for (std::size_t k = 0; k < n1; ++k) {
    core::State& s = p.warm[k];
    s.t_s = ctx.ego.t_s + static_cast<double>(k) * p.dt_s;
    if (k > 0) s.yaw = p.warm[k - 1].yaw + core::wrap_angle(s.yaw - p.warm[k - 1].yaw);
    s.v = std::clamp(s.v, 0.0, p.v_max_mps);
    s.a = std::clamp(s.a, p.a_min_mps2, p.a_max_mps2);
    s.curvature = std::clamp(s.curvature, -p.max_curvature, p.max_curvature);
  }

  // corridor rows: linearised lateral offset around each warm state's projection
  const core::ReferencePath& ref = *ctx.reference;
  p.corridor.resize(n1);
  double hint = -1.0;
  for (std::size_t k = 1; k < n1; ++k) {
    const core::Vec2 pos(p.warm[k].x, p.warm[k].y);
    double s_on = 0.0;
    try {
      s_on = ref.to_frenet(pos, hint).s;
      hint = s_on;
    } catch (const core::FrenetDomainError&) {
      // before the start or past the end: linearise at the nearer end of the path
      const double s0 = 0.0, s1 = ref.length();
      s_on = (pos - ref.position(s0)).norm() < (pos - ref.position(s1)).norm() ? s0 : s1;
    }
    CorridorRow& row = p.corridor[k];
    row.ref_point = ref.position(s_on);
    const double th = ref.heading(s_on);
    row.normal = core::Vec2(-std::sin(th), std::cos(th));
    row.heading = p.warm[k].yaw + core::wrap_angle(th - p.warm[k].yaw);
    const double d_warm = row.normal.dot(pos - row.ref_point);
    if (lateral_target) row.d_target = lateral_target(s_on);
    double lo = 0.0, hi = 0.0;
    if (corridor != nullptr) {
      row.d_lo = (*corridor)[k].lo;
      row.d_hi = (*corridor)[k].hi;
    } else if (config.corridor_from_drivable_area && ctx.drivable != nullptr &&
               probe_corridor(*ctx.drivable, veh, row.ref_point, row.normal, p.warm[k].yaw, d_warm,
                              std::max(config.corridor_half_width_m, std::abs(d_warm)), config.corridor_probe_step_m,
                              lo, hi)) {
      // keep the margin inside, but never cut the warm start out of its own corridor
      row.d_lo = std::min(lo + config.corridor_margin_m, d_warm);
      row.d_hi = std::max(hi - config.corridor_margin_m, d_warm);
    } else {
      row.d_lo = -config.corridor_half_width_m;
      row.d_hi = config.corridor_half_width_m;
      if (config.corridor_include_warm_start) {
        row.d_lo = std::min(row.d_lo, d_warm - 0.1);
        row.d_hi = std::max(row.d_hi, d_warm + 0.1);
      }
    }
  }

  // risk terms: every obstacle x member x mode x step mapped to the ego state at the same time
  if (ctx.predictions != nullptr && config.risk.enabled && config.weights.risk > 0.0) {
    const core::PredictionSet& ps = *ctx.predictions;
    const double s2 = config.risk.inflation_m * config.risk.inflation_m;
    const double dtp = ps.dt_s > 0.0 ? ps.dt_s : p.dt_s;
    for (const core::ObstaclePrediction& o : ps.obstacles) {
      const int M = o.members();
      for (int m = 0; m < M; ++m) {
        for (int q = 0; q < o.modes(); ++q) {
          const double wmq = o.weight(m, q) / static_cast<double>(M);
          if (!(wmq > 0.0)) continue;
          for (int t = 0; t < o.steps(); ++t) {
            const double time = ps.t0_s + static_cast<double>(t + 1) * dtp;
            const double kf = (time - ctx.ego.t_s) / p.dt_s;
            const long k = std::lround(kf);
            if (k < 1 || k > p.N || std::abs(kf - static_cast<double>(k)) > 0.25) continue;
            const core::State& e = p.warm[static_cast<std::size_t>(k)];
            const core::Gaussian2& g = o.at(m, q, t);
            if ((g.mean - core::Vec2(e.x, e.y)).norm() > config.risk.cutoff_m) continue;
            core::Vec2 v_o;
            if (t == 0) {
              v_o = o.initial_speed() * core::Vec2(std::cos(o.initial_heading()), std::sin(o.initial_heading()));
            } else {
              v_o = (g.mean - o.at(m, q, t - 1).mean) / dtp;
            }
            const core::Vec2 v_e = e.v * core::Vec2(std::cos(e.yaw), std::sin(e.yaw));
            const double dv = (v_e - v_o).norm();
            // A constant of the term (warm start), so Ipopt never differentiates it. The logistic is
            // uap_risk's ignore-angle injury model, copied: no planner depends on uap_risk (README).
            const double h =
                std::max(config.risk.harm_min, logistic(config.risk.harm_c + config.risk.harm_k * dv));
            RiskTerm term;
            term.step = static_cast<int>(k);
            term.mean = g.mean;
            term.precision = (g.cov + s2 * core::Mat2::Identity()).inverse();
            term.coeff = config.weights.risk * wmq * h;
            p.risk.push_back(term);
          }
        }
      }
    }
  }
  return p;
}

}  // namespace uap::refiner
