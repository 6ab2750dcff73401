// Dynamic feasibility checks of a planned trajectory.
#include "uap_sampling_planner/feasibility.hpp"

#include <algorithm>
#include <cmath>

namespace uap::planning {

std::string_view to_string(Rejection r) {
  switch (r) {
    case Rejection::none: return "none";
    case Rejection::frenet_domain: return "frenet_domain";
    case Rejection::velocity: return "velocity";
    case Rejection::acceleration: return "acceleration";
    case Rejection::curvature: return "curvature";
    case Rejection::yaw_rate: return "yaw_rate";
    case Rejection::lateral_acceleration: return "lateral_acceleration";
    case Rejection::off_road: return "off_road";
    case Rejection::collision_check: return "collision_check";
  }
  return "unknown";
}

FeasibilityLimits FeasibilityLimits::from(const core::VehicleParameters& vehicle, const FeasibilityConfig& config) {
  FeasibilityLimits l;
  l.v_max_mps = config.max_speed_mps > 0.0 ? std::min(config.max_speed_mps, vehicle.v_max_mps) : vehicle.v_max_mps;
  l.kappa_max_pm = vehicle.max_curvature();
  l.a_max_mps2 = vehicle.a_max_mps2;
  l.a_min_mps2 = -vehicle.a_max_mps2;
  l.v_switch_mps = vehicle.v_switch_mps;
  l.lateral_accel_max_mps2 = config.max_lateral_acceleration_mps2;
  l.yaw_rate_cap_radps = config.max_yaw_rate_radps;
  l.acceleration_tolerance_mps2 = config.acceleration_tolerance_mps2;
  l.curvature_tolerance_pm = config.curvature_tolerance_pm;
  l.yaw_rate_tolerance_radps = config.yaw_rate_tolerance_radps;
  l.speed_tolerance_mps = config.speed_tolerance_mps;
  return l;
}

Rejection check_step(const core::State* previous, const core::State& s, double dt, const FeasibilityLimits& limits) {
  if (!std::isfinite(s.v) || s.v > limits.v_max_mps + limits.speed_tolerance_mps || s.v < -limits.speed_tolerance_mps) {
    return Rejection::velocity;
  }
  if (!std::isfinite(s.a) || s.a > limits.max_acceleration(s.v) + limits.acceleration_tolerance_mps2 ||
      s.a < limits.a_min_mps2 - limits.acceleration_tolerance_mps2) {
    return Rejection::acceleration;
  }
  const double kappa = std::abs(s.curvature);
  if (!std::isfinite(kappa) || kappa > limits.kappa_max_pm + limits.curvature_tolerance_pm) return Rejection::curvature;
  if (previous != nullptr && dt > 0.0) {
    const double yaw_rate = std::abs(core::wrap_angle(s.yaw - previous->yaw)) / dt;
    const double bound = limits.kappa_max_pm * std::max(std::abs(previous->v), std::abs(s.v));
    if (!std::isfinite(yaw_rate) || yaw_rate > bound + limits.yaw_rate_tolerance_radps ||
        (limits.yaw_rate_cap_radps > 0.0 && yaw_rate > limits.yaw_rate_cap_radps + limits.yaw_rate_tolerance_radps)) {
      return Rejection::yaw_rate;
    }
  }
  if (limits.lateral_accel_max_mps2 > 0.0 && kappa * s.v * s.v > limits.lateral_accel_max_mps2) {
    return Rejection::lateral_acceleration;
  }
  return Rejection::none;
}

Rejection check_feasibility(const core::Trajectory& trajectory, const FeasibilityLimits& limits,
                            std::size_t first_step) {
  const auto& st = trajectory.states;
  for (std::size_t k = first_step; k < st.size(); ++k) {
    const Rejection r = check_step(k >= 1 ? &st[k - 1] : nullptr, st[k], trajectory.dt_s, limits);
    if (r != Rejection::none) return r;
  }
  return Rejection::none;
}

}  // namespace uap::planning
