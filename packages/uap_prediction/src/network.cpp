// The network module (LibTorch), batching, losses, save / load.
#include "network_impl.hpp"

#include "uap_core/atomic_file.hpp"

#include <dlfcn.h>
#include <malloc.h>

#include <cmath>
#include <numbers>

namespace uap::prediction {

namespace {
torch::Tensor lrelu(const torch::Tensor& x, double s) { return torch::leaky_relu(x, s); }
constexpr double kRhoScale = 0.99999;  // 1 - rho^2 >= 2e-5 > 1e-5 by construction
}  // namespace

void use_single_torch_thread() {
  // glibc hands tensors above its mmap threshold (a few 100 KiB: the decoder's [K N, T, H]
  // states) to mmap / munmap and trims the heap after frees, so every forward pass page-faults
  // fresh memory: measured 35-47 ms instead of 18 ms for the M = 5 ensemble. Keep freed memory in
  // the heap instead (costs up to ~128 MiB of retained memory per process).
  static const bool malloc_tuned = [] {
    ::mallopt(M_MMAP_THRESHOLD, 64 << 20);
    ::mallopt(M_TRIM_THRESHOLD, 128 << 20);
    ::mallopt(M_TOP_PAD, 16 << 20);
    return true;
  }();
  (void)malloc_tuned;
  torch::set_num_threads(1);
  // OpenBLAS keeps its own thread pool, which torch's setting does not reach; its threads fight
  // the other processes on this 2-core machine (3-8x slower inference under load).
  // Debian loads two copies (libblas.so.3 from openblas-pthread and libopenblas.so.0): set both.
  using SetThreads = void (*)(int);
  for (const char* lib : {"libblas.so.3", "libopenblas.so.0"}) {
    if (void* h = ::dlopen(lib, RTLD_LAZY | RTLD_NOLOAD)) {
      if (auto* f = reinterpret_cast<SetThreads>(::dlsym(h, "openblas_set_num_threads"))) f(1);
      ::dlclose(h);
    }
  }
  // The inter-op pool can be sized only once, before any parallel work.
  static const bool interop_set = [] {
    try {
      torch::set_num_interop_threads(1);
      return true;
    } catch (const c10::Error&) {
      return false;
    }
  }();
  (void)interop_set;
}

double bivariate_nll(double dx, double dy, double sx, double sy, double rho) {
  const double omr = std::max(1.0 - rho * rho, 1e-5);
  const double z = dx * dx / (sx * sx) + dy * dy / (sy * sy) - 2.0 * rho * dx * dy / (sx * sy);
  return 0.5 * z / omr + std::log(2.0 * std::numbers::pi) + std::log(sx) + std::log(sy) + 0.5 * std::log(omr);
}

WaleNetImpl::WaleNetImpl(const NetworkConfig& c) : cfg(c) {
  const FeatureConfig& f = c.features;
  embed = register_module("embed", torch::nn::Linear(f.history_channels(), c.embedding));
  encoder = register_module("encoder", torch::nn::GRU(torch::nn::GRUOptions(c.embedding, c.encoder).batch_first(true)));
  dyn = register_module("dyn", torch::nn::Linear(c.encoder, c.dynamics));
  soc1 = register_module("soc1", torch::nn::Conv2d(torch::nn::Conv2dOptions(c.encoder, c.social_channels, 3)));
  soc2 = register_module("soc2", torch::nn::Conv2d(torch::nn::Conv2dOptions(c.social_channels, c.social_out, {3, 1})));
  map1 = register_module("map1", torch::nn::Conv2d(torch::nn::Conv2dOptions(1, c.map_channels, 3).padding(1)));
  map2 = register_module("map2", torch::nn::Conv2d(torch::nn::Conv2dOptions(c.map_channels, 2 * c.map_channels, 3).padding(1)));
  map3 = register_module("map3",
                         torch::nn::Conv2d(torch::nn::Conv2dOptions(2 * c.map_channels, 2 * c.map_channels, 3).padding(1)));
  {
    torch::NoGradGuard ng;
    auto g = torch::zeros({1, c.encoder, f.grid_lon, f.grid_lat});
    auto s = torch::max_pool2d(soc2(soc1(g)), {2, 1}, {2, 1}, {1, 0});
    social_flat = s.numel();
    map_flat = static_cast<std::int64_t>(2 * c.map_channels) * (f.map_px / 8) * (f.map_px / 8);
  }
  map_fc = register_module("map_fc", torch::nn::Linear(map_flat, c.map_features));
  context = c.dynamics + social_flat + c.map_features;
  if (c.modes > 1) weights = register_module("weights", torch::nn::Linear(context, c.modes));
  decoder = register_module("decoder",
                            torch::nn::GRU(torch::nn::GRUOptions(context + c.modes, c.decoder).batch_first(true)));
  for (const auto& p : decoder->named_parameters()) {
    if (p.key() == "weight_ih_l0") dec_w_ih = p.value();
    else if (p.key() == "weight_hh_l0") dec_w_hh = p.value();
    else if (p.key() == "bias_ih_l0") dec_b_ih = p.value();
    else if (p.key() == "bias_hh_l0") dec_b_hh = p.value();
  }
  out = register_module("out", torch::nn::Linear(c.decoder, c.output_dims()));
  if (c.head == HeadKind::cvae) {
    fut_embed = register_module("fut_embed", torch::nn::Linear(2 * f.future_steps, c.encoder));
    posterior_fc = register_module("posterior", torch::nn::Linear(context + c.encoder, c.modes));
  }
  {
    // Start close to the CV extrapolation and sigma = floor + 1 m.
    torch::NoGradGuard ng;
    out->weight.mul_(0.1);
    out->bias.zero_();
  }
}

// The decoder GRU fed the same input at every step (the repeated context of Wale-Net): the input
// projection is computed once instead of T times (same parameters and equations as torch's GRU).
torch::Tensor WaleNetImpl::decode(const torch::Tensor& input, std::int64_t steps) {
  const std::vector<torch::Tensor> g = torch::linear(input, dec_w_ih, dec_b_ih).chunk(3, 1);  // once
  torch::Tensor h = torch::zeros({input.size(0), static_cast<std::int64_t>(cfg.decoder)});
  std::vector<torch::Tensor> hs;
  hs.reserve(static_cast<std::size_t>(steps));
  for (std::int64_t t = 0; t < steps; ++t) {
    const std::vector<torch::Tensor> gh = torch::linear(h, dec_w_hh, dec_b_hh).chunk(3, 1);
    const torch::Tensor r = torch::sigmoid(g[0] + gh[0]);
    const torch::Tensor z = torch::sigmoid(g[1] + gh[1]);
    const torch::Tensor n = torch::tanh(g[2] + r * gh[2]);
    h = (1 - z) * n + z * h;
    hs.push_back(h);
  }
  return torch::stack(hs, 1);  // [N, T, hidden]
}

torch::Tensor WaleNetImpl::embedded_histories(const Batch& b) {
  const std::int64_t N = b.nb_history.defined() ? b.nb_history.size(0) : 0;
  const torch::Tensor seqs = N > 0 ? torch::cat({b.history, b.nb_history}, 0) : b.history;
  return lrelu(embed(seqs), cfg.leaky_slope);
}

WaleNetImpl::Encoded WaleNetImpl::encode(const Batch& b) {
  const auto enc = encoder->forward(embedded_histories(b));
  return encode_from(b, std::get<1>(enc).squeeze(0));  // [B + N, encoder]
}

WaleNetImpl::Encoded WaleNetImpl::encode_from(const Batch& b, const torch::Tensor& hn) {
  const double s = cfg.leaky_slope;
  const FeatureConfig& f = cfg.features;
  const std::int64_t B = b.size, K = cfg.modes, cells = f.grid_cells();
  const std::int64_t N = b.nb_history.defined() ? b.nb_history.size(0) : 0;
  const torch::Tensor dyn_f = lrelu(dyn(hn.narrow(0, 0, B)), s);
  torch::Tensor grid = torch::zeros({B * cells, static_cast<std::int64_t>(cfg.encoder)});
  if (N > 0) grid = grid.index_copy(0, b.nb_index, hn.narrow(0, B, N));
  grid = grid.view({B, f.grid_lon, f.grid_lat, cfg.encoder}).permute({0, 3, 1, 2});
  torch::Tensor soc = lrelu(soc2(lrelu(soc1(grid), s)), s);
  soc = torch::max_pool2d(soc, {2, 1}, {2, 1}, {1, 0}).flatten(1);
  torch::Tensor m = torch::max_pool2d(lrelu(map1(b.map), s), 2);
  m = torch::max_pool2d(lrelu(map2(m), s), 2);
  m = torch::max_pool2d(lrelu(map3(m), s), 2);
  m = lrelu(map_fc(m.flatten(1)), s);
  const torch::Tensor ctx = torch::cat({dyn_f, soc, m}, 1);  // [B, C]
  Encoded e;
  e.ctx = ctx;
  e.log_w = K > 1 ? torch::log_softmax(weights(ctx), 1) : torch::zeros({B, 1});
  // Mode k is decoded from the features and its one-hot code, fed at every output step.
  const torch::Tensor code = torch::eye(K).unsqueeze(0).expand({B, K, K});
  e.decoder_input = torch::cat({ctx.unsqueeze(1).expand({B, K, context}), code}, 2).reshape({B * K, context + K});
  return e;
}

torch::Tensor WaleNetImpl::cv_extrapolation(const Batch& b) const {
  const FeatureConfig& f = cfg.features;
  const std::int64_t H = f.history_steps, T = f.future_steps;
  const torch::Tensor vel = -b.history.select(1, H - 3).narrow(1, 0, 2) / 2.0;  // [B, 2] per step, scaled
  const torch::Tensor ahead = torch::arange(1, T + 1, torch::kFloat32).view({1, T, 1});
  return vel.view({b.size, 1, 2}) * ahead;
}

NetOutput WaleNetImpl::head(const Batch& b, const torch::Tensor& log_w, const torch::Tensor& decoded) {
  const FeatureConfig& f = cfg.features;
  const std::int64_t B = b.size, T = f.future_steps, K = cfg.modes;
  const torch::Tensor y = out(decoded).view({B, K, T, cfg.output_dims()});
  NetOutput o;
  o.log_w = log_w;
  // Means are a learned correction to the constant-velocity extrapolation of the last two steps
  // of history (the target is at the origin now): the network starts from CV and learns where
  // traffic deviates from it (braking, turning, lane changes).
  o.mu = (cv_extrapolation(b).unsqueeze(1) + y.narrow(3, 0, 2)) * f.position_scale_m;
  if (cfg.output_dims() == 5) {
    o.sx = cfg.sigma_floor_m + torch::exp(y.select(3, 2));
    o.sy = cfg.sigma_floor_m + torch::exp(y.select(3, 3));
    o.rho = torch::tanh(y.select(3, 4)) * kRhoScale;
  }
  return o;
}

NetOutput WaleNetImpl::forward(const Batch& b) {
  const Encoded e = encode(b);
  return head(b, e.log_w, decode(e.decoder_input, cfg.features.future_steps));
}

torch::Tensor WaleNetImpl::posterior(const Batch& b, const torch::Tensor& ctx) {
  // The recorded future's deviation from the constant-velocity extrapolation (agent frame, in
  // metres; unrecorded steps zero), flattened into one layer: every step is seen directly. Metres,
  // not the inputs' scale: deviations are an order of magnitude smaller than positions, and scaled
  // like them they barely moved q at the start, so on a two-way fork half the seeds collapsed the
  // latent before it separated the branches (test_cvae's fork, its seed changed by hand: 5 of 10
  // seeds at 20 epochs; in metres, 12 of 12 within 0.26 m of the branches at 30 epochs).
  const torch::Tensor dev =
      (b.future - cv_extrapolation(b) * cfg.features.position_scale_m) * b.mask.unsqueeze(2);
  const torch::Tensor h = lrelu(fut_embed(dev.flatten(1)), cfg.leaky_slope);  // [B, encoder]
  return torch::log_softmax(posterior_fc(torch::cat({ctx, h}, 1)), 1);
}

std::pair<NetOutput, torch::Tensor> WaleNetImpl::forward_cvae(const Batch& b) {
  const Encoded e = encode(b);
  NetOutput o = head(b, e.log_w, decode(e.decoder_input, cfg.features.future_steps));
  return {o, posterior(b, e.ctx)};
}

ElboTerms elbo_terms(const NetOutput& o, const torch::Tensor& log_q, const Batch& b, double beta, double alpha) {
  const torch::Tensor per = (nll_per_step(o, b.future) * b.mask.unsqueeze(1)).sum(2);  // [B, K]
  const torch::Tensor q = torch::exp(log_q);
  ElboTerms t;
  t.recon = (q * per).sum(1);
  t.kl = (q * (log_q - o.log_w)).sum(1);
  const torch::Tensor q_mean = q.mean(0);
  const torch::Tensor h_mean = -(q_mean * torch::log(q_mean.clamp_min(1e-12))).sum();
  const torch::Tensor h_each = -(q * log_q).sum(1).mean();
  t.mutual_information = h_mean - h_each;
  t.loss = ((t.recon + beta * t.kl) / b.mask.sum(1).clamp_min(1.0)).mean() - alpha * t.mutual_information;
  return t;
}

std::vector<RawPrediction> predict_ensemble(const std::vector<PredictionNetwork>& members,
                                            const std::vector<AgentFeatures>& agents) {
  std::vector<RawPrediction> out;
  if (members.empty()) return out;
  const NetworkConfig& c = members.front().config();
  for (const auto& m : members) {
    if (m.config().features.fingerprint() != c.features.fingerprint() || m.config().decoder != c.decoder ||
        m.config().modes != c.modes || m.config().head != c.head) {
      throw std::invalid_argument("predict_ensemble: the members have different network configs");
    }
  }
  if (agents.empty() || members.size() == 1) {
    for (const auto& m : members) out.push_back(m.predict(agents));
    return out;
  }
  torch::InferenceMode guard;
  const Batch b = make_batch(agents, c.features);
  const auto M = static_cast<std::int64_t>(members.size());
  const std::int64_t Hd = c.decoder, T = c.features.future_steps;
  // The history GRUs and the decoder GRUs of all members step together (batched matmuls, the same
  // equations and gate order as torch's GRU): the two recurrent loops are the cost of inference,
  // and M small matmuls per step cost M times the dispatch overhead of one batched one.
  const std::int64_t He = c.encoder;
  std::vector<torch::Tensor> xs, e_wih, e_whh, e_bih, e_bhh;
  for (const auto& m : members) {
    WaleNetImpl& net = *m.impl().net;
    net.eval();
    xs.push_back(net.embedded_histories(b));
    for (const auto& p : net.encoder->named_parameters()) {
      if (p.key() == "weight_ih_l0") e_wih.push_back(p.value().t());
      else if (p.key() == "weight_hh_l0") e_whh.push_back(p.value().t());
      else if (p.key() == "bias_ih_l0") e_bih.push_back(p.value().unsqueeze(0));
      else if (p.key() == "bias_hh_l0") e_bhh.push_back(p.value().unsqueeze(0));
    }
  }
  const torch::Tensor x = torch::stack(xs, 0);  // [M, S, H, E]
  const std::int64_t S = x.size(1), Th = x.size(2);
  const torch::Tensor e_gi =
      torch::baddbmm(torch::stack(e_bih, 0), x.reshape({M, S * Th, x.size(3)}), torch::stack(e_wih, 0).contiguous())
          .view({M, S, Th, 3 * He});
  const torch::Tensor ew = torch::stack(e_whh, 0).contiguous(), eb = torch::stack(e_bhh, 0);
  torch::Tensor he = torch::zeros({M, S, He});
  for (std::int64_t t = 0; t < Th; ++t) {
    const torch::Tensor gt = e_gi.select(2, t);
    const torch::Tensor gh = torch::baddbmm(eb, he, ew);
    const torch::Tensor r = torch::sigmoid(gt.narrow(2, 0, He) + gh.narrow(2, 0, He));
    const torch::Tensor z = torch::sigmoid(gt.narrow(2, He, He) + gh.narrow(2, He, He));
    const torch::Tensor n = torch::tanh(gt.narrow(2, 2 * He, He) + r * gh.narrow(2, 2 * He, He));
    he = (1 - z) * n + z * he;
  }
  std::vector<torch::Tensor> log_w, gi, whh, bhh;
  for (std::size_t mi = 0; mi < members.size(); ++mi) {
    WaleNetImpl& net = *members[mi].impl().net;
    const WaleNetImpl::Encoded e = net.encode_from(b, he[static_cast<std::int64_t>(mi)]);
    log_w.push_back(e.log_w);
    gi.push_back(torch::linear(e.decoder_input, net.dec_w_ih, net.dec_b_ih));
    whh.push_back(net.dec_w_hh.t());
    bhh.push_back(net.dec_b_hh.unsqueeze(0));
  }
  const torch::Tensor g = torch::stack(gi, 0);  // [M, N, 3H]
  const torch::Tensor g_r = g.narrow(2, 0, Hd), g_z = g.narrow(2, Hd, Hd), g_n = g.narrow(2, 2 * Hd, Hd);
  const torch::Tensor w = torch::stack(whh, 0).contiguous();  // [M, H, 3H]
  const torch::Tensor bias = torch::stack(bhh, 0);            // [M, 1, 3H]
  torch::Tensor h = torch::zeros({M, g.size(1), Hd});
  std::vector<torch::Tensor> hs;
  hs.reserve(static_cast<std::size_t>(T));
  for (std::int64_t t = 0; t < T; ++t) {
    const torch::Tensor gh = torch::baddbmm(bias, h, w);
    const torch::Tensor r = torch::sigmoid(g_r + gh.narrow(2, 0, Hd));
    const torch::Tensor z = torch::sigmoid(g_z + gh.narrow(2, Hd, Hd));
    const torch::Tensor n = torch::tanh(g_n + r * gh.narrow(2, 2 * Hd, Hd));
    h = (1 - z) * n + z * h;
    hs.push_back(h);
  }
  const torch::Tensor decoded = torch::stack(hs, 2);  // [M, N, T, H]
  for (std::int64_t m = 0; m < M; ++m) {
    WaleNetImpl& net = *members[static_cast<std::size_t>(m)].impl().net;
    out.push_back(to_raw(net.head(b, log_w[static_cast<std::size_t>(m)], decoded[m]), c));
  }
  return out;
}

torch::Tensor nll_per_step(const NetOutput& o, const torch::Tensor& future) {
  const torch::Tensor y = future.unsqueeze(1);  // [B, 1, T, 2]
  const torch::Tensor dx = y.select(3, 0) - o.mu.select(3, 0);
  const torch::Tensor dy = y.select(3, 1) - o.mu.select(3, 1);
  const torch::Tensor omr = torch::clamp_min(1.0 - o.rho * o.rho, 1e-5);
  const torch::Tensor z = (dx / o.sx).square() + (dy / o.sy).square() - 2.0 * o.rho * dx * dy / (o.sx * o.sy);
  return 0.5 * z / omr + std::log(2.0 * std::numbers::pi) + torch::log(o.sx) + torch::log(o.sy) + 0.5 * torch::log(omr);
}

torch::Tensor se_per_step(const NetOutput& o, const torch::Tensor& future) {
  return (future.unsqueeze(1) - o.mu).square().sum(3);
}

torch::Tensor masked_step_mean(const torch::Tensor& per_step, const torch::Tensor& mask) {
  return (per_step * mask.unsqueeze(1)).sum(2) / mask.sum(1).clamp_min(1.0).unsqueeze(1);
}

namespace {
torch::Tensor tensor_of(std::vector<float>& v, std::vector<std::int64_t> shape) {
  return torch::from_blob(v.data(), shape, torch::kFloat32).clone();
}
}  // namespace

Batch make_batch(const Dataset& d, const std::vector<std::size_t>& idx, std::size_t begin, std::size_t end) {
  const FeatureConfig& f = d.features;
  const auto H = static_cast<std::size_t>(f.history_steps), T = static_cast<std::size_t>(f.future_steps);
  const auto C = static_cast<std::size_t>(f.history_channels());
  const auto P2 = static_cast<std::size_t>(f.map_px) * static_cast<std::size_t>(f.map_px);
  const std::size_t B = end - begin;
  std::vector<float> hist(B * H * C), fut(B * T * 2), mask(B * T), map(B * P2), nbh;
  std::vector<std::int64_t> nbi;
  for (std::size_t r = 0; r < B; ++r) {
    const std::size_t i = idx[begin + r];
    std::copy_n(d.history.begin() + static_cast<std::ptrdiff_t>(i * H * C), H * C, hist.begin() + static_cast<std::ptrdiff_t>(r * H * C));
    std::copy_n(d.future.begin() + static_cast<std::ptrdiff_t>(i * T * 2), T * 2, fut.begin() + static_cast<std::ptrdiff_t>(r * T * 2));
    std::copy_n(d.future_mask.begin() + static_cast<std::ptrdiff_t>(i * T), T, mask.begin() + static_cast<std::ptrdiff_t>(r * T));
    for (std::size_t p = 0; p < P2; ++p) map[r * P2 + p] = static_cast<float>(d.map[i * P2 + p]) / 254.0F;
    for (auto j = static_cast<std::size_t>(d.nb_offset[i]); j < static_cast<std::size_t>(d.nb_offset[i + 1]); ++j) {
      nbi.push_back(static_cast<std::int64_t>(r) * f.grid_cells() + d.nb_cell[j]);
      nbh.insert(nbh.end(), d.nb_history.begin() + static_cast<std::ptrdiff_t>(j * H * C),
                 d.nb_history.begin() + static_cast<std::ptrdiff_t>((j + 1) * H * C));
    }
  }
  Batch b;
  b.size = static_cast<std::int64_t>(B);
  const auto h = static_cast<std::int64_t>(H), t = static_cast<std::int64_t>(T), n = static_cast<std::int64_t>(nbi.size());
  const auto c = static_cast<std::int64_t>(C);
  b.history = tensor_of(hist, {b.size, h, c});
  b.future = tensor_of(fut, {b.size, t, 2});
  b.mask = tensor_of(mask, {b.size, t});
  b.map = tensor_of(map, {b.size, 1, f.map_px, f.map_px});
  b.nb_history = n > 0 ? tensor_of(nbh, {n, h, c}) : torch::zeros({0, h, c});
  b.nb_index = torch::from_blob(nbi.data(), {n}, torch::kInt64).clone();
  return b;
}

Batch make_batch(const std::vector<AgentFeatures>& agents, const FeatureConfig& f) {
  const auto H = static_cast<std::size_t>(f.history_steps), C = static_cast<std::size_t>(f.history_channels());
  const auto P2 = static_cast<std::size_t>(f.map_px) * static_cast<std::size_t>(f.map_px);
  std::vector<float> hist, map, nbh;
  std::vector<std::int64_t> nbi;
  hist.reserve(agents.size() * H * C);
  map.reserve(agents.size() * P2);
  for (std::size_t r = 0; r < agents.size(); ++r) {
    const AgentFeatures& a = agents[r];
    if (a.history.size() != H * C || a.map.size() != P2 || a.neighbour_histories.size() != a.neighbour_cells.size() * H * C) {
      throw std::invalid_argument("PredictionNetwork: agent features do not match the network's feature sizes");
    }
    hist.insert(hist.end(), a.history.begin(), a.history.end());
    map.insert(map.end(), a.map.begin(), a.map.end());
    for (const int c : a.neighbour_cells) nbi.push_back(static_cast<std::int64_t>(r) * f.grid_cells() + c);
    nbh.insert(nbh.end(), a.neighbour_histories.begin(), a.neighbour_histories.end());
  }
  Batch b;
  b.size = static_cast<std::int64_t>(agents.size());
  const auto h = static_cast<std::int64_t>(H), n = static_cast<std::int64_t>(nbi.size()), c = static_cast<std::int64_t>(C);
  b.history = tensor_of(hist, {b.size, h, c});
  b.map = tensor_of(map, {b.size, 1, f.map_px, f.map_px});
  b.nb_history = n > 0 ? tensor_of(nbh, {n, h, c}) : torch::zeros({0, h, c});
  b.nb_index = torch::from_blob(nbi.data(), {n}, torch::kInt64).clone();
  return b;
}

RawPrediction to_raw(const NetOutput& o, const NetworkConfig& c) {
  RawPrediction r;
  r.n = static_cast<int>(o.mu.size(0));
  r.modes = c.predicted_modes();
  r.steps = c.features.future_steps;
  NetOutput kept;
  const NetOutput* src = &o;
  if (r.modes < c.modes) {
    // cvae: the likeliest latent values under the prior, their weights renormalised.
    const torch::Tensor top = std::get<1>(o.log_w.topk(r.modes, 1));  // [B, K'], descending
    const auto pick = [&](const torch::Tensor& x) {
      std::vector<std::int64_t> shape = x.sizes().vec();
      shape[1] = r.modes;
      torch::Tensor idx = top;
      for (std::int64_t d = 2; d < x.dim(); ++d) idx = idx.unsqueeze(-1);
      return x.gather(1, idx.expand(shape));
    };
    kept.log_w = torch::log_softmax(o.log_w.gather(1, top), 1);
    kept.mu = pick(o.mu);
    kept.sx = pick(o.sx);
    kept.sy = pick(o.sy);
    kept.rho = pick(o.rho);
    src = &kept;
  }
  const NetOutput& sel = *src;
  const torch::Tensor w = torch::exp(sel.log_w).contiguous();
  r.weights.assign(w.data_ptr<float>(), w.data_ptr<float>() + w.numel());
  torch::Tensor p;
  if (sel.sx.defined()) {
    p = torch::stack({sel.mu.select(3, 0), sel.mu.select(3, 1), sel.sx, sel.sy, sel.rho}, 3).contiguous();
  } else {
    const auto z = torch::zeros_like(sel.mu.select(3, 0));
    p = torch::stack({sel.mu.select(3, 0), sel.mu.select(3, 1), z, z, z}, 3).contiguous();
  }
  r.params.assign(p.data_ptr<float>(), p.data_ptr<float>() + p.numel());
  return r;
}

PredictionNetwork::PredictionNetwork(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
PredictionNetwork::PredictionNetwork(PredictionNetwork&&) noexcept = default;
PredictionNetwork& PredictionNetwork::operator=(PredictionNetwork&&) noexcept = default;
PredictionNetwork::~PredictionNetwork() = default;

PredictionNetwork::PredictionNetwork(const NetworkConfig& config, std::uint64_t seed) : impl_(std::make_unique<Impl>()) {
  config.validate();
  impl_->config = config;
  torch::manual_seed(seed);
  impl_->net = WaleNet(config);
}

PredictionNetwork PredictionNetwork::load(const std::filesystem::path& file, const NetworkConfig& config) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw ModelError(file.string() + ": model weights file not found");
  auto impl = std::make_unique<Impl>();
  impl->config = config;
  try {
    config.validate();
    impl->net = WaleNet(config);
    std::vector<std::pair<std::string, std::vector<std::int64_t>>> shapes;
    for (const auto& p : impl->net->named_parameters()) shapes.emplace_back(p.key(), p.value().sizes().vec());
    torch::load(impl->net, file.string());
    // torch::load resizes parameters to what the file holds: check the shapes are the config's.
    std::size_t i = 0;
    for (const auto& p : impl->net->named_parameters()) {
      if (p.value().sizes().vec() != shapes[i].second) {
        throw ModelError(file.string() + ": parameter '" + p.key() + "' has another shape than model.yaml's network " +
                         "describes (weights of another network)");
      }
      ++i;
    }
  } catch (const ModelError&) {
    throw;
  } catch (const c10::Error& e) {
    std::string what = e.what_without_backtrace();
    if (what.size() > 300) what = what.substr(0, 300) + "...";
    throw ModelError(file.string() + ": cannot load the model weights (corrupt or of another network shape): " + what);
  } catch (const std::invalid_argument& e) {
    throw ModelError(file.string() + ": " + e.what());
  }
  for (const auto& p : impl->net->parameters()) {
    if (!torch::isfinite(p).all().item<bool>()) throw ModelError(file.string() + ": the weights contain non-finite numbers");
  }
  return PredictionNetwork(std::move(impl));
}

void PredictionNetwork::save(const std::filesystem::path& file) const {
  core::write_file_atomically(file, [this](const std::filesystem::path& tmp) { torch::save(impl_->net, tmp.string()); });
}

const NetworkConfig& PredictionNetwork::config() const { return impl_->config; }

std::size_t PredictionNetwork::parameter_count() const {
  std::size_t n = 0;
  for (const auto& p : impl_->net->parameters()) n += static_cast<std::size_t>(p.numel());
  return n;
}

RawPrediction PredictionNetwork::predict(const std::vector<AgentFeatures>& agents) const {
  if (agents.empty()) {
    RawPrediction r;
    r.modes = impl_->config.predicted_modes();
    r.steps = impl_->config.features.future_steps;
    return r;
  }
  torch::InferenceMode guard;
  impl_->net->eval();
  return to_raw(impl_->net->forward(make_batch(agents, impl_->config.features)), impl_->config);
}

RawPrediction PredictionNetwork::predict(const Dataset& data, std::size_t begin, std::size_t end) const {
  if (data.features.fingerprint() != impl_->config.features.fingerprint()) {
    throw std::invalid_argument("PredictionNetwork: the dataset's feature sizes differ from the network's");
  }
  std::vector<std::size_t> idx(end - begin);
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = begin + i;
  torch::InferenceMode guard;
  impl_->net->eval();
  return to_raw(impl_->net->forward(make_batch(data, idx, 0, idx.size())), impl_->config);
}

}  // namespace uap::prediction
