// The `refined` TrajectoryPlanner (DESIGN §6): the sampling planner's selection refined by the Ipopt
// NLP of uap_refiner, then re-scored with the sampling planner's checks and cost (the exact
// RiskModel included); the better of the two is executed. Every fallback has a reason.
#pragma once

#include "uap_core/planner.hpp"
#include "uap_refiner/refiner.hpp"
#include "uap_sampling_planner/sampling_planner.hpp"

#include <string_view>

namespace uap::sim {

/// The comfort part of the comparison: k_jerk * mean |jerk| + k_steering_rate * mean |steering
/// rate| over the plan, measured as the evaluation measures the driven trajectory (jerk from the
/// speeds, steering angle atan(L kappa)), starting from the ego's current a and curvature.
[[nodiscard]] double comfort_cost(const core::Trajectory& trajectory, const core::State& ego, double wheelbase_m,
                                  const refiner::ComparisonConfig& weights);

/// The least gap between the planned states and the predicted obstacle means at the same steps
/// (every member and mode): centre distance minus half the ego's and the obstacle's lengths [m];
/// +inf without predictions in the horizon.
[[nodiscard]] double prediction_clearance(const core::Trajectory& trajectory, const core::PredictionSet& predictions,
                                          double ego_length_m);

/// Does the ego's footprint, grown by `margin_m` on every side, overlap an obstacle's box at some
/// predicted mean (any member and mode) at a state of the trajectory? The obstacle's heading is
/// ObstaclePrediction::heading (its mean's motion).
[[nodiscard]] bool overlaps_prediction(const core::Trajectory& trajectory, const core::PredictionSet& predictions,
                                       double ego_length_m, double ego_width_m, double margin_m);

/// The margin of overlaps_prediction in the refined planner's comparison [m].
inline constexpr double kRefinedOverlapMargin_m = 0.2;

/// Below this gap to a predicted obstacle the refined trajectory may not come closer than the sampled one [m].
inline constexpr double kRefinedClearance_m = 5.0;

class RefinedPlanner final : public core::TrajectoryPlanner {
 public:
  RefinedPlanner(planning::SamplingPlannerConfig sampling, refiner::RefinerConfig refiner);

  [[nodiscard]] std::string_view name() const override { return "refined"; }
  /// The sampled plan when the sampling planner found no ok plan (fallback / emergency tiers are
  /// not refined), or with `reason` nlp_failed | cpu_limit (Ipopt did not converge),
  /// infeasible_after_check/<check> (the refined trajectory fails that check of the sampling
  /// planner), riskier_than_sampled (a higher C_r under the method's risk model), closer_than_sampled
  /// (prediction_clearance below both the sampled plan's and kRefinedClearance_m), overlaps_prediction
  /// (its footprint meets a predicted obstacle's box, kRefinedOverlapMargin_m, where the sampled one's does not),
  /// goal_window_within_horizon (not refined: the NLP knows no goal) or worse_than_sampled (its
  /// eq. 4 cost plus comfort_cost is higher) and status `fallback`; otherwise the refined
  /// trajectory, status `ok`.
  /// When the sampling stage finds no valid candidate while the last cycle executed a refined
  /// trajectory, that trajectory's rest (from the current time, extended at constant speed and
  /// heading to the horizon, states[0] = the ego) is scored like a refined one and, when it passes
  /// every check, executed (status `ok`, reason previous_refined): refinement moved the ego off the
  /// lattice's states, so the lattice alone may find no escape from where the refined plan leads.
  /// timings.refine_ms is the Ipopt solve.
  [[nodiscard]] core::PlanResult plan(const core::PlanningContext& context) override;

 private:
  /// The rest of last_refined_ from the ego's time as a full-horizon trajectory; empty when none.
  [[nodiscard]] core::Trajectory continuation(const core::State& ego, int steps) const;

  planning::SamplingPlanner sampling_;
  refiner::Refiner refiner_;
  core::Trajectory last_refined_;  ///< the refined trajectory executed last cycle (empty: none)
};

}  // namespace uap::sim
