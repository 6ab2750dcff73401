// OraclePredictor: the obstacles' true futures (from the scenario's recorded trajectories) with a
// small fixed covariance: an upper bound that isolates planner failures from prediction failures
// (not in the paper). Also the source of "risk (ground truth)".
#pragma once

#include "uap_core/prediction.hpp"
#include "uap_scenario/model.hpp"

#include <string_view>
#include <unordered_map>
#include <vector>

namespace uap::sim {

class OraclePredictor final : public core::Predictor {
 public:
  /// Keeps a pointer to `scenario` (it must outlive the predictor). `covariance` must be symmetric
  /// positive definite (std::invalid_argument otherwise); default diag(0.01, 0.01) m^2.
  explicit OraclePredictor(const scenario::Scenario& scenario, core::Mat2 covariance = default_covariance());
  [[nodiscard]] static core::Mat2 default_covariance();

  [[nodiscard]] std::string_view name() const override { return "oracle"; }
  /// The true future of every perceived obstacle (by id) at t0 + (t+1) dt; past the end of an
  /// obstacle's recording its last state is held. Obstacles the scenario does not know are left out.
  [[nodiscard]] core::PredictionSet predict(const std::vector<core::ObservedObstacle>& observed, double t0_s,
                                            int horizon_steps, double dt_s) override;
  /// The true future of every dynamic obstacle present at the step of t0 and every static one (ground truth, no perception).
  [[nodiscard]] core::PredictionSet predict_all(double t0_s, int horizon_steps, double dt_s) const;

 private:
  /// A dynamic or static obstacle with an initial state (what the oracle predicts).
  [[nodiscard]] static bool known(const scenario::Obstacle& o);
  [[nodiscard]] bool add(core::PredictionSet& set, const scenario::Obstacle& o, int k0, int horizon_steps) const;
  const scenario::Scenario* scenario_;
  core::Mat2 covariance_;
  std::unordered_map<int, const scenario::Obstacle*> by_id_;
};

}  // namespace uap::sim
