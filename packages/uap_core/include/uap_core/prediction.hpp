// PredictionSet: the whole predictive distribution P of the paper, M members x K modes x T steps of
// bivariate Gaussians per obstacle, and the Predictor interface that produces it.
#pragma once

#include "uap_core/geometry.hpp"
#include "uap_core/obstacle_type.hpp"

#include <optional>
#include <string_view>
#include <vector>

namespace uap::core {

struct Gaussian2 {
  Vec2 mean = Vec2::Zero();
  Mat2 cov = Mat2::Identity();
};

/// The fixed covariance deterministic predictors fill in (DESIGN §3): diag(0.1, 0.1) m^2.
[[nodiscard]] Mat2 default_deterministic_covariance();

/// What is wrong with a covariance, or nullptr when it is finite, symmetric and strictly positive
/// definite (the test ObstaclePrediction::validate applies to every step).
[[nodiscard]] const char* covariance_problem(const Mat2& cov);

/// Prediction of one obstacle: members x modes x steps, step t at time t0 + (t+1) * dt.
class ObstaclePrediction {
 public:
  ObstaclePrediction() = default;
  ObstaclePrediction(int obstacle_id, ObstacleType type, double length_m, double width_m,
                     int members, int modes, int steps);

  [[nodiscard]] int obstacle_id() const { return obstacle_id_; }
  [[nodiscard]] ObstacleType type() const { return type_; }
  [[nodiscard]] double length_m() const { return length_m_; }
  [[nodiscard]] double width_m() const { return width_m_; }
  [[nodiscard]] int members() const { return members_; }
  [[nodiscard]] int modes() const { return modes_; }
  [[nodiscard]] int steps() const { return steps_; }

  [[nodiscard]] const Gaussian2& at(int m, int k, int t) const { return g_[index(m, k, t)]; }
  Gaussian2& at(int m, int k, int t) { return g_[index(m, k, t)]; }
  /// Mode weight w[m][k]; the weights of a member sum to 1.
  [[nodiscard]] double weight(int m, int k) const { return w_[static_cast<std::size_t>(m * modes_ + k)]; }
  void set_weight(int m, int k, double w) { w_[static_cast<std::size_t>(m * modes_ + k)] = w; }
  /// Heading of the obstacle at step t from the motion of its mean (the observed heading while the
  /// mean moves less than 1 cm), for footprint placement.
  [[nodiscard]] double heading(int m, int k, int t) const;
  void set_initial_heading(double yaw) { initial_heading_ = yaw; }
  [[nodiscard]] double initial_heading() const { return initial_heading_; }
  /// Observed speed at prediction time [m/s] (harm uses it before the means move).
  void set_initial_speed(double v_mps) { initial_speed_ = v_mps; }
  [[nodiscard]] double initial_speed() const { return initial_speed_; }

  /// Throws std::invalid_argument when a weight row does not sum to 1, a number is not finite or
  /// a covariance is not symmetric positive definite.
  void validate() const;

 private:
  [[nodiscard]] std::size_t index(int m, int k, int t) const {
    return static_cast<std::size_t>((m * modes_ + k) * steps_ + t);
  }
  int obstacle_id_ = -1;
  ObstacleType type_ = ObstacleType::unknown;
  double length_m_ = 0.0;
  double width_m_ = 0.0;
  int members_ = 0;
  int modes_ = 0;
  int steps_ = 0;
  std::vector<double> w_;
  std::vector<Gaussian2> g_;
  double initial_heading_ = 0.0;  // used while the mean does not move
  double initial_speed_ = 0.0;
};

struct PredictionSet {
  double t0_s = 0.0;  ///< time of the observation the prediction was made from
  double dt_s = 0.1;
  std::vector<ObstaclePrediction> obstacles;
  /// How old the prediction is when used (DDS deadline handling) [s]; 0 when fresh.
  double age_s = 0.0;
};

/// One observed sample of an obstacle; `observed == false` marks a gap (occluded / out of range).
struct ObservedSample {
  int step = 0;
  bool observed = false;
  State state;
};

/// What the ego perceives of one obstacle: its class, size and observed history (oldest first,
/// the last entry is the current step).
struct ObservedObstacle {
  int id = -1;
  ObstacleType type = ObstacleType::unknown;
  double length_m = 0.0;
  double width_m = 0.0;
  std::vector<ObservedSample> history;
};

/// Turns observed obstacles into a PredictionSet over a horizon. CV, oracle, the network and its
/// ensembles implement it.
class Predictor {
 public:
  virtual ~Predictor() = default;
  [[nodiscard]] virtual std::string_view name() const = 0;
  [[nodiscard]] virtual PredictionSet predict(const std::vector<ObservedObstacle>& observed,
                                              double t0_s, int horizon_steps, double dt_s) = 0;
};

}  // namespace uap::core
