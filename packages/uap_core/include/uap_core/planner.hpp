// TrajectoryPlanner: plan(PlanningContext) -> PlanResult. The sampling planner and the refined
// planner implement it; a config key picks which.
#pragma once

#include "uap_core/geometry.hpp"
#include "uap_core/goal.hpp"
#include "uap_core/prediction.hpp"
#include "uap_core/risk_model.hpp"
#include "uap_core/vehicle.hpp"

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace uap::core {

class ReferencePath;
class DrivableArea;

struct PlanningContext {
  State ego;
  VehicleParameters vehicle;
  const ReferencePath* reference = nullptr;  ///< the route's centre line (required)
  const DrivableArea* drivable = nullptr;    ///< for the road-boundary check (required)
  const PredictionSet* predictions = nullptr;
  RiskModel* risk = nullptr;  ///< the planner prepare()s it once per cycle
  /// The goal, projected on `reference` (PlanningGoal::project); null = no goal (drive on at the
  /// no-goal speed). Not owned: it outlives the call.
  const PlanningGoal* goal = nullptr;
  /// Whether PlanResult::candidates is wanted (it is only drawn); false lets a planner skip the
  /// copy, which the closed loop does on the steps it does not record.
  bool keep_candidates = true;
};

enum class PlanStatus { ok, fallback, emergency, failed };
[[nodiscard]] std::string_view to_string(PlanStatus s);

/// Check tiers of a candidate, best first.
enum class CandidateTier { valid, collision_check_failed, off_road, infeasible };
[[nodiscard]] std::string_view to_string(CandidateTier t);

struct CostTerms {
  double risk = 0.0;
  double boundary = 0.0;
  double target = 0.0;
  double global_path = 0.0;
  double total = 0.0;
  /// C_goal (sampling planner; not a term of the paper's eq. 4): while some candidate of the cycle
  /// reaches the goal within the horizon, 1 for one that does not, 0.5 k / N for one that first does
  /// at its state k of N; else 0.
  double goal = 0.0;
};

struct Candidate {
  Trajectory trajectory;
  CandidateTier tier = CandidateTier::valid;
  bool emergency = false;
  CostTerms cost;
};

struct PlanTimings {
  double total_ms = 0.0;
  double candidates_ms = 0.0;
  double checks_ms = 0.0;
  double risk_ms = 0.0;
  double refine_ms = 0.0;
};

struct PlanResult {
  Trajectory trajectory;
  PlanStatus status = PlanStatus::ok;
  std::string reason;  ///< why the status is not ok (e.g. "nlp_failed", "no_valid_candidate")
  std::vector<Candidate> candidates;
  PlanTimings timings;
};

class TrajectoryPlanner {
 public:
  virtual ~TrajectoryPlanner() = default;
  [[nodiscard]] virtual std::string_view name() const = 0;
  /// Always returns a trajectory (an emergency one when nothing passes).
  [[nodiscard]] virtual PlanResult plan(const PlanningContext& context) = 0;
};

}  // namespace uap::core
