# Parameters of the Ipopt trajectory refiner (uap_refiner). Every key is optional; the values
# below are the defaults (include/uap_refiner/config.hpp). Units in the key names or comments.
refiner:
  horizon_steps: 30                    # N, planned steps; states 0..N
  dt_s: 0.1                            # step of the planned trajectory [s]
  corridor_half_width_m: 3.5           # road corridor |d| <= this along the reference path [m]
  corridor_include_warm_start: true    # widen the corridor (+0.1 m) where the warm start lies outside it
  corridor_from_drivable_area: true    # probe the corridor sideways in the drivable area (else the fixed half-width)
  corridor_probe_step_m: 0.2           # probe spacing [m]
  corridor_margin_m: 0.1               # kept inside the last probe where the footprint fits [m]
  max_lateral_acceleration_mps2: 10.0  # |kappa| v^2 limit [m/s^2]; <= 0 disables
  max_speed_mps: 0.0                   # speed limit [m/s]; 0 = the vehicle's v_max
  # Ipopt options file, e.g. third_party_configs/ipopt/ipopt.opt (relative to the working
  # directory); "" = built-in values identical to that file
  ipopt_options_file: ""
  max_iter: 0                          # Ipopt max_iter; 0 = the options file's (built-in 40)
  max_cpu_time_s: 0.0                  # Ipopt max_cpu_time [s]; 0 = the options file's (built-in 0.15)
  warm_start_previous: true            # start from the previous cycle's solution shifted one step (primal + dual)
  warm_start_mu_init: 0.001            # Ipopt mu_init of such a warm-started solve
  weights:                             # cost weights, summed over the planned steps
    speed: 0.1                         # (v_k - v_des)^2 per step [1/(m/s)^2]
    mean_speed: 10.0                   # (mean_k v_k - v_des)^2, the smooth mirror of C_t [1/(m/s)^2]
    lateral: 0.2                       # (d_k - d_target)^2, offset from C_g's lateral target [1/m^2]
    heading: 2.0                       # (yaw_k - reference heading)^2, damps the receding-horizon weave [1/rad^2]
    jerk: 0.5                          # ((a_k - a_{k-1}) / dt)^2 [1/(m/s^3)^2]
    steering_rate: 20.0                # (L (kappa_k - kappa_{k-1}) / dt)^2, ~ steering rate^2 [1/(rad/s)^2]
    steering_rate_abs: 0.0             # sqrt(r_k^2 + eps^2) - eps, r_k = L (kappa_k - kappa_{k-1}) / dt: smooth |steering rate| [1/(rad/s)]
    steering_rate_abs_eps: 0.01        # eps of that smooth |.| [rad/s], > 0
    acceleration: 0.01                 # a_k^2 [1/(m/s^2)^2]
    curvature: 0.0                     # (L kappa_k)^2 [1]
    risk: 200.0                        # weight of the Gaussian risk potential [1]
  risk:                                # w[m][k]/M * h * exp(-1/2 r^T (Sigma + s^2 I)^-1 r) per obstacle, member, mode, step
    enabled: true
    inflation_m: 1.5                   # s, isotropic spread added to Sigma for the vehicles' extent [m]
    harm_c: -4.591                     # harm estimate h = max(harm_min, logistic(harm_c + harm_k * |dv|)), uap_risk's ignore-angle model
    harm_k: 0.185                      # [1/(m/s)]; dv = ego velocity - obstacle velocity (warm start)
    harm_min: 0.05                     # floor of h (uap_risk has none)
    cutoff_m: 10.0                     # drop terms whose mean is farther from the warm start [m]
  comparison:                          # refined vs sampled: eq. 4 + these comfort terms, the lower wins
    k_jerk: 1.0                        # per mean |jerk| over the plan [1/(m/s^3)]
    k_steering_rate: 50.0              # per mean |steering rate| over the plan [1/(rad/s)]
