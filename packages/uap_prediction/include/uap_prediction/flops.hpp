// The floating-point work of one network pass, counted from the layer shapes of a NetworkConfig:
// per obstacle and member, split by part (history encoder, social pooling, map CNN, context heads,
// decoder per mode). The numerator of the achieved GFLOP/s and roofline ratio of the benchmark.
#pragma once

#include "uap_prediction/model_config.hpp"

#include <span>

namespace uap::prediction {

/// FLOPs of one part: `fma` counts a multiply-add of a matrix product or convolution as 2 (the
/// work an FMA unit can do, the roofline's numerator); `elementwise` counts every other add,
/// multiply, max and transcendental (sigmoid, tanh, exp) as 1.
struct FlopCount {
  double fma = 0.0;
  double elementwise = 0.0;
  [[nodiscard]] double total() const { return fma + elementwise; }
  FlopCount& operator+=(const FlopCount& o) {
    fma += o.fma;
    elementwise += o.elementwise;
    return *this;
  }
  friend FlopCount operator*(double s, FlopCount c) { return {s * c.fma, s * c.elementwise}; }
};

/// One member's work for one obstacle, by part, as the network computes it (dense: the social
/// grid's empty cells are convolved like occupied ones).
struct NetworkFlops {
  FlopCount encoder_per_history;  ///< embedding + GRU over history_steps, one history (target or neighbour)
  FlopCount social;               ///< social convolutions 3 x 3, 3 x 1, max-pool
  FlopCount map;                  ///< three map convolutions with max-pools, Linear -> map_features
  FlopCount context;              ///< dynamics Linear, mode weights Linear + softmax (K > 1)
  FlopCount decoder_per_mode;     ///< input projection (once), future_steps GRU steps, output Linear and head
  int modes = 1;

  /// One obstacle with `neighbours` occupied social cells (each neighbour history is encoded).
  [[nodiscard]] FlopCount per_obstacle(int neighbours) const;
};

[[nodiscard]] NetworkFlops network_flops(const NetworkConfig& config);

/// One ensemble pass: `members` members over obstacles with the given neighbour counts.
[[nodiscard]] FlopCount ensemble_flops(const NetworkConfig& config, int members, std::span<const int> neighbours);

/// Peak single-precision FLOP/s of one core of the reference machine: 2.1 GHz x 32 FLOP/cycle
/// (two 8-wide AVX2 FMA units).
inline constexpr double kCorePeakFlops = 2.1e9 * 32.0;

}  // namespace uap::prediction
