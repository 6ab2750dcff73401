# Perception presets of the closed loop (the paper's Table 7). `uap run/evaluate --perception NAME`.
# Fields of a preset (missing fields take the default in brackets):
#   sensor_range_m       [m]     obstacles whose centre is farther than this from the ego's centre are
#                                not seen; 0 = unlimited [0]
#   occlusion            bool    line-of-sight occlusion: an obstacle is seen only when at least
#                                min_visible_corners of its footprint corners can be reached from the
#                                ego's centre by a segment that crosses no other obstacle's footprint
#                                (dynamic and static obstacles occlude) [false]
#   min_visible_corners  count   1..4 [1]
#   noise_sigma_m        [m]     σ of the zero-mean Gaussian noise added to the observed x and y,
#                                independently per axis and step [0]
#   seed                 integer noise seed; mixed with each scenario's benchmark id [1]
#   history_steps        steps   length of the observed history given to the predictor, incl. the
#                                current step (3.0 s at dt = 0.1 s) [30]
presets:
  ideal:
    sensor_range_m: 0
    occlusion: false
    noise_sigma_m: 0.0
  occlusion:
    sensor_range_m: 80
    occlusion: true
    min_visible_corners: 1
    noise_sigma_m: 0.0
  noise_0.01:
    noise_sigma_m: 0.01
  noise_0.1:
    noise_sigma_m: 0.1
  noise_0.2:
    noise_sigma_m: 0.2
  occlusion_noise_0.2:
    sensor_range_m: 80
    occlusion: true
    min_visible_corners: 1
    noise_sigma_m: 0.2
