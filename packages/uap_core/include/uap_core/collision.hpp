// Overlap of oriented boxes and convex polygons: the project's one separating-axis test (inline,
// for the hot paths: the risk models' preliminary checks, the generator's validation), FCL's
// narrowphase for exact box queries (the closed loop's collisions), and one box against all
// obstacles of a time step through an FCL broadphase manager. FCL stays behind this header (pimpl).
#pragma once

#include "uap_core/geometry.hpp"

#include <cmath>
#include <memory>
#include <span>
#include <vector>

namespace uap::core {

/// Do two oriented boxes overlap (touching counts)? FCL narrowphase (agrees with the separating-axis
/// test below on random pairs: test BoxesOverlap.AgreesWithCgalOnRandomPairs).
[[nodiscard]] bool boxes_overlap(const OrientedBox& a, const OrientedBox& b);

/// An oriented box as the separating-axis test takes it: centre, heading as (cos, sin), half sizes.
struct BoxFrame {
  double cx = 0.0, cy = 0.0;
  double c = 1.0, s = 0.0;  ///< cos and sin of the heading
  double half_length = 0.0, half_width = 0.0;
  /// `box` grown by `margin` [m] on every side.
  [[nodiscard]] static BoxFrame of(const OrientedBox& box, double margin = 0.0) {
    const Vec2 h = box.heading();
    return {box.center.x(), box.center.y(), h.x(), h.y(), 0.5 * box.length + margin, 0.5 * box.width + margin};
  }
};

/// Separating-axis test of two oriented boxes (touching counts): the four edge normals. Exact for
/// rectangles; no allocation, no validation (callers pass finite boxes).
[[nodiscard]] inline bool boxes_overlap(const BoxFrame& a, const BoxFrame& b) {
  const double dx = b.cx - a.cx;
  const double dy = b.cy - a.cy;
  const double axes[4][2] = {{a.c, a.s}, {-a.s, a.c}, {b.c, b.s}, {-b.s, b.c}};
  for (const auto& u : axes) {
    const double ra = a.half_length * std::abs(a.c * u[0] + a.s * u[1]) + a.half_width * std::abs(-a.s * u[0] + a.c * u[1]);
    const double rb = b.half_length * std::abs(b.c * u[0] + b.s * u[1]) + b.half_width * std::abs(-b.s * u[0] + b.c * u[1]);
    if (std::abs(dx * u[0] + dy * u[1]) > ra + rb) return false;
  }
  return true;
}

/// Separating-axis test of two convex polygons (vertices in order, either orientation): they
/// overlap unless some edge normal separates them by more than `tolerance` [m] (so touching and
/// gaps up to the tolerance count as overlap). Degenerate edges (< 1e-6 m) are skipped.
[[nodiscard]] bool convex_polygons_overlap(std::span<const Vec2> a, std::span<const Vec2> b, double tolerance);

/// The obstacles of one time step in an FCL broadphase manager (dynamic AABB tree).
class ObstacleBroadphase {
 public:
  ObstacleBroadphase();
  ~ObstacleBroadphase();
  ObstacleBroadphase(ObstacleBroadphase&&) noexcept;
  ObstacleBroadphase& operator=(ObstacleBroadphase&&) noexcept;
  ObstacleBroadphase(const ObstacleBroadphase&) = delete;
  ObstacleBroadphase& operator=(const ObstacleBroadphase&) = delete;

  /// Replaces the obstacle set (ids are the caller's, e.g. CommonRoad obstacle ids).
  void set_obstacles(const std::vector<int>& ids, const std::vector<OrientedBox>& boxes);
  [[nodiscard]] std::size_t size() const;
  /// True when `box` overlaps any obstacle; allocation-free after the first call.
  [[nodiscard]] bool collides(const OrientedBox& box) const;
  /// Ids of every obstacle `box` overlaps, ascending.
  [[nodiscard]] std::vector<int> colliding_ids(const OrientedBox& box) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace uap::core
