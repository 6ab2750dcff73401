# Harder traffic for the planning comparison: more rare behaviours (hard braking, late cut-ins,
# stop-and-go), denser traffic, more route and speed changes. Every other key: generator.yaml.
generator:
  rare_behaviour_rate: 0.25
  highway_density_veh_per_km: 26.0
  urban_density_veh_per_km: 40.0
  inflow_veh_per_s: 0.4
  lane_choice_probability: 0.5
  speed_change_rate_per_s: 0.1
