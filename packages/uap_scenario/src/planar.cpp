// Planar point / polygon tests on plain vertex lists (no CGAL: these run per query).
#include "planar.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace uap::scenario::detail {
namespace {

using core::kOnEdge_m;
using core::ring_crossing;
using core::segment_distance;

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

bool segments_cross(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double d1 = cross(b - a, c - a);
  const double d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c);
  const double d4 = cross(d - c, b - c);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  return segment_distance(a, b, c) <= kOnEdge_m || segment_distance(a, b, d) <= kOnEdge_m ||
         segment_distance(c, d, a) <= kOnEdge_m || segment_distance(c, d, b) <= kOnEdge_m;
}

}  // namespace

Box bounding_box(const std::vector<Vec2>& pts) {
  Box b{Vec2::Constant(std::numeric_limits<double>::infinity()),
        Vec2::Constant(-std::numeric_limits<double>::infinity())};
  for (const Vec2& p : pts) {
    b.lo = b.lo.cwiseMin(p);
    b.hi = b.hi.cwiseMax(p);
  }
  return b;
}

Box bounding_box(const Lanelet& l) {
  Box a = bounding_box(l.left_bound);
  const Box b = bounding_box(l.right_bound);
  a.lo = a.lo.cwiseMin(b.lo);
  a.hi = a.hi.cwiseMax(b.hi);
  return a;
}

bool point_in_lanelet(const Lanelet& l, const Vec2& p) {
  const auto& L = l.left_bound;
  const auto& R = l.right_bound;
  if (L.empty() || R.empty()) return false;
  bool inside = false;
  bool on_edge = false;
  for (std::size_t i = 1; i < L.size(); ++i) ring_crossing(L[i - 1], L[i], p, inside, on_edge);
  ring_crossing(L.back(), R.back(), p, inside, on_edge);
  for (std::size_t i = R.size() - 1; i > 0; --i) ring_crossing(R[i], R[i - 1], p, inside, on_edge);
  ring_crossing(R.front(), L.front(), p, inside, on_edge);
  return inside || on_edge;
}

std::vector<Vec2> lanelet_ring(const Lanelet& l) {
  std::vector<Vec2> r(l.left_bound);
  r.insert(r.end(), l.right_bound.rbegin(), l.right_bound.rend());
  return r;
}

bool rings_overlap(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  if (a.empty() || b.empty() || !bounding_box(a).overlaps(bounding_box(b))) return false;
  if (point_in_ring(b, a.front()) || point_in_ring(a, b.front())) return true;
  for (std::size_t i = 0, j = a.size() - 1; i < a.size(); j = i++) {
    for (std::size_t k = 0, m = b.size() - 1; k < b.size(); m = k++) {
      if (segments_cross(a[j], a[i], b[m], b[k])) return true;
    }
  }
  return false;
}

bool point_in_shape(const Shape& s, const Vec2& p) {
  if (const auto* r = std::get_if<Rectangle>(&s)) {
    const Vec2 d = p - r->center;
    const double c = std::cos(r->orientation);
    const double sn = std::sin(r->orientation);
    const double along = c * d.x() + sn * d.y();
    const double across = -sn * d.x() + c * d.y();
    return std::abs(along) <= 0.5 * r->length + kOnEdge_m && std::abs(across) <= 0.5 * r->width + kOnEdge_m;
  }
  if (const auto* c = std::get_if<Circle>(&s)) return (p - c->center).norm() <= c->radius + kOnEdge_m;
  return point_in_ring(std::get<Polygon>(s).points, p);
}

double distance_to_polyline(const std::vector<Vec2>& line, const Vec2& p) {
  if (line.empty()) return std::numeric_limits<double>::infinity();
  if (line.size() == 1) return (line.front() - p).norm();
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < line.size(); ++i) best = std::min(best, segment_distance(line[i - 1], line[i], p));
  return best;
}

}  // namespace uap::scenario::detail
