// Cost terms of eq. 4 outside the risk model, and the goal target they aim at.
#include "uap_sampling_planner/cost.hpp"

#include <algorithm>
#include <cmath>

namespace uap::planning {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Time to cover `distance` from speed v, accelerating at a up to v_max.
double min_time(double distance, double v, double v_max, double a) {
  if (distance <= 0.0) return 0.0;
  v = std::clamp(v, 0.0, v_max);
  const double t_acc = (v_max - v) / a;
  const double d_acc = v * t_acc + 0.5 * a * t_acc * t_acc;
  if (distance <= d_acc) return (-v + std::sqrt(v * v + 2.0 * a * distance)) / a;
  return t_acc + (distance - d_acc) / std::max(v_max, 1e-6);
}
}  // namespace

double boundary_harm(double v_mps, const CostConfig& config) {
  return 1.0 / (1.0 + std::exp(-(config.boundary_harm_c + config.boundary_harm_k * std::abs(v_mps))));
}

GoalTarget select_goal_target(const core::PlanningGoal& goal, double s, double v, double t, double v_limit,
                              double a_max, const CostConfig& config) {
  GoalTarget best;
  double best_arrival = kInf;
  double best_close = kInf;
  bool best_reachable = false;
  for (std::size_t i = 0; i < goal.states.size(); ++i) {
    const core::GoalState& g = goal.states[i];
    const double t_lo = g.step_lo * goal.dt_s, t_hi = g.step_hi * goal.dt_s;
    if (t_hi < t - 1e-9) continue;  // the window has closed
    // Candidate aims: the goal state's areas on the path (or, without a position, anywhere).
    std::vector<GoalTarget> aims;
    GoalTarget base;
    base.has_goal = true;
    base.goal_index = static_cast<int>(i);
    base.t_lo_s = t_lo;
    base.t_hi_s = t_hi;
    base.velocity = g.velocity;
    base.orientation = g.orientation;
    if (!g.has_position()) {
      aims.push_back(base);
    } else {
      for (const core::GoalProjection& p : g.projections) {
        if (!p.valid) continue;
        GoalTarget a = base;
        a.has_position = true;
        double lo = p.s_m.lo, hi = p.s_m.hi;
        const double margin_d = std::min(config.goal_lateral_margin_m, 0.25 * (p.d_m.hi - p.d_m.lo));
        if (p.on_path && p.d_m.lo + margin_d <= 0.0 && 0.0 <= p.d_m.hi - margin_d) {
          lo = p.on_path_s_m.lo;
          hi = p.on_path_s_m.hi;
          a.d_m = 0.0;
        } else {
          a.d_m = 0.5 * (p.d_m.lo + p.d_m.hi);
        }
        const double margin = std::min(config.goal_position_margin_m, 0.25 * (hi - lo));
        a.s_entry_m = lo + margin;
        a.s_exit_m = hi - margin;
        if (a.s_exit_m < s - 1e-6) continue;  // behind the ego: no reversing
        aims.push_back(a);
      }
    }
    for (GoalTarget& a : aims) {
      const double arrival = t + min_time(a.s_entry_m - s, v, v_limit, a_max);
      a.reachable = arrival <= t_hi + 1e-9;
      const double when = std::max(arrival, t_lo);
      const bool better = a.reachable ? (!best_reachable || when < best_arrival)
                                      : (!best_reachable && t_hi < best_close);
      if (best.goal_index < 0 || better) {
        best = a;
        best_arrival = when;
        best_close = t_hi;
        best_reachable = a.reachable;
      }
    }
  }
  return best;
}

