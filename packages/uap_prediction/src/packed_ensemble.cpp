// The batched ensemble pass (see packed_ensemble.hpp): the same equations as WaleNetImpl, all
// members at once.
#include "packed_ensemble.hpp"

#include "gru_gates.hpp"

#include <array>

namespace uap::prediction {

namespace {

constexpr double kRhoScale = 0.99999;  // as WaleNetImpl::head

torch::Tensor param(const torch::nn::Module& m, const std::string& name) {
  for (const auto& p : m.named_parameters()) {
    if (p.key() == name) return p.value();
  }
  throw std::invalid_argument("PackedEnsemble: no parameter '" + name + "'");
}

/// Stacks f(member) over members into one contiguous tensor (dim 0 = member, or concatenated).
template <class F>
torch::Tensor stack(const std::vector<PredictionNetwork>& members, F f, bool concatenate = false) {
  std::vector<torch::Tensor> parts;
  parts.reserve(members.size());
  for (const auto& m : members) parts.push_back(f(*m.impl().net));
  return (concatenate ? torch::cat(parts, 0) : torch::stack(parts, 0)).contiguous();
}

/// A GRU's biases folded: the input bias b_ih + (b_hr, b_hz, 0) [1, 3H] (r and z need only the sum)
/// and b_hn [H] (it stays inside r * (W_hn h + b_hn)).
std::pair<torch::Tensor, torch::Tensor> folded_biases(const torch::Tensor& b_ih, const torch::Tensor& b_hh, std::int64_t h) {
  torch::Tensor bi = b_ih.clone();
  bi.narrow(0, 0, 2 * h).add_(b_hh.narrow(0, 0, 2 * h));
  return {bi.unsqueeze(0), b_hh.narrow(0, 2 * h, h)};
}

/// Runs `steps` GRU steps over [M, rows, H] states. `gi(t)`: step t's input projection with the
/// folded biases ([M, rows, 3H], rows contiguous); `b_hn`: [M, H]; step t's state is written to
/// `state(t)` (rows contiguous); `h0` is the initial state. Per step: one batched product W_hh h,
/// then the gates in one pass (gru_gates).
template <class Gi, class State>
void run_gru(const torch::Tensor& whh, const torch::Tensor& b_hn, std::int64_t steps, const torch::Tensor& h0, Gi gi,
             State state) {
  const std::int64_t M = h0.size(0), rows = h0.size(1), H = h0.size(2);
  torch::Tensor g = torch::empty({M, rows, 3 * H});
  torch::Tensor h = h0;
  const float* bn = b_hn.data_ptr<float>();
  for (std::int64_t t = 0; t < steps; ++t) {
    torch::bmm_out(g, h, whh);
    const torch::Tensor in = gi(t);
    torch::Tensor next = state(t);
    for (std::int64_t m = 0; m < M; ++m) {
      gru_gates(g.data_ptr<float>() + m * g.stride(0), g.stride(1), in.data_ptr<float>() + m * in.stride(0), in.stride(1),
                bn + m * H, h.data_ptr<float>() + m * h.stride(0), next.data_ptr<float>() + m * next.stride(0), rows, H);
    }
    h = next;
  }
}

/// Stride-1 convolution of `groups` members with `pad` zeros around.
torch::Tensor conv(const torch::Tensor& x, const torch::Tensor& w, const torch::Tensor& b, std::int64_t pad,
                   std::int64_t groups) {
  const std::array<std::int64_t, 2> stride{1, 1}, padding{pad, pad}, dilation{1, 1};
  return torch::conv2d(x, w, b, stride, padding, dilation, groups);
}

}  // namespace

PackedEnsemble::PackedEnsemble(const std::vector<PredictionNetwork>& members) {
  if (members.empty()) throw std::invalid_argument("PackedEnsemble: needs at least one member");
  cfg_ = members.front().config();
  for (const auto& m : members) {
    const NetworkConfig& c = m.config();
    if (c.features.fingerprint() != cfg_.features.fingerprint() || c.decoder != cfg_.decoder || c.modes != cfg_.modes ||
        c.head != cfg_.head || c.embedding != cfg_.embedding || c.encoder != cfg_.encoder ||
        c.dynamics != cfg_.dynamics || c.social_channels != cfg_.social_channels || c.social_out != cfg_.social_out ||
        c.map_channels != cfg_.map_channels || c.map_features != cfg_.map_features ||
        c.sigma_floor_m != cfg_.sigma_floor_m || c.leaky_slope != cfg_.leaky_slope) {
      throw std::invalid_argument("PackedEnsemble: the members have different network configs");
    }
  }
  members_ = static_cast<std::int64_t>(members.size());
  torch::NoGradGuard no_grad;
  const std::int64_t He = cfg_.encoder, Hd = cfg_.decoder;
  const std::int64_t C = members.front().impl().net->context;
  using Net = WaleNetImpl;
  emb_w_ = stack(members, [](Net& n) { return n.embed->weight.t(); });
  emb_b_ = stack(members, [](Net& n) { return n.embed->bias.unsqueeze(0); });
  enc_wih_ = stack(members, [](Net& n) { return param(*n.encoder, "weight_ih_l0").t(); });
  enc_whh_ = stack(members, [](Net& n) { return param(*n.encoder, "weight_hh_l0").t(); });
  enc_bi_ = stack(members, [He](Net& n) {
    return folded_biases(param(*n.encoder, "bias_ih_l0"), param(*n.encoder, "bias_hh_l0"), He).first;
  });
  enc_bhn_ = stack(members, [He](Net& n) {
    return folded_biases(param(*n.encoder, "bias_ih_l0"), param(*n.encoder, "bias_hh_l0"), He).second;
  });
  dyn_w_ = stack(members, [](Net& n) { return n.dyn->weight.t(); });
  dyn_b_ = stack(members, [](Net& n) { return n.dyn->bias.unsqueeze(0); });
  map_fc_w_ = stack(members, [](Net& n) { return n.map_fc->weight.t(); });
  map_fc_b_ = stack(members, [](Net& n) { return n.map_fc->bias.unsqueeze(0); });
  if (cfg_.modes > 1) {
    weights_w_ = stack(members, [](Net& n) { return n.weights->weight.t(); });
    weights_b_ = stack(members, [](Net& n) { return n.weights->bias.unsqueeze(0); });
  }
  dec_wctx_ = stack(members, [C](Net& n) { return n.dec_w_ih.narrow(1, 0, C).t(); });
  dec_code_ = stack(members, [C](Net& n) { return n.dec_w_ih.narrow(1, C, n.cfg.modes).t(); });
  dec_whh_ = stack(members, [](Net& n) { return n.dec_w_hh.t(); });
  dec_bi_ = stack(members, [Hd](Net& n) { return folded_biases(n.dec_b_ih, n.dec_b_hh, Hd).first; });
  dec_bhn_ = stack(members, [Hd](Net& n) { return folded_biases(n.dec_b_ih, n.dec_b_hh, Hd).second; });
  out_w_ = stack(members, [](Net& n) { return n.out->weight.t(); });
  out_b_ = stack(members, [](Net& n) { return n.out->bias.unsqueeze(0); });
  soc1_w_ = stack(members, [](Net& n) { return n.soc1->weight; }, true);
  soc1_b_ = stack(members, [](Net& n) { return n.soc1->bias; }, true);
  soc2_w_ = stack(members, [](Net& n) { return n.soc2->weight; }, true);
  soc2_b_ = stack(members, [](Net& n) { return n.soc2->bias; }, true);
  map1_w_ = stack(members, [](Net& n) { return n.map1->weight; }, true);
  map1_b_ = stack(members, [](Net& n) { return n.map1->bias; }, true);
  map2_w_ = stack(members, [](Net& n) { return n.map2->weight; }, true);
  map2_b_ = stack(members, [](Net& n) { return n.map2->bias; }, true);
  map3_w_ = stack(members, [](Net& n) { return n.map3->weight; }, true);
  map3_b_ = stack(members, [](Net& n) { return n.map3->bias; }, true);
}

std::vector<RawPrediction> PackedEnsemble::predict(const std::vector<AgentFeatures>& agents) const {
  const std::int64_t M = members_, K = cfg_.modes, T = cfg_.features.future_steps;
  std::vector<RawPrediction> out(static_cast<std::size_t>(M));
  for (auto& r : out) {
    r.modes = cfg_.modes;
    r.steps = cfg_.features.future_steps;
  }
  if (agents.empty()) return out;
  torch::InferenceMode guard;
  const FeatureConfig& f = cfg_.features;
  const double s = cfg_.leaky_slope;
  const Batch b = make_batch(agents, f);
  const std::int64_t B = b.size, N = b.nb_history.size(0), S = B + N, H = f.history_steps;
  const std::int64_t He = cfg_.encoder, Hd = cfg_.decoder, O = cfg_.output_dims();

  // History encoder, time-major ([M, H, S, .]) so that every step reads one contiguous block.
  const torch::Tensor seqs = (N > 0 ? torch::cat({b.history, b.nb_history}, 0) : b.history).transpose(0, 1).contiguous();
  const std::int64_t C = f.history_channels();
  torch::Tensor x = torch::baddbmm(emb_b_, seqs.reshape({1, H * S, C}).expand({M, H * S, C}), emb_w_);
  torch::leaky_relu_(x, s);
  const torch::Tensor gi = torch::baddbmm(enc_bi_, x, enc_wih_).reshape({M, H, S, 3 * He});
  torch::Tensor he_buf = torch::empty({2, M, S, He});
  run_gru(enc_whh_, enc_bhn_, H, torch::zeros({M, S, He}), [&](std::int64_t t) { return gi.select(1, t); },
          [&](std::int64_t t) { return he_buf[t % 2]; });
  const torch::Tensor he = he_buf[(H - 1) % 2];  // [M, S, He]

  // Context: dynamics, social pooling, map CNN (members as groups of one convolution).
  torch::Tensor dyn_f = torch::baddbmm(dyn_b_, he.narrow(1, 0, B), dyn_w_);
  torch::leaky_relu_(dyn_f, s);
  const std::int64_t cells = f.grid_cells();
  torch::Tensor grid = torch::zeros({M, B * cells, He});
  if (N > 0) grid.index_copy_(1, b.nb_index, he.narrow(1, B, N));
  grid = grid.reshape({M, B, f.grid_lon, f.grid_lat, He}).permute({1, 0, 4, 2, 3}).reshape({B, M * He, f.grid_lon, f.grid_lat});
  // Leaky ReLU is monotone, so it commutes with max-pooling: pool first, on fewer elements.
  torch::Tensor soc = conv(grid, soc1_w_, soc1_b_, 0, M);
  torch::leaky_relu_(soc, s);
  soc = conv(soc, soc2_w_, soc2_b_, 0, M);
  soc = torch::max_pool2d(soc, {2, 1}, {2, 1}, {1, 0});
  torch::leaky_relu_(soc, s);
  soc = soc.reshape({B, M, -1}).transpose(0, 1);  // [M, B, social_flat], the flatten order of WaleNetImpl
  torch::Tensor m = conv(b.map, map1_w_, map1_b_, 1, 1);
  m = torch::max_pool2d(m, 2);
  torch::leaky_relu_(m, s);
  m = conv(m, map2_w_, map2_b_, 1, M);
  m = torch::max_pool2d(m, 2);
  torch::leaky_relu_(m, s);
  m = conv(m, map3_w_, map3_b_, 1, M);
  m = torch::max_pool2d(m, 2);
  torch::leaky_relu_(m, s);
  m = torch::baddbmm(map_fc_b_, m.reshape({B, M, -1}).transpose(0, 1), map_fc_w_);
  torch::leaky_relu_(m, s);
  const torch::Tensor ctx = torch::cat({dyn_f, soc, m}, 2);  // [M, B, C]
  const torch::Tensor log_w =
      K > 1 ? torch::log_softmax(torch::baddbmm(weights_b_, ctx, weights_w_), 2) : torch::zeros({M, B, 1});

  // Decoder: the repeated input projected once per obstacle (mode k adds W_ih's column k), then
  // only W_hh h per step, for all members x obstacles x modes in one product.
  const std::int64_t R = B * K;
  const torch::Tensor gd = (torch::baddbmm(dec_bi_, ctx, dec_wctx_).unsqueeze(2) + dec_code_.unsqueeze(1)).reshape({M, R, 3 * Hd});
  torch::Tensor hs = torch::empty({M, T, R, Hd});
  run_gru(dec_whh_, dec_bhn_, T, torch::zeros({M, R, Hd}), [&](std::int64_t) { return gd; },
          [&](std::int64_t t) { return hs.select(1, t); });

  // Head, in place on the output layer: mu = (CV + y) * scale, sigma = floor + exp, rho = tanh * scale.
  torch::Tensor y = torch::baddbmm(out_b_, hs.reshape({M, T * R, Hd}), out_w_).reshape({M, T, B, K, O});
  const torch::Tensor vel = -b.history.select(1, H - 3).narrow(1, 0, 2) / 2.0;  // [B, 2]
  const torch::Tensor ahead = torch::arange(1, T + 1, torch::kFloat32).reshape({1, T, 1, 1, 1});
  y.narrow(4, 0, 2).add_(vel.reshape({1, 1, B, 1, 2}) * ahead).mul_(f.position_scale_m);
  if (O == 5) {
    y.narrow(4, 2, 2).exp_().add_(cfg_.sigma_floor_m);
    y.select(4, 4).tanh_().mul_(kRhoScale);
  }
  torch::Tensor p = torch::zeros({M, B, K, T, 5});
  p.narrow(4, 0, O).copy_(y.permute({0, 2, 3, 1, 4}));
  const torch::Tensor w = torch::exp(log_w).contiguous();
  const auto per_params = static_cast<std::size_t>(B * K * T * 5), per_w = static_cast<std::size_t>(B * K);
  const float* pp = p.data_ptr<float>();
  const float* wp = w.data_ptr<float>();
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i].n = static_cast<int>(B);
    out[i].params.assign(pp + i * per_params, pp + (i + 1) * per_params);
    out[i].weights.assign(wp + i * per_w, wp + (i + 1) * per_w);
  }
  return out;
}

}  // namespace uap::prediction
