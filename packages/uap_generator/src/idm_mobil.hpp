// Traffic on parallel roads (highways, merges): IDM car following under a curve speed profile,
// MOBIL-style lane changes with keep-right, lane-choice and forced-merge biases, the acceleration
// lane's end.
#pragma once

#include "traffic_state.hpp"

#include <vector>

namespace uap::generator::gen {

class ParallelTraffic {
 public:
  /// On a parallel road, computes the curve speed profile of the reference line.
  explicit ParallelTraffic(TrafficState& st);

  /// One step of every living vehicle: accelerations, lane changes, integration, leaving the road.
  void step(int k);

  /// The nearest vehicle ahead of `me` occupying `lane` (`self`: index of `me` in the state, -1 if
  /// it is not in it yet).
  [[nodiscard]] Leader leader_in(int lane, const Veh& me, int self) const;

 private:
  TrafficState& st_;
  const Road& road_;
  const GeneratorConfig& c_;
  Rng& rng_;
  std::vector<Veh>& veh_;
  std::vector<double> ref_limit_;  // curve speed limit per metre of the reference

  void parallel_speed_profile();
  [[nodiscard]] double ref_limit(double s) const;
  [[nodiscard]] double stretch(const Veh& v) const;
  [[nodiscard]] bool occupies(const Veh& v, int lane) const;
  [[nodiscard]] Leader follower_in(int lane, const Veh& me, int self) const;
  [[nodiscard]] double v0_at(const Veh& v) const;
  double parallel_accel(Veh& v, int self, int k);
  void consider_lane_change(int self, int k);
  /// The cut-in into the witness's gap (GeneratorConfig::gap_cut_in_*): started at the first step
  /// from TrafficState::gap_cut_step on where a vehicle beside the witness qualifies.
  void gap_cut_in(int k);

  int witness_keeps_lane_until_ = -1;  // the witness changes no lane before this step
};

}  // namespace uap::generator::gen
