// Field-by-field comparison of two scenario models for the tests (doubles compared exactly:
// the writer prints shortest round-trip numbers).
#pragma once

#include "uap_scenario/model.hpp"

#include <gtest/gtest.h>

#include <string>

namespace uap::scenario::testing {

inline ::testing::AssertionResult fail(const std::string& where) {
  return ::testing::AssertionFailure() << "differs at " << where;
}

inline bool same(const Vec2& a, const Vec2& b) { return a.x() == b.x() && a.y() == b.y(); }
inline bool same(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!same(a[i], b[i])) return false;
  }
  return true;
}

inline bool same(const Shape& a, const Shape& b) {
  if (a.index() != b.index()) return false;
  if (const auto* r = std::get_if<Rectangle>(&a)) {
    const auto& s = std::get<Rectangle>(b);
    return r->length == s.length && r->width == s.width && r->orientation == s.orientation &&
           same(r->center, s.center);
  }
  if (const auto* c = std::get_if<Circle>(&a)) {
    const auto& d = std::get<Circle>(b);
    return c->radius == d.radius && same(c->center, d.center);
  }
  return same(std::get<Polygon>(a).points, std::get<Polygon>(b).points);
}
inline bool same(const std::vector<Shape>& a, const std::vector<Shape>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!same(a[i], b[i])) return false;
  }
  return true;
}

inline bool same(const ObstacleState& a, const ObstacleState& b) {
  return a.time_step == b.time_step && same(a.position, b.position) && a.orientation == b.orientation &&
         a.velocity == b.velocity && a.acceleration == b.acceleration && a.yaw_rate == b.yaw_rate &&
         a.slip_angle == b.slip_angle;
}

inline bool same(const std::optional<Adjacency>& a, const std::optional<Adjacency>& b) {
  if (a.has_value() != b.has_value()) return false;
  return !a || (a->ref == b->ref && a->direction == b->direction);
}

inline ::testing::AssertionResult equal(const Scenario& a, const Scenario& b) {
  if (a.benchmark_id != b.benchmark_id) return fail("benchmark_id");
  if (a.dt != b.dt) return fail("dt");
  if (a.author != b.author || a.affiliation != b.affiliation || a.source != b.source) return fail("attributes");
  if (a.date != b.date) return fail("date");
  if (a.tags != b.tags) return fail("tags");
  if (a.lanelet_file_ids != b.lanelet_file_ids) return fail("lanelet_file_ids");
  if (a.lanelets.size() != b.lanelets.size()) return fail("lanelet count");
  for (const auto& [id, l] : a.lanelets) {
    const auto it = b.lanelets.find(id);
    if (it == b.lanelets.end()) return fail("lanelet " + std::to_string(id) + " missing");
    const Lanelet& m = it->second;
    const std::string w = "lanelet " + std::to_string(id) + " ";
    if (l.id != m.id) return fail(w + "id");
    if (!same(l.left_bound, m.left_bound) || !same(l.right_bound, m.right_bound)) return fail(w + "bounds");
    if (l.left_marking != m.left_marking || l.right_marking != m.right_marking) return fail(w + "markings");
    if (l.predecessors != m.predecessors || l.successors != m.successors) return fail(w + "topology");
    if (!same(l.adjacent_left, m.adjacent_left) || !same(l.adjacent_right, m.adjacent_right)) return fail(w + "adjacency");
    if (l.types != m.types) return fail(w + "types");
    if (l.speed_limit_mps != m.speed_limit_mps) return fail(w + "speed limit");
  }
  if (a.obstacles.size() != b.obstacles.size()) return fail("obstacle count");
  for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
    const Obstacle& o = a.obstacles[i];
    const Obstacle& p = b.obstacles[i];
    const std::string w = "obstacle " + std::to_string(o.id) + " ";
    if (o.id != p.id || o.role != p.role || o.type != p.type) return fail(w + "id/role/type");
    if (!same(o.shape, p.shape)) return fail(w + "shape");
    if (o.initial_state.has_value() != p.initial_state.has_value()) return fail(w + "initial state presence");
    if (o.initial_state && !same(*o.initial_state, *p.initial_state)) return fail(w + "initial state");
    if (o.trajectory.size() != p.trajectory.size()) return fail(w + "trajectory length");
    for (std::size_t k = 0; k < o.trajectory.size(); ++k) {
      if (!same(o.trajectory[k], p.trajectory[k])) return fail(w + "trajectory state " + std::to_string(k));
    }
    if (o.occupancy_set.size() != p.occupancy_set.size()) return fail(w + "occupancy count");
    for (std::size_t k = 0; k < o.occupancy_set.size(); ++k) {
      const auto& x = o.occupancy_set[k];
      const auto& y = p.occupancy_set[k];
      if (x.time.lo != y.time.lo || x.time.hi != y.time.hi || !same(x.shapes, y.shapes)) {
        return fail(w + "occupancy " + std::to_string(k));
      }
    }
  }
  if (a.planning_problems.size() != b.planning_problems.size()) return fail("planning problem count");
  for (std::size_t i = 0; i < a.planning_problems.size(); ++i) {
    const PlanningProblem& p = a.planning_problems[i];
    const PlanningProblem& q = b.planning_problems[i];
    const std::string w = "planning problem " + std::to_string(p.id) + " ";
    if (p.id != q.id) return fail(w + "id");
    if (!same(p.initial_state, q.initial_state)) return fail(w + "initial state");
    if (p.goals.size() != q.goals.size()) return fail(w + "goal count");
    for (std::size_t k = 0; k < p.goals.size(); ++k) {
      const GoalState& g = p.goals[k];
      const GoalState& h = q.goals[k];
      const std::string gw = w + "goal " + std::to_string(k) + " ";
      if (g.time_step.lo != h.time_step.lo || g.time_step.hi != h.time_step.hi) return fail(gw + "time");
      if (g.position.has_value() != h.position.has_value()) return fail(gw + "position presence");
      if (g.position && (!same(g.position->shapes, h.position->shapes) || g.position->lanelets != h.position->lanelets)) {
        return fail(gw + "position");
      }
      if (g.velocity.has_value() != h.velocity.has_value() ||
          (g.velocity && (g.velocity->lo != h.velocity->lo || g.velocity->hi != h.velocity->hi))) {
        return fail(gw + "velocity");
      }
      if (g.orientation.has_value() != h.orientation.has_value() ||
          (g.orientation && (g.orientation->lo != h.orientation->lo || g.orientation->hi != h.orientation->hi))) {
        return fail(gw + "orientation");
      }
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace uap::scenario::testing
