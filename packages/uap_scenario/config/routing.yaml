# Default routing parameters of uap_scenario (RoutingOptions in include/uap_scenario/routing.hpp).
# The C++ defaults are these values; a caller that reads this file (uap_sim / uap_tools) fills
# RoutingOptions from it. Every key is documented in packages/uap_scenario/README.md.
routing:
  lane_change_penalty_m: 30.0      # cost of one lane change, added to the route length [m]
  start_snap_radius_m: 2.0         # start off every lanelet: use the nearest one within this [m]
  max_chain_length_m: 5000.0       # time-only goal: stop extending a successor chain here [m]
  max_chain_expansions: 20000      # time-only goal: search budget of the longest-chain DFS [expansions]
  shared_bound_tolerance_m: 0.05   # lanelets sharing a bound (end points this close) without a declared
                                   # adjacency count as same-direction neighbours; 0 turns it off [m]
