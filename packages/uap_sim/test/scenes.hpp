// Hand-built scenes shared by the tests and benchmarks: a straight multi-lane road with obstacles
// moving at constant speed, and a constant-velocity planner.
#pragma once

#include "uap_core/planner.hpp"
#include "uap_scenario/model.hpp"

#include <cmath>

namespace uap::sim::testing {

struct MovingObstacle {
  int id;
  core::ObstacleType type;
  double length, width;
  double x0, y0, v;
};

/// Lanes of width 3.5 m along +x from x = 0 to `length_m`, lane 0's right bound at y = 0.
inline scenario::Scenario straight_road(int lanes, double length_m, const std::vector<MovingObstacle>& obstacles,
                                        int steps, double ego_x, double ego_y, double ego_v, int goal_lo, int goal_hi,
                                        double goal_x, double goal_y) {
  scenario::Scenario sc;
  sc.benchmark_id = "ZAM_UAPTest-1_1_T-1";
  sc.version = "2020a";
  for (int i = 0; i < lanes; ++i) {
    scenario::Lanelet l;
    l.id = 100 + i;
    for (int k = 0; k <= 10; ++k) {
      const double x = length_m * k / 10.0;
      l.left_bound.emplace_back(x, 3.5 * (i + 1));
      l.right_bound.emplace_back(x, 3.5 * i);
    }
    if (i + 1 < lanes) l.adjacent_left = scenario::Adjacency{101 + i, scenario::DrivingDirection::same};
    if (i > 0) l.adjacent_right = scenario::Adjacency{99 + i, scenario::DrivingDirection::same};
    sc.lanelets.emplace(l.id, l);
  }
  for (const auto& m : obstacles) {
    scenario::Obstacle o;
    o.id = m.id;
    o.type = m.type;
    o.shape = scenario::Rectangle{m.length, m.width, 0.0, core::Vec2::Zero()};
    for (int k = 0; k < steps; ++k) {
      scenario::ObstacleState s;
      s.time_step = k;
      s.position = core::Vec2(m.x0 + m.v * 0.1 * k, m.y0);
      s.velocity = m.v;
      if (k == 0) o.initial_state = s;
      else o.trajectory.push_back(s);
    }
    sc.obstacles.push_back(o);
  }
  scenario::PlanningProblem pp;
  pp.id = 9000;
  pp.initial_state.position = core::Vec2(ego_x, ego_y);
  pp.initial_state.velocity = ego_v;
  scenario::GoalState g;
  g.time_step = {goal_lo, goal_hi};
  scenario::GoalPosition pos;
  pos.shapes.push_back(scenario::Rectangle{10.0, 3.5, 0.0, core::Vec2(goal_x, goal_y)});
  g.position = pos;
  pp.goals.push_back(g);
  sc.planning_problems.push_back(pp);
  return sc;
}

/// Keeps speed and heading.
class ConstantVelocityPlanner : public core::TrajectoryPlanner {
 public:
  [[nodiscard]] std::string_view name() const override { return "cv"; }
  [[nodiscard]] core::PlanResult plan(const core::PlanningContext& c) override {
    core::PlanResult r;
    for (int i = 0; i <= 30; ++i) {
      core::State s = c.ego;
      s.t_s = c.ego.t_s + 0.1 * i;
      s.x += std::cos(s.yaw) * s.v * 0.1 * i;
      s.y += std::sin(s.yaw) * s.v * 0.1 * i;
      r.trajectory.states.push_back(s);
    }
    return r;
  }
};

}  // namespace uap::sim::testing
