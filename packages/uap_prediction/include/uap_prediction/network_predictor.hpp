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
#include <optional>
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

/// Where the planner can be this cycle, for NetworkPredictor::set_reach: obstacles that cannot come
/// within the risk model's cut-off of any candidate's footprint over the horizon are not predicted.
/// Obstacle i is predicted when
///   |p_i - ego_position| <= radius_m + r_i + |v_i| T + 1/2 obstacle_accel_mps2 T^2
/// (p_i, v_i: its latest observed position and speed, r_i: half its diagonal, T = horizon_steps dt):
/// the obstacle's predicted means are assumed to stay within |v_i| T + 1/2 a T^2 of p_i.
struct PredictionReach {
  core::Vec2 ego_position = core::Vec2::Zero();  ///< ego's reference point now [m]
  /// The farthest any candidate's reference point gets from ego_position over the horizon, plus
  /// the ego's footprint half-diagonal, plus the risk model's cut-off (RiskParameters::cutoff_m) [m].
  double radius_m = 0.0;
  double obstacle_accel_mps2 = 10.0;  ///< bound on |mean - CV| growth of an obstacle's prediction [m/s^2]
};

/// Whether `o` (its latest observed sample) is within `reach` over horizon_s (the rule above).
/// Obstacles without an observed sample are not.
[[nodiscard]] bool within_reach(const core::ObservedObstacle& o, const PredictionReach& reach, double horizon_s);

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

  /// From the next predict() on, obstacles outside `reach` are left out of the PredictionSet (they
  /// still appear in the others' social grids, so the others' predictions do not change);
  /// std::nullopt (the default) predicts every obstacle. The caller sets it every cycle from the
  /// ego state (see PredictionReach).
  void set_reach(std::optional<PredictionReach> reach) { reach_ = reach; }

 private:
  std::shared_ptr<const Ensemble> model_;
  MapSegments map_;
  std::string name_;
  std::optional<PredictionReach> reach_;
};

}  // namespace uap::prediction
