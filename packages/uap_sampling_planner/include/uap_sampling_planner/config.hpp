// SamplingPlannerConfig: every parameter of the sampling planner (defaults here, documented in
// config/sampling_planner.yaml and the README) and its YAML loading / writing.
#pragma once

#include "uap_core/planner.hpp"

#include <yaml-cpp/yaml.h>

#include <map>
#include <string>
#include <string_view>

namespace uap::planning {

struct SamplingConfig {
  double horizon_s = 3.0;                ///< candidate duration = planning horizon
  double dt_s = 0.1;                     ///< step of the planned trajectories
  int lateral_offsets = 15;              ///< number of lateral end offsets
  double lateral_min_m = -3.5;           ///< smallest lateral end offset (right of the path)
  double lateral_max_m = 3.5;            ///< largest lateral end offset (left of the path)
  int velocity_samples = 14;             ///< evenly spaced end velocities in [v_min, v_max]
  bool include_current_speed = true;     ///< one more end velocity: the current speed
  double velocity_range_accel_mps2 = 0;  ///< a_max of the velocity range; 0 = the vehicle's a_max
  double low_speed_threshold_mps = 3.0;  ///< below it the lateral profile is d(s), not d(t)
  /// Goal-directed families (all 0 / false in the paper preset):
  int short_velocity_samples = 0;    ///< velocity keeping that reaches its end velocity at short_end_time_s, then holds it
  double short_end_time_s = 1.5;     ///< end time of that family [s]
  int position_targets = 0;          ///< quintic s(t) to points inside the goal area with the goal's speed (0 = stop while the window has not opened)
  bool goal_lateral_target = false;  ///< one more lateral end offset: the goal's (0 when none)
  bool goal_heading_target = false;  ///< one more lateral row: the goal's offset with an end heading inside its orientation interval, at the goal
  /// Lateral rows that reach their offset at short_lateral_time_s (then hold it), evenly spaced in
  /// [lateral_min_m, lateral_max_m]: a swerve or lane change faster than the horizon allows
  /// (Frenetix samples 8 durations 1.1-3.0 s; one short one is the 2-core compromise).
  int short_lateral_offsets = 0;
  double short_lateral_time_s = 1.5;  ///< [s]
};

struct EmergencyConfig {
  bool enabled = true;
  int lateral_targets = 8;       ///< lateral targets per set (braking, accelerating)
  double lateral_step_m = 0.5;   ///< spacing of the targets around the current offset
  double deceleration_mps2 = 0;  ///< braking deceleration; 0 = 0.9 x the vehicle's a_max
};

struct FeasibilityConfig {
  double max_speed_mps = 0;                    ///< speed limit; 0 = the vehicle's v_max
  double max_lateral_acceleration_mps2 = 10.0; ///< |kappa| v^2 limit; <= 0 disables
  double max_yaw_rate_radps = 0;               ///< absolute yaw-rate cap; <= 0 disables (kappa_max v still applies)
  double acceleration_tolerance_mps2 = 0.05;   ///< slack on both acceleration limits
  double curvature_tolerance_pm = 1e-6;        ///< slack on the curvature limit [1/m]
  double yaw_rate_tolerance_radps = 0.01;      ///< slack on the yaw-rate limit
  double speed_tolerance_mps = 1e-3;           ///< slack on the speed limits (and on v >= 0)
};

struct ChecksConfig {
  bool road_boundary = true;          ///< footprint inside the drivable area at every planned step
  int boundary_group_steps = 8;       ///< run of steps one enclosing box tests first, halved on failure (1 = per step)
  bool preliminary_collision = true;  ///< RiskModel::preliminary_check (Algorithm 2)
};

/// How the desired speed of C_t is derived from the goal (cost.hpp desired_speed).
enum class DesiredSpeedModel {
  window_middle,     ///< round 1: the goal area's middle at the middle of the window
  arrive_in_window,  ///< the preferred speed kept inside the range that arrives in the window (hold / stop curves)
};

struct CostConfig {
  double k_risk = 50.0;            ///< k_r, weight of C_r (risk model total)
  double k_boundary = 50.0;        ///< k_b, weight of C_b (boundary harm, probability in [0, 1])
  double k_target = 1.0;           ///< k_t, weight of C_t [1/(m/s)]
  double k_global_path = 0.5;      ///< k_g, weight of C_g [1/m]
  /// k_goal, weight of C_goal: while some candidate reaches the goal within the horizon, 1 for a
  /// candidate that does not, 0.5 k / N for one that first does at its state k of N; 0 disables it
  double k_goal = 10.0;
  double boundary_harm_c = -4.591; ///< logistic intercept of the ignore-angle injury model
  double boundary_harm_k = 0.185;  ///< logistic slope [1/(m/s)]
  double preferred_speed_mps = 13.9;   ///< the desired speed is max(current, this) where the goal window allows
  double no_goal_speed_mps = 13.9;     ///< desired speed when the context has no goal window
  double goal_braking_mps2 = 2.0;      ///< deceleration of the approach curves to the goal's velocity / exit
  double goal_position_margin_m = 0.5; ///< the centre aims this far inside the goal area's arc-length range
  double goal_velocity_lookahead_s = 3.0;
  DesiredSpeedModel desired_speed = DesiredSpeedModel::window_middle;  ///< within this many seconds of the entry the goal's velocity interval applies
  /// C_g measures |d - d_goal| instead of |d| from this far before a goal that lies beside the
  /// reference path: max(goal_lateral_lead_m, goal_lateral_lead_s * speed).
  double goal_lateral_lead_m = 30.0;
  double goal_lateral_lead_s = 4.0;
  double goal_lateral_margin_m = 0.5;  ///< the path counts as through the goal when 0 is this far inside its range (else aim at its middle)
};

struct SelectionConfig {
  /// Worst tier the normal selection may pick from (valid or collision_check_failed or off_road);
  /// below it the least-risk emergency candidate is taken (status emergency).
  core::CandidateTier min_passing_tier = core::CandidateTier::collision_check_failed;
  bool fallback_by_risk = false;      ///< in a tier below valid, the least k_r C_r + k_b C_b first, then the total
  bool emergency_in_primary = false;  ///< let the emergency candidates compete in the normal selection
  /// Evaluate C_r only for candidates that can still win: within the tier being selected, in the
  /// order of their cost without C_r (a lower bound, as k_r C_r >= 0), stopping once that bound
  /// exceeds the best total found. Selects exactly what evaluating every candidate selects; the
  /// candidates it skips carry NaN as risk and total in PlanResult::candidates.
  bool lazy_risk = true;
};

struct OutputConfig {
  bool candidates = true;  ///< copy every candidate into PlanResult::candidates (for plots)
};

struct SamplingPlannerConfig {
  SamplingConfig sampling;
  EmergencyConfig emergency;
  FeasibilityConfig feasibility;
  ChecksConfig checks;
  CostConfig cost;
  SelectionConfig selection;
  OutputConfig output;

