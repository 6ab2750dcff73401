// RefinerConfig: every parameter of the Ipopt trajectory refiner (defaults here, documented in
// config/refiner.yaml and the README) and its YAML loading.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

namespace uap::refiner {

/// Weights of the NLP's cost (all per planned step; see the README's "Design").
struct RefinerWeights {
  double speed = 0.1;            ///< (v_k - v_des)^2 per step, keeps every speed anchored [1/(m/s)^2]
  double mean_speed = 10.0;      ///< (mean_k v_k - v_des)^2 once, the smooth mirror of C_t [1/(m/s)^2]
  double lateral = 0.2;          ///< (d_k - d_target)^2, offset from C_g's lateral target [1/m^2]
  double heading = 2.0;          ///< (yaw_k - reference heading)^2, damps the receding-horizon weave [1/rad^2]
  double jerk = 0.5;             ///< ((a_k - a_{k-1}) / dt)^2 [1/(m/s^3)^2]
  double steering_rate = 20.0;   ///< (L (kappa_k - kappa_{k-1}) / dt)^2 ~ steering rate^2 [1/(rad/s)^2]
  /// sqrt(r_k^2 + eps^2) - eps, r_k = L (kappa_k - kappa_{k-1}) / dt: a smooth |steering rate|, the
  /// measure the evaluation reports (total variation); the square above leaves small weaves cheap
  double steering_rate_abs = 0.0;       ///< [1/(rad/s)]
  double steering_rate_abs_eps = 0.01;  ///< eps of the smooth |.| [rad/s], > 0
  double acceleration = 0.01;    ///< a_k^2, keeps the inputs well-posed [1/(m/s^2)^2]
  double curvature = 0.0;        ///< (L kappa_k)^2 [1]
  double risk = 200.0;           ///< weight of the Gaussian risk potential [1]
};

/// The smooth risk term: for every obstacle, member m, mode k and step t,
/// w[m][k] / M * h * exp(-1/2 r^T (Sigma + s^2 I)^-1 r), r = ego position - mean.
struct RiskTermConfig {
  bool enabled = true;
  double inflation_m = 1.5;        ///< s, added isotropically to Sigma (ego and obstacle extent) [m]
  // harm_c / harm_k are uap_risk's ignore-angle coefficients (occupant_injury with
  // HarmModel::ignore_angle), copied because no planner may depend on uap_risk (DESIGN §3);
  // test_problem checks the two against each other. harm_min is the refiner's own (uap_risk has no floor).
  double harm_c = -4.591;          ///< logistic intercept of the harm estimate (ignore-angle model)
  double harm_k = 0.185;           ///< logistic slope of the harm estimate [1/(m/s)]
  double harm_min = 0.05;          ///< floor of the harm estimate (slow / static encounters still repel)
  double cutoff_m = 10.0;          ///< terms whose mean is farther than this from the warm start are dropped [m]
};

/// How the refined planner compares the refined and the sampled trajectory: eq. 4 of the sampling
/// planner plus these comfort terms (the NLP trades eq. 4 against comfort, so the comparison must
/// count comfort too, or a smoother trajectory always loses).
struct ComparisonConfig {
  double k_jerk = 1.0;            ///< weight of the mean |jerk| over the plan [1/(m/s^3)]
  double k_steering_rate = 50.0;  ///< weight of the mean |steering rate| over the plan [1/(rad/s)]
};

struct RefinerConfig {
  int horizon_steps = 30;            ///< N, planned steps (states 0..N)
  double dt_s = 0.1;                 ///< step of the planned trajectory [s]
  double corridor_half_width_m = 3.5;   ///< lateral corridor |d| <= this along the reference path [m]
  bool corridor_include_warm_start = true;  ///< widen the corridor where the warm start lies outside it
  /// Corridor from the drivable area: from each warm-start state, probe sideways along the
  /// reference normal until the ego footprint leaves PlanningContext::drivable (at most
  /// corridor_half_width_m from the reference); falls back to the fixed half-width without one.
  bool corridor_from_drivable_area = true;
  double corridor_probe_step_m = 0.2;   ///< probe spacing [m]
  double corridor_margin_m = 0.1;       ///< kept inside the last probe that fits [m]
  double max_lateral_acceleration_mps2 = 10.0;  ///< |kappa| v^2 limit; <= 0 disables
  double max_speed_mps = 0.0;        ///< speed limit; 0 = the vehicle's v_max [m/s]
  RefinerWeights weights;
  RiskTermConfig risk;
  ComparisonConfig comparison;
  /// Ipopt options file (third_party_configs/ipopt/ipopt.opt); empty = built-in defaults that
  /// match that file. A relative path is taken relative to the working directory.
  std::string ipopt_options_file;
  int max_iter = 0;                  ///< Ipopt max_iter; 0 = the options file's (or built-in 40)
  double max_cpu_time_s = 0.0;       ///< Ipopt max_cpu_time [s]; 0 = the options file's (or built-in 0.15)
  /// Start each solve from the previous cycle's solution shifted by one step (primal, bound
  /// multipliers and constraint multipliers; Ipopt's warm_start_init_point) when the previous solve
  /// was accepted one step earlier with the same N; otherwise from the sampled trajectory.
  bool warm_start_previous = true;
  double warm_start_mu_init = 1e-3;  ///< mu_init of a warm-started solve (Ipopt's default 0.1 undoes the start)
};

/// Reads the keys present in `node` over the defaults; throws std::invalid_argument naming the key
/// on an unknown key or a bad value.
[[nodiscard]] RefinerConfig refiner_config_from_yaml(const YAML::Node& node);
/// Loads a YAML file (the `refiner:` section when present, else the document root); throws
/// std::invalid_argument naming the file.
[[nodiscard]] RefinerConfig load_refiner_config(const std::string& path);

}  // namespace uap::refiner
