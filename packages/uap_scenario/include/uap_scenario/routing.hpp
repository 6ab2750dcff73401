// Routing over the lanelet graph (successors, and lane changes to same-direction neighbours),
// the route's centre line as the ReferencePath, and the road's drivable area.
#pragma once

#include "uap_core/occupancy.hpp"
#include "uap_core/reference_path.hpp"
#include "uap_scenario/model.hpp"

#include <optional>
#include <vector>

namespace uap::scenario {

struct Route {
  std::vector<int> lanelets;       ///< from the start lanelet to a goal lanelet
  std::vector<Vec2> center_line;   ///< the concatenated centre line (lane changes blended)
  double length_m = 0.0;
};

/// Lanelets whose polygon contains the point (ascending ids).
[[nodiscard]] std::vector<int> lanelets_at(const Scenario& scenario, const Vec2& point);

/// Shortest route (by centre-line length, lane changes penalised) from the planning problem's
/// initial position to any goal state's region. A goal without position (time-only) routes
/// along successors as far as the road goes (longest successor chain). std::nullopt when no
/// route exists.
[[nodiscard]] std::optional<Route> find_route(const Scenario& scenario, const PlanningProblem& problem);

/// The route's reference path (resampled, smoothed).
[[nodiscard]] core::ReferencePath reference_path(const Route& route);

/// The union of every lanelet polygon.
[[nodiscard]] core::DrivableArea drivable_area(const Scenario& scenario);

}  // namespace uap::scenario
