#!/usr/bin/env bash
# Table 1 for CV and every shipped model on the generated test split and on the shared real
# scenarios; saves each model's rows to models/<name>/metrics/{generated_test,real}.json and prints
# the tables (two processes: the ensembles of SAU&LAU are the expensive part).
#   packages/uap_prediction/scripts/eval_model_set.sh [UAP_BINARY] [DATA] [REAL]
source "$(dirname "$0")/common.sh"
data="${2:-$data}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
real="${3:-$here/../../../shared/scenarios/commonroad}"
m="$here/models"
a="$m/sau,$m/deterministic,$m/sau_spt,$m/sau_lau,$m/sau_lau_spt,$m/sau_lau_wta,$m/sau_eu,$m/sau_eu_noboot"
b="$m/sau_lau_eu,$m/sau_lau_eu_noboot"
run() {  # label scenarios extra-args
  "$uap" eval-prediction --quiet --model "$a" --scenarios "$2" --save "$1" $3 > "$tmp/uap_eval_$1_a.txt" &
  "$uap" eval-prediction --quiet --no-cv --model "$b" --scenarios "$2" --save "$1" $3 > "$tmp/uap_eval_$1_b.txt"
  wait
  echo "== $1 ($2 $3)"
  cat "$tmp/uap_eval_$1_a.txt"
  sed -n '3,4p' "$tmp/uap_eval_$1_b.txt"
}
run generated_test "$data:test" "--stride 20"
run real "$real" "--stride 10 --max-samples-per-scenario 200"
