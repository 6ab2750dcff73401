// EU, the rare behaviours: drawn per vehicle, their overrides of the car following, their flags.
#include "rare_behaviours.hpp"

#include <algorithm>

namespace uap::generator::gen {

void draw_rare_behaviour(TrafficState& st, Veh& v, int k) {
  if (!st.rng.chance(st.c.rare_behaviour_rate)) return;
  const int n = st.road.is_junction ? 2 : 3;
  const int pick = st.rng.integer(0, n - 1);
  v.rare = pick == 0 ? Rare::hard_brake : (pick == 1 ? Rare::stop_and_go : Rare::late_cut_in);
  v.rare_step = k + st.rng.integer(5, std::max(6, std::min(90, st.steps - 20)));
}

bool rare_accel(TrafficState& st, Veh& v, int k, double& acc) {
  if (v.rare == Rare::hard_brake) {
    if (k == v.rare_step && v.v > 3.0) {
      v.rare_until = k + static_cast<int>(std::lround(st.c.hard_brake_duration_s / kDt));
      st.flag(v, "hard_brake", k);
    }
    if (k >= v.rare_step && k < v.rare_until) {
      acc = -st.c.hard_brake_decel_mps2;
      return true;
    }
  }
  return false;
}

double stop_and_go_gap(TrafficState& st, Veh& v, int k) {
  if (v.rare != Rare::stop_and_go || k < v.rare_step) return 1e9;
  if (v.rare_phase == 0 && v.cycles < 2) {
    v.stop_at = v.s + v.v * v.v / (2.0 * 2.5) + 0.5 * v.len + v.idm.s0 + 2.0;
    v.rare_phase = 1;
    if (v.cycles == 0) st.flag(v, "stop_and_go", k);
  }
  if (v.rare_phase == 1) {
    if (v.v < 0.05 && v.rare_until < 0) v.rare_until = k + static_cast<int>(std::lround(st.c.stop_and_go_stop_s / kDt));
    if (v.rare_until >= 0 && k >= v.rare_until) {
      v.rare_phase = 2;
      v.rare_until = k + 50;  // drive on for 5 s before the next stop
      ++v.cycles;
    } else {
      return v.stop_at - v.s - 0.5 * v.len;
    }
  }
  if (v.rare_phase == 2 && k >= v.rare_until) {
    v.rare_phase = 0;
    v.rare_until = -1;
  }
  return 1e9;
}

bool late_cut_in_due(const Veh& v, int k) {
  return v.rare == Rare::late_cut_in && k >= v.rare_step && k < v.rare_step + 60 && v.rare_phase == 0;
}

void start_late_cut_in(TrafficState& st, Veh& v, int k) {
  v.rare_phase = 1;
  st.flag(v, "late_cut_in", k);
}

}  // namespace uap::generator::gen
