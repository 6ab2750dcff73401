// RefinerProblem: the numbers of one refinement NLP (initial state, warm start, linearised road
// corridor, risk terms, weights), built from a PlanningContext; pure data, no Ipopt.
#pragma once

#include "uap_core/geometry.hpp"
#include "uap_core/planner.hpp"
#include "uap_refiner/config.hpp"

#include <functional>
#include <vector>

namespace uap::refiner {

/// One Gaussian potential c * exp(-1/2 (p_k - mean)^T A (p_k - mean)) on the ego position p_k.
struct RiskTerm {
  int step = 0;            ///< ego state index k (1..N)
  core::Vec2 mean = core::Vec2::Zero();
  core::Mat2 precision = core::Mat2::Identity();  ///< A = (Sigma + s^2 I)^-1
  double coeff = 0.0;      ///< weight_risk * w[m][k] / M * h
};

/// Corridor row of step k: d_lo <= normal . (p_k - ref_point) <= d_hi.
struct CorridorRow {
  core::Vec2 ref_point = core::Vec2::Zero();
  core::Vec2 normal = core::Vec2(0.0, 1.0);  ///< unit left normal of the reference at the projection
  double d_lo = -1e19;
  double d_hi = 1e19;
  double d_target = 0.0;  ///< lateral offset the lateral cost pulls towards (C_g's target) [m]
  double heading = 0.0;   ///< reference heading at the projection, unwrapped near the warm yaw [rad]
};

struct RefinerProblem {
  int N = 30;
  double dt_s = 0.1;
  core::State initial;                 ///< fixed state 0 (x, y, yaw, v; a / curvature = previous inputs)
  std::vector<core::State> warm;       ///< N + 1 states, warm[k].a / curvature = inputs of step k
  std::vector<CorridorRow> corridor;   ///< N + 1 rows; row 0 unused (state 0 is fixed)
  std::vector<RiskTerm> risk;
  double desired_speed_mps = 0.0;
  double wheelbase_m = 2.579;
  double max_curvature = 0.7;          ///< |kappa| bound [1/m]
  double a_min_mps2 = -11.5;
  double a_max_mps2 = 11.5;
  double a_power_limit = 11.5 * 7.319; ///< a * v <= a_max * v_switch (the switching-speed rule)
  double v_max_mps = 50.8;
  double max_lateral_acceleration_mps2 = 10.0;  ///< <= 0 disables
  RefinerWeights weights;
};

/// Per-step corridor bounds [lo, hi] the caller fills (N + 1 entries, entry 0 unused); overrides
/// the configured half-width.
using Corridor = std::vector<core::Interval>;

/// Lateral target d(s) of the lateral cost at arc length s on the reference path [m].
using LateralTarget = std::function<double(double s)>;

/// Builds the problem: resamples / pads the warm start to N + 1 states at dt (states[0] =
/// ctx.ego), projects each warm state on ctx.reference for the corridor rows (bounds from
/// `corridor`, else probed in ctx.drivable when configured, else the fixed half-width; lateral
/// target from `lateral_target`, else 0), and turns ctx.predictions into risk terms with harm
/// estimated from the warm start's relative speed.
/// Throws std::invalid_argument when ctx.reference is null or the warm start is empty.
[[nodiscard]] RefinerProblem build_problem(const core::PlanningContext& ctx, const core::Trajectory& warm_start,
                                           double desired_speed_mps, const RefinerConfig& config,
                                           const Corridor* corridor = nullptr,
                                           const LateralTarget& lateral_target = {});

}  // namespace uap::refiner
