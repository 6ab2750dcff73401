// CommonRoad goal check: a goal state is reached when every field it gives holds.
#include "uap_scenario/goal.hpp"

#include "planar.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace uap::scenario {
namespace {

// Is some angle yaw + 2*pi*k inside [lo, hi]?
bool orientation_in(const RealInterval& iv, double yaw) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  if (iv.hi - iv.lo >= kTwoPi) return true;
  const double shifted = iv.lo + std::fmod(std::fmod(yaw - iv.lo, kTwoPi) + kTwoPi, kTwoPi);
  return shifted <= iv.hi + 1e-12;
}

bool position_in(const Scenario& sc, const GoalPosition& pos, const Vec2& p) {
  for (const Shape& s : pos.shapes) {
    if (detail::point_in_shape(s, p)) return true;
  }
  for (const int id : pos.lanelets) {
    const auto it = sc.lanelets.find(id);
    if (it != sc.lanelets.end() && detail::point_in_lanelet(it->second, p)) return true;
  }
  return false;
}

}  // namespace

GoalCheck check_goal(const Scenario& scenario, const PlanningProblem& problem, const core::State& ego,
                     int time_step) {
  GoalCheck out;
  const Vec2 p(ego.x, ego.y);
  for (std::size_t i = 0; i < problem.goals.size(); ++i) {
    const GoalState& g = problem.goals[i];
    const bool place = (!g.position || position_in(scenario, *g.position, p)) &&
                       (!g.velocity || g.velocity->contains(ego.v)) &&
                       (!g.orientation || orientation_in(*g.orientation, ego.yaw));
    if (!place) continue;
    out.position_ok = true;
    if (g.time_step.contains(time_step)) {
      out.reached = true;
      out.goal_index = static_cast<int>(i);
      return out;
    }
  }
  return out;
}

std::vector<std::string> goal_kinds(const Scenario& scenario) {
  bool position = false;
  bool time = false;
  bool velocity = false;
  bool orientation = false;
  for (const PlanningProblem& pp : scenario.planning_problems) {
    for (const GoalState& g : pp.goals) {
      time = true;  // mandatory in every goal state
      position = position || g.position.has_value();
      velocity = velocity || g.velocity.has_value();
      orientation = orientation || g.orientation.has_value();
    }
  }
  std::vector<std::string> kinds;
  if (position) kinds.emplace_back("position");
  if (time) kinds.emplace_back("time");
  if (velocity) kinds.emplace_back("velocity");
  if (orientation) kinds.emplace_back("orientation");
  return kinds;
}

}  // namespace uap::scenario
