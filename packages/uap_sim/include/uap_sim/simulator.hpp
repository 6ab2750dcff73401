// The closed loop (DESIGN §4, §7): obstacles replay their recorded trajectories (non-reactive); at
// every step the ego perceives, the predictor (if any) predicts, the planner plans and the ego moves
// to the plan's next state. Each step is checked for collision, leaving the road and the goal.
#pragma once

#include "uap_core/occupancy.hpp"
#include "uap_core/planner.hpp"
#include "uap_core/prediction.hpp"
#include "uap_core/reference_path.hpp"
#include "uap_core/risk_model.hpp"
#include "uap_core/vehicle.hpp"
#include "uap_scenario/model.hpp"
#include "uap_sim/perception.hpp"

#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace uap::sim {

enum class Outcome { success, late, collision, off_road, timeout };
[[nodiscard]] std::string_view to_string(Outcome o);
/// Throws std::invalid_argument for an unknown name.
[[nodiscard]] Outcome parse_outcome(std::string_view s);

struct SimulationConfig {
  core::VehicleParameters vehicle;  ///< the ego (default BMW 320i)
  int extra_steps = 20;             ///< timeout this many steps after the goal's end step (2 s)
  int horizon_steps = 30;           ///< prediction horizon handed to the predictor
  bool stop_at_traffic_end = true;  ///< also time out at the end of the recorded traffic (never before the goal's end)
  int record_plans_every = 0;       ///< keep the plan (candidates) and predictions every this many steps (0: never), for renders
  /// Compute each executed plan's risk (prediction) and risk (ground truth) for StepRecord (run
  /// logs, case figures, renders). Evaluations that read neither turn it off: two more risk
  /// evaluations per step that change no outcome.
  bool risk_curves = true;
};

/// What the planner saw and returned at a step (kept only where SimulationConfig asks).
struct StepSnapshot {
  core::PredictionSet predictions;
  core::PlanResult plan;
};

/// "Risk (ground truth)": the chosen plan against the obstacles' real futures.
struct GroundTruthRisk {
  const core::RiskModel* model = nullptr;  ///< e.g. uap_risk's ground_truth model
  /// Ground-truth futures of every obstacle from time t0 over the horizon.
  std::function<core::PredictionSet(double t0_s, int horizon_steps, double dt_s)> futures;
};

/// What happened at one executed step (the state the ego is in at `step`).
struct StepRecord {
  int step = 0;
  core::State ego;
  double plan_ms = 0.0;             ///< wall time of predict + plan at this step
  core::PlanStatus status = core::PlanStatus::ok;
  std::string reason;               ///< the plan's reason when its status is not ok
  int observed = 0;                 ///< obstacles perceived at this step
  int present = 0;                  ///< obstacles present (ground truth)
  std::vector<int> observed_ids;
  double risk_prediction = -1.0;    ///< risk of the chosen plan against the prediction; -1 = not computed
  double risk_ground_truth = -1.0;  ///< risk against the true futures; -1 = not computed
  std::shared_ptr<const StepSnapshot> snapshot;  ///< see SimulationConfig::record_plans_every
};

/// How close the ego came to the goal over a run (the diagnosis of a run that did not succeed).
struct GoalApproach {
  int goal_index = -1;     ///< the goal state it came closest to
  double distance_m = std::numeric_limits<double>::infinity();  ///< closest distance of the centre to that state's area (0 = inside)
  int failing = 5;         ///< failing conditions at the closest step
  int step = -1;           ///< the closest step
  std::string failed;      ///< the conditions that failed there ("time", "orientation+velocity", ...)
};

struct SimulationResult {
  Outcome outcome = Outcome::timeout;
  /// Why the run did not succeed: timeout -> never_reached | orientation | velocity |
  /// missed_in_time; collision -> rear_ended | hit_while_standing | ego_at_fault; off_road; late.
  std::string failure_cause;
  GoalApproach approach;
  int outcome_step = 0;          ///< step at which the outcome was decided
  int collision_obstacle = -1;   ///< obstacle id hit (collision only)
  int goal_index = -1;
  int limit_step = 0;            ///< the timeout step
  double mean_speed_mps = 0.0;   ///< mean ego speed over the executed steps
  double time_to_goal_s = -1.0;  ///< success / late: time from the start to reaching the goal
  int planned_steps = 0;
  double plan_ms_mean = 0.0;
  double plan_ms_max = 0.0;
  std::vector<double> plan_ms;   ///< per planned step
  std::vector<StepRecord> steps;
  core::Trajectory driven;       ///< the ego's executed states
};

