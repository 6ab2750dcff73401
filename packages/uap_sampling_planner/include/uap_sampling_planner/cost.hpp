// The cost terms of eq. 4 that do not come from the risk model: boundary harm C_b, target
// deviation C_t (speed needed to reach the goal in its time window vs planned speed) and global
// path deviation C_g (mean |d|).
#pragma once

#include "uap_sampling_planner/config.hpp"

#include "uap_core/geometry.hpp"
#include "uap_core/planner.hpp"

namespace uap::planning {

/// Ignore-angle logistic injury probability of hitting the road boundary at speed v:
/// p = 1 / (1 + exp(-(c + k |v|))) (c = -4.591, k = 0.185 by default).
[[nodiscard]] double boundary_harm(double v_mps, const CostConfig& config);

/// The speed the ego should drive to reach the goal region inside its time window [m/s].
///   - no goal window (time_s.hi <= 0): config.no_goal_speed_mps;
///   - goal entry behind (s_goal <= s_ego): the current speed (clamped into the goal velocity
///     interval when given);
///   - otherwise distance / time to the middle of the window (to its end once the middle has
///     passed; the cap once the window has passed), clamped to [0, target_max_speed_mps]; when the
///     goal is within reach of this horizon (distance <= v_ego * horizon) and a goal velocity
///     interval is given, clamped into it.
[[nodiscard]] double desired_speed(const core::PlanningGoal& goal, double s_ego_m, double v_ego_mps,
                                   double t_now_s, double horizon_s, const CostConfig& config);

/// C_t = |mean planned speed over states[1..] - desired speed| [m/s].
[[nodiscard]] double target_cost(const core::Trajectory& trajectory, double desired_speed_mps);

/// C = k_r C_r + k_b C_b + k_t C_t + k_g C_g, written into terms.total.
void total_cost(core::CostTerms& terms, const CostConfig& config);

}  // namespace uap::planning
