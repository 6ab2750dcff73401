// Internal (LibTorch): the fast inference path of an ensemble. The members' parameters are stacked
// once (at load), and one pass runs every layer of every member as one batched product or one
// grouped convolution over all obstacles (and all modes in the decoder), with the GRUs' biases
// folded into their input projections and no tensor allocated inside the recurrent loops.
#pragma once

#include "network_impl.hpp"

#include <vector>

namespace uap::prediction {

class PackedEnsemble {
 public:
  /// The members must share a config (predict_ensemble's check); throws std::invalid_argument.
  explicit PackedEnsemble(const std::vector<PredictionNetwork>& members);

  /// One RawPrediction per member: predict_ensemble(members, agents) to float rounding.
  [[nodiscard]] std::vector<RawPrediction> predict(const std::vector<AgentFeatures>& agents) const;

 private:
  NetworkConfig cfg_;
  std::int64_t members_ = 0;
  // [M, in, out] products and [M, 1, out] biases (baddbmm layout).
  torch::Tensor emb_w_, emb_b_;
  torch::Tensor enc_wih_, enc_bi_;   ///< bias: b_ih + (b_hr, b_hz, 0): r and z need the sum only
  torch::Tensor enc_whh_, enc_bhn_;  ///< b_hn [M, H] stays inside r * (W_hn h + b_hn)
  torch::Tensor dyn_w_, dyn_b_;
  torch::Tensor map_fc_w_, map_fc_b_;
  torch::Tensor weights_w_, weights_b_;
  torch::Tensor dec_wctx_, dec_bi_;  ///< the context's part of W_ih; bias as the encoder's
  torch::Tensor dec_code_;           ///< [M, K, 3 Hd]: W_ih's one-hot columns (mode k adds column k)
  torch::Tensor dec_whh_, dec_bhn_;
  torch::Tensor out_w_, out_b_;
  // Convolutions of all members as one grouped convolution: [M * out, in, kh, kw], [M * out].
  torch::Tensor soc1_w_, soc1_b_, soc2_w_, soc2_b_;
  torch::Tensor map1_w_, map1_b_, map2_w_, map2_b_, map3_w_, map3_b_;
};

}  // namespace uap::prediction