/// Called after every executed step (logging, rendering).
using StepObserver = std::function<void(const StepRecord&, const std::vector<core::ObservedObstacle>&,
                                        const core::PlanResult*)>;

/// Builds the per-scenario fixtures (drivable area, route, reference path, obstacle boxes per step)
/// once; `run` can then be called with any planner.
class ClosedLoop {
 public:
  /// Throws std::invalid_argument when the problem id is not in the scenario.
  ClosedLoop(const scenario::Scenario& scenario, int planning_problem_id, SimulationConfig config = {});
  ~ClosedLoop();
  ClosedLoop(const ClosedLoop&) = delete;
  ClosedLoop& operator=(const ClosedLoop&) = delete;

  /// One closed-loop run. `predictor` and `risk` may be null (then the planner gets an empty
  /// PredictionSet and no risk model). A MemoizedPredictor's reused predictions are charged the
  /// compute time they were computed in, so plan_ms is the cycle's cost with or without the memo.
  [[nodiscard]] SimulationResult run(core::TrajectoryPlanner& planner, core::Predictor* predictor,
                                     core::RiskModel* risk, const PerceptionConfig& perception,
                                     const StepObserver& observer = {}, const GroundTruthRisk* ground_truth = nullptr) const;

  /// Ground truth at a step: every obstacle with a state then (static ones always).
  [[nodiscard]] const std::vector<WorldObstacle>& world_at(int step) const;
  [[nodiscard]] const core::DrivableArea& drivable() const;
  [[nodiscard]] const core::ReferencePath* reference() const;  ///< null when no route was found
  /// The goal both the success check and the planner read (projected on the reference path).
  [[nodiscard]] const core::PlanningGoal& goal() const;
  /// Why the goal or the route could not be built (empty when both were): the run cannot be planned.
  [[nodiscard]] const std::string& setup_error() const;
  [[nodiscard]] const scenario::PlanningProblem& problem() const { return *problem_; }
  [[nodiscard]] const scenario::Scenario& scenario() const { return *scenario_; }
  [[nodiscard]] int first_step() const { return first_step_; }
  [[nodiscard]] int limit_step() const { return limit_step_; }

  struct Check {
    bool collision = false;
    int obstacle_id = -1;
    bool off_road = false;
    std::string cause;  ///< collision: rear_ended | hit_while_standing | ego_at_fault
  };
  /// Whether a footprint that leaves the drivable area does so only by the rear overhang (the part
  /// behind the rear axle) or by less than kStartTolerance_m on every side: a start the closed
  /// loop accepts (CommonRoad files often place the ego at the map's first edge) until the whole
  /// footprint has been on the road once.
  [[nodiscard]] bool start_overhang_tolerated(const core::State& ego) const;
  static constexpr double kStartTolerance_m = 0.05;
  /// What the set-up changed, for the run's record (e.g. obstacles dropped as copies of the ego).
  [[nodiscard]] const std::vector<std::string>& notes() const { return notes_; }
  /// Collision (exact footprint overlap at the same step) and road checks of an ego state.
  [[nodiscard]] Check check(const core::State& ego, int step) const;

 private:
  struct Fixtures;
  const scenario::Scenario* scenario_;
  const scenario::PlanningProblem* problem_;
  SimulationConfig config_;
  int first_step_ = 0;
  int limit_step_ = 0;
  std::vector<std::string> notes_;
  std::unique_ptr<Fixtures> fx_;
};

/// The planning problem's goal (scenario::planning_goal) projected on `reference` when given.
[[nodiscard]] core::PlanningGoal planning_goal(const scenario::Scenario& scenario,
                                               const scenario::PlanningProblem& problem,
                                               const core::ReferencePath* reference);

/// Ego state of a planning problem's initial state (centre, t = step * dt).
[[nodiscard]] core::State initial_ego_state(const scenario::Scenario& scenario, const scenario::PlanningProblem& p);

}  // namespace uap::sim
