// Training one ensemble member (LibTorch behind this header): two-phase (weighted MSE, eq. 2.5,
// then weighted NLL, eq. 3, from the best MSE checkpoint), SPT (NLL only) or WTA; Adam, gradient
// clipping, best-by-validation checkpoints, resumable after an interruption, deterministic given
// the seed. Bootstrap or shuffled training sets for deep ensembles.
#pragma once

#include "uap_prediction/dataset.hpp"
#include "uap_prediction/model_config.hpp"

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace uap::prediction {

struct TrainProgress {
  int member = 0;
  int epoch = 0;        ///< 0-based over all phases
  int epochs = 0;
  std::size_t batch = 0, batches = 0;
  double loss = 0.0;    ///< running mean of the epoch's training loss
  double val_loss = 0.0;  ///< of the last finished epoch (NaN before the first)
  std::string phase;    ///< "mse" or "nll"
};
using TrainProgressFn = std::function<void(const TrainProgress&)>;

struct EpochRecord {
  std::string phase;
  double train_loss = 0.0, val_loss = 0.0, seconds = 0.0;
};

struct MemberResult {
  bool already_done = false;  ///< found finished on disk; nothing trained
  double seconds = 0.0;       ///< training time of this run (all epochs when not resumed)
  std::vector<EpochRecord> epochs;
  double best_val_loss = 0.0;
  std::size_t train_samples = 0;
};

/// member_dir(model, m) = model / "member_MM".
[[nodiscard]] std::filesystem::path member_dir(const std::filesystem::path& model_dir, int member);
/// True when member_dir holds weights.pt and train.json (a finished member).
[[nodiscard]] bool member_finished(const std::filesystem::path& member_dir);

/// The training indices of member m: identity (shuffle ensembles) or n draws with replacement
/// (bootstrap, seeded by the member's seed).
[[nodiscard]] std::vector<std::size_t> member_indices(const ModelConfig& config, int member, std::size_t n);

/// Trains member m into member_dir (weights.pt, train.json; checkpoint files while running, used to
/// resume). Returns at once when the member is finished. Throws std::runtime_error on bad input.
MemberResult train_member(const ModelConfig& config, int member, const Dataset& train, const Dataset& validation,
                          const std::filesystem::path& member_dir, const TrainProgressFn& progress = {});

/// Mean validation loss of a network file under the config's final-phase loss (for tests / reports).
[[nodiscard]] double evaluate_loss(const ModelConfig& config, const std::filesystem::path& weights, const Dataset& data,
                                   bool nll_phase);

}  // namespace uap::prediction
