# Weight trial of issue 6 (docs/results.md, "Weight trials on the turns"): the defaults with one change; scripts/weight_trials.sh.
# Only the keys the trial changes; every other key is the default (packages/uap_refiner/config/refiner.yaml).
refiner:
  weights:
    lateral: 0.05
    heading: 0.5
