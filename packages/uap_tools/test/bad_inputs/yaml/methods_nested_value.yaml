# A parameter that is a list, where only scalars are allowed.
methods:
  cv:
    planner: sampling
    predictor: cv
    risk: sau
    lattice: [paper, goal_directed]
