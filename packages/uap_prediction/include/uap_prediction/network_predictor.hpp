// NetworkPredictor: the trained network (one model or a deep ensemble of M members) behind the
// Predictor interface; batched inference over every observed obstacle of a step, output M x K x T
// in world coordinates (covariances rotated back, R S R^T).
#pragma once

#include "uap_core/prediction.hpp"
#include "uap_prediction/features.hpp"
#include "uap_prediction/model_config.hpp"
#include "uap_prediction/network.hpp"

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace uap::prediction {

class PackedEnsemble;  // the fast inference path (src/packed_ensemble.hpp)

/// A trained model folder: model.yaml (config, member list) + member_MM/weights.pt.
class Ensemble {
 public:
  /// Loads DIR/model.yaml and the members' weights; max_members > 0 keeps the first ones (M = 2..10
  /// of one bootstrap ensemble). Throws ModelError naming the file and the problem.
  [[nodiscard]] static std::shared_ptr<const Ensemble> load(const std::filesystem::path& dir, int max_members = 0);
  /// An in-memory ensemble (tests).
  Ensemble(ModelConfig config, std::vector<PredictionNetwork> members);

  [[nodiscard]] const ModelConfig& config() const { return config_; }
  [[nodiscard]] int members() const { return static_cast<int>(members_.size()); }
  [[nodiscard]] const PredictionNetwork& member(int m) const { return members_[static_cast<std::size_t>(m)]; }
  /// One RawPrediction per member: all members, obstacles and modes in one batched pass per layer
  /// (the members' weights stacked once, at construction).
  [[nodiscard]] std::vector<RawPrediction> predict(const std::vector<AgentFeatures>& agents) const;
  /// The same through predict_ensemble (the members' modules, stepped together): the unoptimised
  /// path predict() is tested against (equal within 1e-5 m).
  [[nodiscard]] std::vector<RawPrediction> predict_reference(const std::vector<AgentFeatures>& agents) const;

 private:
  ModelConfig config_;
  std::vector<PredictionNetwork> members_;
  std::shared_ptr<const PackedEnsemble> packed_;
};

/// Names of the model's folder files (written by `uap train`).
inline constexpr const char* kModelFile = "model.yaml";

class NetworkPredictor final : public core::Predictor {
 public:
  /// `map`: the lanelet network the obstacles drive on (for the map raster).
  NetworkPredictor(std::shared_ptr<const Ensemble> model, MapSegments map, std::string name = "network");

  [[nodiscard]] std::string_view name() const override { return name_; }
  /// Every obstacle with an observed sample gets a prediction. Steps beyond the model's horizon
  /// continue the last predicted velocity with the last covariance. A latest observation older
  /// than t0 shifts the network's steps accordingly. Deterministic heads get
  /// default_deterministic_covariance(). Throws std::invalid_argument for horizon_steps < 1 or a dt
  /// other than 0.1 s (the network's step).
  [[nodiscard]] core::PredictionSet predict(const std::vector<core::ObservedObstacle>& observed, double t0_s,
                                            int horizon_steps, double dt_s) override;

 private:
  std::shared_ptr<const Ensemble> model_;
  MapSegments map_;
  std::string name_;
};

}  // namespace uap::prediction
