// Prediction metrics (paper Table 1) of any Predictor on recorded scenarios: ADE, FDE, NLL; wADE,
// wFDE, wNLL; minADE, minFDE, minNLL; calibration (ground truth inside the 1 sigma / 2 sigma
// ellipses) and mode-weight entropy. A PredictionSet's M x K components form one mixture with
// weights w[m][k] / M:
//  - ADE / FDE: of the mixture mean (for an SAU ensemble: the averaged trajectory);
//  - NLL: -log of the mixture density (for M = K = 1 the Gaussian NLL), mean over steps;
//  - wADE / wFDE / wNLL: component errors weighted by the mixture weights;
//  - minADE / minFDE / minNLL: best component (each metric minimised on its own);
//  - calibration: Mahalanobis distance under the moment-matched Gaussian of the mixture;
//  - entropy: of each member's mode weights (nats), averaged over members.
#pragma once

#include "uap_core/prediction.hpp"
#include "uap_scenario/model.hpp"

#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace uap::prediction {

/// A recorded position change above this in one 0.1 s step (300 m/s) is not a vehicle's motion.
inline constexpr double kMaxStepJumpM = 30.0;

struct PredictionMetrics {
  std::size_t samples = 0;
  std::size_t implausible_samples = 0;  ///< left out: teleporting ground truth
  double ade = 0, fde = 0, nll = 0;
  double wade = 0, wfde = 0, wnll = 0;
  double min_ade = 0, min_fde = 0, min_nll = 0;
  double inside_1sigma = 0, inside_2sigma = 0;  ///< fractions of all evaluated steps
  double mode_entropy = 0;
  /// Calibration under scaled sigmas (PredictionEvalConfig::sigma_scale_probe): for each scale s,
  /// the fractions inside 1 sigma / 2 sigma when every component's covariance is multiplied by s^2.
  std::vector<double> probe_scales, probe_inside_1sigma, probe_inside_2sigma;
};

/// Accumulates per-sample errors; finish() gives the means.
class MetricsAccumulator {
 public:
  MetricsAccumulator() = default;
  /// Also counts calibration under each of these sigma scales (see PredictionMetrics).
  explicit MetricsAccumulator(std::vector<double> probe_scales);
  /// `truth`: the ground-truth positions at the prediction's steps 0..T-1 (T = truth.size() <= steps).
  void add(const core::ObstaclePrediction& p, const std::vector<core::Vec2>& truth);
  [[nodiscard]] PredictionMetrics finish() const;
  void merge(const MetricsAccumulator& o);
  /// Samples left out because their recorded future jumps more than kMaxStepJumpM in one step.
  std::size_t implausible_samples = 0;

 private:
  PredictionMetrics sum_;
  double steps_ = 0;
  std::vector<double> probe_1_, probe_2_;
};

struct PredictionEvalConfig {
  int horizon_steps = 30;       ///< T evaluated (every sample has its full future recorded)
  int history_steps = 30;       ///< history handed to the predictor
  int min_history_steps = 5;    ///< recorded history points a target needs
  int stride_steps = 10;        ///< one evaluation time every this many steps
  int max_samples_per_scenario = 0;  ///< > 0: cap per file (evenly over its time steps)
  std::vector<double> sigma_scale_probe;  ///< sigma scales to also measure calibration under (uap calibrate)
};

/// The sigma scale whose calibration is closest to the Gaussian's (least squares over the 1 sigma
/// and 2 sigma fractions against 1 - e^-1/2 and 1 - e^-2); index into m.probe_scales.
[[nodiscard]] std::size_t best_sigma_scale(const PredictionMetrics& m);

using PredictorForScenario = std::function<std::unique_ptr<core::Predictor>(const scenario::Scenario&)>;

/// Runs the predictor on every scenario (one predictor per scenario from the factory) at every
/// stride-th step on all dynamic obstacles present then, scoring those with a full future.
/// Scenarios with dt != 0.1 s are skipped and counted in `skipped`. Throws naming the file that
/// cannot be read.
[[nodiscard]] PredictionMetrics evaluate_predictions(const std::vector<std::filesystem::path>& files,
                                                     const PredictorForScenario& make, const PredictionEvalConfig& cfg,
                                                     std::vector<std::string>* skipped = nullptr,
                                                     const std::function<void(std::size_t, std::size_t)>& progress = {});
/// Same on scenarios in memory.
[[nodiscard]] MetricsAccumulator evaluate_scenario(const scenario::Scenario& s, core::Predictor& predictor,
                                                   const PredictionEvalConfig& cfg);

}  // namespace uap::prediction
