// Traffic on parallel roads: IDM following, MOBIL lane changes, the curve speed profile.
#include "idm_mobil.hpp"

#include "rare_behaviours.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace uap::generator::gen {

ParallelTraffic::ParallelTraffic(TrafficState& st)
    : st_(st), road_(st.road), c_(st.c), rng_(st.rng), veh_(st.veh) {
  if (!road_.is_junction) parallel_speed_profile();
}

void ParallelTraffic::parallel_speed_profile() {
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

double ParallelTraffic::ref_limit(double s) const {
  const auto i = static_cast<std::size_t>(std::clamp(s, 0.0, static_cast<double>(ref_limit_.size() - 1)));
  return ref_limit_[i];
}

double ParallelTraffic::stretch(const Veh& v) const {
  const ParallelRoad& r = road_.parallel;
  const double d = parallel_lateral(r, v);
  double st = 1.0 - r.ref.kappa_at(v.s) * d;
  if (v.lane == -1 && v.target == kNone && v.s < r.s_accel) {
    const double g1 = r.ramp_gap(v.s + 0.5), g0 = r.ramp_gap(v.s - 0.5);
    st = std::hypot(st, g1 - g0);
  }
  return st;
}

bool ParallelTraffic::occupies(const Veh& v, int lane) const {
  return v.alive && (v.lane == lane || v.target == lane);
}

Leader ParallelTraffic::leader_in(int lane, const Veh& me, int self) const {
  Leader L;
  const double scale = 1.0 - road_.parallel.ref.kappa_at(me.s) * parallel_lateral(road_.parallel, me);
  for (std::size_t j = 0; j < veh_.size(); ++j) {
    const Veh& o = veh_[j];
    if (static_cast<int>(j) == self || !occupies(o, lane) || o.s < me.s) continue;
    if (o.s == me.s && static_cast<int>(j) < self) continue;
    const double gap = (o.s - me.s) * scale - 0.5 * (o.len + me.len);
    if (gap < L.gap) L = {true, gap, o.v, static_cast<int>(j)};
  }
  return L;
}

Leader ParallelTraffic::follower_in(int lane, const Veh& me, int self) const {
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

double ParallelTraffic::v0_at(const Veh& v) const {
  double lim = 50.0;
  for (double ds = 0.0; ds <= 60.0; ds += 10.0) lim = std::min(lim, ref_limit(v.s + ds));
  return std::min(v.v0, lim);
}

double ParallelTraffic::parallel_accel(Veh& v, int self, int k) {
  double acc = 0.0;
  if (rare_accel(st_, v, k, acc)) return acc;
  if (k >= v.gap_cut_brake_from && k < v.gap_cut_brake_until) return -c_.gap_cut_in_brake_mps2;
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
  const double sg = stop_and_go_gap(st_, v, k);
  if (sg < 1e8) acc = std::min(acc, idm_accel(v.idm, v.v, v0, sg, v.v, true));
  acc = std::clamp(acc, -c_.max_brake_mps2, v.idm.a);
  if (!v.witness) acc += st_.noise();
  return std::clamp(acc, -c_.max_brake_mps2, 3.0);
}

void ParallelTraffic::consider_lane_change(int self, int k) {
  Veh& v = veh_[static_cast<std::size_t>(self)];
  const ParallelRoad& r = road_.parallel;
  if (v.target != kNone) return;
  if (v.witness && k < witness_keeps_lane_until_) return;  // while a vehicle cuts into its gap
  const bool cut_in = late_cut_in_due(v, k);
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
  if (cut_in) start_late_cut_in(st_, v, k);
}

void ParallelTraffic::gap_cut_in(int k) {
  if (st_.gap_cut_step < 0 || k < st_.gap_cut_step || veh_.empty()) return;
  const Veh& w = veh_.front();
  if (!w.witness || !w.alive || w.target != kNone || w.lane < 0) return;
  const ParallelRoad& r = road_.parallel;
  const Leader ahead = leader_in(w.lane, w, 0);
  std::vector<int> candidates;
  for (std::size_t j = 1; j < veh_.size(); ++j) {
    const Veh& o = veh_[j];
    if (!o.alive || o.target != kNone || std::abs(o.lane - w.lane) != 1 || o.rare != Rare::none) continue;
    if (o.lane == -1 && o.s < r.s_accel + 2.0) continue;  // still on the ramp
    if (!r.exists(w.lane, o.s) || !r.exists(w.lane, o.s + 40.0)) continue;
    const double gap = (o.s - w.s) - 0.5 * (o.len + w.len);
    if (gap < c_.gap_cut_in_gap_min_m || gap > c_.gap_cut_in_gap_max_m) continue;
    if (std::abs(o.v - w.v) > c_.gap_cut_in_max_dv_mps) continue;
    // into the gap: the witness's leader (if any) lies ahead of the cutter, with room for it
    if (ahead.found && ahead.gap < gap + o.len + c_.gap_cut_in_gap_min_m) continue;
    candidates.push_back(static_cast<int>(j));
  }
  if (candidates.empty()) {
    if (k >= c_.gap_cut_in_latest_step + 30) st_.gap_cut_step = -1;  // no chance came: none
    return;
  }
  Veh& o = veh_[static_cast<std::size_t>(candidates[static_cast<std::size_t>(rng_.integer(0, static_cast<int>(candidates.size()) - 1))])];
  o.target = w.lane;
  o.lc_t = 0.0;
  o.lc_T = c_.gap_cut_in_duration_s;
  o.gap_cut_brake_from = k + static_cast<int>(std::lround(0.5 * c_.gap_cut_in_duration_s / kDt));
  o.gap_cut_brake_until = o.gap_cut_brake_from + static_cast<int>(std::lround(c_.gap_cut_in_brake_s / kDt));
  st_.flag_conflict(o, "gap_cut_in", k);
  witness_keeps_lane_until_ = o.gap_cut_brake_until;
  st_.gap_cut_step = -1;
  if (std::getenv("UAP_GEN_DEBUG") != nullptr) {
    std::fprintf(stderr, "k %d gap cut-in by %d (gap %.1f, v %.1f): witness v %.1f\n", k, o.id,
                 (o.s - w.s) - 0.5 * (o.len + w.len), o.v, w.v);
  }
}

void ParallelTraffic::step(int k) {
  gap_cut_in(k);
  for (std::size_t i = 0; i < veh_.size(); ++i) {
    if (veh_[i].alive) veh_[i].a_next = parallel_accel(veh_[i], static_cast<int>(i), k);
  }
  for (std::size_t i = 0; i < veh_.size(); ++i) {
    if (veh_[i].alive) consider_lane_change(static_cast<int>(i), k);
  }
  for (auto& v : veh_) {
    if (!v.alive) continue;
    st_.integrate(v, stretch(v));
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
    st_.speed_episode(v);
  }
}

}  // namespace uap::generator::gen
