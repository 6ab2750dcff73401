# A method whose predictor type does not exist.
methods:
  cv:
    planner: sampling
    predictor: constant_velocity_typo
    risk: sau
