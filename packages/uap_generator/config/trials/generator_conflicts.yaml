# Junction traffic that does not always give way (issue 20, item 1, in progress): a vehicle whose
# connector conflicts with the witness's takes the junction anyway, half of them, late (when the
# witness can just stop), and the witness yields once. The goal may lie later (the witness waits).
# Every other key: generator.yaml.
generator:
  priority_violation_probability: 0.5
  junction_goal_step_max: 170
