// Predictions shared by the runs of one scenario. The obstacles replay their recordings, so under
// a perception that does not depend on the ego (ideal, noise) every method perceives the same
// histories at a step, and every method with the same predictor computes the same PredictionSet.
// The memo keys on the predictor's identity and the exact input (every observed sample, t0,
// horizon, dt) — a different input is a miss, never a wrong answer — and keeps the time the
// computation took, which the closed loop charges to the cycle that reuses it.
#pragma once

#include "uap_core/prediction.hpp"
#include "uap_sim/methods.hpp"

#include <cstddef>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace uap::sim {

class PredictionMemo {
 public:
  struct Entry {
    core::PredictionSet prediction;
    double compute_ms = 0.0;  ///< wall time of the predict() call that computed it
  };
  /// The stored entry for `key`, or null.
  [[nodiscard]] const Entry* find(const std::string& key) const;
  /// Stores `entry` under `key` (replacing nothing: the first entry of a key stays).
  const Entry& insert(const std::string& key, Entry entry);
  /// Forgets every entry (call between scenarios: the key does not name the scenario's map).
  void clear();
  [[nodiscard]] std::size_t size() const { return entries_.size(); }
  [[nodiscard]] std::size_t hits() const { return hits_; }
  [[nodiscard]] std::size_t misses() const { return misses_; }
  void count(bool hit) { ++(hit ? hits_ : misses_); }

 private:
  std::map<std::string, Entry> entries_;
  std::size_t hits_ = 0;
  std::size_t misses_ = 0;
};

/// What makes two methods' predictors compute the same thing: the predictor type and every
/// parameter of the method except the planner's and risk model's configuration files. Empty for
/// predictor "none" (nothing to share).
[[nodiscard]] std::string predictor_identity(const MethodSpec& spec);

/// The exact input of a predict() call as a byte string (identity first).
[[nodiscard]] std::string prediction_key(std::string_view identity, const std::vector<core::ObservedObstacle>& observed,
                                         double t0_s, int horizon_steps, double dt_s);

/// Wraps a predictor: a call whose input is in the memo returns the stored PredictionSet, any
/// other call computes it with the inner predictor and stores it.
class MemoizedPredictor final : public core::Predictor {
 public:
  MemoizedPredictor(std::unique_ptr<core::Predictor> inner, std::string identity, PredictionMemo& memo);
  [[nodiscard]] std::string_view name() const override { return inner_->name(); }
  [[nodiscard]] core::PredictionSet predict(const std::vector<core::ObservedObstacle>& observed, double t0_s,
                                            int horizon_steps, double dt_s) override;
  /// When the last predict() came from the memo: the compute time of the call that computed it
  /// [ms]; nullopt when the last call computed its own prediction.
  [[nodiscard]] std::optional<double> last_reused_ms() const { return last_reused_ms_; }

 private:
  std::unique_ptr<core::Predictor> inner_;
  std::string identity_;
  PredictionMemo* memo_;
  std::optional<double> last_reused_ms_;
};

}  // namespace uap::sim
