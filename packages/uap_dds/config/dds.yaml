# Deadlines and timeouts of the DDS closed-loop nodes (uap_dds), in seconds. Pass with
# `--config FILE` to a node or to `uap dds-run`; single keys can be overridden on the command line.
# The defaults are generous so that a loaded machine never turns a slow cycle into a fault: the DDS
# loop then gives exactly the in-process loop's result. Lower them to emulate real-time deadlines.
timeouts:
  # every node: the peers it talks to must have matched within this (discovery is 5-200 ms on loopback)
  startup_s: 20.0
  # planner: wait this long for the prediction of the current cycle; after it, plan with the last
  # prediction received (PredictionSet::age_s set) and count the cycle as aged
  prediction_deadline_s: 5.0
  # simulator: wait this long for the trajectory of the current cycle; after it, apply emergency
  # braking (maximum deceleration along the current heading) and count the cycle
  trajectory_deadline_s: 20.0
  # prediction / planner: wait this long for the next observation before giving up (the simulator
  # died); a simulator whose participant left is noticed sooner, within the 3 s participant lease
  idle_s: 60.0
