// Plain geometry (boxes, angles, areas) and the CommonRoad vehicle parameter sets.
#include "uap_core/geometry.hpp"
#include "uap_core/vehicle.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace uap::core {

std::array<Vec2, 4> OrientedBox::corners() const {
  const Vec2 f = heading() * (0.5 * length);
  const Vec2 l = Vec2(-std::sin(yaw), std::cos(yaw)) * (0.5 * width);
  return {center - f - l, center + f - l, center + f + l, center - f + l};
}

Polygon2 OrientedBox::polygon() const {
  const auto c = corners();
  return Polygon2(c.begin(), c.end());
}

Vec2 OrientedBox::heading() const { return {std::cos(yaw), std::sin(yaw)}; }

OrientedBox footprint(const State& s, double length_m, double width_m) {
  return OrientedBox{Vec2(s.x, s.y), s.yaw, length_m, width_m};
}

double wrap_angle(double a) {
  constexpr double kPi = std::numbers::pi;
  if (a > -kPi && a <= kPi) return a;
  a = std::fmod(a + kPi, 2.0 * kPi);  // in (-2pi, 2pi)
  if (a <= 0.0) a += 2.0 * kPi;       // in (0, 2pi]
  return a - kPi;
}

double signed_area(const Polygon2& p) {
  const std::size_t n = p.size();
  if (n < 3) return 0.0;
  double a = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& u = p[i];
    const Vec2& w = p[(i + 1) % n];
    a += u.x() * w.y() - w.x() * u.y();
  }
  return 0.5 * a;
}

double segment_distance(const Vec2& a, const Vec2& b, const Vec2& p) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double u = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + u * ab - p).norm();
}

void ring_crossing(const Vec2& a, const Vec2& b, const Vec2& p, bool& inside, bool& on_edge) {
  if ((a.y() > p.y()) != (b.y() > p.y())) {
    const double x = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
    if (x > p.x()) inside = !inside;
  }
  if (!on_edge && segment_distance(a, b, p) <= kOnEdge_m) on_edge = true;
}

bool point_in_ring(const Polygon2& ring, const Vec2& p) {
  if (ring.size() < 3) return false;
  bool inside = false;
  bool on_edge = false;
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) ring_crossing(ring[j], ring[i], p, inside, on_edge);
  return inside || on_edge;
}

double VehicleParameters::max_curvature() const { return std::tan(max_steer_rad) / wheelbase_m(); }

double VehicleParameters::max_acceleration(double v_mps) const {
  // CommonRoad vehicle models: the engine's power limits acceleration above the switching speed.
  if (v_mps > v_switch_mps) return a_max_mps2 * v_switch_mps / v_mps;
  return a_max_mps2;
}

Trajectory emergency_braking(const State& ego, const VehicleParameters& vehicle, int steps, double dt_s) {
  Trajectory t;
  t.dt_s = dt_s;
  State s = ego;
  s.v = std::max(s.v, 0.0);
  t.states.push_back(s);
  const double decel = vehicle.a_max_mps2;
  for (int i = 0; i < std::max(steps, 1); ++i) {
    const double v_next = std::max(0.0, s.v - decel * dt_s);
    const double ds = 0.5 * (s.v + v_next) * dt_s;
    s.a = v_next > 0.0 || s.v > 0.0 ? -(s.v - v_next) / dt_s : 0.0;
    s.x += ds * std::cos(s.yaw);
    s.y += ds * std::sin(s.yaw);
    s.yaw += ds * s.curvature;
    s.v = v_next;
    s.t_s += dt_s;
    t.states.push_back(s);
  }
  return t;
}

VehicleParameters commonroad_vehicle(int type_id) {
  // CommonRoad's vehicle models 1-3: name, length, width, mass, a, b, max steer, max steer rate,
  // v_min, v_max, v_switch, a_max
  static const VehicleParameters kTypes[] = {
      {"ford_escort", 4.298, 1.674, 1225.9, 0.884, 1.509, 0.910, 0.4, -13.9, 45.8, 4.755, 11.5},
      {"bmw_320i", 4.508, 1.610, 1093.3, 1.156, 1.423, 1.066, 0.4, -13.6, 50.8, 7.319, 11.5},
      {"vw_vanagon", 4.569, 1.844, 1478.9, 1.151, 1.321, 1.023, 0.4, -11.2, 41.7, 7.824, 11.5},
  };
  if (type_id < 1 || type_id > 3) {
    throw std::invalid_argument("commonroad_vehicle: unknown CommonRoad vehicle type " + std::to_string(type_id) +
                                " (expected 1, 2 or 3)");
  }
  return kTypes[type_id - 1];
}

std::vector<Vec2> resample_polyline(const std::vector<Vec2>& pts, std::size_t n) {
  if (pts.size() < 2 || n < 2) {
    throw std::invalid_argument("resample_polyline: needs >= 2 points and n >= 2, got " + std::to_string(pts.size()) +
                                " points, n = " + std::to_string(n));
  }
  std::vector<double> s(pts.size(), 0.0);
  for (std::size_t i = 1; i < pts.size(); ++i) s[i] = s[i - 1] + (pts[i] - pts[i - 1]).norm();
  const double total = s.back();
  std::vector<Vec2> out;
  out.reserve(n);
  std::size_t seg = 1;
  for (std::size_t k = 0; k < n; ++k) {
    const double target = total * static_cast<double>(k) / static_cast<double>(n - 1);
    while (seg + 1 < pts.size() && s[seg] < target) ++seg;
    const double len = s[seg] - s[seg - 1];
    const double u = len > 0.0 ? std::clamp((target - s[seg - 1]) / len, 0.0, 1.0) : 0.0;
    out.push_back(pts[seg - 1] + u * (pts[seg] - pts[seg - 1]));
  }
  out.front() = pts.front();
  out.back() = pts.back();
  return out;
}

}  // namespace uap::core
