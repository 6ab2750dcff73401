// Planar point / polygon tests on plain vertex lists (no CGAL: these run per query).
#include "planar.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace uap::scenario::detail {
namespace {

constexpr double kOnEdge = 1e-9;

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

double segment_distance(const Vec2& a, const Vec2& b, const Vec2& p) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double u = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + u * ab - p).norm();
}

// One edge's contribution to the crossing count; sets `on_edge` when p lies on it.
void crossing(const Vec2& a, const Vec2& b, const Vec2& p, bool& inside, bool& on_edge) {
  if ((a.y() > p.y()) != (b.y() > p.y())) {
    const double x = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
    if (x > p.x()) inside = !inside;
  }
  if (!on_edge && segment_distance(a, b, p) <= kOnEdge) on_edge = true;
}

bool segments_cross(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double d1 = cross(b - a, c - a);
  const double d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c);
  const double d4 = cross(d - c, b - c);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  return segment_distance(a, b, c) <= kOnEdge || segment_distance(a, b, d) <= kOnEdge ||
         segment_distance(c, d, a) <= kOnEdge || segment_distance(c, d, b) <= kOnEdge;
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

bool point_in_ring(const std::vector<Vec2>& ring, const Vec2& p) {
  if (ring.size() < 3) return false;
  bool inside = false;
  bool on_edge = false;
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) crossing(ring[j], ring[i], p, inside, on_edge);
  return inside || on_edge;
}

bool point_in_lanelet(const Lanelet& l, const Vec2& p) {
  const auto& L = l.left_bound;
  const auto& R = l.right_bound;
  if (L.empty() || R.empty()) return false;
  bool inside = false;
  bool on_edge = false;
  for (std::size_t i = 1; i < L.size(); ++i) crossing(L[i - 1], L[i], p, inside, on_edge);
  crossing(L.back(), R.back(), p, inside, on_edge);
  for (std::size_t i = R.size() - 1; i > 0; --i) crossing(R[i], R[i - 1], p, inside, on_edge);
  crossing(R.front(), L.front(), p, inside, on_edge);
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
    return std::abs(along) <= 0.5 * r->length + kOnEdge && std::abs(across) <= 0.5 * r->width + kOnEdge;
  }
  if (const auto* c = std::get_if<Circle>(&s)) return (p - c->center).norm() <= c->radius + kOnEdge;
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
