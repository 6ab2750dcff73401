// The CommonRoad goal: areas, the success check and the projection on a reference path.
#include "uap_core/goal.hpp"

#include "uap_core/reference_path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace uap::core {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

}  // namespace

bool orientation_in(const Interval& iv, double yaw) {
  if (iv.hi - iv.lo >= kTwoPi) return true;
  const double shifted = iv.lo + std::fmod(std::fmod(yaw - iv.lo, kTwoPi) + kTwoPi, kTwoPi);
  return shifted <= iv.hi + 1e-12;
}

double nearest_orientation(const Interval& iv, double yaw) {
  if (orientation_in(iv, yaw)) return yaw;
  const double to_lo = std::abs(wrap_angle(iv.lo - yaw));
  const double to_hi = std::abs(wrap_angle(iv.hi - yaw));
  return to_lo <= to_hi ? yaw + wrap_angle(iv.lo - yaw) : yaw + wrap_angle(iv.hi - yaw);
}

GoalArea GoalArea::from_polygon(Polygon2 polygon, int lanelet_id) {
  GoalArea a;
  a.polygon = std::move(polygon);
  a.lanelet_id = lanelet_id;
  for (const Vec2& v : a.polygon) a.center += v;
  if (!a.polygon.empty()) a.center /= static_cast<double>(a.polygon.size());
  return a;
}

GoalArea GoalArea::circle(const Vec2& center, double radius_m) {
  GoalArea a;
  a.center = center;
  a.radius_m = radius_m;
  return a;
}

bool GoalArea::contains(const Vec2& p) const {
  if (polygon.empty()) return (p - center).norm() <= radius_m;
  return point_in_ring(polygon, p);  // boundary inclusive
}

double GoalArea::distance(const Vec2& p) const {
  if (polygon.empty()) return std::max(0.0, (p - center).norm() - radius_m);
  if (contains(p)) return 0.0;
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    d = std::min(d, segment_distance(polygon[j], polygon[i], p));
  }
  return d;
}

bool GoalState::position_holds(const Vec2& p) const {
  if (areas.empty()) return true;
  return std::any_of(areas.begin(), areas.end(), [&](const GoalArea& a) { return a.contains(p); });
}

double GoalState::position_distance(const Vec2& p) const {
  double d = areas.empty() ? 0.0 : std::numeric_limits<double>::infinity();
  for (const GoalArea& a : areas) d = std::min(d, a.distance(p));
  return d;
}

GoalConditions PlanningGoal::conditions(std::size_t index, const State& ego, int time_step) const {
  const GoalState& g = states.at(index);
  GoalConditions c;
  c.position = g.position_holds(Vec2(ego.x, ego.y));
  c.velocity = !g.velocity || g.velocity->contains(ego.v);
  c.orientation = !g.orientation || orientation_in(*g.orientation, ego.yaw);
  c.time = time_step >= g.step_lo && time_step <= g.step_hi;
  return c;
}

GoalCheck PlanningGoal::check(const State& ego, int time_step) const {
  GoalCheck out;
  for (std::size_t i = 0; i < states.size(); ++i) {
    const GoalConditions c = conditions(i, ego, time_step);
    if (!(c.position && c.velocity && c.orientation)) continue;
    out.position_ok = true;
    if (c.time) {
      out.reached = true;
      out.goal_index = static_cast<int>(i);
      return out;
    }
  }
  return out;
}

int PlanningGoal::last_step() const {
  int hi = -1;
  for (const GoalState& g : states) hi = std::max(hi, g.step_hi);
  return hi;
}

void PlanningGoal::project(const ReferencePath& reference) {
  const std::vector<Vec2>& pts = reference.points();
  const std::vector<double>& s = reference.arc_lengths();
  for (GoalState& g : states) {
    g.projections.assign(g.areas.size(), GoalProjection{});
    for (std::size_t a = 0; a < g.areas.size(); ++a) {
      const GoalArea& area = g.areas[a];
      GoalProjection& p = g.projections[a];
      // The path's own points inside the area: the stretch a candidate along the path crosses it.
      double on_lo = std::numeric_limits<double>::infinity(), on_hi = -on_lo;
      for (std::size_t i = 0; i < pts.size(); ++i) {
        if (area.contains(pts[i])) {
          on_lo = std::min(on_lo, s[i]);
          on_hi = std::max(on_hi, s[i]);
        }
      }
      p.on_path = on_lo <= on_hi;
      if (p.on_path) p.on_path_s_m = {on_lo, on_hi};
      Polygon2 outline = area.polygon;
      if (outline.empty()) {
        for (int k = 0; k < 16; ++k) {
          const double t = kTwoPi * k / 16.0;
          outline.push_back(area.center + area.radius_m * Vec2(std::cos(t), std::sin(t)));
        }
      }
      double slo = std::numeric_limits<double>::infinity(), shi = -slo, dlo = slo, dhi = -slo;
      const double hint = p.on_path ? 0.5 * (on_lo + on_hi) : -1.0;
      for (const Vec2& v : outline) {
        try {
          const FrenetPoint f = reference.to_frenet(v, hint);
          slo = std::min(slo, f.s);
          shi = std::max(shi, f.s);
          dlo = std::min(dlo, f.d);
          dhi = std::max(dhi, f.d);
        } catch (const FrenetDomainError&) {
          // a vertex outside the frame: the others still bound the area
        }
      }
      if (p.on_path) {
        slo = std::min(slo, on_lo);
        shi = std::max(shi, on_hi);
        dlo = std::min(dlo, 0.0);
        dhi = std::max(dhi, 0.0);
      }
      p.valid = slo <= shi;
      if (p.valid) {
        p.s_m = {slo, shi};
        p.d_m = {dlo, dhi};
      }
    }
  }
}

PlanningGoal PlanningGoal::on_path(const ReferencePath& reference, double s_lo, double s_hi, double d_lo, double d_hi,
                                   double t_lo_s, double t_hi_s, double dt_s) {
  PlanningGoal goal;
  goal.dt_s = dt_s;
  GoalState g;
  g.step_lo = static_cast<int>(std::lround(t_lo_s / dt_s));
  g.step_hi = static_cast<int>(std::lround(t_hi_s / dt_s));
  Polygon2 band;
  const int n = std::max(2, static_cast<int>(std::ceil((s_hi - s_lo) / 0.5)) + 1);
  for (int i = 0; i < n; ++i) {
    band.push_back(reference.to_cartesian(FrenetPoint{s_lo + (s_hi - s_lo) * i / (n - 1), d_lo}));
  }
  for (int i = n - 1; i >= 0; --i) {
    band.push_back(reference.to_cartesian(FrenetPoint{s_lo + (s_hi - s_lo) * i / (n - 1), d_hi}));
  }
  g.areas.push_back(GoalArea::from_polygon(std::move(band)));
  goal.states.push_back(std::move(g));
  goal.project(reference);
  return goal;
}

std::string failing_conditions(const GoalConditions& c) {
  std::string out;
  const auto add = [&](bool ok, const char* name) {
    if (ok) return;
    if (!out.empty()) out += '+';
    out += name;
  };
  add(c.position, "position");
  add(c.orientation, "orientation");
  add(c.velocity, "velocity");
  add(c.time, "time");
  return out;
}

}  // namespace uap::core
