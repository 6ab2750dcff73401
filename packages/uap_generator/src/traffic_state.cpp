// The traffic simulation's shared state: the IDM law, adding, integrating and recording vehicles.
#include "traffic_state.hpp"

#include "junction.hpp"
#include "rare_behaviours.hpp"

#include <algorithm>
#include <utility>

namespace uap::generator::gen {

double idm_accel(const Idm& p, double v, double v0, double gap, double dv, bool has_leader) {
  const double vd = std::max(v0, 0.5);
  const double r = v / vd;
  double acc = 1.0 - r * r * r * r;
  if (has_leader) {
    const double ss = p.s0 + std::max(0.0, v * p.T + v * dv / (2.0 * std::sqrt(p.a * p.b)));
    const double g = std::max(gap, 0.1);
    acc -= (ss / g) * (ss / g);
  }
  return p.a * acc;
}

namespace {

double smooth5(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
}

}  // namespace

double parallel_lateral(const ParallelRoad& r, const Veh& v) {
  double d = r.center_d(v.lane, v.s);
  if (v.target != kNone) d += (r.center_d(v.target, v.s) - d) * smooth5(v.lc_t / v.lc_T);
  return d + v.jitter;
}

int TrafficState::add_vehicle(Veh v, const VehicleClass& cls, int k) {
  v.id = next_id++;
  v.len = cls.len;
  v.wid = cls.wid;
  Track t;
  t.id = v.id;
  t.type = cls.type;
  t.length = cls.len;
  t.width = cls.wid;
  t.witness = v.witness;
  t.spawn_step = k;
  v.track = static_cast<int>(out.tracks.size());
  out.tracks.push_back(std::move(t));
  if (!v.witness) draw_rare_behaviour(*this, v, k);
  if (!v.witness && road.is_junction) draw_priority_violation(*this, v);
  veh.push_back(v);
  return static_cast<int>(veh.size()) - 1;
}

Idm TrafficState::random_idm(bool truck) {
  Idm p;
  p.T = rng.uniform(c.idm_headway_min_s, c.idm_headway_max_s);
  p.s0 = c.idm_min_gap_m;
  p.a = truck ? rng.uniform(0.6, 1.0) : rng.uniform(c.idm_accel_min_mps2, c.idm_accel_max_mps2);
  p.b = c.idm_comfort_decel_mps2;
  return p;
}

void TrafficState::flag(Veh& v, const char* what, int k) {
  out.tracks[static_cast<std::size_t>(v.track)].rare.push_back({v.id, what, k});
}

void TrafficState::flag_conflict(Veh& v, const char* what, int k) {
  out.tracks[static_cast<std::size_t>(v.track)].conflicts.push_back({v.id, what, k});
}

double TrafficState::noise() { return c.accel_noise_sigma_mps2 * rng.normal(); }

void TrafficState::integrate(Veh& v, double stretch) {
  const double vn = std::max(0.0, v.v + v.a_next * kDt);
  v.a = (vn - v.v) / kDt;
  v.s += 0.5 * (v.v + vn) * kDt / std::max(stretch, 0.2);
  v.v = vn;
  if (!v.witness) {
    const double rho = 0.95;
    v.jitter = rho * v.jitter + c.lateral_noise_sigma_m * std::sqrt(1 - rho * rho) * rng.normal();
    v.jitter = std::clamp(v.jitter, -c.lateral_noise_max_m, c.lateral_noise_max_m);
  }
}

void TrafficState::speed_episode(Veh& v) {
  if (v.witness || !rng.chance(c.speed_change_rate_per_s * kDt)) return;
  const double base = road.is_junction ? 0.5 * (c.urban_speed_min_mps + c.urban_speed_max_mps)
                                       : 0.5 * (c.highway_speed_min_mps + c.highway_speed_max_mps);
  v.v0 = std::clamp(v.v0 + rng.uniform(-c.speed_change_max_mps, c.speed_change_max_mps), 0.5 * base, 1.3 * base);
}

void TrafficState::record(int k) {
  for (auto& v : veh) {
    if (!v.alive) continue;
    Track& t = out.tracks[static_cast<std::size_t>(v.track)];
    Vec2 p;
    double h = 0.0;
    if (road.is_junction) {
      const Path& path = road.junction.routes[static_cast<std::size_t>(v.route)].path;
      h = path.heading_at(v.s);
      p = path.at(v.s) + v.jitter * Vec2(-std::sin(h), std::cos(h));
    } else {
      const double d = parallel_lateral(road.parallel, v);
      p = road.parallel.pos(v.s, d);
      h = road.parallel.ref.heading_at(v.s);
    }
    (void)k;
    t.pos.push_back(p);
    t.v.push_back(v.v);
    t.a.push_back(v.a);
    t.path_heading.push_back(h);
  }
}

}  // namespace uap::generator::gen
