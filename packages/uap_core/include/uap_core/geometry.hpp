// Plain geometric value types shared by every package: states, trajectories, boxes, polygons.
#pragma once

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

namespace uap::core {

using Vec2 = Eigen::Vector2d;
using Mat2 = Eigen::Matrix2d;

/// A simple polygon as its vertices, counter-clockwise, not closed (first != last).
using Polygon2 = std::vector<Vec2>;

/// Kinematic state of a vehicle's reference point (its centre) at time t_s.
struct State {
  double t_s = 0.0;        ///< time since scenario start [s]
  double x = 0.0;          ///< [m]
  double y = 0.0;          ///< [m]
  double yaw = 0.0;        ///< heading [rad]
  double v = 0.0;          ///< speed along the heading [m/s]
  double a = 0.0;          ///< longitudinal acceleration [m/s^2]
  double curvature = 0.0;  ///< path curvature [1/m]
};

/// Time-stamped states at a fixed step (default 0.1 s); states[0] is the current state.
struct Trajectory {
  double dt_s = 0.1;
  std::vector<State> states;

  [[nodiscard]] bool empty() const { return states.empty(); }
  [[nodiscard]] std::size_t size() const { return states.size(); }
  [[nodiscard]] double duration_s() const {
    return states.size() < 2 ? 0.0 : static_cast<double>(states.size() - 1) * dt_s;
  }
};

/// A rectangle of length x width centred at `center`, its length along `yaw`.
struct OrientedBox {
  Vec2 center = Vec2::Zero();
  double yaw = 0.0;
  double length = 0.0;
  double width = 0.0;

  /// Corners counter-clockwise: rear-right, front-right, front-left, rear-left.
  [[nodiscard]] std::array<Vec2, 4> corners() const;
  /// The box as a counter-clockwise polygon.
  [[nodiscard]] Polygon2 polygon() const;
  /// Unit vector along the heading.
  [[nodiscard]] Vec2 heading() const;
};

/// Footprint of a vehicle of the given size whose centre is at `s`.
[[nodiscard]] OrientedBox footprint(const State& s, double length_m, double width_m);

/// Wraps an angle to (-pi, pi].
[[nodiscard]] double wrap_angle(double a);

/// Signed area of a polygon (positive when counter-clockwise).
[[nodiscard]] double signed_area(const Polygon2& p);

/// Distance from p to the segment [a, b] [m].
[[nodiscard]] double segment_distance(const Vec2& a, const Vec2& b, const Vec2& p);

/// `n` (>= 2) points at equal fractions of the polyline's arc length (point k at k / (n - 1) of it),
/// the first and last kept exactly; a polyline of zero length gives n copies of its first point.
/// Throws std::invalid_argument for fewer than 2 points or n < 2.
[[nodiscard]] std::vector<Vec2> resample_polyline(const std::vector<Vec2>& pts, std::size_t n);

/// Points within this distance of a ring's edge count as on it [m].
inline constexpr double kOnEdge_m = 1e-9;

/// Is p inside the ring (not closed: the last vertex connects to the first)? Even-odd crossing
/// test; points on the boundary (within kOnEdge_m) count as inside, as CommonRoad's shapes are
/// closed sets. False for fewer than 3 vertices.
[[nodiscard]] bool point_in_ring(const Polygon2& ring, const Vec2& p);

/// One edge's part of point_in_ring: flips `inside` when the edge crosses the ray from p towards
/// +x, sets `on_edge` when p lies on it (for outlines walked without building the ring).
void ring_crossing(const Vec2& a, const Vec2& b, const Vec2& p, bool& inside, bool& on_edge);

}  // namespace uap::core
