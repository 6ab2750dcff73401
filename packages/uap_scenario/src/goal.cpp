// CommonRoad goal: the scenario's goal states as one core::PlanningGoal.
#include "uap_scenario/goal.hpp"

#include "uap_core/occupancy.hpp"

#include <cmath>
#include <stdexcept>

namespace uap::scenario {
namespace {

bool finite(const Vec2& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }

core::GoalArea area_of(const Shape& shape, const std::string& where) {
  if (const auto* c = std::get_if<Circle>(&shape)) {
    if (!(c->radius > 0.0) || !std::isfinite(c->radius) || !finite(c->center)) {
      throw std::invalid_argument(where + ": circle with radius " + std::to_string(c->radius) + " (must be > 0 and finite)");
    }
    return core::GoalArea::circle(c->center, c->radius);
  }
  if (const auto* r = std::get_if<Rectangle>(&shape)) {
    if (!(r->length > 0.0) || !(r->width > 0.0) || !std::isfinite(r->length) || !std::isfinite(r->width) ||
        !std::isfinite(r->orientation) || !finite(r->center)) {
      throw std::invalid_argument(where + ": rectangle " + std::to_string(r->length) + " x " + std::to_string(r->width) +
                                  " (sides must be > 0 and finite)");
    }
  } else {
    const auto& pts = std::get<Polygon>(shape).points;
    if (pts.size() < 3) throw std::invalid_argument(where + ": polygon with " + std::to_string(pts.size()) + " points (needs >= 3)");
    for (const Vec2& p : pts) {
      if (!finite(p)) throw std::invalid_argument(where + ": polygon point is not finite");
    }
  }
  return core::GoalArea::from_polygon(shape_polygon(shape, Vec2::Zero(), 0.0));
}

}  // namespace

core::PlanningGoal planning_goal(const Scenario& sc, const PlanningProblem& problem) {
  core::PlanningGoal goal;
  goal.dt_s = sc.dt;
  goal.planning_problem_id = problem.id;
  for (std::size_t i = 0; i < problem.goals.size(); ++i) {
    const GoalState& gs = problem.goals[i];
    const std::string where = "scenario " + sc.benchmark_id + ", planning problem " + std::to_string(problem.id) +
                              ", goal state " + std::to_string(i + 1);
    if (gs.time_step.hi < gs.time_step.lo) {
      throw std::invalid_argument(where + ": <time> interval [" + std::to_string(gs.time_step.lo) + ", " +
                                  std::to_string(gs.time_step.hi) + "] is empty");
    }
    core::GoalState g;
    g.step_lo = gs.time_step.lo;
    g.step_hi = gs.time_step.hi;
    if (gs.velocity) {
      if (!(gs.velocity->hi >= gs.velocity->lo)) throw std::invalid_argument(where + ": <velocity> interval is empty or NaN");
      g.velocity = core::Interval{gs.velocity->lo, gs.velocity->hi};
    }
    if (gs.orientation) {
      if (!(gs.orientation->hi >= gs.orientation->lo)) throw std::invalid_argument(where + ": <orientation> interval is empty or NaN");
      g.orientation = core::Interval{gs.orientation->lo, gs.orientation->hi};
    }
    if (gs.position) {
      for (std::size_t k = 0; k < gs.position->shapes.size(); ++k) {
        g.areas.push_back(area_of(gs.position->shapes[k], where + ", <position> shape " + std::to_string(k + 1)));
      }
      for (const int id : gs.position->lanelets) {
        const auto it = sc.lanelets.find(id);
        if (it == sc.lanelets.end()) {
          throw std::invalid_argument(where + ": <position> references lanelet " + std::to_string(id) +
                                      ", which the lanelet network does not hold");
        }
        g.areas.push_back(core::GoalArea::from_polygon(core::lanelet_polygon(it->second.left_bound, it->second.right_bound), id));
      }
    }
    goal.states.push_back(std::move(g));
  }
  return goal;
}

GoalCheck check_goal(const Scenario& scenario, const PlanningProblem& problem, const core::State& ego,
                     int time_step) {
  return planning_goal(scenario, problem).check(ego, time_step);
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
