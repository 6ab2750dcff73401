// Occupancy with CGAL: lanelet polygons, the drivable area as their union, footprint containment
// and polygon-polygon intersection. CGAL stays behind this header (pimpl): including it is cheap.
#pragma once

#include "uap_core/geometry.hpp"

#include <memory>
#include <vector>

namespace uap::core {

/// The polygon of a lanelet: left bound forward, right bound backward, reversed when that is
/// clockwise (the usual case, as the area lies right of the left bound) so the result is
/// counter-clockwise. The bound with fewer points gets points inserted on its longest segments so
/// both halves have the same count: vertex i of one half faces vertex i of the other, which lets
/// DrivableArea decompose a self-intersecting lanelet into quads. Duplicate points are kept.
/// Throws std::invalid_argument when a bound has fewer than 2 points or a point is not finite.
[[nodiscard]] Polygon2 lanelet_polygon(const std::vector<Vec2>& left_bound,
                                       const std::vector<Vec2>& right_bound);

/// True when the two polygons share any area or boundary point (exact, CGAL).
[[nodiscard]] bool polygons_intersect(const Polygon2& a, const Polygon2& b);

/// Area of the intersection of two simple polygons [m^2] (exact, CGAL).
[[nodiscard]] double intersection_area(const Polygon2& a, const Polygon2& b);

/// A polygon with holes, as plain vertex lists (for rendering and export).
struct PolygonWithHoles2 {
  Polygon2 outer;
  std::vector<Polygon2> holes;
};

/// The drivable area: the union of lanelet polygons. Built once per scenario; `contains` is
/// answered from precomputed boundary segments so it stays cheap on the planner's hot path.
class DrivableArea {
 public:
  DrivableArea();
  /// Union of the given polygons. Self-intersecting or degenerate lanelet polygons (seen in real
  /// maps) are repaired by decomposing them into the quads between consecutive bound points.
  explicit DrivableArea(const std::vector<Polygon2>& lanelet_polygons);
  ~DrivableArea();
  DrivableArea(DrivableArea&&) noexcept;
  DrivableArea& operator=(DrivableArea&&) noexcept;
  DrivableArea(const DrivableArea&) = delete;
  DrivableArea& operator=(const DrivableArea&) = delete;

  [[nodiscard]] bool empty() const;
  /// Total area [m^2].
  [[nodiscard]] double area() const;
  /// The union as polygons with holes.
  [[nodiscard]] std::vector<PolygonWithHoles2> regions() const;
  /// Is the point inside (or on the boundary of) the area?
  [[nodiscard]] bool contains(const Vec2& p) const;
  /// Is the whole footprint inside the area (boundary touching allowed)? Fast path.
  [[nodiscard]] bool contains(const OrientedBox& footprint) const;
  /// The same question answered with CGAL's exact polygon-set difference (slow; the reference).
  [[nodiscard]] bool contains_exact(const Polygon2& footprint) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace uap::core
