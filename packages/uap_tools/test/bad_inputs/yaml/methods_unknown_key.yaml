# A misspelt key: `risc` instead of `risk`.
methods:
  cv:
    planner: sampling
    predictor: cv
    risc: sau
