// Dynamic feasibility of a planned trajectory (speed, acceleration with the switching-speed rule,
// curvature, yaw rate, lateral acceleration) and the reasons a candidate is rejected.
#pragma once

#include "uap_sampling_planner/config.hpp"

#include "uap_core/geometry.hpp"
#include "uap_core/vehicle.hpp"

#include <array>
#include <cstddef>
#include <string_view>

namespace uap::planning {

/// Why a candidate left the valid tier; the first failing check is recorded (checks run in this
/// order: frenet_domain while generating, then feasibility, road boundary, preliminary collision).
enum class Rejection {
  none,
  frenet_domain,          ///< a step cannot be expressed in the reference frame (|d| beyond 1/kappa)
  velocity,               ///< v > v_max or v < 0 (the lattice never plans reversing)
  acceleration,           ///< a above the switching-speed rule or below -a_max
  curvature,              ///< |kappa| > tan(delta_max) / wheelbase
  yaw_rate,               ///< |dpsi/dt| > kappa_max * v (or the absolute cap)
  lateral_acceleration,   ///< |kappa| v^2 above the limit
  off_road,               ///< footprint outside the drivable area
  collision_check,        ///< RiskModel::preliminary_check failed
};
inline constexpr std::size_t kRejectionCount = 9;
[[nodiscard]] std::string_view to_string(Rejection r);

/// Counts per rejection reason (index = static_cast<size_t>(Rejection)); `none` counts the valid.
struct RejectionCounts {
  std::array<int, kRejectionCount> count{};
  [[nodiscard]] int operator[](Rejection r) const { return count[static_cast<std::size_t>(r)]; }
  void add(Rejection r) { ++count[static_cast<std::size_t>(r)]; }
  void clear() { count.fill(0); }
};

/// The limits one planning cycle checks against (vehicle parameters merged with the config).
struct FeasibilityLimits {
  double v_max_mps = 0.0;
  double kappa_max_pm = 0.0;
  double a_min_mps2 = 0.0;  ///< -a_max (negative)
  double a_max_mps2 = 0.0;  ///< a_max below the switching speed
  double v_switch_mps = 0.0;
  double lateral_accel_max_mps2 = 0.0;  ///< <= 0: not checked
  double yaw_rate_cap_radps = 0.0;      ///< <= 0: not checked
  double acceleration_tolerance_mps2 = 0.0;
  double curvature_tolerance_pm = 0.0;
  double yaw_rate_tolerance_radps = 0.0;
  double speed_tolerance_mps = 0.0;

  [[nodiscard]] static FeasibilityLimits from(const core::VehicleParameters& vehicle,
                                              const FeasibilityConfig& config);
  /// Forward acceleration limit at speed v: a_max * v_switch / v above v_switch, else a_max.
  [[nodiscard]] double max_acceleration(double v_mps) const {
    return v_mps > v_switch_mps ? a_max_mps2 * v_switch_mps / v_mps : a_max_mps2;
  }
};

/// Checks states[first_step ..] of the trajectory (states[0], the current state, is not a
/// decision and is skipped by default). Per step k:
///   -tol_v <= v_k <= v_max + tol_v;  -a_max - tol_a <= a_k <= a_max(v_k) + tol_a;
///   |kappa_k| <= kappa_max + tol_kappa;  |kappa_k| v_k^2 <= a_lat_max (when enabled);
/// and per step pair (k-1, k), the finite-difference yaw rate
///   |wrap(psi_k - psi_{k-1})| / dt <= kappa_max * max(|v_{k-1}|, |v_k|) + tol_yaw (and <= the cap).
/// Returns the first failing reason (in the order above), Rejection::none when feasible.
[[nodiscard]] Rejection check_feasibility(const core::Trajectory& trajectory, const FeasibilityLimits& limits,
                                          std::size_t first_step = 1);

/// The checks above for one state; `previous` (may be null) gives the yaw-rate pair.
[[nodiscard]] Rejection check_step(const core::State* previous, const core::State& state, double dt_s,
                                   const FeasibilityLimits& limits);

}  // namespace uap::planning
