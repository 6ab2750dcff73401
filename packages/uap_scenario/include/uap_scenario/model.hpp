// The CommonRoad scenario model: what the reader fills and the writer writes (format 2020a),
// normalised across format versions (times are integer steps; obstacles always have an initial state).
#pragma once

#include "uap_core/geometry.hpp"
#include "uap_core/obstacle_type.hpp"

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace uap::scenario {

using core::Vec2;

struct IntInterval {
  int lo = 0;
  int hi = 0;
  [[nodiscard]] bool contains(int x) const { return x >= lo && x <= hi; }
};
struct RealInterval {
  double lo = 0.0;
  double hi = 0.0;
  [[nodiscard]] bool contains(double x) const { return x >= lo && x <= hi; }
};

enum class DrivingDirection { same, opposite };

struct Adjacency {
  int ref = -1;
  DrivingDirection direction = DrivingDirection::same;
};

struct Lanelet {
  int id = -1;
  std::vector<Vec2> left_bound;
  std::vector<Vec2> right_bound;
  std::string left_marking;   ///< 2020a lineMarking of the left bound; empty when not given
  std::string right_marking;
  std::vector<int> predecessors;
  std::vector<int> successors;
  std::optional<Adjacency> adjacent_left;
  std::optional<Adjacency> adjacent_right;
  std::vector<std::string> types;      ///< 2020a laneletType values
  std::optional<double> speed_limit_mps;  ///< 2017a-2018b speedLimit
  /// Centre line: the mean of the two bounds after resampling them to the same number of points.
  [[nodiscard]] std::vector<Vec2> center_line() const;
};

struct Rectangle {
  double length = 0.0;
  double width = 0.0;
  double orientation = 0.0;
  Vec2 center = Vec2::Zero();
};
struct Circle {
  double radius = 0.0;
  Vec2 center = Vec2::Zero();
};
struct Polygon {
  std::vector<Vec2> points;
};
using Shape = std::variant<Rectangle, Circle, Polygon>;

/// Polygon of a shape placed at a position / orientation (rectangles and polygons are rotated,
/// circles approximated by 16 vertices).
[[nodiscard]] core::Polygon2 shape_polygon(const Shape& shape, const Vec2& position, double orientation);

/// A state of an obstacle trajectory or an initial state; optional fields absent in the file
/// stay empty.
struct ObstacleState {
  int time_step = 0;
  Vec2 position = Vec2::Zero();
  double orientation = 0.0;
  double velocity = 0.0;
  std::optional<double> acceleration;
  std::optional<double> yaw_rate;
  std::optional<double> slip_angle;
};

/// The recorded state as a core::State at time `t_s` (a missing acceleration is 0); the obstacle's
/// own frame, before any shape offset.
[[nodiscard]] core::State to_state(const ObstacleState& s, double t_s);

/// Occupancy of a set-based prediction at a time step (interval of steps).
struct Occupancy {
  IntInterval time;
  std::vector<Shape> shapes;
};

enum class ObstacleRole { dynamic_obstacle, static_obstacle, environment_obstacle, phantom_obstacle };

struct Obstacle {
  int id = -1;
  ObstacleRole role = ObstacleRole::dynamic_obstacle;
  core::ObstacleType type = core::ObstacleType::unknown;
  Shape shape;
  std::optional<ObstacleState> initial_state;  ///< absent only for phantom / occupancy-only obstacles
  std::vector<ObstacleState> trajectory;       ///< states after the initial one, ascending steps
  std::vector<Occupancy> occupancy_set;

  /// Bounding length / width of the shape (for boxes, predictors and harm).
  [[nodiscard]] double length() const;
  [[nodiscard]] double width() const;
  /// The state at a time step (initial state or trajectory), std::nullopt when not present then.
  [[nodiscard]] std::optional<ObstacleState> state_at(int time_step) const;
  /// Last time step with a state.
  [[nodiscard]] int last_step() const;
};

/// Goal position: a shape list, or references to lanelets (reached on any of them).
struct GoalPosition {
  std::vector<Shape> shapes;
  std::vector<int> lanelets;
  [[nodiscard]] bool empty() const { return shapes.empty() && lanelets.empty(); }
};

struct GoalState {
  IntInterval time_step;  ///< mandatory
  std::optional<GoalPosition> position;
  std::optional<RealInterval> velocity;
  std::optional<RealInterval> orientation;
};

struct PlanningProblem {
  int id = -1;
  ObstacleState initial_state;
  std::vector<GoalState> goals;  ///< alternatives: reaching any one is enough (may be empty in real files)
};

struct Scenario {
  std::string benchmark_id;
  std::string version;  ///< commonRoadVersion as read ("2017a" ... "2020a")
  double dt = 0.1;
  std::string author;
  std::string affiliation;
  std::string source;
  std::string date;
  std::vector<std::string> tags;
  std::map<int, Lanelet> lanelets;
  std::vector<Obstacle> obstacles;
  std::vector<PlanningProblem> planning_problems;
  /// Lanelets whose id in the file does not fit an int (seen in a converted map): the model gives
  /// them negative ids (-1, -2, ... in ascending order of the file id) and the writer puts the
  /// file id back. Model id -> file id.
  std::map<int, std::int64_t> lanelet_file_ids;

  [[nodiscard]] const Lanelet& lanelet(int id) const;  ///< throws std::out_of_range naming the id
  [[nodiscard]] std::size_t count(ObstacleRole role) const;
};

}  // namespace uap::scenario
