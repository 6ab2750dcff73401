// ReplayPlanner: a TrajectoryPlanner that replays a fixed trajectory (open loop). The `witness`
// method is a ReplayPlanner over the solution file written beside a generated scenario; tests
// inject faults by replaying modified trajectories.
#pragma once

#include "uap_core/planner.hpp"

#include <string>

namespace uap::sim {

class ReplayPlanner : public core::TrajectoryPlanner {
 public:
  /// `trajectory.states[i]` is the state at time step first_step + i.
  ReplayPlanner(core::Trajectory trajectory, int first_step, std::string name = "replay");
  [[nodiscard]] std::string_view name() const override { return name_; }
  /// Returns the recorded states from the context's time step on (horizon_steps + 1 of them);
  /// past the recorded end the vehicle stands at its last recorded position.
  [[nodiscard]] core::PlanResult plan(const core::PlanningContext& context) override;

  int horizon_steps = 30;

 private:
  core::Trajectory trajectory_;
  int first_step_;
  std::string name_;
};

}  // namespace uap::sim
