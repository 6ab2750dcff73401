// Generator traffic: IDM car following, MOBIL-style lane changes, junction reservations, the three
// uncertainties (control noise, route / lane / speed choices, rare behaviours) and a witness ego
// driven by the same model.
#include "gen_internal.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <set>

namespace uap::generator::gen {
namespace {

constexpr double kDt = 0.1;
constexpr int kNone = -99;

struct Idm {
  double T = 1.5, s0 = 2.0, a = 1.5, b = 2.0;
};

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

enum class Rare { none, hard_brake, late_cut_in, stop_and_go };

struct Veh {
  int id = -1;
  int track = -1;
  bool witness = false;
  bool alive = true;
  double len = 4.5, wid = 1.8;
  Idm idm;
  double v0 = 10.0;
  double s = 0.0, v = 0.0, a = 0.0, a_next = 0.0;
  double jitter = 0.0;
  // parallel roads
  int lane = 0, target = kNone;
  double lc_t = 0.0, lc_T = 4.0;
  int desired_lane = kNone;
  // junctions
  int route = -1;
  bool holds = false;
  // rare behaviour
  Rare rare = Rare::none;
  int rare_step = -1;
  int rare_phase = 0;
  int rare_until = -1;
  double stop_at = -1.0;
  int cycles = 0;
};

struct Leader {
  bool found = false;
  double gap = 1e9;
  double v = 0.0;
  int idx = -1;
};

struct VehicleClass {
  core::ObstacleType type;
  double len, wid;
};

VehicleClass random_car(Rng& rng) {
  // The CommonRoad vehicle types' sizes, and a spread of other passenger cars.
  switch (rng.integer(0, 5)) {
    case 0: return {core::ObstacleType::car, 4.298, 1.674};
    case 1: return {core::ObstacleType::car, 4.508, 1.610};
    case 2: return {core::ObstacleType::car, 4.569, 1.844};
    default: return {core::ObstacleType::car, rng.uniform(3.9, 5.1), rng.uniform(1.65, 1.95)};
  }
}

class Sim {
 public:
  Sim(const Road& road, ScenarioKind kind, const GeneratorConfig& c, Rng& rng, int steps)
      : road_(road), kind_(kind), c_(c), rng_(rng), steps_(steps) {
    if (!road_.is_junction) parallel_speed_profile();
  }

  Traffic run() {
    place_witness();
    if (out_.witness < 0) return out_;
    if (road_.is_junction) place_junction_traffic();
    else place_parallel_traffic();
    for (int k = 0; k < steps_; ++k) {
      record(k);
      if (k + 1 == steps_) break;
      if (road_.is_junction) step_junction(k);
      else step_parallel(k);
      spawn(k + 1);
    }
    out_.steps = steps_;
    return out_;
  }

 private:
  const Road& road_;
  ScenarioKind kind_;
  const GeneratorConfig& c_;
  Rng& rng_;
  int steps_;
  Traffic out_;
  std::vector<Veh> veh_;
  int next_id_ = 1000;
  std::vector<double> ref_limit_;  // parallel: curve speed limit per metre of the reference
  std::map<int, std::set<int>> holders_;  // junction connector -> vehicle indices

  // ------------------------------------------------------------ common
  int add_vehicle(Veh v, const VehicleClass& cls, int k) {
    v.id = next_id_++;
    v.len = cls.len;
    v.wid = cls.wid;
    Track t;
    t.id = v.id;
    t.type = cls.type;
    t.length = cls.len;
    t.width = cls.wid;
    t.witness = v.witness;
    t.spawn_step = k;
    v.track = static_cast<int>(out_.tracks.size());
    out_.tracks.push_back(std::move(t));
    if (!v.witness && rng_.chance(c_.rare_behaviour_rate)) {
      const int n = road_.is_junction ? 2 : 3;
      const int pick = rng_.integer(0, n - 1);
      v.rare = pick == 0 ? Rare::hard_brake : (pick == 1 ? Rare::stop_and_go : Rare::late_cut_in);
      v.rare_step = k + rng_.integer(5, std::max(6, std::min(90, steps_ - 20)));
    }
    veh_.push_back(v);
    return static_cast<int>(veh_.size()) - 1;
  }

