# Weight trial of issue 6 (docs/results.md, "Weight trials on the turns"): corner cutting, lateral 0.02, heading 0.0, curvature 2.0, comparison k_steering_rate 2000.0, k_jerk 10.0.
# Only the keys the trial changes; every other key is the default (packages/uap_refiner/config/refiner.yaml).
refiner:
  weights:
    lateral: 0.02
    heading: 0.0
    curvature: 2.0
  comparison:
    k_jerk: 10.0
    k_steering_rate: 2000.0
