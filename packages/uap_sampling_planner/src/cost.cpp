// Cost terms of eq. 4 outside the risk model.
#include "uap_sampling_planner/cost.hpp"

#include <algorithm>
#include <cmath>

namespace uap::planning {

double boundary_harm(double v_mps, const CostConfig& config) {
  return 1.0 / (1.0 + std::exp(-(config.boundary_harm_c + config.boundary_harm_k * std::abs(v_mps))));
}

double desired_speed(const core::PlanningGoal& goal, double s_ego_m, double v_ego_mps, double t_now_s,
                     double horizon_s, const CostConfig& config) {
  const auto clamp_to_goal_velocity = [&](double v) {
    return goal.velocity ? std::clamp(v, goal.velocity->lo, std::max(goal.velocity->lo, goal.velocity->hi)) : v;
  };
  if (!(goal.time_s.hi > 0.0)) return config.no_goal_speed_mps;
  const double distance = goal.s_goal_m - s_ego_m;
  if (distance <= 0.0) return clamp_to_goal_velocity(std::max(v_ego_mps, 0.0));
  const double to_lo = goal.time_s.lo - t_now_s;
  const double to_hi = goal.time_s.hi - t_now_s;
  constexpr double kMinTime = 0.1;  // below it the window counts as passed: hurry at the cap
  double v = config.target_max_speed_mps;
  const double to_mid = 0.5 * (to_lo + to_hi);
  if (to_mid > kMinTime) {
    v = distance / to_mid;
  } else if (to_hi > kMinTime) {
    v = distance / to_hi;
  }
  v = std::clamp(v, 0.0, config.target_max_speed_mps);
  if (goal.velocity && distance <= std::max(v_ego_mps, 0.0) * horizon_s) v = clamp_to_goal_velocity(v);
  return v;
}

double target_cost(const core::Trajectory& trajectory, double desired_speed_mps) {
  const auto& st = trajectory.states;
  if (st.size() < 2) return 0.0;
  double sum = 0.0;
  for (std::size_t k = 1; k < st.size(); ++k) sum += st[k].v;
  return std::abs(sum / static_cast<double>(st.size() - 1) - desired_speed_mps);
}

void total_cost(core::CostTerms& terms, const CostConfig& config) {
  terms.total = config.k_risk * terms.risk + config.k_boundary * terms.boundary + config.k_target * terms.target +
                config.k_global_path * terms.global_path;
}

}  // namespace uap::planning
