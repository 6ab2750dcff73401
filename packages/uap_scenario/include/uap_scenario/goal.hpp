// CommonRoad goal check (DESIGN §7, REFERENCE_FACTS "Goal and success").
#pragma once

#include "uap_core/geometry.hpp"
#include "uap_scenario/model.hpp"

#include <string>
#include <vector>

namespace uap::scenario {

struct GoalCheck {
  bool reached = false;    ///< every present field of some goal state holds
  bool position_ok = false;  ///< for some goal state, position (and velocity/orientation) hold but maybe not time
  int goal_index = -1;     ///< which goal state was reached, -1 when none
};

/// Checks the ego state at `time_step` against every goal state of the problem. Position is
/// tested with the ego's centre point (CommonRoad semantics); lanelet goals use the lanelet
/// polygons of the scenario; orientation intervals are compared modulo 2*pi.
[[nodiscard]] GoalCheck check_goal(const Scenario& scenario, const PlanningProblem& problem,
                                   const core::State& ego, int time_step);

/// The kinds of goal fields present over all planning problems: "position", "time", "velocity",
/// "orientation" (in that order, without duplicates).
[[nodiscard]] std::vector<std::string> goal_kinds(const Scenario& scenario);

}  // namespace uap::scenario
