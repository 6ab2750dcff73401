// Traffic at intersections and T-junctions: vehicles follow their routes with IDM, and a connector
// is reserved before it is entered (conflict matrix, first come first served; a vehicle waiting at
// its stop line reserves its connector so a conflicting stream cannot starve it; the witness asks
// first).
#pragma once

#include "traffic_state.hpp"

#include <map>
#include <set>
#include <vector>

namespace uap::generator::gen {

/// A point of a route: the lanelet it lies on and its arc length there.
struct Where {
  int lanelet = -1;
  double local = 0.0;
};
Where where_on(const Route& r, double s);

/// Do connector lanelets `a` and `b` conflict (Junction::conflicts)? False for -1 (no connector).
[[nodiscard]] bool connectors_conflict(const Junction& junction, int a, int b);

/// With `priority_violation_probability`, makes the new vehicle `v` a violator when its connector
/// conflicts with the witness's (the witness is the first vehicle); with `turn_across_probability`,
/// a turning one a violator that keeps its speed and turns across. Draws nothing when the
/// probabilities are 0, so scenarios without conflicts are unchanged.
void draw_priority_violation(TrafficState& st, Veh& v);

/// The speed limit of `v`'s route where `v` is.
double route_limit(const Junction& junction, const Veh& v);

class JunctionTraffic {
 public:
  explicit JunctionTraffic(TrafficState& st);

  /// One step: connector requests, accelerations, integration, releases, leaving the road.
  void step(int k);

 private:
  TrafficState& st_;
  const Road& road_;
  const GeneratorConfig& c_;
  std::vector<Veh>& veh_;
  std::map<int, std::set<int>> holders_;  // connector -> vehicle indices

  [[nodiscard]] Leader junction_leader(int self) const;
  /// No vehicle but `ignoring` (-1: none) holds a connector conflicting with `connector`.
  [[nodiscard]] bool can_acquire(int connector, int ignoring = -1) const;
  /// A turn-across violator that has not gone keeps its speed towards its stop line while it
  /// could still stop there with `turn_across_yield_decel_mps2`.
  [[nodiscard]] bool keeps_speed(const Veh& v, double dist) const;
  [[nodiscard]] bool conflicts_with_any(int connector, const std::vector<int>& others) const;
  /// A violator first in its lane near its stop line takes its connector when the witness, before
  /// its own stop line on a conflicting connector, could just stop (a turn-across violator: at
  /// speed, when both are about as far in time from their stop lines and the witness can still
  /// stop); the witness loses its hold.
  /// Returns whether `self` went.
  bool try_violate(int self, double dist, int k);
};

}  // namespace uap::generator::gen
