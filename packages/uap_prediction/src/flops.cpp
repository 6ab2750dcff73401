// FLOP count of the network from its layer shapes (the same shapes WaleNetImpl builds).
#include "uap_prediction/flops.hpp"

namespace uap::prediction {

namespace {
/// Linear(in -> out) over `rows` rows: the product with its bias as multiply-adds.
FlopCount linear(double rows, double in, double out) { return {2.0 * rows * in * out, 0.0}; }
/// Conv with `cin` x `kernel` inputs per output value, `cout` channels, `outputs` positions.
FlopCount conv(double cin, double kernel, double cout, double outputs) { return {2.0 * cin * kernel * cout * outputs, 0.0}; }
FlopCount elementwise(double n) { return {0.0, n}; }
/// One GRU step of hidden size h, input projection done elsewhere: W_hh h + b, then the gates
/// (r, z: add + sigmoid; n: r * gh_n + gi_n, tanh; h' = (1 - z) n + z h: 4).
FlopCount gru_step(double h) { return FlopCount{2.0 * h * 3.0 * h, 0.0} += elementwise(11.0 * h); }
}  // namespace

FlopCount NetworkFlops::per_obstacle(int neighbours) const {
  FlopCount f = (1.0 + neighbours) * encoder_per_history;
  f += social;
  f += map;
  f += context;
  f += static_cast<double>(modes) * decoder_per_mode;
  return f;
}

NetworkFlops network_flops(const NetworkConfig& c) {
  const FeatureConfig& fc = c.features;
  const double H = fc.history_steps, T = fc.future_steps, K = c.modes;
  const double E = c.embedding, He = c.encoder, Hd = c.decoder;
  NetworkFlops n;
  n.modes = c.modes;

  n.encoder_per_history = linear(H, fc.history_channels(), E);
  n.encoder_per_history += elementwise(H * E);         // leaky ReLU
  n.encoder_per_history += linear(H, E, 3 * He);       // input projection of every step
  n.encoder_per_history += H * gru_step(He);

  const int lon1 = fc.grid_lon - 2, lon2 = lon1 - 2, lat = fc.grid_lat - 2;  // valid 3x3, then 3x1
  const int pooled = lon2 / 2 + 1;                                             // max-pool (2, 1), stride 2, pad 1
  n.social = conv(He, 9, c.social_channels, lon1 * lat);
  n.social += elementwise(c.social_channels * lon1 * lat);  // leaky ReLU
  n.social += conv(c.social_channels, 3, c.social_out, lon2 * lat);
  n.social += elementwise(c.social_out * lon2 * lat + c.social_out * pooled * lat);  // leaky ReLU, max-pool

  const double P = fc.map_px, C1 = c.map_channels, C2 = 2.0 * c.map_channels;
  n.map = conv(1, 9, C1, P * P);
  n.map += elementwise(C1 * P * P + 3.0 * C1 * P * P / 4);  // leaky ReLU, 2x2 max-pool (3 max per output)
  n.map += conv(C1, 9, C2, P * P / 4);
  n.map += elementwise(C2 * P * P / 4 + 3.0 * C2 * P * P / 16);
  n.map += conv(C2, 9, C2, P * P / 16);
  n.map += elementwise(C2 * P * P / 16 + 3.0 * C2 * P * P / 64);
  n.map += linear(1, C2 * (P / 8) * (P / 8), c.map_features);
  n.map += elementwise(c.map_features);

  const double context = c.dynamics + c.social_out * pooled * lat + c.map_features;
  n.context = linear(1, He, c.dynamics);
  n.context += elementwise(c.dynamics);
  if (c.modes > 1) {
    n.context += linear(1, context, K);
    n.context += elementwise(3.0 * K);  // log-softmax: max, exp, sum
  }

  const double out = c.output_dims();
  n.decoder_per_mode = linear(1, context + K, 3 * Hd);  // the repeated input: projected once
  n.decoder_per_mode += T * gru_step(Hd);
  n.decoder_per_mode += linear(T, Hd, out);
  // Head: mu = (CV + y) * scale (2 x 2 per step); sigma = floor + exp (2 x 2), rho = tanh * scale (2).
  n.decoder_per_mode += elementwise(T * (out == 5 ? 10.0 : 4.0));
  return n;
}

FlopCount ensemble_flops(const NetworkConfig& config, int members, std::span<const int> neighbours) {
  const NetworkFlops n = network_flops(config);
  FlopCount f;
  for (const int nb : neighbours) f += n.per_obstacle(nb);
  return static_cast<double>(members) * f;
}

}  // namespace uap::prediction
