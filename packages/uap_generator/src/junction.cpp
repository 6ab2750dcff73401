// Junction traffic: route following, connector reservations, one junction step.
#include "junction.hpp"

#include "rare_behaviours.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <utility>

namespace uap::generator::gen {

Where where_on(const Route& r, double s) {
  for (std::size_t i = r.lanelets.size(); i-- > 0;) {
    if (s >= r.start[i] || i == 0) return {r.lanelets[i], s - r.start[i]};
  }
  return {};
}

bool connectors_conflict(const Junction& junction, int a, int b) {
  const auto it = junction.conflicts.find(a);
  return a >= 0 && b >= 0 && it != junction.conflicts.end() &&
         std::find(it->second.begin(), it->second.end(), b) != it->second.end();
}

void draw_priority_violation(TrafficState& st, Veh& v) {
  const double p_violation = st.c.priority_violation_probability;
  const double p_turn = st.c.turn_across_probability;
  if ((p_violation <= 0.0 && p_turn <= 0.0) || st.veh.empty() || !st.veh.front().witness) return;
  const Junction& J = st.road.junction;
  const auto route = static_cast<std::size_t>(v.route);
  if (!connectors_conflict(J, J.routes[route].connector, J.routes[static_cast<std::size_t>(st.veh.front().route)].connector)) {
    return;
  }
  // Each kind draws only while its probability is positive, so a configuration without one draws
  // exactly what it drew before that kind existed.
  // A turning vehicle draws a turn across first; one that does not turn across may still violate.
  if (p_turn > 0.0 && J.turn[route] != 0 && st.rng.chance(p_turn)) {
    v.violator = true;
    v.turns_across = true;
    return;
  }
  if (p_violation > 0.0 && st.rng.chance(p_violation)) {
    v.violator = true;
    v.violation_margin = st.rng.uniform(st.c.violation_margin_min_m, st.c.violation_margin_max_m);
  }
}

double route_limit(const Junction& junction, const Veh& v) {
  const auto& lim = junction.routes[static_cast<std::size_t>(v.route)].speed_limit;
  const auto i = static_cast<std::size_t>(std::clamp(v.s, 0.0, static_cast<double>(lim.size() - 1)));
  return lim[i];
}

JunctionTraffic::JunctionTraffic(TrafficState& st) : st_(st), road_(st.road), c_(st.c), veh_(st.veh) {}

Leader JunctionTraffic::junction_leader(int self) const {
  const Veh& me = veh_[static_cast<std::size_t>(self)];
  const Route& rm = road_.junction.routes[static_cast<std::size_t>(me.route)];
  Leader L;
  for (std::size_t j = 0; j < veh_.size(); ++j) {
    const Veh& o = veh_[j];
    if (static_cast<int>(j) == self || !o.alive) continue;
    const Route& ro = road_.junction.routes[static_cast<std::size_t>(o.route)];
    for (const double off : {0.0, -0.5 * o.len}) {
      const Where w = where_on(ro, o.s + off);
      for (std::size_t i = 0; i < rm.lanelets.size(); ++i) {
        if (rm.lanelets[i] != w.lanelet) continue;
        const double pos = rm.start[i] + w.local;
        if (pos < me.s || (pos == me.s && static_cast<int>(j) < self)) continue;
        const double gap = pos - me.s - 0.5 * me.len - (off == 0.0 ? 0.5 * o.len : 0.0);
        if (gap < L.gap) L = {true, gap, o.v, static_cast<int>(j)};
      }
    }
  }
  return L;
}

bool JunctionTraffic::can_acquire(int connector, int ignoring) const {
  const auto it = road_.junction.conflicts.find(connector);
  if (it == road_.junction.conflicts.end()) return true;
  for (const int other : it->second) {
    const auto h = holders_.find(other);
    if (h == holders_.end()) continue;
    for (const int holder : h->second) {
      if (holder != ignoring) return false;
    }
  }
  return true;
}

bool JunctionTraffic::keeps_speed(const Veh& v, double dist) const {
  return v.turns_across && !v.violated && dist > v.v * v.v / (2.0 * c_.turn_across_yield_decel_mps2) + 1.0;
}

bool JunctionTraffic::conflicts_with_any(int connector, const std::vector<int>& others) const {
  return std::any_of(others.begin(), others.end(), [&](int o) { return connectors_conflict(road_.junction, connector, o); });
}

bool JunctionTraffic::try_violate(int self, double dist, int k) {
  Veh& v = veh_[static_cast<std::size_t>(self)];
  if (!v.violator || v.violated) return false;
  if (!v.turns_across && dist > c_.violation_max_distance_m) return false;
  Veh& w = veh_.front();
  if (!w.witness || !w.alive || !w.holds || w.violated) return false;  // the witness yields once
  const Route& rw = road_.junction.routes[static_cast<std::size_t>(w.route)];
  const double dw = rw.stop_s - (w.s + 0.5 * w.len);
  if (dw < 0.0) return false;  // the witness is in the junction already
  const double stop_dist = w.v * w.v / (2.0 * c_.violation_witness_decel_mps2);
  if (v.turns_across) {
    // At speed, and at its stop line about when the witness would be at its own.
    if (!keeps_speed(v, dist) || v.v < c_.turn_across_min_speed_mps || dw < stop_dist + 0.5) return false;
    const double t_self = dist / std::max(v.v, 0.5);
    const double t_witness = dw / std::max(w.v, 0.5);
    if (std::abs(t_self - t_witness) > c_.turn_across_time_window_s) return false;
  } else if (dw > stop_dist + v.violation_margin || dw < stop_dist + 0.5) {
    return false;
  }
  // Nobody else may hold a conflicting connector: the violator ignores the witness (vehicle 0) only.
  const int mine = road_.junction.routes[static_cast<std::size_t>(v.route)].connector;
  if (!can_acquire(mine, 0)) return false;
  w.holds = false;
  w.violated = true;
  holders_[rw.connector].erase(0);
  v.holds = true;
  v.violated = true;
  v.idm.a = std::max(v.idm.a, c_.violation_accel_mps2);
  holders_[mine].insert(self);
  st_.flag_conflict(v, v.turns_across ? "turn_across" : "priority_violation", k);
  if (std::getenv("UAP_GEN_DEBUG") != nullptr) {
    std::fprintf(stderr, "k %d violation by %d (dist %.1f, v %.1f): witness dw %.1f v %.1f\n", k, self, dist, v.v, dw, w.v);
  }
  return true;
}

void JunctionTraffic::step(int k) {
  // Requests, closest to its stop line first; only the first vehicle of a lane may ask.
  std::vector<std::pair<double, int>> order;
  for (std::size_t i = 0; i < veh_.size(); ++i) {
    const Veh& v = veh_[i];
    const Route& r = road_.junction.routes[static_cast<std::size_t>(v.route)];
    if (!v.alive || v.holds || r.connector < 0 || v.s + 0.5 * v.len > r.stop_s + 0.05) continue;
    const double dist = r.stop_s - (v.s + 0.5 * v.len);
    // The witness asks first: its scenario's goal lies past the junction (see generate_scenario).
    if (dist < c_.junction_request_distance_m) order.emplace_back(v.witness ? dist - 1e6 : dist, static_cast<int>(i));
  }
  std::sort(order.begin(), order.end());
  std::vector<int> waiting;  // connectors of the vehicles at their stop lines that could not go
  for (const auto& [key, i] : order) {
    Veh& v = veh_[static_cast<std::size_t>(i)];
    const Route& r = road_.junction.routes[static_cast<std::size_t>(v.route)];
    const double dist = v.witness ? key + 1e6 : key;
    const Leader L = junction_leader(i);
    if (L.found && L.gap < dist + 0.5) {
      // Someone is between this vehicle and the stop line: not first in the lane.
      const Veh& o = veh_[static_cast<std::size_t>(L.idx)];
      const Route& ro = road_.junction.routes[static_cast<std::size_t>(o.route)];
      if (!(o.holds || o.s - 0.5 * o.len > ro.stop_s)) continue;
    }
    if (try_violate(i, dist, k)) continue;
    // Fairness: a vehicle waiting at its stop line reserves its connector, so a stream on a
    // conflicting connector cannot starve it (followers that can still stop comfortably wait).
    const bool can_stop = dist > v.v * v.v / (2.0 * c_.idm_comfort_decel_mps2) + 1.0;
    const bool blocked_by_waiting = can_stop && conflicts_with_any(r.connector, waiting);
    if (!blocked_by_waiting && can_acquire(r.connector)) {
      v.holds = true;
      holders_[r.connector].insert(i);
    } else if (dist < 3.0) {
      waiting.push_back(r.connector);
    }
  }
  for (std::size_t i = 0; i < veh_.size(); ++i) {
    Veh& v = veh_[i];
    if (!v.alive) continue;
    const Route& r = road_.junction.routes[static_cast<std::size_t>(v.route)];
    double acc = 0.0;
    if (!rare_accel(st_, v, k, acc)) {
      const double v0 = std::min(v.v0, route_limit(road_.junction, v));
      const Leader L = junction_leader(static_cast<int>(i));
      acc = idm_accel(v.idm, v.v, v0, L.gap, v.v - L.v, L.found);
      const double to_stop = r.stop_s - (v.s + 0.5 * v.len);
      if (r.connector >= 0 && !v.holds && to_stop >= -0.05 && !keeps_speed(v, to_stop)) {
        const double gap = to_stop - 0.5;
        acc = std::min(acc, idm_accel(v.idm, v.v, v0, gap, v.v, true));
      }
      const double sg = stop_and_go_gap(st_, v, k);
      if (sg < 1e8) acc = std::min(acc, idm_accel(v.idm, v.v, v0, sg, v.v, true));
      acc = std::clamp(acc, -c_.max_brake_mps2, v.idm.a);
      if (!v.witness) acc += st_.noise();
      acc = std::clamp(acc, -c_.max_brake_mps2, 3.0);
    }
    v.a_next = acc;
  }
  for (std::size_t i = 0; i < veh_.size(); ++i) {
    Veh& v = veh_[i];
    if (!v.alive) continue;
    const Route& r = road_.junction.routes[static_cast<std::size_t>(v.route)];
    st_.integrate(v, 1.0);
    st_.speed_episode(v);
    if (v.holds && v.s - 0.5 * v.len > r.clear_s + 0.5) {
      v.holds = false;
      holders_[r.connector].erase(static_cast<int>(i));
    }
    if (v.s + 0.5 * v.len > r.path.length() - 0.5) {
      v.alive = false;
      if (v.holds) holders_[r.connector].erase(static_cast<int>(i));
      v.holds = false;
    }
  }
}

}  // namespace uap::generator::gen