double desired_speed(const GoalTarget& g, double s, double v, double t, double v_limit, const CostConfig& config) {
  if (!g.has_goal) return std::min(config.no_goal_speed_mps, v_limit);
  if (config.desired_speed == DesiredSpeedModel::window_middle) {
    // Round 1's model: the area's middle at the window's middle.
    const auto into_velocity = [&](double x) {
      return g.velocity ? std::clamp(x, g.velocity->lo, std::max(g.velocity->lo, g.velocity->hi)) : x;
    };
    const double s_mid = g.has_position ? 0.5 * (g.s_entry_m + g.s_exit_m) : s;
    const double distance = s_mid - s;
    if (distance <= 0.0) return std::clamp(into_velocity(std::max(v, 0.0)), 0.0, v_limit);
    const double to_lo = g.t_lo_s - t, to_hi = g.t_hi_s - t, to_mid = 0.5 * (to_lo + to_hi);
    double out = v_limit;
    if (to_mid > 0.1) {
      out = distance / to_mid;
    } else if (to_hi > 0.1) {
      out = distance / to_hi;
    }
    out = std::clamp(out, 0.0, v_limit);
    if (g.velocity && distance <= std::max(v, 0.0) * config.goal_velocity_lookahead_s) out = into_velocity(out);
    return std::clamp(out, 0.0, v_limit);
  }
  const double b = config.goal_braking_mps2;
  const double to_entry = g.s_entry_m - s;
  const double to_exit = g.s_exit_m - s;
  const double to_lo = g.t_lo_s - t;
  const double to_hi = g.t_hi_s - t;
  double lo = 0.0, hi = v_limit;
  if (to_exit < 0.0) return std::clamp(std::max(v, config.preferred_speed_mps), 0.0, v_limit);  // passed: nothing to aim at
  if (to_entry > 0.0) lo = to_hi > 0.1 ? to_entry / to_hi : v_limit;  // arrive before the window closes
  const double lo_window = lo;
  if (to_lo > 0.0) {
    // Do not pass the area before the window opens: slow down, hold or stop inside.
    hi = std::min({hi, to_exit / to_lo, std::sqrt(2.0 * b * to_exit)});
  }
  if (g.velocity) {
    const double vl = std::max(g.velocity->lo, 0.0), vh = std::max(g.velocity->hi, vl);
    if (to_entry > std::max(v, 0.0) * config.goal_velocity_lookahead_s) {
      hi = std::min(hi, std::sqrt(vh * vh + 2.0 * b * to_entry));
      lo = std::max(lo, std::sqrt(std::max(0.0, vl * vl - 2.0 * b * to_entry)));
    } else {  // within the lookahead or inside: the interval itself
      hi = std::min(hi, vh);
      lo = std::max(lo, vl);
    }
  }
  const double preferred = std::max(v, config.preferred_speed_mps);
  if (lo > hi) {
    // Conflicting bounds. A window that closes before a slow approach reaches the area: hurry. A
    // velocity interval whose lower bound would carry the ego through the area before the window
    // opens: keep the slower mean speed that is still inside at the opening (the position-target
    // candidates speed up into the interval there) rather than pass it early.
    const double out = to_lo > 0.0 && lo_window <= hi ? hi : lo;
    return std::clamp(out, 0.0, v_limit);
  }
  return std::clamp(std::clamp(preferred, lo, hi), 0.0, v_limit);
}

double target_cost(const core::Trajectory& trajectory, double desired_speed_mps) {
  const auto& st = trajectory.states;
  if (st.size() < 2) return 0.0;
  double sum = 0.0;
  for (std::size_t k = 1; k < st.size(); ++k) sum += st[k].v;
  return std::abs(sum / static_cast<double>(st.size() - 1) - desired_speed_mps);
}

void GoalReach::prepare(const core::PlanningGoal* goal) {
  goal_ = goal != nullptr && !goal->empty() ? goal : nullptr;
  boxes_.clear();
  if (goal_ == nullptr) return;
  for (const core::GoalState& g : goal_->states) {
    Box b{-kInf, kInf, -kInf, kInf};
    if (g.has_position()) {
      b = Box{kInf, -kInf, kInf, -kInf};
      const auto add = [&b](double x, double y) {
        b.x_lo = std::min(b.x_lo, x);
        b.x_hi = std::max(b.x_hi, x);
        b.y_lo = std::min(b.y_lo, y);
        b.y_hi = std::max(b.y_hi, y);
      };
      for (const core::GoalArea& a : g.areas) {
        if (a.polygon.empty()) {
          add(a.center.x() - a.radius_m, a.center.y() - a.radius_m);
          add(a.center.x() + a.radius_m, a.center.y() + a.radius_m);
        }
        for (const core::Vec2& p : a.polygon) add(p.x(), p.y());
      }
    }
    boxes_.push_back(b);
  }
}

int GoalReach::first_state(const core::Trajectory& trajectory) const {
  if (goal_ == nullptr) return -1;
  const auto& st = trajectory.states;
  for (std::size_t k = 1; k < st.size(); ++k) {
    const int step = static_cast<int>(std::lround(st[k].t_s / goal_->dt_s));
    for (std::size_t i = 0; i < boxes_.size(); ++i) {
      const core::GoalState& g = goal_->states[i];
      const Box& b = boxes_[i];
      if (step < g.step_lo || step > g.step_hi) continue;
      if (st[k].x < b.x_lo || st[k].x > b.x_hi || st[k].y < b.y_lo || st[k].y > b.y_hi) continue;
      if (goal_->conditions(i, st[k], step).all()) return static_cast<int>(k);
    }
  }
  return -1;
}

double goal_cost(bool goal_in_reach, int first_state, int horizon_steps) {
  if (!goal_in_reach) return 0.0;
  if (first_state < 0) return 1.0;
  return 0.5 * static_cast<double>(first_state) / static_cast<double>(std::max(horizon_steps, 1));
}

void total_cost(core::CostTerms& terms, const CostConfig& config) {
  terms.total = config.k_risk * terms.risk + config.k_boundary * terms.boundary + config.k_target * terms.target +
                config.k_global_path * terms.global_path + config.k_goal * terms.goal;
}

}  // namespace uap::planning
