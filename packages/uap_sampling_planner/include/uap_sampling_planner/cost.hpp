// The cost terms of eq. 4 that do not come from the risk model: boundary harm C_b, target
// deviation C_t (planned speed vs the speed that reaches the goal inside its window) and global
// path deviation C_g (mean |d - d_ref|), and the goal target the lattice and C_t aim at.
#pragma once

#include "uap_sampling_planner/config.hpp"

#include "uap_core/geometry.hpp"
#include "uap_core/planner.hpp"

#include <limits>
#include <optional>
#include <vector>

namespace uap::planning {

/// Ignore-angle logistic injury probability of hitting the road boundary at speed v:
/// p = 1 / (1 + exp(-(c + k |v|))) (c = -4.591, k = 0.185 by default).
[[nodiscard]] double boundary_harm(double v_mps, const CostConfig& config);

/// The goal state (and area) one planning cycle aims at, in the reference path's frame.
struct GoalTarget {
  bool has_goal = false;      ///< some goal state whose window has not closed (else no_goal_speed)
  int goal_index = -1;        ///< the goal state aimed at
  bool has_position = false;  ///< it has a position on the path (else s_entry = -inf, s_exit = +inf)
  double s_entry_m = -std::numeric_limits<double>::infinity();  ///< first arc length of the centre inside the area (margin applied)
  double s_exit_m = std::numeric_limits<double>::infinity();    ///< last one
  double d_m = 0.0;              ///< lateral offset to reach it (0 when the path runs through it)
  double t_lo_s = 0.0;           ///< window [s since the scenario start]
  double t_hi_s = std::numeric_limits<double>::infinity();
  std::optional<core::Interval> velocity;
  std::optional<core::Interval> orientation;
  bool reachable = true;  ///< the window can still be met from the current state (rough estimate)
};

/// Picks the goal state the cycle aims at: among the goal states whose window has not closed and
/// whose area (if any) lies on the reference path ahead of or around the ego (arc length s,
/// speed v, time t), the reachable one (by accelerating at a_max up to v_limit) that can be
/// arrived at earliest; where none is reachable, the one with the nearest window end. `goal`
/// must be projected on the same reference path.
[[nodiscard]] GoalTarget select_goal_target(const core::PlanningGoal& goal, double s_m, double v_mps, double t_s,
                                            double v_limit_mps, double a_max_mps2, const CostConfig& config);

/// The speed the ego should drive at arc length s and time t [m/s]:
///   - no goal: config.no_goal_speed_mps;
///   - otherwise the preferred speed max(v, preferred_speed_mps), kept inside the range that
///     arrives in the window at constant speed — at least (s_entry - s) / (t_hi - t) (do not
///     arrive after it closes), at most (s_exit - s) / (t_lo - t) and the braking curve
///     sqrt(2 b (s_exit - s)) while it has not opened (do not pass the area before it opens: slow
///     down, hold or stop inside) — and, with a goal velocity interval, on the braking /
///     accelerating curves that reach it at the entry (inside the area: the interval itself);
///     clamped to [0, v_limit]. b = goal_braking_mps2.
[[nodiscard]] double desired_speed(const GoalTarget& target, double s_m, double v_mps, double t_s, double v_limit_mps,
                                   const CostConfig& config);

/// C_t = |mean planned speed over states[1..] - desired speed| [m/s].
[[nodiscard]] double target_cost(const core::Trajectory& trajectory, double desired_speed_mps);

/// Where a planned trajectory meets the goal: the closed loop's success check
/// (core::PlanningGoal::check) applied to each planned state at its time step, with a box around
/// each goal state's areas and its window ruling most states out before the polygon test.
class GoalReach {
 public:
  /// `goal` may be null or empty (nothing is ever reached); it must outlive the calls to first_state.
  void prepare(const core::PlanningGoal* goal);
  /// Index of the first state of states[1..] that reaches the goal, -1 when none does.
  [[nodiscard]] int first_state(const core::Trajectory& trajectory) const;
  [[nodiscard]] bool active() const { return goal_ != nullptr; }

 private:
  struct Box {
    double x_lo, x_hi, y_lo, y_hi;
  };
  const core::PlanningGoal* goal_ = nullptr;
  std::vector<Box> boxes_;  // per goal state (unbounded without a position condition)
};

/// C_goal of a plan whose first state inside the goal is `first_state` (-1: none) of
/// `horizon_steps`: 0 when no candidate of the cycle reaches the goal (`goal_in_reach` false), else
/// 1 for a miss and 0.5 first_state / horizon_steps for a reach (earlier, cheaper: a plan that
/// reaches at its last state slides out of reach as the horizon recedes).
[[nodiscard]] double goal_cost(bool goal_in_reach, int first_state, int horizon_steps);

/// C = k_r C_r + k_b C_b + k_t C_t + k_g C_g + k_goal C_goal, written into terms.total.
void total_cost(core::CostTerms& terms, const CostConfig& config);

}  // namespace uap::planning
