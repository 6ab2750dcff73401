// ReplayPlanner: replays a recorded trajectory from the context's time step on.
#include "uap_sim/replay_planner.hpp"

#include <algorithm>
#include <cmath>

namespace uap::sim {

ReplayPlanner::ReplayPlanner(core::Trajectory trajectory, int first_step, std::string name)
    : trajectory_(std::move(trajectory)), first_step_(first_step), name_(std::move(name)) {}

core::PlanResult ReplayPlanner::plan(const core::PlanningContext& context) {
  core::PlanResult r;
  r.trajectory.dt_s = trajectory_.dt_s;
  const int k = static_cast<int>(std::lround(context.ego.t_s / trajectory_.dt_s));
  const int n = static_cast<int>(trajectory_.states.size());
  if (n == 0) {
    r.status = core::PlanStatus::failed;
    r.reason = "empty_trajectory";
    r.trajectory.states.push_back(context.ego);
    return r;
  }
  for (int i = 0; i <= horizon_steps; ++i) {
    const int idx = k + i - first_step_;
    core::State s;
    if (idx < 0) {
      s = trajectory_.states.front();
    } else if (idx >= n) {
      s = trajectory_.states.back();  // past the recorded end: standing at the last position
      s.v = 0.0;
      s.a = 0.0;
    } else {
      s = trajectory_.states[static_cast<std::size_t>(idx)];
    }
    s.t_s = (k + i) * trajectory_.dt_s;
    r.trajectory.states.push_back(s);
  }
  if (k - first_step_ + 1 >= n) {
    r.status = core::PlanStatus::fallback;
    r.reason = "past_recorded_end";
  }
  return r;
}

}  // namespace uap::sim
