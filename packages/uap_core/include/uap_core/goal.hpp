// The planning goal as CommonRoad defines it (DESIGN §7, REFERENCE_FACTS "Goal and success"):
// alternative goal states, each with a mandatory time-step interval and optional position (any of
// several areas: rectangles, circles, polygons, lanelet outlines), velocity and orientation
// intervals. The closed loop's success check and the planner read this one object.
#pragma once

#include "uap_core/geometry.hpp"

#include <optional>
#include <string>
#include <vector>

namespace uap::core {

class ReferencePath;

struct Interval {
  double lo = 0.0;
  double hi = 0.0;
  [[nodiscard]] bool contains(double x) const { return x >= lo && x <= hi; }
};

/// Is some angle yaw + 2 pi k inside [lo, hi]? (CommonRoad compares orientations modulo 2 pi.)
[[nodiscard]] bool orientation_in(const Interval& interval, double yaw);
/// The angle of `interval` closest to `yaw` (yaw itself when inside), modulo 2 pi.
[[nodiscard]] double nearest_orientation(const Interval& interval, double yaw);

/// One area of a goal position: a polygon (a rectangle's or a polygon's corners, or a lanelet's
/// outline) or a circle. The position condition holds when the ego's centre is inside any area.
struct GoalArea {
  Polygon2 polygon;            ///< empty for a circle
  Vec2 center = Vec2::Zero();  ///< the circle's centre, or the polygon's vertex mean
  double radius_m = 0.0;       ///< circle radius; 0 for polygons
  int lanelet_id = -1;         ///< the lanelet this area outlines; -1 for a shape

  [[nodiscard]] static GoalArea from_polygon(Polygon2 polygon, int lanelet_id = -1);
  [[nodiscard]] static GoalArea circle(const Vec2& center, double radius_m);
  [[nodiscard]] bool contains(const Vec2& p) const;
  /// Distance from p to the area (0 inside) [m].
  [[nodiscard]] double distance(const Vec2& p) const;
};

/// Where one area lies along a reference path (what the planner aims at).
struct GoalProjection {
  bool valid = false;
  Interval s_m;  ///< arc-length range of the area's vertices on the path
  Interval d_m;  ///< lateral range of the area's vertices
  /// Arc-length range over which the path's own points are inside the area (valid = true and
  /// on_path = false: the path passes beside the area, the ego must leave it by d_m).
  bool on_path = false;
  Interval on_path_s_m;
};

struct GoalState {
  int step_lo = 0;  ///< time-step interval (mandatory in CommonRoad)
  int step_hi = 0;
  std::vector<GoalArea> areas;  ///< position: any one of them; empty = no position condition
  std::optional<Interval> velocity;
  std::optional<Interval> orientation;
  std::vector<GoalProjection> projections;  ///< one per area, filled by PlanningGoal::project

  [[nodiscard]] bool has_position() const { return !areas.empty(); }
  [[nodiscard]] bool position_holds(const Vec2& p) const;
  /// Distance from p to the nearest area (0 inside, 0 without a position condition) [m].
  [[nodiscard]] double position_distance(const Vec2& p) const;
};

/// Which goal conditions hold for one state at one step.
struct GoalConditions {
  bool position = false;
  bool orientation = false;
  bool velocity = false;
  bool time = false;
  [[nodiscard]] bool all() const { return position && orientation && velocity && time; }
  [[nodiscard]] int failing() const { return !position + !orientation + !velocity + !time; }
};

struct GoalCheck {
  bool reached = false;      ///< every present field of some goal state holds
  bool position_ok = false;  ///< for some goal state position, velocity and orientation hold, not necessarily time
  int goal_index = -1;       ///< the goal state reached, -1 when none
};

struct PlanningGoal {
  std::vector<GoalState> states;  ///< alternatives: reaching any one is success
  double dt_s = 0.1;              ///< the scenario's time step (steps -> seconds)
  int planning_problem_id = -1;

  [[nodiscard]] bool empty() const { return states.empty(); }
  [[nodiscard]] GoalConditions conditions(std::size_t index, const State& ego, int time_step) const;
  /// The CommonRoad goal check of the ego at `time_step`.
  [[nodiscard]] GoalCheck check(const State& ego, int time_step) const;
  /// The latest step of any goal state's window (-1 without goal states).
  [[nodiscard]] int last_step() const;
  /// Fills every goal state's projections on `reference` (invalid where an area cannot be placed).
  void project(const ReferencePath& reference);

  /// A goal for tests and simple scenes: one goal state whose area is the band of the path
  /// between arc lengths [s_lo, s_hi] and lateral offsets [d_lo, d_hi] (no polygon: the planner
  /// reads the projection; contains() is tested against the path).
  [[nodiscard]] static PlanningGoal on_path(const ReferencePath& reference, double s_lo, double s_hi,
                                            double d_lo, double d_hi, double t_lo_s, double t_hi_s,
                                            double dt_s = 0.1);
};

/// Names of the conditions that fail ("position", "orientation", "velocity", "time"), joined by '+'.
[[nodiscard]] std::string failing_conditions(const GoalConditions& c);

}  // namespace uap::core
