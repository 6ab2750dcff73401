// Where the traffic comes from: the witness ego, the initial traffic on every lane / arm and the
// inflow at the entries, with their vehicle classes, IDM parameters, desired speeds and (LAU) lane
// and route choices.
#pragma once

#include "idm_mobil.hpp"
#include "traffic_state.hpp"

#include <vector>

namespace uap::generator::gen {

class TrafficPlacement {
 public:
  /// `parallel` answers the inflow's leader queries on parallel roads.
  TrafficPlacement(TrafficState& st, const ParallelTraffic& parallel);

  /// The witness (BMW 320i, no noise, no rare behaviour); leaves `st.out.witness` < 0 when it
  /// cannot be placed.
  void place_witness();
  /// Initial traffic on every lane, around the witness (which is vehicle 0).
  void place_parallel_traffic();
  /// Initial traffic on every arm, incoming and outgoing, around the witness (vehicle 0).
  void place_junction_traffic();
  /// Inflow at the entries at step `k` (none in the last 10 steps).
  void spawn(int k);

 private:
  TrafficState& st_;
  const ParallelTraffic& parallel_;
  const Road& road_;
  const GeneratorConfig& c_;
  Rng& rng_;
  std::vector<Veh>& veh_;

  Veh parallel_vehicle(int lane, double s, bool truck, bool witness);
  void place_cutter();
  /// Junctions (GeneratorConfig::turn_across_place_probability): a turning vehicle on a
  /// conflicting approach that reaches its stop line about when the witness reaches its own.
  void place_turner();
  VehicleClass parallel_class(int lane);
  int pick_route(int arm);
  Veh junction_vehicle(int route, double s, bool witness);
};

}  // namespace uap::generator::gen
