# Weight trial of issue 6: smooth |steering rate| 2.0, steering_rate 20.0, comparison k_steering_rate 50.0, k_jerk 1.0.
# Only the keys the trial changes; every other key is the default (packages/uap_refiner/config/refiner.yaml).
refiner:
  weights:
    steering_rate_abs: 2.0
