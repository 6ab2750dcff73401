// Vehicle parameters of the CommonRoad vehicle models (see REFERENCE_FACTS "Time and vehicles").
#pragma once

#include <string>

namespace uap::core {

struct VehicleParameters {
  std::string name = "bmw_320i";
  double length_m = 4.508;
  double width_m = 1.610;
  double mass_kg = 1093.3;
  double front_axle_m = 1.156;  ///< centre of gravity to front axle (a)
  double rear_axle_m = 1.423;   ///< centre of gravity to rear axle (b)
  double max_steer_rad = 1.066;
  double max_steer_rate_radps = 0.4;
  double v_min_mps = -13.6;
  double v_max_mps = 50.8;
  double v_switch_mps = 7.319;
  double a_max_mps2 = 11.5;

  [[nodiscard]] double wheelbase_m() const { return front_axle_m + rear_axle_m; }
  /// Maximum curvature tan(delta_max) / wheelbase [1/m].
  [[nodiscard]] double max_curvature() const;
  /// Maximum forward acceleration at speed v with the switching-speed rule [m/s^2].
  [[nodiscard]] double max_acceleration(double v_mps) const;
};

struct State;
struct Trajectory;

/// The last-resort plan: full braking (a_max) from `ego` along its heading, the current curvature
/// held, `steps` + 1 states at `dt_s` (states[0] = ego), standing once stopped. The sampling
/// planner's fallback when no candidate is feasible and the DDS simulator's when no trajectory
/// arrives in time.
[[nodiscard]] Trajectory emergency_braking(const State& ego, const VehicleParameters& vehicle, int steps, double dt_s);

/// CommonRoad vehicle type 1, 2 or 3 (Ford Escort, BMW 320i, VW Vanagon); throws std::invalid_argument.
[[nodiscard]] VehicleParameters commonroad_vehicle(int type_id);

}  // namespace uap::core