  Idm random_idm(bool truck) {
    Idm p;
    p.T = rng_.uniform(c_.idm_headway_min_s, c_.idm_headway_max_s);
    p.s0 = c_.idm_min_gap_m;
    p.a = truck ? rng_.uniform(0.6, 1.0) : rng_.uniform(c_.idm_accel_min_mps2, c_.idm_accel_max_mps2);
    p.b = c_.idm_comfort_decel_mps2;
    return p;
  }

  void flag(Veh& v, const char* what, int k) {
    out_.tracks[static_cast<std::size_t>(v.track)].rare.push_back({v.id, what, k});
  }

  /// Rare-behaviour override of the acceleration; returns true when it replaces IDM.
  bool rare_accel(Veh& v, int k, double& acc) {
    if (v.rare == Rare::hard_brake) {
      if (k == v.rare_step && v.v > 3.0) {
        v.rare_until = k + static_cast<int>(std::lround(c_.hard_brake_duration_s / kDt));
        flag(v, "hard_brake", k);
      }
      if (k >= v.rare_step && k < v.rare_until) {
        acc = -c_.hard_brake_decel_mps2;
        return true;
      }
    }
    return false;
  }

  /// Stop-and-go: a virtual stopped leader ahead; returns the gap to it or a large value.
  double stop_and_go_gap(Veh& v, int k) {
    if (v.rare != Rare::stop_and_go || k < v.rare_step) return 1e9;
    if (v.rare_phase == 0 && v.cycles < 2) {
      v.stop_at = v.s + v.v * v.v / (2.0 * 2.5) + 0.5 * v.len + v.idm.s0 + 2.0;
      v.rare_phase = 1;
      if (v.cycles == 0) flag(v, "stop_and_go", k);
    }
    if (v.rare_phase == 1) {
      if (v.v < 0.05 && v.rare_until < 0) v.rare_until = k + static_cast<int>(std::lround(c_.stop_and_go_stop_s / kDt));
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

  double noise() { return c_.accel_noise_sigma_mps2 * rng_.normal(); }

  void integrate(Veh& v, double stretch) {
    const double vn = std::max(0.0, v.v + v.a_next * kDt);
    v.a = (vn - v.v) / kDt;
    v.s += 0.5 * (v.v + vn) * kDt / std::max(stretch, 0.2);
    v.v = vn;
    if (!v.witness) {
      const double rho = 0.95;
      v.jitter = rho * v.jitter + c_.lateral_noise_sigma_m * std::sqrt(1 - rho * rho) * rng_.normal();
      v.jitter = std::clamp(v.jitter, -c_.lateral_noise_max_m, c_.lateral_noise_max_m);
    }
  }

  void record(int k) {
    for (auto& v : veh_) {
      if (!v.alive) continue;
      Track& t = out_.tracks[static_cast<std::size_t>(v.track)];
      Vec2 p;
      double h = 0.0;
      if (road_.is_junction) {
        const Path& path = road_.junction.routes[static_cast<std::size_t>(v.route)].path;
        h = path.heading_at(v.s);
        p = path.at(v.s) + v.jitter * Vec2(-std::sin(h), std::cos(h));
      } else {
        const double d = lateral(v);
        p = road_.parallel.pos(v.s, d);
        h = road_.parallel.ref.heading_at(v.s);
      }
      (void)k;
      t.pos.push_back(p);
      t.v.push_back(v.v);
      t.a.push_back(v.a);
      t.path_heading.push_back(h);
    }
  }

  // ------------------------------------------------------------ parallel roads
  void parallel_speed_profile() {
    const Path& ref = road_.parallel.ref;
    const int n = static_cast<int>(std::ceil(ref.length())) + 1;
    ref_limit_.assign(static_cast<std::size_t>(n), 50.0);
    for (int i = 0; i < n; ++i) {
      const double k = std::abs(ref.kappa_at(i));
      if (k > 1e-5) ref_limit_[static_cast<std::size_t>(i)] = std::min(50.0, std::sqrt(c_.lateral_accel_max_mps2 / k));
    }
    for (int i = n - 2; i >= 0; --i) {
      auto& x = ref_limit_[static_cast<std::size_t>(i)];
      const double nxt = ref_limit_[static_cast<std::size_t>(i + 1)];
      x = std::min(x, std::sqrt(nxt * nxt + 2.0 * c_.idm_comfort_decel_mps2));
    }
  }
  double ref_limit(double s) const {
    const auto i = static_cast<std::size_t>(std::clamp(s, 0.0, static_cast<double>(ref_limit_.size() - 1)));
    return ref_limit_[i];
  }

  static double smooth5(double u) {
    u = std::clamp(u, 0.0, 1.0);
    return u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
  }
  double lateral(const Veh& v) const {
    const ParallelRoad& r = road_.parallel;
    double d = r.center_d(v.lane, v.s);
    if (v.target != kNone) d += (r.center_d(v.target, v.s) - d) * smooth5(v.lc_t / v.lc_T);
    return d + v.jitter;
  }
  double stretch(const Veh& v) const {
    const ParallelRoad& r = road_.parallel;
    const double d = lateral(v);
    double st = 1.0 - r.ref.kappa_at(v.s) * d;
    if (v.lane == -1 && v.target == kNone && v.s < r.s_accel) {
      const double g1 = r.ramp_gap(v.s + 0.5), g0 = r.ramp_gap(v.s - 0.5);
      st = std::hypot(st, g1 - g0);
    }
    return st;
  }
  bool occupies(const Veh& v, int lane) const { return v.alive && (v.lane == lane || v.target == lane); }

  Leader leader_in(int lane, const Veh& me, int self) const {
    Leader L;
    const double scale = 1.0 - road_.parallel.ref.kappa_at(me.s) * lateral(me);
    for (std::size_t j = 0; j < veh_.size(); ++j) {
      const Veh& o = veh_[j];
      if (static_cast<int>(j) == self || !occupies(o, lane) || o.s < me.s) continue;
      if (o.s == me.s && static_cast<int>(j) < self) continue;
      const double gap = (o.s - me.s) * scale - 0.5 * (o.len + me.len);
      if (gap < L.gap) L = {true, gap, o.v, static_cast<int>(j)};
    }
    return L;
  }
  Leader follower_in(int lane, const Veh& me, int self) const {
    Leader L;
    for (std::size_t j = 0; j < veh_.size(); ++j) {
      const Veh& o = veh_[j];
      if (static_cast<int>(j) == self || !occupies(o, lane) || o.s > me.s) continue;
      if (o.s == me.s && static_cast<int>(j) > self) continue;
      const double gap = (me.s - o.s) - 0.5 * (o.len + me.len);
      if (gap < L.gap) L = {true, gap, o.v, static_cast<int>(j)};
    }
    return L;
  }

  double v0_at(const Veh& v) const {
    double lim = 50.0;
    for (double ds = 0.0; ds <= 60.0; ds += 10.0) lim = std::min(lim, ref_limit(v.s + ds));
    return std::min(v.v0, lim);
  }

  double parallel_accel(Veh& v, int self, int k) {
    double acc = 0.0;
    if (rare_accel(v, k, acc)) return acc;
    const double v0 = v0_at(v);
    Leader L = leader_in(v.lane, v, self);
    if (v.target != kNone) {
      const Leader L2 = leader_in(v.target, v, self);
      if (L2.gap < L.gap) L = L2;
    }
    acc = idm_accel(v.idm, v.v, v0, L.gap, v.v - L.v, L.found);
    // The acceleration lane ends: a stopped obstacle at its end (also while still mostly in it).
    if (v.lane == -1 && (v.target == kNone || v.lc_t < 0.7 * v.lc_T)) {
      const double gap = road_.parallel.s_end_accel - 3.0 - v.s - 0.5 * v.len;
      acc = std::min(acc, idm_accel(v.idm, v.v, v0, gap, v.v, true));
    }
    const double sg = stop_and_go_gap(v, k);
    if (sg < 1e8) acc = std::min(acc, idm_accel(v.idm, v.v, v0, sg, v.v, true));
    acc = std::clamp(acc, -c_.max_brake_mps2, v.idm.a);
    if (!v.witness) acc += noise();
    return std::clamp(acc, -c_.max_brake_mps2, 3.0);
  }

  void consider_lane_change(int self, int k) {
    Veh& v = veh_[static_cast<std::size_t>(self)];
    const ParallelRoad& r = road_.parallel;
    if (v.target != kNone) return;
    const bool cut_in = v.rare == Rare::late_cut_in && k >= v.rare_step && k < v.rare_step + 60 && v.rare_phase == 0;
    if (!cut_in && (k + v.id) % 5 != 0) return;
    if (v.s < 15.0 || v.s > r.ref.length() - 50.0) return;
    if (v.lane == -1 && v.s < r.s_accel + 2.0) return;
    const double a_old = v.a_next;
    double best = -1e9;
    int best_lane = kNone;
    for (const int t : {v.lane + 1, v.lane - 1}) {
      if (t < 0 || t >= r.lanes) continue;  // never into the merge lane
      if (!r.exists(t, v.s) || !r.exists(t, v.s + 40.0)) continue;
      // Leaving the acceleration lane: the change must be done before its end.
      if (v.lane == -1 && v.s + 0.5 * v.len + v.v * c_.lane_change_duration_s * 1.15 > r.s_end_accel - 3.0) continue;
      const Leader F = follower_in(t, v, self);
      const Leader L = leader_in(t, v, self);
      const double min_front = cut_in ? c_.cut_in_min_gap_m : std::max(v.idm.s0, 0.3 * v.v);
      const double min_back = cut_in ? c_.cut_in_min_gap_m : std::max(v.idm.s0, 0.3 * (F.found ? F.v : 0.0));
      if (L.found && L.gap < min_front) continue;
      if (F.found && F.gap < min_back) continue;
      const double v0 = v0_at(v);
      const double a_new = idm_accel(v.idm, v.v, v0, L.gap, v.v - L.v, L.found);
      const double safe = cut_in ? 6.0 : c_.mobil_safe_decel_mps2;
      if (a_new < -safe) continue;
      double follower_gain = 0.0;
      if (F.found) {
        const Veh& f = veh_[static_cast<std::size_t>(F.idx)];
        const double af_new = idm_accel(f.idm, f.v, v0_at(f), F.gap, f.v - v.v, true);
        if (af_new < -safe) continue;
        follower_gain = af_new - f.a_next;
      }
      double bias = 0.0;
      if (v.lane == -1) bias += 2.0 + 3.0 * std::clamp((v.s - r.s_accel) / (r.s_end_accel - r.s_accel), 0.0, 1.0);
      else bias += (t < v.lane ? 1.0 : -1.0) * c_.keep_right_bias_mps2;
      if (v.desired_lane != kNone && v.desired_lane != v.lane && (t - v.lane) * (v.desired_lane - v.lane) > 0) bias += 1.0;
      if (cut_in) bias += 3.0;
      const double incentive = a_new - a_old + c_.mobil_politeness * follower_gain + bias;
      if (incentive > c_.mobil_threshold_mps2 && incentive > best) {
        best = incentive;
        best_lane = t;
      }
    }
    if (best_lane == kNone) return;
    v.target = best_lane;
    v.lc_t = 0.0;
    v.lc_T = cut_in ? c_.cut_in_duration_s : c_.lane_change_duration_s * rng_.uniform(0.85, 1.15);
    if (cut_in) {
      v.rare_phase = 1;
      flag(v, "late_cut_in", k);
    }
  }

  void step_parallel(int k) {
    for (std::size_t i = 0; i < veh_.size(); ++i) {
      if (veh_[i].alive) veh_[i].a_next = parallel_accel(veh_[i], static_cast<int>(i), k);
    }
    for (std::size_t i = 0; i < veh_.size(); ++i) {
      if (veh_[i].alive) consider_lane_change(static_cast<int>(i), k);
    }
    for (auto& v : veh_) {
      if (!v.alive) continue;
      integrate(v, stretch(v));
      if (v.target != kNone) {
        v.lc_t += kDt;
        if (v.lc_t >= v.lc_T) {
          v.lane = v.target;
          v.target = kNone;
          if (v.desired_lane == v.lane) v.desired_lane = kNone;
        }
      }
      if (v.s + 0.5 * v.len > road_.parallel.lane_end(v.lane == -1 && v.target == kNone ? -1 : std::max(v.lane, 0)) - 0.5) {
        v.alive = false;
      }
      speed_episode(v);
    }
  }

  /// LAU: now and then a vehicle picks a new desired speed (brakes or accelerates).
  void speed_episode(Veh& v) {
    if (v.witness || !rng_.chance(c_.speed_change_rate_per_s * kDt)) return;
    const double base = road_.is_junction ? 0.5 * (c_.urban_speed_min_mps + c_.urban_speed_max_mps)
                                          : 0.5 * (c_.highway_speed_min_mps + c_.highway_speed_max_mps);
    v.v0 = std::clamp(v.v0 + rng_.uniform(-c_.speed_change_max_mps, c_.speed_change_max_mps), 0.5 * base, 1.3 * base);
  }

  Veh parallel_vehicle(int lane, double s, bool truck, bool witness) {
    Veh v;
    v.witness = witness;
    v.lane = lane;
    v.s = s;
    v.idm = random_idm(truck);
    v.v0 = truck ? rng_.uniform(22.0, 25.0) : rng_.uniform(c_.highway_speed_min_mps, c_.highway_speed_max_mps);
    if (lane == -1) v.v0 = std::min(v.v0, rng_.uniform(18.0, 26.0));
    if (rng_.chance(c_.lane_choice_probability) && road_.parallel.lanes > 1) {
      v.desired_lane = rng_.integer(0, road_.parallel.lanes - 1);
    }
    return v;
  }

  VehicleClass parallel_class(int lane) {
    if (lane >= 0 && lane <= 1 && rng_.chance(c_.truck_share)) {
      return {core::ObstacleType::truck, rng_.uniform(9.0, 16.5), rng_.uniform(2.4, 2.55)};
    }
    return random_car(rng_);
  }

  void place_parallel_traffic() {
    const ParallelRoad& r = road_.parallel;
    const Veh& w = veh_[0];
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
          add_vehicle(v, cls, 0);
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
  }

  // ------------------------------------------------------------ junctions
  struct Where {
    int lanelet = -1;
    double local = 0.0;
  };
  Where where_on(const Route& r, double s) const {
    for (std::size_t i = r.lanelets.size(); i-- > 0;) {
      if (s >= r.start[i] || i == 0) return {r.lanelets[i], s - r.start[i]};
    }
    return {};
  }
  Leader junction_leader(int self) const {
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
  double route_limit(const Veh& v) const {
    const auto& lim = road_.junction.routes[static_cast<std::size_t>(v.route)].speed_limit;
    const auto i = static_cast<std::size_t>(std::clamp(v.s, 0.0, static_cast<double>(lim.size() - 1)));
    return lim[i];
  }
  bool can_acquire(int connector) const {
    const auto it = road_.junction.conflicts.find(connector);
    if (it == road_.junction.conflicts.end()) return true;
    for (const int other : it->second) {
      const auto h = holders_.find(other);
      if (h != holders_.end() && !h->second.empty()) return false;
    }
    return true;
  }

  bool conflicts_with_any(int connector, const std::vector<int>& others) const {
    const auto it = road_.junction.conflicts.find(connector);
    if (it == road_.junction.conflicts.end()) return false;
    for (const int o : others) {
      if (std::find(it->second.begin(), it->second.end(), o) != it->second.end()) return true;
    }
    return false;
  }

  void step_junction(int k) {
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
      if (!rare_accel(v, k, acc)) {
        const double v0 = std::min(v.v0, route_limit(v));
        const Leader L = junction_leader(static_cast<int>(i));
        acc = idm_accel(v.idm, v.v, v0, L.gap, v.v - L.v, L.found);
        if (r.connector >= 0 && !v.holds && v.s + 0.5 * v.len <= r.stop_s + 0.05) {
          const double gap = r.stop_s - (v.s + 0.5 * v.len) - 0.5;
          acc = std::min(acc, idm_accel(v.idm, v.v, v0, gap, v.v, true));
        }
        const double sg = stop_and_go_gap(v, k);
        if (sg < 1e8) acc = std::min(acc, idm_accel(v.idm, v.v, v0, sg, v.v, true));
        acc = std::clamp(acc, -c_.max_brake_mps2, v.idm.a);
        if (!v.witness) acc += noise();
        acc = std::clamp(acc, -c_.max_brake_mps2, 3.0);
      }
      v.a_next = acc;
    }
    for (std::size_t i = 0; i < veh_.size(); ++i) {
      Veh& v = veh_[i];
      if (!v.alive) continue;
      const Route& r = road_.junction.routes[static_cast<std::size_t>(v.route)];
      integrate(v, 1.0);
      speed_episode(v);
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

  int pick_route(int arm) {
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

  Veh junction_vehicle(int route, double s, bool witness) {
    Veh v;
    v.witness = witness;
    v.route = route;
    v.s = s;
    v.idm = random_idm(false);
    v.v0 = rng_.uniform(c_.urban_speed_min_mps, c_.urban_speed_max_mps);
    return v;
  }

  void place_junction_traffic() {
    const auto& J = road_.junction;
    const Veh& w = veh_[0];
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
          add_vehicle(v, cls, 0);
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
          add_vehicle(v, cls, 0);
          lr = so - 0.5 * cls.len;
        }
        so -= std::max(cls.len + 10.0, mean_gap * (0.5 + 1.5 * rng_.uniform()));
      }
      (void)wr;
    }
  }

  // ------------------------------------------------------------ witness and inflow
  void place_witness() {
    const VehicleClass ego{core::ObstacleType::car, 4.508, 1.610};  // BMW 320i, the ego of the loop
    if (road_.is_junction) {
      const auto& J = road_.junction;
      const int arm = rng_.integer(0, static_cast<int>(J.incoming.size()) - 1);
      const int route = pick_route(arm);
      if (route < 0) return;
      const Route& r = J.routes[static_cast<std::size_t>(route)];
      Veh v = junction_vehicle(route, r.stop_s - rng_.uniform(25.0, 50.0), true);
      v.v = std::min(v.v0, route_limit(v)) * rng_.uniform(0.8, 1.0);
      out_.witness = static_cast<int>(out_.tracks.size());
      add_vehicle(v, ego, 0);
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
    out_.witness = static_cast<int>(out_.tracks.size());
    add_vehicle(v, ego, 0);
  }

  void spawn(int k) {
    if (k > steps_ - 10) return;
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
        add_vehicle(v, cls, k);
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
      const Leader L = leader_in(lane, v, -1);
      if (L.found) {
        v.v = std::min(v.v, L.v);
        if (L.gap < v.v * v.idm.T + v.idm.s0 + 6.0) continue;
      }
      add_vehicle(v, cls, k);
    }
  }
};

}  // namespace

Traffic simulate(const Road& road, ScenarioKind kind, const GeneratorConfig& c, Rng& rng, int steps) {
  Sim sim(road, kind, c, rng, steps);
  Traffic t = sim.run();
  for (auto& tr : t.tracks) finish_yaw(tr);
  return t;
}

void finish_yaw(Track& t) {
  const std::size_t n = t.pos.size();
  t.yaw.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = t.pos[i > 0 ? i - 1 : i];
    const Vec2 b = t.pos[i + 1 < n ? i + 1 : i];
    const Vec2 d = b - a;
    // Below ~2.5 m/s the lateral noise would dominate the direction of motion: use the path's heading.
    t.yaw[i] = d.norm() > 0.5 ? std::atan2(d.y(), d.x()) : t.path_heading[i];
  }
  for (std::size_t i = 0; i < n; ++i) t.yaw[i] = core::wrap_angle(t.yaw[i]);
}

}  // namespace uap::generator::gen
