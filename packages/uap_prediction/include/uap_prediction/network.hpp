// PredictionNetwork: the Wale-Net-style network (shared GRU history encoder, convolutional social
// pooling, map CNN, GRU decoder) behind a LibTorch-free interface (pimpl): torch stays out of
// every public header.
#pragma once

#include "uap_prediction/dataset.hpp"
#include "uap_prediction/features.hpp"
#include "uap_prediction/model_config.hpp"

#include <cstdint>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <vector>

namespace uap::prediction {

/// A model file that is missing, unreadable, corrupt or of another shape; the message names the file.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Network output for n samples in the agent frame: K modes x T steps of (mu_x, mu_y [m],
/// sigma_x, sigma_y [m], rho); deterministic heads give sigma = 0, rho = 0.
struct RawPrediction {
  int n = 0, modes = 0, steps = 0;
  std::vector<float> weights;  ///< n x K (sum to 1)
  std::vector<float> params;   ///< n x K x T x 5
  [[nodiscard]] const float* at(int i, int k, int t) const {
    return params.data() + ((static_cast<std::size_t>(i) * modes + k) * steps + t) * 5;
  }
};

class PredictionNetwork {
 public:
  /// A freshly initialised network (LibTorch's default initialisation after manual_seed(seed)).
  PredictionNetwork(const NetworkConfig& config, std::uint64_t seed);
  /// Loads parameters saved by save(). Throws ModelError naming the file.
  static PredictionNetwork load(const std::filesystem::path& file, const NetworkConfig& config);
  PredictionNetwork(PredictionNetwork&&) noexcept;
  PredictionNetwork& operator=(PredictionNetwork&&) noexcept;
  ~PredictionNetwork();

  /// Writes the parameters atomically. Throws std::runtime_error naming the file.
  void save(const std::filesystem::path& file) const;

  [[nodiscard]] const NetworkConfig& config() const;
  [[nodiscard]] std::size_t parameter_count() const;
  /// Inference (no gradients) on encoded agents / on dataset samples.
  [[nodiscard]] RawPrediction predict(const std::vector<AgentFeatures>& agents) const;
  [[nodiscard]] RawPrediction predict(const Dataset& data, std::size_t begin, std::size_t end) const;

  struct Impl;
  [[nodiscard]] Impl& impl() { return *impl_; }
  [[nodiscard]] const Impl& impl() const { return *impl_; }

 private:
  explicit PredictionNetwork(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// One RawPrediction per member, as members[m].predict(agents) gives (to float rounding), with the
/// members' decoders run together: the fast path of an ensemble. The members must share a config.
[[nodiscard]] std::vector<RawPrediction> predict_ensemble(const std::vector<PredictionNetwork>& members,
                                                          const std::vector<AgentFeatures>& agents);

/// Bivariate normal negative log density -log N(y | mu, sigma_x, sigma_y, rho), in closed form
/// (with the 1/2 and log 2 pi; 1 - rho^2 floored at 1e-5). The reference the network's loss is tested against.
[[nodiscard]] double bivariate_nll(double dx, double dy, double sigma_x, double sigma_y, double rho);

/// Sets LibTorch (and OpenBLAS) to one thread (fastest on this 2-core machine, TOOLCHAIN §3) and
/// tunes glibc malloc to keep freed tensor memory (2x faster ensemble inference). Process-wide.
void use_single_torch_thread();

}  // namespace uap::prediction
