// Road-boundary check of many candidates at once: the first step at which a candidate's footprint
// leaves the drivable area, answered with few DrivableArea::contains queries by testing boxes that
// enclose the footprints of a family of neighbouring candidates over a run of steps first.
#pragma once

#include "uap_core/geometry.hpp"
#include "uap_core/occupancy.hpp"
#include "uap_core/planner.hpp"
#include "uap_core/vehicle.hpp"

#include <span>
#include <vector>

namespace uap::planning {

/// The reference answer, one query per step: first step in [first_step, size) whose footprint is
/// not inside the area, -1 when every one is.
[[nodiscard]] int first_off_road_step_per_step(const core::Trajectory& trajectory, const core::VehicleParameters& vehicle,
                                               const core::DrivableArea& area, int first_step = 1);

class RoadBoundaryCheck {
 public:
  /// `group_steps`: the length of the runs of steps tested by one enclosing box first (>= 1).
  RoadBoundaryCheck(const core::DrivableArea& area, const core::VehicleParameters& vehicle, int group_steps);

  /// For every candidate index in `family`, writes into off_road_step[index] the first step
  /// (>= 1) whose footprint leaves the area, -1 when none does. `headings` holds the unit heading
  /// vector of every state, candidate c's step k at c * stride + k (stride = states per
  /// trajectory); all trajectories of the family have `stride` states. A box enclosing the
  /// footprints of several candidates and steps is tested first: when it lies inside, so do they
  /// all (exact, not an approximation). When it does not, the family is halved (so list
  /// neighbouring candidates next to each other), then the run of steps, down to one footprint.
  /// `family` is used as scratch (reordered); nothing is allocated.
  void run(const std::vector<core::Candidate>& candidates, std::span<const core::Vec2> headings, std::size_t stride,
           std::span<int> family, std::vector<int>& off_road_step) const;

  /// Number of DrivableArea::contains queries since construction (for tests and benchmarks).
  [[nodiscard]] long queries() const { return queries_; }

 private:
  struct Context;
  void family_run(const Context& ctx, std::span<const int> family, int k0, int k1) const;
  [[nodiscard]] int single_run(const Context& ctx, int c, int k0, int k1) const;
  [[nodiscard]] bool contains(const Context& ctx, std::span<const int> family, int k0, int k1) const;

  const core::DrivableArea& area_;
  double half_length_;
  double half_width_;
  int group_;
  mutable long queries_ = 0;
};

}  // namespace uap::planning
