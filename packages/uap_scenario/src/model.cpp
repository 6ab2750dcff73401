// Model helpers: lanelet centre lines, shape polygons, obstacle extents and state lookup.
#include "uap_scenario/model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace uap::scenario {

std::vector<Vec2> Lanelet::center_line() const {
  if (left_bound.empty() || right_bound.empty()) return {};
  if (left_bound.size() == right_bound.size()) {
    // CommonRoad maps pair the bound vertices across the lane: the pairwise mean follows curves
    // better than an arc-length resampling whose fractions differ on the inner and outer bound.
    std::vector<Vec2> c(left_bound.size());
    for (std::size_t i = 0; i < c.size(); ++i) c[i] = 0.5 * (left_bound[i] + right_bound[i]);
    return c;
  }
  const std::size_t n = std::max<std::size_t>({left_bound.size(), right_bound.size(), 2});
  const std::vector<Vec2> l = left_bound.size() < 2 ? std::vector<Vec2>(n, left_bound.front())
                                                    : core::resample_polyline(left_bound, n);
  const std::vector<Vec2> r = right_bound.size() < 2 ? std::vector<Vec2>(n, right_bound.front())
                                                     : core::resample_polyline(right_bound, n);
  std::vector<Vec2> c(n);
  for (std::size_t i = 0; i < n; ++i) c[i] = 0.5 * (l[i] + r[i]);
  return c;
}

core::Polygon2 shape_polygon(const Shape& shape, const Vec2& position, double orientation) {
  const double c = std::cos(orientation);
  const double s = std::sin(orientation);
  const auto place = [&](const Vec2& local) {
    return Vec2(position.x() + c * local.x() - s * local.y(), position.y() + s * local.x() + c * local.y());
  };
  core::Polygon2 out;
  if (const auto* r = std::get_if<Rectangle>(&shape)) {
    const double rc = std::cos(r->orientation);
    const double rs = std::sin(r->orientation);
    const double hl = 0.5 * r->length;
    const double hw = 0.5 * r->width;
    const double corners[4][2] = {{-hl, -hw}, {hl, -hw}, {hl, hw}, {-hl, hw}};
    for (const auto& k : corners) {
      out.push_back(place(r->center + Vec2(rc * k[0] - rs * k[1], rs * k[0] + rc * k[1])));
    }
  } else if (const auto* ci = std::get_if<Circle>(&shape)) {
    constexpr int kVertices = 16;
    for (int i = 0; i < kVertices; ++i) {
      const double a = 2.0 * std::numbers::pi * i / kVertices;
      out.push_back(place(ci->center + ci->radius * Vec2(std::cos(a), std::sin(a))));
    }
  } else {
    const auto& p = std::get<Polygon>(shape);
    out.reserve(p.points.size());
    for (const Vec2& v : p.points) out.push_back(place(v));
    // CommonRoad polygons are often closed (last == first) and may be clockwise.
    if (out.size() > 1 && (out.front() - out.back()).norm() < 1e-12) out.pop_back();
    if (out.size() >= 3 && core::signed_area(out) < 0.0) std::reverse(out.begin(), out.end());
  }
  return out;
}

namespace {

// Extent of a shape along its obstacle's x (length) or y (width) axis.
double extent(const Shape& shape, int axis) {
  if (const auto* r = std::get_if<Rectangle>(&shape)) return axis == 0 ? r->length : r->width;
  if (const auto* c = std::get_if<Circle>(&shape)) return 2.0 * c->radius;
  const auto& p = std::get<Polygon>(shape);
  if (p.points.empty()) return 0.0;
  double lo = p.points.front()[axis];
  double hi = lo;
  for (const Vec2& v : p.points) {
    lo = std::min(lo, v[axis]);
    hi = std::max(hi, v[axis]);
  }
  return hi - lo;
}

}  // namespace

double Obstacle::length() const { return extent(shape, 0); }
double Obstacle::width() const { return extent(shape, 1); }

std::optional<ObstacleState> Obstacle::state_at(int time_step) const {
  if (initial_state && initial_state->time_step == time_step) return initial_state;
  if (trajectory.empty() || time_step < trajectory.front().time_step ||
      time_step > trajectory.back().time_step) {
    return std::nullopt;
  }
  // Trajectories are contiguous in every real file: try the direct index first.
  const auto idx = static_cast<std::size_t>(time_step - trajectory.front().time_step);
  if (idx < trajectory.size() && trajectory[idx].time_step == time_step) return trajectory[idx];
  const auto it = std::lower_bound(trajectory.begin(), trajectory.end(), time_step,
                                   [](const ObstacleState& s, int t) { return s.time_step < t; });
  if (it != trajectory.end() && it->time_step == time_step) return *it;
  return std::nullopt;
}

int Obstacle::last_step() const {
  int last = 0;
  if (initial_state) last = initial_state->time_step;
  if (!trajectory.empty()) last = std::max(last, trajectory.back().time_step);
  for (const Occupancy& o : occupancy_set) last = std::max(last, o.time.hi);
  return last;
}

const Lanelet& Scenario::lanelet(int id) const {
  const auto it = lanelets.find(id);
  if (it == lanelets.end()) {
    throw std::out_of_range("scenario " + benchmark_id + ": no lanelet with id " + std::to_string(id));
  }
  return it->second;
}

std::size_t Scenario::count(ObstacleRole role) const {
  return static_cast<std::size_t>(
      std::count_if(obstacles.begin(), obstacles.end(), [role](const Obstacle& o) { return o.role == role; }));
}

core::State to_state(const ObstacleState& s, double t_s) {
  core::State out;
  out.t_s = t_s;
  out.x = s.position.x();
  out.y = s.position.y();
  out.yaw = s.orientation;
  out.v = s.velocity;
  out.a = s.acceleration.value_or(0.0);
  return out;
}

}  // namespace uap::scenario
