// SamplingPlanner: the Frenet-lattice planner of the paper (Algorithm 2) behind
// core::TrajectoryPlanner: candidates -> checks (tiers) -> cost (eq. 4) -> tiered selection.
#pragma once

#include "uap_sampling_planner/candidates.hpp"
#include "uap_sampling_planner/config.hpp"
#include "uap_sampling_planner/cost.hpp"
#include "uap_sampling_planner/feasibility.hpp"

#include "uap_core/planner.hpp"

#include <memory>
#include <string>
#include <vector>

namespace uap::planning {

/// What the last plan() found beyond core::PlanResult (index-aligned with its candidates).
struct SamplingPlanDetails {
  RejectionCounts rejections;           ///< first failing check per candidate (`none` = valid)
  std::vector<CandidateInfo> info;      ///< per candidate
  int selected = -1;                    ///< index of the chosen candidate, -1 when none (failed)
  int primary_count = 0;                ///< candidates [0, primary_count) are primary, the rest emergency
  double desired_speed_mps = 0.0;       ///< the speed C_t compares against
  GoalTarget target;                    ///< the goal state / area this cycle aimed at
  bool goal_in_reach = false;           ///< some feasible candidate reaches the goal within the horizon (C_goal active)
  bool low_speed = false;               ///< the lateral profiles were planned over s
  int risk_evaluations = 0;             ///< candidates whose C_r was computed (fewer with selection.lazy_risk)
};

class SamplingPlanner final : public core::TrajectoryPlanner {
 public:
  /// Throws std::invalid_argument when the config does not validate.
  explicit SamplingPlanner(SamplingPlannerConfig config = {});

  [[nodiscard]] std::string_view name() const override { return "sampling"; }
  /// Always returns a trajectory of horizon_steps + 1 states (states[0] = context.ego). Throws
  /// std::invalid_argument when context.reference is null; a null drivable area skips the
  /// road-boundary check, a null risk / predictions gives C_r = 0 and no preliminary check.
  /// context.risk is prepare()d here once per call (see README "Limitations").
  [[nodiscard]] core::PlanResult plan(const core::PlanningContext& context) override;

  [[nodiscard]] const SamplingPlanDetails& last_details() const { return details_; }

  /// The checks and cost of this cycle's plan() applied to another trajectory of the same cycle
  /// (e.g. a refined one): feasibility, road boundary, the preliminary collision check against the
  /// risk model plan() prepared, then eq. 4 with this cycle's desired speed. Call after plan() with
  /// the same context.
  struct Score {
    Rejection rejection = Rejection::none;  ///< first failing check, `none` when it passes
    core::CostTerms cost;                   ///< filled when it passes
  };
  [[nodiscard]] Score score(const core::PlanningContext& context, const core::Trajectory& trajectory) const;
  [[nodiscard]] const SamplingPlannerConfig& config() const { return config_; }
  /// The lateral offset C_g measured against at arc length s in the last plan() [m].
  [[nodiscard]] double lateral_target_m(double s) const { return generator_.offset_reference(s); }

 private:
  void check(const core::PlanningContext& context);
  void check_road_boundary(const core::PlanningContext& context);
  /// reach_[i]: the first state of candidate i inside the goal (-1: none); goal_in_reach_: some
  /// feasible candidate reaches it (C_goal then counts the others' misses).
  void find_goal_reach(const core::PlanningContext& context);
  /// The cost terms without C_r (risk 0): a lower bound of the total.
  void evaluate_bound(std::size_t i);
  void evaluate_cost(std::size_t i, const core::PlanningContext& context, bool with_risk);
  [[nodiscard]] int select(const core::PlanningContext& context, bool with_risk, core::PlanResult& result);

  SamplingPlannerConfig config_;
  CandidateGenerator generator_;
  std::vector<core::Candidate> candidates_;  // reused across cycles
  SamplingPlanDetails details_;
  std::vector<char> cost_done_;       // 0: nothing, 1: terms without C_r, 2: all terms
  std::vector<int> order_;            // scratch of the selection
  std::vector<core::Vec2> headings_;  // unit heading of every candidate state (road-boundary check)
  std::vector<int> family_;           // scratch of the road-boundary check
  std::vector<int> off_road_;         // first off-road step per candidate
  GoalReach goal_reach_;
  std::vector<int> reach_;            // first state inside the goal per candidate, -1 when none
  bool goal_in_reach_ = false;
  const core::ReferencePath* last_reference_ = nullptr;  // warm start of the ego's projection
  double last_s_ = -1.0;
  double last_t_ = 0.0;
};

/// Builds a planner from a config node / file (the sim's factory uses these).
[[nodiscard]] std::unique_ptr<SamplingPlanner> make_sampling_planner(const YAML::Node& node,
                                                                     std::string_view source = "<yaml>");
[[nodiscard]] std::unique_ptr<SamplingPlanner> make_sampling_planner_from_file(const std::string& path);

}  // namespace uap::planning
