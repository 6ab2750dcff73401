// Test scenes built in memory: a straight two-lane road along a heading with cars at constant
// speed or braking (no files, no generator).
#pragma once

#include "uap_scenario/model.hpp"

#include <cmath>

namespace uap::prediction::test {

/// Two lanes of 3.5 m along `yaw` from `origin`, `length` metres long; `cars` vehicles, car i in
/// lane i % 2, starting 12 m apart, speed 8 + i m/s, every third one braking at 1.5 m/s^2 (to 0).
inline scenario::Scenario straight_road(int cars = 6, int steps = 80, double yaw = 0.0,
                                        core::Vec2 origin = core::Vec2::Zero(), double length = 400.0) {
  scenario::Scenario s;
  s.benchmark_id = "TEST_Straight-1_1_T-1";
  s.dt = 0.1;
  const core::Vec2 dir(std::cos(yaw), std::sin(yaw)), left(-std::sin(yaw), std::cos(yaw));
  auto pt = [&](double along, double lat) { return core::Vec2(origin + along * dir + lat * left); };
  scenario::Lanelet right_lane, left_lane;
  right_lane.id = 1;
  left_lane.id = 2;
  for (double a = -50.0; a <= length; a += 25.0) {
    right_lane.right_bound.push_back(pt(a, -1.75));
    right_lane.left_bound.push_back(pt(a, 1.75));
    left_lane.right_bound.push_back(pt(a, 1.75));
    left_lane.left_bound.push_back(pt(a, 5.25));
  }
  right_lane.adjacent_left = scenario::Adjacency{2, scenario::DrivingDirection::same};
  left_lane.adjacent_right = scenario::Adjacency{1, scenario::DrivingDirection::same};
  s.lanelets[1] = right_lane;
  s.lanelets[2] = left_lane;
  for (int i = 0; i < cars; ++i) {
    scenario::Obstacle o;
    o.id = 100 + i;
    o.type = core::ObstacleType::car;
    o.shape = scenario::Rectangle{4.5, 1.8, 0.0, core::Vec2::Zero()};
    const double lat = (i % 2) * 3.5;
    double along = 12.0 * i, v = 8.0 + i;
    const double a = (i % 3 == 2) ? -1.5 : 0.0;
    for (int k = 0; k <= steps; ++k) {
      scenario::ObstacleState st;
      st.time_step = k;
      st.position = pt(along, lat);
      st.orientation = yaw;
      st.velocity = v;
      if (k == 0) o.initial_state = st;
      else o.trajectory.push_back(st);
      along += v * s.dt;
      v = std::max(0.0, v + a * s.dt);
    }
    s.obstacles.push_back(o);
  }
  return s;
}

}  // namespace uap::prediction::test
