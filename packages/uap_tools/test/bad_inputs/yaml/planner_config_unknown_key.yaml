# A sampling planner config with a misspelt key.
sampling_planner:
  horizon_ss: 3.0
