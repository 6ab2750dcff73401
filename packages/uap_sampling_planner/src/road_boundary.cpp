// Road-boundary check with enclosing boxes over families of candidates and runs of steps.
#include "uap_sampling_planner/road_boundary.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace uap::planning {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMinChord = 0.5;  // [m] below it the box is oriented along a heading instead
}  // namespace

int first_off_road_step_per_step(const core::Trajectory& trajectory, const core::VehicleParameters& vehicle,
                                 const core::DrivableArea& area, int first_step) {
  for (std::size_t k = static_cast<std::size_t>(std::max(first_step, 0)); k < trajectory.states.size(); ++k) {
    if (!area.contains(core::footprint(trajectory.states[k], vehicle.length_m, vehicle.width_m))) {
      return static_cast<int>(k);
    }
  }
  return -1;
}

struct RoadBoundaryCheck::Context {
  const std::vector<core::Candidate>& candidates;
  std::span<const core::Vec2> headings;
  std::size_t stride;
  std::vector<int>& off_road_step;

  [[nodiscard]] const core::State& state(int c, int k) const {
    return candidates[static_cast<std::size_t>(c)].trajectory.states[static_cast<std::size_t>(k)];
  }
  [[nodiscard]] const core::Vec2& heading(int c, int k) const {
    return headings[static_cast<std::size_t>(c) * stride + static_cast<std::size_t>(k)];
  }
};

RoadBoundaryCheck::RoadBoundaryCheck(const core::DrivableArea& area, const core::VehicleParameters& vehicle,
                                     int group_steps)
    : area_(area), half_length_(0.5 * vehicle.length_m), half_width_(0.5 * vehicle.width_m),
      group_(std::max(group_steps, 1)) {}

void RoadBoundaryCheck::run(const std::vector<core::Candidate>& candidates, std::span<const core::Vec2> headings,
                            std::size_t stride, std::span<int> family, std::vector<int>& off_road_step) const {
  const Context ctx{candidates, headings, stride, off_road_step};
  for (const int c : family) off_road_step[static_cast<std::size_t>(c)] = -1;
  if (family.empty()) return;
  const int n = static_cast<int>(stride);
  // Runs of steps in order; a candidate leaves the family once its first off-road step is known
  // (compacted in place, keeping the spatial order of the rest).
  std::size_t alive = family.size();
  for (int k0 = 1; k0 < n && alive > 0; k0 += group_) {
    family_run(ctx, family.first(alive), k0, std::min(n, k0 + group_));
    std::size_t kept = 0;
    for (std::size_t i = 0; i < alive; ++i) {
      if (off_road_step[static_cast<std::size_t>(family[i])] < 0) family[kept++] = family[i];
    }
    alive = kept;
  }
}

void RoadBoundaryCheck::family_run(const Context& ctx, std::span<const int> family, int k0, int k1) const {
  if (family.size() == 1) {
    const int c = family.front();
    ctx.off_road_step[static_cast<std::size_t>(c)] = single_run(ctx, c, k0, k1);
    return;
  }
  if (contains(ctx, family, k0, k1)) return;
  const std::size_t half = family.size() / 2;
  family_run(ctx, family.first(half), k0, k1);
  family_run(ctx, family.subspan(half), k0, k1);
}

int RoadBoundaryCheck::single_run(const Context& ctx, int c, int k0, int k1) const {
  const std::span<const int> one(&c, 1);
  if (contains(ctx, one, k0, k1)) return -1;
  if (k1 - k0 == 1) return k0;
  const int mid = (k0 + k1) / 2;
  const int r = single_run(ctx, c, k0, mid);
  return r >= 0 ? r : single_run(ctx, c, mid, k1);
}

bool RoadBoundaryCheck::contains(const Context& ctx, std::span<const int> family, int k0, int k1) const {
  ++queries_;
  if (family.size() == 1 && k1 - k0 == 1) {
    const core::State& s = ctx.state(family.front(), k0);
    return area_.contains(core::OrientedBox{core::Vec2(s.x, s.y), s.yaw, 2.0 * half_length_, 2.0 * half_width_});
  }
  // Orientation: the chord of the middle member over the run, else its heading in the middle.
  const int mid = family[family.size() / 2];
  const core::State& a = ctx.state(mid, k0);
  const core::State& b = ctx.state(mid, k1 - 1);
  core::Vec2 h(b.x - a.x, b.y - a.y);
  const double chord = h.norm();
  if (chord > kMinChord) {
    h /= chord;
  } else {
    h = ctx.heading(mid, (k0 + k1 - 1) / 2);
  }
  const core::Vec2 nn(-h.y(), h.x());
  double lo_h = kInf, hi_h = -kInf, lo_n = kInf, hi_n = -kInf;
  for (const int c : family) {
    for (int k = k0; k < k1; ++k) {
      const core::State& s = ctx.state(c, k);
      const core::Vec2& u = ctx.heading(c, k);
      const double cu = std::abs(u.dot(h));   // |cos| of the footprint's angle to h
      const double su = std::abs(u.dot(nn));  // |sin|
      const double eh = half_length_ * cu + half_width_ * su;
      const double en = half_length_ * su + half_width_ * cu;
      const double ph = s.x * h.x() + s.y * h.y();
      const double pn = s.x * nn.x() + s.y * nn.y();
      lo_h = std::min(lo_h, ph - eh);
      hi_h = std::max(hi_h, ph + eh);
      lo_n = std::min(lo_n, pn - en);
      hi_n = std::max(hi_n, pn + en);
    }
  }
  core::OrientedBox box;
  box.center = 0.5 * (lo_h + hi_h) * h + 0.5 * (lo_n + hi_n) * nn;
  box.yaw = std::atan2(h.y(), h.x());
  box.length = hi_h - lo_h;
  box.width = hi_n - lo_n;
  return area_.contains(box);
}

}  // namespace uap::planning
