# Methods by name (DESIGN §3): one entry = one row of the paper's tables. `uap run/evaluate --method NAME`.
# Keys of an entry:
#   planner        planner type, resolved through uap_sim's planner registry (`--planner` overrides
#                  it unless planner_fixed is true). Registered: sampling, solution_replay.
#   planner_fixed  true when the method brings its own planner and ignores --planner [false]
#   predictor      predictor type: none (an empty PredictionSet), cv, oracle [none]
#   risk           risk-model type: none, or a uap_risk model name (sau, deterministic, ground_truth,
#                  wR, mlR, maxR, calib, calib_sau, eu_only, avgR, eu_maxR, comprehensive_<ale>_<epi>) [none]
#   planner_config / risk_config   YAML files (relative to the repository root) replacing the
#                  packages' defaults (packages/uap_sampling_planner/config, packages/uap_risk/config)
#   oracle_variance_m2   the oracle's fixed variance per axis [0.01]
#   description    free text
# Any other scalar key is passed to the factories as a parameter.
methods:
  witness:
    planner: solution_replay
    planner_fixed: true
    predictor: none
    risk: none
    description: >-
      Replays the witness ego's trajectory from the CommonRoad solution file written beside a
      generated scenario (<id>.solution.xml). Generated scenarios only; the upper bound that checks
      the generator, the goal check and the collision check together (SR = 1 by construction).
  cv:
    planner: sampling
    predictor: cv
    risk: sau
    description: >-
      The paper's CV row: constant-velocity prediction with the fixed covariance diag(0.1, 0.1) m^2
      (deterministic, DESIGN §3), SAU risk (eq. 5), the sampling planner (Algorithm 2).
  oracle:
    planner: sampling
    predictor: oracle
    risk: sau
    description: >-
      Not in the paper: the obstacles' true futures (from the recording) with a small covariance
      diag(0.01, 0.01) m^2, SAU risk, the sampling planner. An upper bound that isolates planner
      failures from prediction failures.
