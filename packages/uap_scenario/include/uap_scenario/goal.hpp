// CommonRoad goal check (DESIGN §7, REFERENCE_FACTS "Goal and success"): the planning problem's
// goal as one core::PlanningGoal, which the closed loop's success check and the planner both read.
#pragma once

#include "uap_core/goal.hpp"
#include "uap_scenario/model.hpp"

#include <string>
#include <vector>

namespace uap::scenario {

using core::GoalCheck;

/// The planning problem's goal: every goal state (alternatives), every shape of its position
/// (rectangles and polygons as polygons, circles exactly) and every referenced lanelet (its
/// outline), the time-step, velocity and orientation intervals. Throws std::invalid_argument
/// naming the scenario, the planning problem and the element when a goal references a lanelet
/// the map lacks or a shape is degenerate (non-finite, fewer than 3 polygon points, radius or
/// side <= 0), or an interval is empty.
[[nodiscard]] core::PlanningGoal planning_goal(const Scenario& scenario, const PlanningProblem& problem);

/// Checks the ego state at `time_step` against every goal state of the problem (builds the goal
/// each call: the closed loop builds it once and calls core::PlanningGoal::check). Position is
/// tested with the ego's centre point (CommonRoad semantics); orientation modulo 2*pi.
[[nodiscard]] GoalCheck check_goal(const Scenario& scenario, const PlanningProblem& problem,
                                   const core::State& ego, int time_step);

/// The kinds of goal fields present over all planning problems: "position", "time", "velocity",
/// "orientation" (in that order, without duplicates).
[[nodiscard]] std::vector<std::string> goal_kinds(const Scenario& scenario);

}  // namespace uap::scenario
