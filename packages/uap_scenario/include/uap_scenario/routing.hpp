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

/// Routing parameters (defaults documented in config/routing.yaml and the README).
struct RoutingOptions {
  double lane_change_penalty_m = 30.0;  ///< cost of one lane change, as extra route length [m]
  double start_snap_radius_m = 2.0;     ///< start off every lanelet: nearest lanelet within this [m]
  double max_chain_length_m = 5000.0;   ///< time-only goals: stop extending a successor chain here [m]
  int max_chain_expansions = 20000;     ///< time-only goals: search budget of the longest-chain DFS
  /// Lanelets that share a bound (both end points within this distance) but declare no adjacency
  /// on that side are taken as same-direction neighbours (maps that omit adjacency); 0 turns it off [m]
  double shared_bound_tolerance_m = 0.05;
  /// The route runs on past the goal lanelet along successors for at least this far, so the
  /// reference path passes through the goal region rather than ending in it [m]
  double extend_beyond_goal_m = 60.0;
  /// Lane changes are moved as early as the map allows: the lanelets before a lane change are
  /// replaced by their neighbours in the target lane where those exist, so the reference runs in
  /// the goal's lane and the lattice's lateral candidates choose when to change (false: blend
  /// over the lanelet the router put the change on). Off by default: on the generated merges it
  /// made the ego wait for a gap it did not need (docs/results.md, 2026-12-20)
  bool early_lane_change = false;
};

/// Lanelets whose polygon contains the point (ascending ids).
[[nodiscard]] std::vector<int> lanelets_at(const Scenario& scenario, const Vec2& point);

/// Shortest route (by centre-line length, lane changes penalised) from the planning problem's
/// initial position to any goal state's region. A goal without position (time-only) routes
/// along successors as far as the road goes (longest successor chain). std::nullopt when no
/// route exists.
[[nodiscard]] std::optional<Route> find_route(const Scenario& scenario, const PlanningProblem& problem);
[[nodiscard]] std::optional<Route> find_route(const Scenario& scenario, const PlanningProblem& problem,
                                              const RoutingOptions& options);

/// The lanelets a goal state's position designates: its lanelet references, and for shapes the
/// lanelets containing the shape's centre (or, where none does, overlapping the shape).
[[nodiscard]] std::vector<int> goal_lanelets(const Scenario& scenario, const GoalState& goal);

/// The route's reference path (resampled, smoothed).
[[nodiscard]] core::ReferencePath reference_path(const Route& route);

/// How far drivable_area() widens a lanelet towards the lanelets it touches [m] (see there).
inline constexpr double kLaneletSeamTolerance_m = 0.1;

/// The union of every lanelet polygon. Real maps rarely make neighbours share their bounds
/// exactly (gaps of millimetres to centimetres between adjacent lanes are common in the shared
/// CommonRoad files), and an exact union keeps those gaps as slits that a footprint changing lanes
/// "leaves the road" through. So each lanelet is widened by kLaneletSeamTolerance_m on a side that
/// has an adjacent lanelet, and lengthened by it at an end that has a predecessor / successor:
/// seams narrower than twice that close, the road's outer edges stay where the map puts them.
///
/// `start` (optional): the ego's initial footprint. A lanelet that has no predecessor and whose
/// entry edge that footprint crosses gets an apron behind the edge, as long as the footprint: the
/// map's open entry is where traffic comes from, not a wall. Recordings place vehicles straddling
/// it (the `DEU_test_*` files put the ego's centre on the map's first edge); without the apron
/// every trajectory from such a start "leaves the road" until the rear has crossed the edge.
[[nodiscard]] core::DrivableArea drivable_area(const Scenario& scenario, const core::OrientedBox* start = nullptr);

}  // namespace uap::scenario
