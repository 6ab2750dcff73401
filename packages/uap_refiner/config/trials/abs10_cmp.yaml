# Weight trial of issue 6: smooth |steering rate| 10.0, steering_rate 20.0, comparison k_steering_rate 2000.0, k_jerk 10.0.
# Only the keys the trial changes; every other key is the default (packages/uap_refiner/config/refiner.yaml).
refiner:
  weights:
    steering_rate_abs: 10.0
  comparison:
    k_jerk: 10.0
    k_steering_rate: 2000.0
