// EU, the rare behaviours of the traffic: which vehicles get one (hard brake, late cut-in,
// stop-and-go) and how each overrides the car following; every one is flagged on its track.
#pragma once

#include "traffic_state.hpp"

namespace uap::generator::gen {

/// With `rare_behaviour_rate`, gives the new vehicle `v` (spawned at step `k`) a rare behaviour and
/// the step it starts at.
void draw_rare_behaviour(TrafficState& st, Veh& v, int k);

/// Hard brake: overrides the acceleration; returns true when it replaces IDM.
bool rare_accel(TrafficState& st, Veh& v, int k, double& acc);

/// Stop-and-go: a virtual stopped leader ahead; returns the gap to it or a large value.
double stop_and_go_gap(TrafficState& st, Veh& v, int k);

/// Late cut-in: whether `v` looks for a gap to cut into at step `k` (with the cut-in's gaps).
bool late_cut_in_due(const Veh& v, int k);
/// ... and found one: the cut-in is done once and flagged.
void start_late_cut_in(TrafficState& st, Veh& v, int k);

}  // namespace uap::generator::gen
