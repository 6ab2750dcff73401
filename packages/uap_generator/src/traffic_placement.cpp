// Where the traffic comes from: the witness, the initial traffic, the inflow.
#include "traffic_placement.hpp"

#include "junction.hpp"

#include <algorithm>

namespace uap::generator::gen {
namespace {

VehicleClass random_car(Rng& rng) {
  // The CommonRoad vehicle types' sizes, and a spread of other passenger cars.
  switch (rng.integer(0, 5)) {
    case 0: return {core::ObstacleType::car, 4.298, 1.674};
    case 1: return {core::ObstacleType::car, 4.508, 1.610};
    case 2: return {core::ObstacleType::car, 4.569, 1.844};
    default: return {core::ObstacleType::car, rng.uniform(3.9, 5.1), rng.uniform(1.65, 1.95)};
  }
}

}  // namespace

TrafficPlacement::TrafficPlacement(TrafficState& st, const ParallelTraffic& parallel)
    : st_(st), parallel_(parallel), road_(st.road), c_(st.c), rng_(st.rng), veh_(st.veh) {}

// ------------------------------------------------------------ parallel roads
Veh TrafficPlacement::parallel_vehicle(int lane, double s, bool truck, bool witness) {
  Veh v;
  v.witness = witness;
  v.lane = lane;
  v.s = s;
  v.idm = st_.random_idm(truck);
  v.v0 = truck ? rng_.uniform(22.0, 25.0) : rng_.uniform(c_.highway_speed_min_mps, c_.highway_speed_max_mps);
  if (lane == -1) v.v0 = std::min(v.v0, rng_.uniform(18.0, 26.0));
  if (rng_.chance(c_.lane_choice_probability) && road_.parallel.lanes > 1) {
    v.desired_lane = rng_.integer(0, road_.parallel.lanes - 1);
  }
  return v;
}

VehicleClass TrafficPlacement::parallel_class(int lane) {
  if (lane >= 0 && lane <= 1 && rng_.chance(c_.truck_share)) {
    return {core::ObstacleType::truck, rng_.uniform(9.0, 16.5), rng_.uniform(2.4, 2.55)};
  }
  return random_car(rng_);
}

void TrafficPlacement::place_parallel_traffic() {
  const ParallelRoad& r = road_.parallel;
  const Veh w = veh_[0];  // a copy: add_vehicle() below may reallocate veh_
  for (int lane = r.merge ? -1 : 0; lane < r.lanes; ++lane) {
    const double start = r.lane_start(lane) + 5.0;
    double s = r.lane_end(lane) - (lane == -1 ? 60.0 : rng_.uniform(20.0, 60.0));
    double lead_v = 1e9;
    double lead_rear = 1e9;
    const double mean_gap = 1000.0 / c_.highway_density_veh_per_km;
    while (s > start) {
      const VehicleClass cls = parallel_class(lane);
      const bool truck = cls.type == core::ObstacleType::truck;
      Veh v = parallel_vehicle(lane, s, truck, false);
      v.v = std::min(v.v0 * rng_.uniform(0.85, 1.0), lead_v);
      if (lane == -1) v.v = std::min(v.v, 18.0);
      const double front = s + 0.5 * cls.len;
      const bool clear_of_leader = lead_rear - front >= v.v * v.idm.T + v.idm.s0 + 2.0;
      const bool clear_of_witness = w.lane != lane || std::abs(s - w.s) > 0.5 * (cls.len + w.len) + w.v * 1.8 + 8.0;
      if (clear_of_leader && clear_of_witness && s - 0.5 * cls.len > r.lane_start(lane) + 1.0) {
        // Behind the witness a follower must not start faster than it.
        if (w.lane == lane && s < w.s) v.v = std::min(v.v, w.v);
        st_.add_vehicle(v, cls, 0);
        lead_v = v.v;
        lead_rear = s - 0.5 * cls.len;
      } else if (w.lane == lane && s < w.s && lead_rear > w.s) {
        lead_v = std::min(lead_v, w.v);
        lead_rear = std::min(lead_rear, w.s - 0.5 * w.len);
      }
      s -= std::max(cls.len + 12.0, mean_gap * (0.4 + 1.2 * rng_.uniform()));
      if (w.lane == lane && s < w.s && lead_rear > w.s - 0.5 * w.len) {
        lead_v = std::min(lead_v, w.v);
        lead_rear = w.s - 0.5 * w.len;
      }
    }
  }
  // Drawn after the ordinary traffic, so that with probability 0 nothing else changes.
  if (c_.gap_cut_in_probability > 0.0 && rng_.chance(c_.gap_cut_in_probability)) {
    st_.gap_cut_step = rng_.integer(c_.gap_cut_in_earliest_step, c_.gap_cut_in_latest_step);
    place_cutter();
  }
}

void TrafficPlacement::place_cutter() {
  // A car in a lane next to the witness's, a little ahead of it, at its speed and with its desired
  // speed, so that it is still beside its gap when the cut-in is due. It takes the place of the
  // vehicles placed too close to it in that lane (they are never recorded).
  const ParallelRoad& r = road_.parallel;
  const Veh w = veh_[0];
  if (w.lane < 0) return;  // a witness on the ramp: the merge is its conflict
  std::vector<int> lanes;
  for (const int t : {w.lane - 1, w.lane + 1}) {
    if (t >= 0 && t < r.lanes && r.exists(t, w.s) && r.exists(t, w.s + 150.0)) lanes.push_back(t);
  }
  if (lanes.empty()) return;
  const int lane = lanes[static_cast<std::size_t>(rng_.integer(0, static_cast<int>(lanes.size()) - 1))];
  const VehicleClass cls = random_car(rng_);
  const double s = w.s + 0.5 * (w.len + cls.len) + rng_.uniform(c_.gap_cut_in_gap_min_m, c_.gap_cut_in_gap_max_m);
  for (Veh& o : veh_) {
    if (!o.witness && o.lane == lane && std::abs(o.s - s) < 0.5 * (o.len + cls.len) + std::max(8.0, 0.8 * w.v)) o.alive = false;
  }
  Veh v = parallel_vehicle(lane, s, false, false);
  v.v = w.v;
  v.v0 = w.v0;
  v.desired_lane = kNone;
  const int i = st_.add_vehicle(v, cls, 0);
  veh_[static_cast<std::size_t>(i)].rare = Rare::none;  // a cutter, nothing else
}

// ------------------------------------------------------------ junctions
int TrafficPlacement::pick_route(int arm) {
  const auto& J = road_.junction;
  std::vector<int> cands;
  std::vector<double> weights;
  for (std::size_t i = 0; i < J.routes.size(); ++i) {
    if (J.arm[i] != arm || J.turn[i] == 2) continue;
    cands.push_back(static_cast<int>(i));
    weights.push_back(J.turn[i] == 1 ? c_.turn_left_probability
                                     : (J.turn[i] == -1 ? c_.turn_right_probability
                                                        : 1.0 - c_.turn_left_probability - c_.turn_right_probability));
  }
  double total = 0;
  for (const double w : weights) total += std::max(w, 0.0);
  double u = rng_.uniform() * total;
  for (std::size_t i = 0; i < cands.size(); ++i) {
    u -= std::max(weights[i], 0.0);
    if (u <= 0) return cands[i];
  }
  return cands.empty() ? -1 : cands.back();
}

Veh TrafficPlacement::junction_vehicle(int route, double s, bool witness) {
  Veh v;
  v.witness = witness;
  v.route = route;
  v.s = s;
  v.idm = st_.random_idm(false);
  v.v0 = rng_.uniform(c_.urban_speed_min_mps, c_.urban_speed_max_mps);
  return v;
}

void TrafficPlacement::place_junction_traffic() {
  const auto& J = road_.junction;
  const Veh w = veh_[0];  // a copy: add_vehicle() below may reallocate veh_
  const Route& wr = J.routes[static_cast<std::size_t>(w.route)];
  const double mean_gap = 1000.0 / c_.urban_density_veh_per_km;
  for (std::size_t arm = 0; arm < J.incoming.size(); ++arm) {
    // Incoming: from near the stop line back to the arm's start.
    const int proto = pick_route(static_cast<int>(arm));
    if (proto < 0) continue;
    const double stop = J.routes[static_cast<std::size_t>(proto)].stop_s;
    double s = stop - rng_.uniform(6.0, 30.0);
    double lead_rear = 1e9, lead_v = 1e9;
    const bool witness_arm = J.arm[static_cast<std::size_t>(w.route)] == static_cast<int>(arm);
    while (s > 4.0) {
      const VehicleClass cls = random_car(rng_);
      const int route = pick_route(static_cast<int>(arm));
      Veh v = junction_vehicle(route, s, false);
      const double dist = stop - (s + 0.5 * cls.len);
      v.v = std::min({v.v0 * rng_.uniform(0.7, 0.95), lead_v, std::sqrt(2.0 * 1.5 * std::max(0.0, dist - 2.0))});
      const bool clear_w = !witness_arm || std::abs(s - w.s) > 0.5 * (cls.len + w.len) + 1.5 * w.v + 8.0;
      const bool ahead_of_w_ok = !witness_arm || s < w.s || true;
      (void)ahead_of_w_ok;
      if (lead_rear - (s + 0.5 * cls.len) >= v.v * v.idm.T + v.idm.s0 + 2.0 && clear_w && s - 0.5 * cls.len > 1.0) {
        if (witness_arm && s < w.s) v.v = std::min(v.v, w.v);
        st_.add_vehicle(v, cls, 0);
        lead_rear = s - 0.5 * cls.len;
        lead_v = v.v;
      }
      if (witness_arm && s < w.s && lead_rear > w.s - 0.5 * w.len) {
        lead_rear = w.s - 0.5 * w.len;
        lead_v = std::min(lead_v, w.v);
      }
      s -= std::max(cls.len + 10.0, mean_gap * (0.4 + 1.2 * rng_.uniform()));
    }
    // Outgoing: vehicles driving away.
    int out_route = -1;
    for (std::size_t i = 0; i < J.routes.size(); ++i) {
      if (J.turn[i] == 2 && J.arm[i] == static_cast<int>(arm)) out_route = static_cast<int>(i);
    }
    const double len = J.routes[static_cast<std::size_t>(out_route)].path.length();
    double so = len - rng_.uniform(15.0, 40.0);
    double lr = 1e9;
    while (so > 8.0) {
      const VehicleClass cls = random_car(rng_);
      Veh v = junction_vehicle(out_route, so, false);
      v.v = v.v0 * rng_.uniform(0.8, 1.0);
      if (lr - (so + 0.5 * cls.len) > v.v * v.idm.T + v.idm.s0 + 2.0) {
        st_.add_vehicle(v, cls, 0);
        lr = so - 0.5 * cls.len;
      }
      so -= std::max(cls.len + 10.0, mean_gap * (0.5 + 1.5 * rng_.uniform()));
    }
    (void)wr;
  }
  if (c_.turn_across_place_probability > 0.0 && rng_.chance(c_.turn_across_place_probability)) place_turner();
}

void TrafficPlacement::place_turner() {
  const auto& J = road_.junction;
  const Veh w = veh_[0];
  const Route& wr = J.routes[static_cast<std::size_t>(w.route)];
  std::vector<int> routes;
  for (std::size_t i = 0; i < J.routes.size(); ++i) {
    const bool turns = J.turn[i] == 1 || J.turn[i] == -1;
    if (turns && J.arm[i] != J.arm[static_cast<std::size_t>(w.route)] &&
        connectors_conflict(J, wr.connector, J.routes[i].connector)) {
      routes.push_back(static_cast<int>(i));
    }
  }
  if (routes.empty()) return;
  const int route = routes[static_cast<std::size_t>(rng_.integer(0, static_cast<int>(routes.size()) - 1))];
  const Route& r = J.routes[static_cast<std::size_t>(route)];
  const VehicleClass cls = random_car(rng_);
  Veh v = junction_vehicle(route, 0.0, false);
  const double v_start = v.v0 * rng_.uniform(0.85, 1.0);
  // Back from its stop line until it needs the witness's time to get there, at its speed under the
  // route's speed limit (which already slows it for the turn).
  const double t_witness = (wr.stop_s - (w.s + 0.5 * w.len)) / std::max(w.v, 1.0);
  double front = r.stop_s, t = 0.0;
  while (t < t_witness && front > 1.0) {
    front -= 1.0;
    const auto m = static_cast<std::size_t>(std::clamp(front, 0.0, static_cast<double>(r.speed_limit.size() - 1)));
    t += 1.0 / std::max(1.0, std::min(v_start, r.speed_limit[m]));
  }
  v.s = front - 0.5 * cls.len;
  if (t < t_witness || v.s - 0.5 * cls.len < 1.0) return;
  v.v = std::min(v_start, route_limit(J, v));
  // Its approach is clear ahead of it: it takes the place of the vehicles placed there and of those
  // too close behind it (never recorded).
  for (Veh& o : veh_) {
    const auto oi = static_cast<std::size_t>(o.route);
    if (!o.witness && J.arm[oi] == J.arm[static_cast<std::size_t>(route)] && J.turn[oi] != 2 &&
        o.s > v.s - 0.5 * (o.len + cls.len) - std::max(10.0, 1.5 * v.v)) {
      o.alive = false;
    }
  }
  const int i = st_.add_vehicle(v, cls, 0);
  Veh& placed = veh_[static_cast<std::size_t>(i)];
  placed.rare = Rare::none;  // a turner, nothing else
  placed.violator = true;
  placed.turns_across = true;
}

// ------------------------------------------------------------ witness and inflow
void TrafficPlacement::place_witness() {
  const VehicleClass ego{core::ObstacleType::car, 4.508, 1.610};  // BMW 320i, the ego of the loop
  if (road_.is_junction) {
    const auto& J = road_.junction;
    const int arm = rng_.integer(0, static_cast<int>(J.incoming.size()) - 1);
    const int route = pick_route(arm);
    if (route < 0) return;
    const Route& r = J.routes[static_cast<std::size_t>(route)];
    Veh v = junction_vehicle(route, r.stop_s - rng_.uniform(25.0, 50.0), true);
    v.v = std::min(v.v0, route_limit(J, v)) * rng_.uniform(0.8, 1.0);
    st_.out.witness = static_cast<int>(st_.out.tracks.size());
    st_.add_vehicle(v, ego, 0);
    return;
  }
  const ParallelRoad& r = road_.parallel;
  int lane = rng_.integer(0, r.lanes - 1);
  double s = rng_.uniform(25.0, 70.0);
  if (r.merge && rng_.chance(0.5)) {
    lane = -1;
    s = r.s_ramp + rng_.uniform(8.0, 30.0);
  }
  Veh v = parallel_vehicle(lane, s, false, true);
  v.v = v.v0 * rng_.uniform(0.85, 1.0);
  if (lane == -1) v.v = std::min(v.v, 18.0);
  st_.out.witness = static_cast<int>(st_.out.tracks.size());
  st_.add_vehicle(v, ego, 0);
}

void TrafficPlacement::spawn(int k) {
  if (k > st_.steps - 10) return;
  if (road_.is_junction) {
    const auto& J = road_.junction;
    for (std::size_t arm = 0; arm < J.incoming.size(); ++arm) {
      if (!rng_.chance(c_.inflow_veh_per_s * kDt)) continue;
      const VehicleClass cls = random_car(rng_);
      const int route = pick_route(static_cast<int>(arm));
      if (route < 0) continue;
      Veh v = junction_vehicle(route, 0.5 * cls.len + 0.6, false);
      v.v = v.v0 * rng_.uniform(0.8, 1.0);
      // Gap to the last vehicle on this arm's incoming lane.
      double gap = 1e9, lv = 1e9;
      for (const auto& o : veh_) {
        if (!o.alive) continue;
        const Where w = where_on(J.routes[static_cast<std::size_t>(o.route)], o.s - 0.5 * o.len);
        if (w.lanelet != J.incoming[arm]) continue;
        const double g = w.local - (v.s + 0.5 * cls.len);
        if (g < gap) {
          gap = g;
          lv = o.v;
        }
      }
      v.v = std::min(v.v, lv);
      if (gap < v.v * v.idm.T + v.idm.s0 + 6.0) continue;
      st_.add_vehicle(v, cls, k);
    }
    return;
  }
  const ParallelRoad& r = road_.parallel;
  for (int lane = r.merge ? -1 : 0; lane < r.lanes; ++lane) {
    if (!rng_.chance(c_.inflow_veh_per_s * kDt)) continue;
    const VehicleClass cls = parallel_class(lane);
    Veh v = parallel_vehicle(lane, r.lane_start(lane) + 0.5 * cls.len + 0.6, cls.type == core::ObstacleType::truck, false);
    v.v = v.v0 * rng_.uniform(0.85, 1.0);
    if (lane == -1) v.v = std::min(v.v, 18.0);
    const Leader L = parallel_.leader_in(lane, v, -1);
    if (L.found) {
      v.v = std::min(v.v, L.v);
      if (L.gap < v.v * v.idm.T + v.idm.s0 + 6.0) continue;
    }
    st_.add_vehicle(v, cls, k);
  }
}

}  // namespace uap::generator::gen
