// RiskModel: risk of one ego trajectory against a PredictionSet, with its breakdown, and the
// preliminary collision check of Algorithm 2. Implemented by uap_risk; planners only see this.
#pragma once

#include "uap_core/geometry.hpp"
#include "uap_core/prediction.hpp"
#include "uap_core/vehicle.hpp"

#include <string>
#include <string_view>
#include <vector>

namespace uap::core {

struct ObstacleRisk {
  int obstacle_id = -1;
  double risk = 0.0;               ///< this obstacle's contribution to the total
  std::vector<double> per_step;    ///< risk at each step (after the model's aggregation over modes/members)
  std::vector<double> per_member;  ///< g_ale result of each member (size M)
  std::vector<double> per_mode;    ///< risk of each mode, averaged over members (size K)
};

struct RiskResult {
  double total = 0.0;
  std::vector<ObstacleRisk> per_obstacle;
};

struct PreliminaryCheckResult {
  bool pass = true;
  double collision_rate = 0.0;  ///< the value compared against CC_th1 / CC_th2
  int obstacle_id = -1;         ///< the obstacle that failed the check, -1 when passed
};

/// Use per planning cycle: prepare() once with the cycle's predictions, then total() for every
/// candidate (the hot path: allocation-free, per-Gaussian work reused), and evaluate() /
/// preliminary_check() where the breakdown or the check is needed.
class RiskModel {
 public:
  virtual ~RiskModel() = default;
  [[nodiscard]] virtual std::string_view name() const = 0;
  /// Binds this cycle's predictions and the ego vehicle; precomputes what every candidate reuses.
  virtual void prepare(const PredictionSet& predictions, const VehicleParameters& ego) = 0;
  /// C_r of one candidate against the prepared predictions (throws std::logic_error when not prepared).
  [[nodiscard]] virtual double total(const Trajectory& trajectory) const = 0;
  /// Algorithm 2's preliminary check of one candidate against the prepared predictions (the hot-path
  /// form of the three-argument overload; throws std::logic_error when not prepared).
  [[nodiscard]] virtual PreliminaryCheckResult preliminary_check(const Trajectory& trajectory) const = 0;
  /// Risk C_r of the ego trajectory (ego footprint from `ego`) against the predictions.
  [[nodiscard]] virtual RiskResult evaluate(const Trajectory& trajectory, const VehicleParameters& ego,
                                            const PredictionSet& predictions) const = 0;
  /// Algorithm 2's collision check of the trajectory against the representative (mean) trajectories.
  [[nodiscard]] virtual PreliminaryCheckResult preliminary_check(const Trajectory& trajectory,
                                                                 const VehicleParameters& ego,
                                                                 const PredictionSet& predictions) const = 0;
};

}  // namespace uap::core
