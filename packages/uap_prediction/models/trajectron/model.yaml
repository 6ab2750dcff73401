name: trajectron
network:
  head: cvae
  modes: 8
  output_modes: 4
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
  strategy: elbo
  mse_epochs: 0
  nll_epochs: 10
  batch_size: 128
  learning_rate: 0.0030000000000000001
  grad_clip_norm: 10
  kl_anneal_epochs: 2
  mutual_information_weight: 1
  seed: 1
ensemble:
  members: 1
  resample: shuffle
members: [member_00]
produced_by:
  command: uap train --config packages/uap_prediction/config/models/trajectron.yaml --quiet
  config: packages/uap_prediction/config/models/trajectron.yaml
  data: out/uap_prediction_data
  generator_seed: 1
  generator_command: uap generate --out out/uap_prediction_data --preset paper --seed 1 --jobs 2
calibration:
  sigma_scale: 0.84999999999999998
  fitted_on: out/uap_prediction_data:validation
  validation_inside_1sigma: 0.41398348444825206
  validation_inside_2sigma: 0.83125104114609361
  command: uap calibrate --model packages/uap_prediction/models/trajectron --scenarios out/uap_prediction_data:validation --quiet
