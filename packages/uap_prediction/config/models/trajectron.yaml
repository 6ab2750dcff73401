# Trajectron++-style CVAE baseline (issue 24): 8 latent values, the 4 likeliest predicted; ELBO with annealed KL and the InfoVAE term. Keys: README.md.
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
  sigma_floor_m: 0.05
  leaky_slope: 0.1
  features:
    history_steps: 30
    future_steps: 30
    grid_lon: 13
    grid_lat: 3
    grid_cell_m: 6.0
    map_px: 32
    map_res_m: 1.5
    map_ahead_m: 36.0
    position_scale_m: 10.0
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
  learning_rate: 0.003
  grad_clip_norm: 10
  kl_anneal_epochs: 2
  mutual_information_weight: 1.0
  seed: 1
ensemble:
  members: 1
  resample: shuffle
