# Weight trial of issue 6: corner cutting with the smooth |steering rate|: lateral 0.02, heading 0, curvature 10, steering_rate_abs 10, comparison k_steering_rate 2000, k_jerk 10.
# Only the keys the trial changes; every other key is the default (packages/uap_refiner/config/refiner.yaml).
refiner:
  weights:
    lateral: 0.02
    heading: 0.0
    steering_rate_abs: 10.0
    curvature: 10.0
  comparison:
    k_jerk: 10.0
    k_steering_rate: 2000.0
