// Internal (LibTorch): the torch module of PredictionNetwork, batches and the losses. Included only
// by network.cpp and training.cpp.
#pragma once

#include "uap_prediction/network.hpp"

#include <torch/torch.h>

namespace uap::prediction {

struct Batch {
  torch::Tensor history;    ///< [B, H, 3]
  torch::Tensor nb_history; ///< [N, H, 3]
  torch::Tensor nb_index;   ///< [N] int64: b * cells + cell
  torch::Tensor map;        ///< [B, 1, P, P]
  torch::Tensor future;     ///< [B, T, 2] (dataset batches only)
  torch::Tensor mask;       ///< [B, T]
  std::int64_t size = 0;
};

/// Batch of dataset samples idx[begin, end).
Batch make_batch(const Dataset& d, const std::vector<std::size_t>& idx, std::size_t begin, std::size_t end);
Batch make_batch(const std::vector<AgentFeatures>& agents, const FeatureConfig& f);

struct NetOutput {
  torch::Tensor log_w;  ///< [B, K]
  torch::Tensor mu;     ///< [B, K, T, 2] metres
  torch::Tensor sx, sy, rho;  ///< [B, K, T] (undefined for deterministic heads)
};

struct WaleNetImpl : torch::nn::Module {
  explicit WaleNetImpl(const NetworkConfig& c);
  NetOutput forward(const Batch& b);
  /// forward = head(decode(encode)): the parts, for the joint decoding of an ensemble.
  struct Encoded {
    torch::Tensor log_w;          ///< [B, K] (cvae: the prior log p(z | x))
    torch::Tensor decoder_input;  ///< [B K, context + K]
    torch::Tensor ctx;            ///< [B, context]
  };
  Encoded encode(const Batch& b);
  /// encode = encode_from(embedded histories through the encoder GRU): the parts, for the joint
  /// history encoding of an ensemble.
  torch::Tensor embedded_histories(const Batch& b);  ///< [B + N, H, embedding]: targets, then neighbours
  Encoded encode_from(const Batch& b, const torch::Tensor& hn);  ///< hn: the GRU's last state [B + N, encoder]
  torch::Tensor decode(const torch::Tensor& input, std::int64_t steps);
  NetOutput head(const Batch& b, const torch::Tensor& log_w, const torch::Tensor& decoded);
  /// The constant-velocity extrapolation of the last two history steps, per future step [B, T, 2]
  /// (scaled like the inputs): the means' base, and the cvae posterior's reference.
  torch::Tensor cv_extrapolation(const Batch& b) const;
  /// cvae, training: the posterior log q(z | x, y) [B, K] from the context and the recorded
  /// future's deviation from constant velocity (one layer over all its steps; unrecorded zero).
  torch::Tensor posterior(const Batch& b, const torch::Tensor& ctx);
  /// cvae, training: every latent value decoded (log_w = the prior) and the posterior.
  std::pair<NetOutput, torch::Tensor> forward_cvae(const Batch& b);

  NetworkConfig cfg;
  torch::nn::Linear embed{nullptr}, dyn{nullptr}, map_fc{nullptr}, weights{nullptr}, out{nullptr};
  torch::nn::GRU encoder{nullptr}, decoder{nullptr};
  torch::nn::Linear fut_embed{nullptr}, posterior_fc{nullptr};  // cvae only: q(z | x, y)
  torch::nn::Conv2d soc1{nullptr}, soc2{nullptr}, map1{nullptr}, map2{nullptr}, map3{nullptr};
  torch::Tensor dec_w_ih, dec_w_hh, dec_b_ih, dec_b_hh;  // the decoder GRU's parameters
  std::int64_t social_flat = 0, map_flat = 0, context = 0;
};
TORCH_MODULE(WaleNet);

struct PredictionNetwork::Impl {
  NetworkConfig config;
  mutable WaleNet net{nullptr};  // inference on a const network still runs the module
};

/// The cvae's training loss of a batch: the negative evidence lower bound per recorded step — for
/// sample b with n_b recorded steps, ( sum_z q(z) sum_t m_t NLL_t(z) + beta KL(q || p) ) / n_b,
/// averaged over the batch — minus alpha times the batch's mutual information between the future
/// and the latent under q, I = H(mean_b q_b) - mean_b H(q_b) (the InfoVAE term Trajectron++
/// adds against posterior collapse). recon and kl are the two sums per sample [B].
struct ElboTerms {
  torch::Tensor recon, kl, mutual_information, loss;
};
ElboTerms elbo_terms(const NetOutput& o, const torch::Tensor& log_q, const Batch& b, double beta, double alpha);

/// Per-step true bivariate normal NLL [B, K, T].
torch::Tensor nll_per_step(const NetOutput& o, const torch::Tensor& future);
/// Per-step squared error [B, K, T].
torch::Tensor se_per_step(const NetOutput& o, const torch::Tensor& future);
/// Masked mean over steps: [B, K, T] x mask [B, T] -> [B, K].
torch::Tensor masked_step_mean(const torch::Tensor& per_step, const torch::Tensor& mask);

RawPrediction to_raw(const NetOutput& o, const NetworkConfig& c);

}  // namespace uap::prediction
