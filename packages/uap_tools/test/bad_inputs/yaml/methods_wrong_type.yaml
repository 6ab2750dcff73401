# planner_fixed must be a bool.
methods:
  cv:
    planner: sampling
    planner_fixed: maybe
    predictor: cv
    risk: sau
