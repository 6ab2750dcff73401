#!/usr/bin/env bash
# Issue 6's refiner weight trials on turning scenarios: the first 15 intersections and the first 15
# T-junctions of `uap generate --count 200 --seed 2026`, CV with the sampling planner, the refined
# planner with the default weights and one variant each (scenarios/experiments/refiner_trials.yaml),
# then SR, mean |steering rate|, mean |jerk| and the fallback rate per method.
#   packages/uap_refiner/scripts/weight_trials.sh [OUT]   (run from the repository root, uap on PATH)
set -euo pipefail
out="${1:-out/refiner_trials}"
[ -f "$out/scenarios/split.json" ] || uap generate --out "$out/scenarios" --count 200 --seed 2026 --jobs 2 > /dev/null
{ ls "$out/scenarios" | grep -v solution | grep '^ZAM_UAPIntersection' | head -15
  ls "$out/scenarios" | grep -v solution | grep '^ZAM_UAPTJunction' | head -15; } | sed "s|^|$(pwd)/$out/scenarios/|" > "$out/turns.txt"
methods=$(grep -o '^  cv_[a-z0-9_.]*' scenarios/experiments/refiner_trials.yaml | tr -d ' ')
for m in $methods; do
  [ -f "$out/$m/results.csv" ] || uap evaluate --scenarios "$out/turns.txt" --method "$m" \
    --methods scenarios/experiments/refiner_trials.yaml --jobs 2 --out "$out/$m" --quiet > /dev/null
done
python3 - "$out" $methods <<'PY'
import csv, sys
out = sys.argv[1]
print("| method | n | SR | mean |steering rate| | mean |jerk| | fallback rate |")
print("|---|---|---|---|---|---|")
for m in sys.argv[2:]:
    rows = list(csv.DictReader(open(f"{out}/{m}/results.csv")))
    n = len(rows)
    steps = sum(int(r["steps"]) for r in rows)
    print(f"| {m} | {n} | {sum(r['outcome'] == 'success' for r in rows) / n:.3f} | "
          f"{sum(float(r['mean_abs_steering_rate_radps']) for r in rows) / n:.5f} | "
          f"{sum(float(r['mean_abs_jerk_mps3']) for r in rows) / n:.3f} | "
          f"{sum(int(r['fallback_steps']) for r in rows) / max(1, steps):.3f} |")
PY
