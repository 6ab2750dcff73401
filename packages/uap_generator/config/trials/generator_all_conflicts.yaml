# Every conflict kind that separates the methods, at once: cut-ins into the witness's gap on
# highways and merges, turns across the witness's path at junctions (drawn and placed), with the
# junction goal allowed up to step 170 (the witness waits). Every other key: generator.yaml.
generator:
  gap_cut_in_probability: 1.0
  turn_across_probability: 1.0
  turn_across_place_probability: 1.0
  junction_goal_step_max: 170
