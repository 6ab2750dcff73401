// Lanelet maps built in code for the occupancy tests and benchmarks: a 4-way intersection of two
// two-lane roads with right-turn lanelets, and a large synthetic map of curved multi-lane roads.
#pragma once

#include "uap_core/occupancy.hpp"

#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

namespace uap::core::testing {

struct Bounds {
  std::vector<uap::core::Vec2> left;
  std::vector<uap::core::Vec2> right;
};

/// A straight lanelet from a to b of the given width, `n` points per bound (left = +normal side).
inline Bounds straight_lanelet(const Vec2& a, const Vec2& b, double half_left, double half_right, int n) {
  const Vec2 t = (b - a).normalized();
  const Vec2 nrm(-t.y(), t.x());
  Bounds out;
  for (int i = 0; i < n; ++i) {
    const Vec2 c = a + (b - a) * (static_cast<double>(i) / (n - 1));
    out.left.push_back(c + half_left * nrm);
    out.right.push_back(c - half_right * nrm);
  }
  return out;
}

/// A quarter-circle lanelet around `center` between radii r_in and r_out, angles a0 -> a1.
inline Bounds arc_lanelet(const Vec2& center, double r_in, double r_out, double a0, double a1, int n) {
  Bounds out;
  const bool ccw = a1 > a0;  // driving direction; the left bound is the inner one when turning left
  for (int i = 0; i < n; ++i) {
    const double a = a0 + (a1 - a0) * static_cast<double>(i) / (n - 1);
    const Vec2 dir(std::cos(a), std::sin(a));
    out.left.push_back(center + (ccw ? r_in : r_out) * dir);
    out.right.push_back(center + (ccw ? r_out : r_in) * dir);
  }
  return out;
}

/// Two roads crossing at the origin (lane width 3.5 m, arms of `arm` m), each arm split into an
/// approach and the crossing square; plus four right-turn lanelets of radius 3.5..7 m that fill
/// the corners with curved boundaries.
inline std::vector<Bounds> four_way_intersection_bounds(double arm = 40.0) {
  constexpr double w = 3.5;
  constexpr double e = 2.0 * w;  // edge of the crossing square (+ the turn radius)
  std::vector<Bounds> out;
  for (int dir = 0; dir < 4; ++dir) {
    const double a = dir * std::numbers::pi / 2.0;
    const Vec2 u(std::cos(a), std::sin(a));
    const Vec2 n(-u.y(), u.x());
    // Inbound lane (drives -u), between 0 and -w along n:
    out.push_back(straight_lanelet(u * arm - n * (w / 2), u * e - n * (w / 2), w / 2, w / 2, 8));
    // Outbound lane (drives +u), between 0 and +w along n:
    out.push_back(straight_lanelet(u * e + n * (w / 2), u * arm + n * (w / 2), w / 2, w / 2, 8));
    // Straight through the square.
    out.push_back(straight_lanelet(u * e - n * (w / 2), -u * e - n * (w / 2), w / 2, w / 2, 5));
  }
  // Right turns: around the corners (+-e, +-e), from radius w to 2w.
  for (int q = 0; q < 4; ++q) {
    const double a = q * std::numbers::pi / 2.0;
    const Vec2 c = e * Vec2(std::cos(a) - std::sin(a), std::sin(a) + std::cos(a));
    const double a_start = a + std::numbers::pi;
    out.push_back(arc_lanelet(c, w, 2.0 * w, a_start, a_start + std::numbers::pi / 2.0, 12));
  }
  return out;
}

inline std::vector<Polygon2> polygons_of(const std::vector<Bounds>& bounds) {
  std::vector<Polygon2> out;
  out.reserve(bounds.size());
  for (const auto& b : bounds) out.push_back(lanelet_polygon(b.left, b.right));
  return out;
}

/// A large map: `roads` curved roads of `lanes` lanes (shared bounds between neighbours, like
/// CommonRoad maps), each road cut into lanelets of `points` points per bound.
inline std::vector<Polygon2> large_map_polygons(int roads = 8, int lanes = 3, int lanelets_per_lane = 15,
                                                int points = 50) {
  std::vector<Polygon2> out;
  constexpr double w = 3.5;
  for (int r = 0; r < roads; ++r) {
    const double phase = 0.7 * r;
    const double y0 = 60.0 * r;
    auto centre = [&](double x, double off) -> Vec2 {
      // y = y0 + 20 sin(x / 80 + phase) offset along the normal
      const double y = y0 + 20.0 * std::sin(x / 80.0 + phase);
      const double dy = 20.0 / 80.0 * std::cos(x / 80.0 + phase);
      const Vec2 n = Vec2(-dy, 1.0).normalized();
      return Vec2(x, y) + off * n;
    };
    for (int l = 0; l < lanes; ++l) {
      for (int k = 0; k < lanelets_per_lane; ++k) {
        std::vector<Vec2> left;
        std::vector<Vec2> right;
        const double x0 = 60.0 * k;
        for (int i = 0; i < points; ++i) {
          const double x = x0 + 60.0 * i / (points - 1);
          left.push_back(centre(x, (l + 1) * w));
          right.push_back(centre(x, l * w));
        }
        out.push_back(lanelet_polygon(left, right));
      }
    }
  }
  return out;
}

}  // namespace uap::core::testing
