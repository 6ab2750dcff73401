#!/usr/bin/env bash
# Trains the shipped model set (packages/uap_prediction/models/) in the background-friendly order:
# SAU first, then deterministic, the SAU&LAU variants and the ensembles. Resumable: finished
# members are skipped, an interrupted member continues from its last epoch checkpoint.
#   packages/uap_prediction/scripts/train_model_set.sh [UAP_BINARY] [JOBS]
# Data: `uap generate --out out/uap_prediction_data --preset paper --seed 1 --jobs 2` (made here
# when missing). Log: stderr (run it under nohup ... > train.log 2>&1 &).
source "$(dirname "$0")/common.sh"
jobs="${2:-2}"
if [ ! -f "$data/split.json" ]; then
  "$uap" generate --out "$data" --preset paper --seed 1 --jobs "$jobs"
fi
cfg="$here/config/models"
exec "$uap" train --data "$data" --out "$here/models" --jobs "$jobs" \
  --config "$cfg/sau.yaml" --config "$cfg/deterministic.yaml" --config "$cfg/sau_lau.yaml" \
  --config "$cfg/sau_eu.yaml" --config "$cfg/sau_spt.yaml" --config "$cfg/sau_lau_spt.yaml" \
  --config "$cfg/sau_lau_wta.yaml" --config "$cfg/sau_lau_eu.yaml" \
  --config "$cfg/sau_eu_noboot.yaml" --config "$cfg/sau_lau_eu_noboot.yaml"
