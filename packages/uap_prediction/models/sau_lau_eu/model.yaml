name: sau_lau_eu
network:
  head: lau
  modes: 4
  embedding: 16
  encoder: 32
  dynamics: 16
  social_channels: 32
  social_out: 8
  map_channels: 8
  map_features: 32
  decoder: 48
  sigma_floor_m: 0.050000000000000003
  leaky_slope: 0.10000000000000001
  features:
    history_steps: 30
    future_steps: 30
    grid_lon: 13
    grid_lat: 3
    grid_cell_m: 6
    map_px: 32
    map_res_m: 1.5
    map_ahead_m: 36
    position_scale_m: 10
data:
  scenarios: out/uap_prediction_data
  generator_seed: 1
  generator_command: uap generate --out out/uap_prediction_data --preset paper --seed 1 --jobs 2
  hold_out_rare: false
  train:
    stride_steps: 10
    min_history_steps: 5
    min_future_steps: 10
    max_samples: 14000
  validation:
    stride_steps: 20
    min_history_steps: 5
    min_future_steps: 10
    max_samples: 2000
training:
  strategy: two_phase
  mse_epochs: 6
  nll_epochs: 4
  batch_size: 128
  learning_rate: 0.0030000000000000001
  grad_clip_norm: 10
  seed: 1
ensemble:
  members: 10
  resample: bootstrap
members: [member_00, member_01, member_02, member_03, member_04, member_05, member_06, member_07, member_08, member_09]
produced_by:
  command: uap train --data /tmp/uap_prediction_data --out /work/main/packages/uap_prediction/models --jobs 2 --config /work/main/packages/uap_prediction/config/models/sau.yaml --config /work/main/packages/uap_prediction/config/models/deterministic.yaml --config /work/main/packages/uap_prediction/config/models/sau_lau.yaml --config /work/main/packages/uap_prediction/config/models/sau_eu.yaml --config /work/main/packages/uap_prediction/config/models/sau_spt.yaml --config /work/main/packages/uap_prediction/config/models/sau_lau_spt.yaml --config /work/main/packages/uap_prediction/config/models/sau_lau_wta.yaml --config /work/main/packages/uap_prediction/config/models/sau_lau_eu.yaml --config /work/main/packages/uap_prediction/config/models/sau_eu_noboot.yaml --config /work/main/packages/uap_prediction/config/models/sau_lau_eu_noboot.yaml
  config: /work/main/packages/uap_prediction/config/models/sau_lau_eu.yaml
  data: /tmp/uap_prediction_data
  generator_seed: 1
  generator_command: uap generate --out out/uap_prediction_data --preset paper --seed 1 --jobs 2
calibration:
  sigma_scale: 0.55000000000000004
  fitted_on: /tmp/uap_prediction_data:validation
  validation_inside_1sigma: 0.4369648509078794
  validation_inside_2sigma: 0.81193450893600816
  command: uap calibrate --model packages/uap_prediction/models/sau,packages/uap_prediction/models/sau_spt,packages/uap_prediction/models/sau_lau,packages/uap_prediction/models/sau_lau_spt,packages/uap_prediction/models/sau_lau_wta,packages/uap_prediction/models/sau_eu,packages/uap_prediction/models/sau_eu_noboot,packages/uap_prediction/models/sau_lau_eu,packages/uap_prediction/models/sau_lau_eu_noboot --scenarios /tmp/uap_prediction_data:validation --quiet
