// The configuration of one prediction model (network, dataset, training, ensemble), read from YAML
// (packages/uap_prediction/config/models/*.yaml, copied into each trained model's model.yaml).
#pragma once

#include "uap_prediction/dataset.hpp"
#include "uap_prediction/features.hpp"

#include <cstdint>
#include <filesystem>
#include <string>

namespace uap::prediction {

/// deterministic: means only (the paper's non-UAP); sau: one Gaussian per step (K = 1);
/// lau: K Gaussian modes with weights (SAU&LAU); cvae: the Trajectron++-style baseline, a
/// conditional VAE whose discrete latent z takes `modes` values (prior p(z | x) from the context,
/// posterior q(z | x, y) from the future in training only), each decoded to a Gaussian per step;
/// at inference the `output_modes` likeliest values with their prior weights, renormalised.
enum class HeadKind { deterministic, sau, lau, cvae };
[[nodiscard]] const char* to_string(HeadKind h);

struct NetworkConfig {
  HeadKind head = HeadKind::sau;
  int modes = 1;              ///< K (1 unless head = lau); for cvae the latent's values N_z
  int output_modes = 0;       ///< cvae: modes predicted (the likeliest latent values); 0 = all
  int embedding = 16;         ///< Linear(3 -> embedding) per history point
  int encoder = 32;           ///< shared history GRU hidden size
  int dynamics = 16;          ///< Linear(encoder -> dynamics) of the target
  int social_channels = 32;   ///< first social conv (3 x 3)
  int social_out = 8;         ///< second social conv (3 x 1)
  int map_channels = 8;       ///< first map conv; the next two have 2x this
  int map_features = 32;      ///< map CNN output
  int decoder = 48;           ///< decoder GRU hidden size
  double sigma_floor_m = 0.05;  ///< sigma = floor + exp(s) [m]
  double leaky_slope = 0.1;
  FeatureConfig features;
  void validate() const;
  [[nodiscard]] int output_dims() const { return head == HeadKind::deterministic ? 2 : 5; }
  /// Modes of a prediction: `modes`, or for cvae `output_modes` (0: all).
  [[nodiscard]] int predicted_modes() const {
    return head == HeadKind::cvae && output_modes > 0 ? output_modes : modes;
  }
};

/// two_phase / spt / wta: the network's (docs/methods.md); elbo: the cvae head's evidence lower
/// bound, summed exactly over the latent's values, its KL term annealed.
enum class Strategy { two_phase, spt, wta, elbo };
[[nodiscard]] const char* to_string(Strategy s);

struct TrainingConfig {
  Strategy strategy = Strategy::two_phase;
  int mse_epochs = 6;   ///< phase 1 (weighted MSE, eq. 2.5); for spt ignored
  int nll_epochs = 4;   ///< phase 2 (weighted NLL, eq. 3); spt trains this many NLL epochs only
  int batch_size = 128;
  double learning_rate = 2e-3;
  double grad_clip_norm = 10.0;
  /// elbo: the KL term's weight rises linearly from 1 / n to 1 over the first n epochs (1: no
  /// annealing); validation always uses the full bound.
  int kl_anneal_epochs = 2;
  /// elbo: weight alpha of the mutual information between future and latent (InfoVAE), which keeps
  /// the posterior from collapsing onto one latent value.
  double mutual_information_weight = 1.0;
  std::uint64_t seed = 1;
};

enum class Resample { shuffle, bootstrap };

struct EnsembleConfig {
  int members = 1;
  Resample resample = Resample::shuffle;  ///< bootstrap: each member draws N samples with replacement
};

struct DataSource {
  std::string scenarios;            ///< folder written by `uap generate` (split.json); --data overrides
  std::uint64_t generator_seed = 0;  ///< the seed it was generated with (recorded, for reproduction)
  std::string generator_command;     ///< how to make it (recorded)
  DatasetConfig train;               ///< sampling of the train split
  DatasetConfig validation;          ///< sampling of the validation split
  bool hold_out_rare = false;        ///< leave rare-behaviour obstacles out of the training targets
};

/// Post-hoc calibration of a trained model (temperature scaling): every predicted sigma is
/// multiplied by `sigma_scale`, fitted by `uap calibrate` on the validation split so that the
/// ground truth falls inside the 1 sigma / 2 sigma ellipses as often as a Gaussian's (39 % / 86 %).
struct CalibrationConfig {
  double sigma_scale = 1.0;
  std::string fitted_on;                ///< the scenarios it was fitted on (recorded)
  double validation_inside_1sigma = 0;  ///< after scaling, on those scenarios (recorded)
  double validation_inside_2sigma = 0;
};

struct ModelConfig {
  std::string name;
  NetworkConfig network;
  DataSource data;
  TrainingConfig training;
  EnsembleConfig ensemble;
  CalibrationConfig calibration;  ///< model.yaml's `calibration:` (absent: sigma_scale 1)
};

/// Reads a model config. Unknown keys and bad values throw std::runtime_error naming the file and key.
[[nodiscard]] ModelConfig load_model_config(const std::filesystem::path& file);
[[nodiscard]] ModelConfig parse_model_config(const std::string& yaml, const std::string& name_for_errors);
/// YAML text of a config (round-trips through parse_model_config).
[[nodiscard]] std::string to_yaml(const ModelConfig& c);

/// Seed of ensemble member m (member 0 uses the training seed itself).
[[nodiscard]] std::uint64_t member_seed(std::uint64_t seed, int member);

}  // namespace uap::prediction
