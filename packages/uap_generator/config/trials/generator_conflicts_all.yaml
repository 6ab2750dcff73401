# As generator_conflicts.yaml, with every vehicle that can violate the witness's priority doing so
# (the witness yields at most once per scenario). Every other key: generator.yaml.
generator:
  priority_violation_probability: 1.0
  junction_goal_step_max: 170
