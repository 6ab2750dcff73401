# Methods by name (DESIGN §3): one entry = one row of the paper's tables. `uap run/evaluate --method NAME`.
# Keys of an entry:
#   planner        planner type, resolved through uap_sim's planner registry (`--planner` overrides
#                  it unless planner_fixed is true). Registered today: solution_replay.
#   planner_fixed  true when the method brings its own planner and ignores --planner [false]
#   predictor      predictor type ("none": the planner gets an empty PredictionSet) [none]
#   risk           risk-model type ("none": no RiskModel) [none]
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
