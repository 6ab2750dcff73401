# Every turning vehicle whose connector conflicts with the witness's keeps its speed to its stop line
# and turns across the witness's path (the witness yields at most once per scenario), with the
# junction goal allowed up to step 170 (the witness waits). Every other key: generator.yaml.
generator:
  turn_across_probability: 1.0
  junction_goal_step_max: 170
