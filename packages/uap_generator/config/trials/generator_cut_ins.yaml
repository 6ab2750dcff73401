# Every highway / merge scenario gets a cut-in into the witness's gap where one can happen: from a
# step drawn in [0.5, 2] s on, a car in the next lane 2-8 m ahead of the witness, at a speed within
# 4 m/s of it, changes into its lane in 2 s and brakes with 6 m/s^2 for 2 s from halfway through
# (generator.yaml's gap_cut_in_* keys). The witness follows by IDM; an attempt where it cannot is
# rejected like any other. Every other key: generator.yaml.
generator:
  gap_cut_in_probability: 1.0
