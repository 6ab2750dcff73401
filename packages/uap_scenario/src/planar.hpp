// Small planar tests shared by routing and the goal check (internal: not installed).
#pragma once

#include "uap_scenario/model.hpp"

#include "uap_core/geometry.hpp"

#include <vector>

namespace uap::scenario::detail {

struct Box {
  Vec2 lo;
  Vec2 hi;
  [[nodiscard]] bool contains(const Vec2& p, double margin = 0.0) const {
    return p.x() >= lo.x() - margin && p.x() <= hi.x() + margin && p.y() >= lo.y() - margin &&
           p.y() <= hi.y() + margin;
  }
  [[nodiscard]] bool overlaps(const Box& o) const {
    return lo.x() <= o.hi.x() && o.lo.x() <= hi.x() && lo.y() <= o.hi.y() && o.lo.y() <= hi.y();
  }
};

[[nodiscard]] Box bounding_box(const std::vector<Vec2>& pts);
[[nodiscard]] Box bounding_box(const Lanelet& l);

using core::point_in_ring;  // even-odd, boundary inclusive (uap_core geometry.hpp)
/// The same on a lanelet's outline (left bound forward, right bound backward) without building it.
[[nodiscard]] bool point_in_lanelet(const Lanelet& l, const Vec2& p);
/// The lanelet outline as a ring.
[[nodiscard]] std::vector<Vec2> lanelet_ring(const Lanelet& l);
/// Do two rings share any point (a vertex inside the other, or crossing edges)?
[[nodiscard]] bool rings_overlap(const std::vector<Vec2>& a, const std::vector<Vec2>& b);
/// Is the point inside a goal shape given in absolute coordinates?
[[nodiscard]] bool point_in_shape(const Shape& s, const Vec2& p);
/// Distance from a point to a polyline.
[[nodiscard]] double distance_to_polyline(const std::vector<Vec2>& line, const Vec2& p);

}  // namespace uap::scenario::detail
