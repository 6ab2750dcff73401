# Default parameters of the sampling planner (uap_sampling_planner). Every key is optional; the
# values below are the built-in defaults. Units are in the key names (README "Parameters").
sampling_planner:
  sampling:
    horizon_s: 3.0                  # candidate duration = planning horizon [s]
    dt_s: 0.1                       # step of the planned trajectories [s]; horizon_s must be a multiple
    lateral_offsets: 15             # lateral end offsets, evenly spaced in [lateral_min_m, lateral_max_m]
    lateral_min_m: -3.5             # right-most end offset from the reference path [m]
    lateral_max_m: 3.5              # left-most end offset [m]
    velocity_samples: 14            # end velocities evenly spaced in [v_min, v_max]
    include_current_speed: true     # plus the current speed as one more end velocity
    velocity_range_accel_mps2: 0.0  # a_max of v_min = max(0.01, v - a T), v_max = min(v + a/2 T, v_limit); 0 = vehicle a_max
    low_speed_threshold_mps: 3.0    # below it the lateral profile is planned over s, d(s)
    short_velocity_samples: 0       # goal_directed: velocity keeping reaching its end velocity at short_end_time_s
    short_end_time_s: 1.5           # [s]
    position_targets: 0             # goal_directed: quintic s(t) to points inside the goal area with the goal's speed
    goal_lateral_target: false      # goal_directed: one more lateral end offset, the goal's
    goal_heading_target: false      # one more lateral row: the goal's offset, reached at the goal with a heading inside its orientation interval
    short_lateral_offsets: 0        # goal_directed (4): lateral rows reaching their offset at short_lateral_time_s, evenly spaced in [lateral_min_m, lateral_max_m]
    short_lateral_time_s: 1.5       # [s], in [dt_s, horizon_s]
  emergency:
    enabled: true                   # add the emergency set (braking + accelerating)
    lateral_targets: 8              # lateral targets per set, around the current offset
    lateral_step_m: 0.5             # spacing of those targets [m]
    deceleration_mps2: 0.0          # braking deceleration [m/s^2]; 0 = 0.9 x vehicle a_max
  feasibility:
    max_speed_mps: 0.0              # speed limit [m/s]; 0 = vehicle v_max
    max_lateral_acceleration_mps2: 10.0  # |kappa| v^2 limit [m/s^2]; <= 0 disables
    max_yaw_rate_radps: 0.0         # absolute yaw-rate cap [rad/s]; <= 0 disables (kappa_max v always applies)
    acceleration_tolerance_mps2: 0.05  # slack on the acceleration limits [m/s^2]
    curvature_tolerance_pm: 1.0e-6  # slack on the curvature limit [1/m]
    yaw_rate_tolerance_radps: 0.01  # slack on the yaw-rate limit [rad/s]
    speed_tolerance_mps: 0.001      # slack on 0 <= v <= v_max [m/s]
  checks:
    road_boundary: true             # footprint inside the drivable area at every planned step
    boundary_group_steps: 8         # run of steps tested first by one box enclosing a family of candidates, halved on failure (1 = per step)
    preliminary_collision: true     # Algorithm 2's check through RiskModel::preliminary_check
  cost:
    k_risk: 50.0                    # k_r, weight of C_r (RiskModel::total) [1]
    k_boundary: 50.0                # k_b, weight of C_b (boundary injury probability) [1]
    k_target: 1.0                   # k_t, weight of C_t [1/(m/s)]
    k_global_path: 0.5              # k_g, weight of C_g (mean |d|) [1/m]
    k_goal: 10.0                    # weight of C_goal: while some candidate reaches the goal within the horizon, 1 = misses it, 0.5 k/N = reaches it at state k of N; 0 = off [1]
    boundary_harm_c: -4.591         # ignore-angle logistic intercept [1]
    boundary_harm_k: 0.185          # ignore-angle logistic slope [1/(m/s)]
    preferred_speed_mps: 13.9       # desired speed max(current, this) where the goal window allows [m/s]
    goal_braking_mps2: 2.0          # deceleration of the approach curves to the goal's exit / velocity [m/s^2]
    goal_position_margin_m: 0.5     # the centre aims this far inside the goal area's arc-length range [m]
    goal_velocity_lookahead_s: 3.0  # within this many seconds of the entry the goal velocity interval applies [s]
    desired_speed: window_middle    # window_middle (round 1: area middle at window middle) or arrive_in_window (goal_directed)
    goal_lateral_lead_m: 30.0       # C_g aims at a goal beside the path from max(lead_m, lead_s * v) before it [m]
    goal_lateral_lead_s: 4.0        # [s]
    goal_lateral_margin_m: 0.5      # keep d = 0 when it is this far inside the goal's lateral range, else aim at its middle [m]
    no_goal_speed_mps: 13.9         # desired speed without a goal time window [m/s]
  selection:
    min_passing_tier: collision_check_failed  # worst tier the normal selection may pick (valid | collision_check_failed | off_road)
    fallback_by_risk: false         # in a tier below valid: the least k_r C_r + k_b C_b first, then the total cost
    emergency_in_primary: false     # let emergency candidates compete by cost with the primary ones
    lazy_risk: true                 # C_r only for candidates whose other terms can still win (same selection; skipped ones carry NaN)
  output:
    candidates: true                # copy every candidate into PlanResult::candidates