  [[nodiscard]] int horizon_steps() const;     ///< round(horizon_s / dt_s)
  [[nodiscard]] int lateral_count() const;     ///< lateral_offsets (+ 1 with goal_lateral_target, + 1 with goal_heading_target) + short_lateral_offsets
  [[nodiscard]] int longitudinal_count() const;  ///< velocity_samples + current + short_velocity_samples + position_targets
  [[nodiscard]] int primary_count() const;     ///< lateral_count x longitudinal_count
  [[nodiscard]] int emergency_count() const;   ///< 2 x lateral_targets when enabled
  /// Throws std::invalid_argument naming the key and the value.
  void validate() const;
};

/// The lattice presets: "paper" (15 x 15 + 16, the paper's shape, the built-in defaults) and
/// "goal_directed" (adds the short velocity-keeping, position-target and goal-lateral families).
/// Throws std::invalid_argument for another name.
[[nodiscard]] SamplingPlannerConfig sampling_planner_preset(std::string_view name);

/// Reads the layout of config/sampling_planner.yaml. Every key is optional (defaults above);
/// unknown sections / keys and wrongly typed values are rejected with std::invalid_argument naming
/// `source` and the key. A top-level `preset: NAME` starts from that preset instead of the defaults. The node may also be the whole file with a top-level `sampling_planner:`.
[[nodiscard]] SamplingPlannerConfig sampling_planner_config_from_yaml(const YAML::Node& node,
                                                                      std::string_view source = "<yaml>");
[[nodiscard]] SamplingPlannerConfig parse_sampling_planner_config(std::string_view yaml_text,
                                                                  std::string_view source = "<yaml>");
/// Throws std::invalid_argument naming the file when it cannot be read or parsed.
[[nodiscard]] SamplingPlannerConfig load_sampling_planner_config(const std::string& path);
/// The config as a YAML node in the file's layout (round-trips through the parser).
[[nodiscard]] YAML::Node to_yaml(const SamplingPlannerConfig& config);
/// Applies "section.key" -> YAML scalar text overrides (e.g. a method's params: {"sampling.horizon_s": "2.0"}).
[[nodiscard]] SamplingPlannerConfig with_overrides(const SamplingPlannerConfig& config,
                                                   const std::map<std::string, std::string>& overrides,
                                                   std::string_view source = "<overrides>");

}  // namespace uap::planning
