# As generator_turns_across.yaml, and in every junction scenario a turning vehicle is placed on an
# approach whose turn conflicts with the witness's connector, timed to reach its stop line about
# when the witness reaches its own. Every other key: generator.yaml.
generator:
  turn_across_probability: 1.0
  turn_across_place_probability: 1.0
  junction_goal_step_max: 170
