// ConstantVelocityPredictor: the paper's CV baseline. Each observed obstacle keeps its last observed
// speed and heading; one member, one mode, a fixed covariance at every step (DESIGN §3).
#pragma once

#include "uap_core/prediction.hpp"

#include <string_view>
#include <vector>

namespace uap::prediction {

class ConstantVelocityPredictor final : public core::Predictor {
 public:
  /// `covariance`: the fixed Sigma of every predicted step (default diag(0.1, 0.1) m^2). Throws
  /// std::invalid_argument when it is not symmetric positive definite.
  explicit ConstantVelocityPredictor(core::Mat2 covariance = core::default_deterministic_covariance());

  [[nodiscard]] std::string_view name() const override { return "cv"; }
  /// Extrapolates from each obstacle's latest observed sample (position, speed, heading) to
  /// t0 + (t+1) dt, t < horizon_steps. Obstacles without an observed sample are left out. Throws
  /// std::invalid_argument for horizon_steps < 1 or dt <= 0, and when an observed state is not finite.
  [[nodiscard]] core::PredictionSet predict(const std::vector<core::ObservedObstacle>& observed, double t0_s,
                                            int horizon_steps, double dt_s) override;

 private:
  core::Mat2 covariance_;
};

}  // namespace uap::prediction
