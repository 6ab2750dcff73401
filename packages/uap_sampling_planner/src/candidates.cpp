// Frenet-lattice candidates: longitudinal profile per step, lateral quintic over t or s, the
// Frenet derivatives (s, s', s'', d, d', d'') assembled per step and converted to Cartesian states
// in reference frames looked up once per longitudinal profile (straight past the path's ends).
#include "uap_sampling_planner/candidates.hpp"

#include "uap_core/enum_names.hpp"
#include "uap_core/goal.hpp"

#include <algorithm>
#include <cmath>

namespace uap::planning {

namespace {
constexpr double kMinSpeed = 1e-3;           // s' below it: lateral motion over t is undefined
constexpr double kMinLateralLength = 1e-2;   // d(s) over a shorter distance: keep the current slope
constexpr double kFoldMargin = 1e-6;         // 1 - kappa d must stay above it (as in ReferencePath)
}  // namespace

std::string_view to_string(CandidateKind k) {
  static constexpr core::EnumName<CandidateKind> kNames[] = {{CandidateKind::primary, "primary"},
                                                             {CandidateKind::emergency_brake, "emergency_brake"},
                                                             {CandidateKind::emergency_accelerate, "emergency_accelerate"}};
  return core::enum_name(kNames, k, "unknown");
}

FrenetStart FrenetStart::from(const core::FrenetState& f) {
  FrenetStart s;
  s.s = f.s;
  s.s_dot = f.s_dot;
  s.s_ddot = f.s_ddot;
  s.d = f.d;
  s.d_prime = f.d_prime;
  s.d_pprime = f.d_pprime;
  s.d_dot = f.d_prime * f.s_dot;
  s.d_ddot = f.d_pprime * f.s_dot * f.s_dot + f.d_prime * f.s_ddot;
  return s;
}

std::string_view to_string(Longitudinal l) {
  static constexpr core::EnumName<Longitudinal> kNames[] = {{Longitudinal::velocity_keeping, "velocity_keeping"},
                                                            {Longitudinal::short_velocity_keeping, "short_velocity_keeping"},
                                                            {Longitudinal::position_target, "position_target"}};
  return core::enum_name(kNames, l, "unknown");
}

void end_velocities(double v0, const std::optional<core::Interval>& goal_velocity, double v_limit, double a_max,
                    double T, int n, bool include_current, std::vector<double>& out) {
  out.clear();
  const double v = std::max(v0, 0.0);
  double hi = std::min(v + 0.5 * a_max * T, v_limit);
  double lo = std::max(0.01, v - a_max * T);
  if (goal_velocity) {
    lo = std::min(lo, std::max(0.01, goal_velocity->lo));
    hi = std::max(hi, std::min(goal_velocity->hi, v_limit));
  }
  lo = std::min(lo, hi);
  for (int j = 0; j < n; ++j) {
    out.push_back(n == 1 ? 0.5 * (lo + hi) : lo + (hi - lo) * static_cast<double>(j) / static_cast<double>(n - 1));
  }
  if (include_current) out.push_back(std::min(v, v_limit));
}

PathFrame path_frame(const core::ReferencePath& reference, double s) {
  const double length = reference.length();
  const double s_in = std::clamp(s, 0.0, length);
  PathFrame f;
  f.theta = reference.heading(s_in);
  f.t = core::Vec2(std::cos(f.theta), std::sin(f.theta));
  f.p = reference.position(s_in);
  if (s_in == s) {
    f.kappa = reference.curvature(s_in);
    f.dkappa = reference.curvature_derivative(s_in);
  } else {
    f.p += (s - s_in) * f.t;  // straight extension: kappa = dkappa = 0
  }
  return f;
}

bool frenet_to_cartesian(const PathFrame& f, const core::FrenetState& fs, double t_s, core::State& out,
                         core::Vec2* heading) {
  const double one_minus_kd = 1.0 - f.kappa * fs.d;
  if (!(one_minus_kd > kFoldMargin)) return false;
  // 1 - kappa d > 0, so the heading offset lies in (-pi/2, pi/2) and cos of it is positive.
  const double tan_dt = fs.d_prime / one_minus_kd;
  const double cos_dt = 1.0 / std::sqrt(1.0 + tan_dt * tan_dt);
  const double kr_d_prime = f.dkappa * fs.d + f.kappa * fs.d_prime;
  out.t_s = t_s;
  out.x = f.p.x() - fs.d * f.t.y();
  out.y = f.p.y() + fs.d * f.t.x();
  out.yaw = core::wrap_angle(f.theta + std::atan(tan_dt));
  out.curvature =
      (((fs.d_pprime + kr_d_prime * tan_dt) * cos_dt * cos_dt) / one_minus_kd + f.kappa) * cos_dt / one_minus_kd;
  // Negative s' is driving backwards along the path with the heading kept along it.
  const double speed = std::abs(fs.s_dot) * one_minus_kd / cos_dt;
  out.v = fs.s_dot < 0.0 ? -speed : speed;
  const double dtheta_prime = one_minus_kd / cos_dt * out.curvature - f.kappa;
  out.a = fs.s_ddot * one_minus_kd / cos_dt + fs.s_dot * fs.s_dot / cos_dt * (fs.d_prime * dtheta_prime - kr_d_prime);
  if (heading != nullptr) {
    const double sin_dt = tan_dt * cos_dt;
    *heading = core::Vec2(f.t.x() * cos_dt - f.t.y() * sin_dt, f.t.y() * cos_dt + f.t.x() * sin_dt);
  }
  return std::isfinite(out.x) && std::isfinite(out.y);
}

CandidateGenerator::CandidateGenerator(const SamplingPlannerConfig& config)
    : config_(config), steps_(config.horizon_steps()) {
  config_.validate();
  const double lo = config_.sampling.lateral_min_m, hi = config_.sampling.lateral_max_m;
  // n offsets evenly spaced in [lo, hi] (one: the middle).
  const auto evenly = [&](int n, int i) {
    return n == 1 ? 0.5 * (lo + hi) : lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(n - 1);
  };
  const int n = config_.sampling.lateral_offsets;
  for (int i = 0; i < n; ++i) lateral_.push_back(evenly(n, i));
  if (config_.sampling.goal_lateral_target) lateral_.push_back(0.0);  // set per cycle
  heading_row_ = lateral_.size();
  if (config_.sampling.goal_heading_target) lateral_.push_back(0.0);  // set per cycle and profile
  lateral_time_.assign(lateral_.size(), std::numeric_limits<double>::quiet_NaN());
  const int m = config_.sampling.short_lateral_offsets;
  for (int i = 0; i < m; ++i) {
    lateral_.push_back(evenly(m, i));
    lateral_time_.push_back(config_.sampling.short_lateral_time_s);
  }
  velocities_.reserve(static_cast<std::size_t>(config_.sampling.velocity_samples + 1));
  profiles_.reserve(static_cast<std::size_t>(config_.longitudinal_count()));
  lon_.resize(static_cast<std::size_t>(steps_ + 1));
  frames_.resize(static_cast<std::size_t>(steps_ + 1));
}

// A position target timed to a window's opening is aimed at most this many horizons ahead (the
// quintic beyond that is a poor guess of the motion over the horizon).
constexpr double kMaxTargetTimeFactor = 2.0;

void CandidateGenerator::plan_profiles(const FrenetStart& start, const GoalTarget& goal, double v_limit,
                                       double a_range) {
  const SamplingConfig& sc = config_.sampling;
  profiles_.clear();
  end_velocities(start.s_dot, goal.velocity, v_limit, a_range, sc.horizon_s, sc.velocity_samples, sc.include_current_speed,
                 velocities_);
  for (const double v : velocities_) profiles_.push_back({Longitudinal::velocity_keeping, v, sc.horizon_s, 0.0});
  if (sc.short_velocity_samples > 0) {
    end_velocities(start.s_dot, goal.velocity, v_limit, a_range, sc.short_end_time_s, sc.short_velocity_samples, false,
                   velocities_);
    for (const double v : velocities_) profiles_.push_back({Longitudinal::short_velocity_keeping, v, sc.short_end_time_s, 0.0});
  }
  if (sc.position_targets > 0) {
    // Points inside the goal area ahead (entry .. exit), reached with the goal's speed: the middle
    // of its velocity interval, or standstill while the window will not have opened on arrival.
    const int n = sc.position_targets;
    const double v0 = std::max(start.s_dot, 0.0);
    const double lo = std::max(goal.s_entry_m, start.s + 0.1);
    const bool usable = goal.has_goal && goal.has_position && goal.s_exit_m > lo;
    for (int j = 0; j < n; ++j) {
      Profile p{Longitudinal::position_target, std::min(v0, v_limit), sc.horizon_s, 0.0};
      if (usable) {
        p.s_target = lo + (goal.s_exit_m - lo) * (j + 0.5) / n;
        const double distance = p.s_target - start.s;
        double v_end = 0.0;
        if (goal.velocity) {
          v_end = std::clamp(0.5 * (std::max(goal.velocity->lo, 0.0) + goal.velocity->hi), 0.0, v_limit);
        }
        // Arrival time at a mean speed between the current and the end speed (at least 1 s).
        const auto arrival_time = [&](double v1) { return std::max(1.0, 2.0 * distance / std::max(v0 + v1, 0.5)); };
        if (!goal.velocity && start_t_ + arrival_time(v_end) >= goal.t_lo_s) {
          v_end = std::min(v0, v_limit);  // window open on arrival: pass through
        }
        p.v_end = v_end;
        p.T = arrival_time(v_end);
        if (goal.velocity && v_end > 0.0 && start_t_ + p.T < goal.t_lo_s) {
          // The interval forbids waiting inside: reach the point with its speed as the window opens.
          p.T = std::min(goal.t_lo_s - start_t_, kMaxTargetTimeFactor * sc.horizon_s);
        }
      } else {
        p.kind = Longitudinal::velocity_keeping;  // no area ahead: a velocity-keeping stand-in
      }
      profiles_.push_back(p);
    }
  }
}

void CandidateGenerator::primary_profile(const FrenetStart& start, const Profile& p) {
  const double dt = config_.sampling.dt_s;
  const Polynomial5 lon = p.kind == Longitudinal::position_target
                              ? quintic(start.s, start.s_dot, start.s_ddot, p.s_target, p.v_end, 0.0, p.T)
                              : quartic(start.s, start.s_dot, start.s_ddot, p.v_end, 0.0, p.T);
  const double s_T = lon.value(p.T);
  for (int k = 0; k <= steps_; ++k) {
    const double t = k * dt;
    lon_[static_cast<std::size_t>(k)] =
        t <= p.T ? LonState{lon.value(t), lon.d1(t), lon.d2(t)} : LonState{s_T + p.v_end * (t - p.T), p.v_end, 0.0};
  }
}

// The emergency profiles use this fraction of the vehicle's acceleration limits: at the full limit
// along the path, any lateral offset on a curve or heading against the path puts the Cartesian
// acceleration over it, and feasibility rejected the braking set exactly when it was needed
// (DEU_Gar-1_2_T-1: every braking candidate "acceleration", the ego drove into the car ahead).
constexpr double kEmergencyLimitFraction = 0.9;

void CandidateGenerator::emergency_profile(const FrenetStart& start, const core::VehicleParameters& vehicle,
                                           CandidateKind kind, double v_limit_mps) {
  const double dt = config_.sampling.dt_s;
  const double v0 = std::max(start.s_dot, 0.0);
  lon_[0] = LonState{start.s, v0, start.s_ddot};
  if (kind == CandidateKind::emergency_brake) {
    const double a = config_.emergency.deceleration_mps2 > 0.0 ? config_.emergency.deceleration_mps2
                                                               : kEmergencyLimitFraction * vehicle.a_max_mps2;
    const double t_stop = v0 / a;
    for (int k = 1; k <= steps_; ++k) {
      const double t = std::min(k * dt, t_stop);
      lon_[static_cast<std::size_t>(k)] = LonState{start.s + v0 * t - 0.5 * a * t * t, v0 - a * t, k * dt < t_stop ? -a : 0.0};
    }
  } else {
    // Piecewise-constant acceleration at the switching-speed limit of each step's start speed.
    double s = start.s, v = v0;
    for (int k = 1; k <= steps_; ++k) {
      const double a =
          v < v_limit_mps ? std::min(kEmergencyLimitFraction * vehicle.max_acceleration(v), (v_limit_mps - v) / dt) : 0.0;
      s += v * dt + 0.5 * a * dt * dt;
      v += a * dt;
      const double a_next = v < v_limit_mps ? kEmergencyLimitFraction * vehicle.max_acceleration(v) : 0.0;
      lon_[static_cast<std::size_t>(k)] = LonState{s, v, a_next};
    }
  }
}

void CandidateGenerator::fill_frames(const core::ReferencePath& reference) {
  for (int k = 1; k <= steps_; ++k) {
    frames_[static_cast<std::size_t>(k)] = path_frame(reference, lon_[static_cast<std::size_t>(k)].s);
  }
}

CandidateGenerator::LateralEnd CandidateGenerator::goal_heading_end(const GoalTarget& goal) const {
  LateralEnd end;
  end.d_m = goal.has_position ? goal.d_m : 0.0;
  if (!goal.has_goal || !goal.has_position || !goal.orientation || !std::isfinite(goal.s_entry_m) ||
      !std::isfinite(goal.s_exit_m)) {
    return end;
  }
  // The middle of the goal's arc-length range, where this profile passes it within the horizon.
  const double s_goal = 0.5 * (goal.s_entry_m + goal.s_exit_m);
  int k = 1;
  while (k <= steps_ && lon_[static_cast<std::size_t>(k)].s < s_goal) ++k;
  if (k > steps_ || k < 2) return end;  // not reached within the horizon, or too soon to turn
  const double theta = frames_[static_cast<std::size_t>(k)].theta;
  const core::Interval& iv = *goal.orientation;
  const double nearest = core::nearest_orientation(iv, theta);
  if (nearest == theta) return end;  // the path's heading already meets the interval
  // A little inside the interval (a quarter of its width, at most 0.05 rad), at most 0.6 rad off
  // the path (the Frenet frame's heading offset stays well inside (-pi/2, pi/2)).
  const double offset = core::wrap_angle(nearest - theta);
  const double inside = std::min(0.05, 0.25 * (iv.hi - iv.lo));
  end.heading_offset_rad = std::clamp(offset + std::copysign(inside, offset), -0.6, 0.6);
  end.s_end_m = s_goal;
  return end;
}

void CandidateGenerator::lateral(const FrenetStart& start, const core::State& ego, const LateralEnd& end,
                                 bool lateral_over_s, core::Candidate& out, CandidateInfo& info,
                                 core::Vec2* headings) const {
  const double dt = config_.sampling.dt_s;
  const double d_target_m = end.d_m;
  Polynomial5 lat;
  double lateral_length = lateral_over_s ? lon_.back().s - start.s : 0.0;
  double lateral_time = config_.sampling.horizon_s;
  double end_slope = 0.0;  // d' (over s) or d_dot (over t) at the end
  if (std::isfinite(end.time_s)) {
    // A short row: over t it ends at time_s; over s, at the distance travelled by then.
    const int k = std::clamp(static_cast<int>(std::lround(end.time_s / dt)), 1, steps_);
    if (lateral_over_s) {
      lateral_length = lon_[static_cast<std::size_t>(k)].s - start.s;
    } else {
      lateral_time = end.time_s;
    }
  } else if (std::isfinite(end.s_end_m)) {
    // Ends at s_end with the heading offset: tan(offset) = d' / (1 - kappa d) there.
    int k = 1;
    while (k <= steps_ && lon_[static_cast<std::size_t>(k)].s < end.s_end_m) ++k;
    k = std::min(k, steps_);
    const LonState& a = lon_[static_cast<std::size_t>(k - 1)];
    const LonState& b = lon_[static_cast<std::size_t>(k)];
    const double w = b.s > a.s ? std::clamp((end.s_end_m - a.s) / (b.s - a.s), 0.0, 1.0) : 1.0;
    const double d_prime = std::tan(end.heading_offset_rad) *
                           (1.0 - frames_[static_cast<std::size_t>(k)].kappa * d_target_m);
    if (lateral_over_s) {
      lateral_length = end.s_end_m - start.s;
      end_slope = d_prime;
    } else {
      lateral_time = (k - 1 + w) * dt;
      end_slope = d_prime * std::max(a.s_dot + w * (b.s_dot - a.s_dot), 0.0);
    }
  }
  if (!lateral_over_s) {
    lat = quintic(start.d, start.d_dot, start.d_ddot, d_target_m, end_slope, 0.0, lateral_time);
  } else if (lateral_length >= kMinLateralLength) {
    lat = quintic(start.d, start.d_prime, start.d_pprime, d_target_m, end_slope, 0.0, lateral_length);
  }
  info.lateral_target_m = d_target_m;
  info.heading_offset_rad = end.heading_offset_rad;
  info.low_speed = lateral_over_s;
  info.rejection = Rejection::none;
  info.off_road_step = -1;
  info.collision_obstacle_id = -1;

  auto& states = out.trajectory.states;
  states.resize(static_cast<std::size_t>(steps_ + 1));  // no-op after the first cycle
  out.trajectory.dt_s = dt;
  states[0] = ego;
  if (headings != nullptr) headings[0] = core::Vec2(std::cos(ego.yaw), std::sin(ego.yaw));
  double sum_abs_d = 0.0;
  for (int k = 1; k <= steps_; ++k) {
    const LonState& l = lon_[static_cast<std::size_t>(k)];
    core::FrenetState f;
    f.s = l.s;
    f.s_dot = l.s_dot;
    f.s_ddot = l.s_ddot;
    if (lateral_over_s) {
      const double sigma = l.s - start.s;
      if (lateral_length < kMinLateralLength) {
        f.d = start.d + start.d_prime * sigma;
        f.d_prime = start.d_prime;
        f.d_pprime = 0.0;
      } else {
        // Beyond the planned distance the offset goes on with the end slope (0: held).
        const double x = std::clamp(sigma, 0.0, lateral_length);
        f.d = lat.value(x) + end_slope * std::max(sigma - lateral_length, 0.0);
        f.d_prime = lat.d1(x);
        f.d_pprime = lat.d2(x);
      }
    } else {
      const double t = k * dt;
      const double x = std::min(t, lateral_time);
      const double d_dot = lat.d1(x);
      const double d_ddot = t <= lateral_time ? lat.d2(x) : 0.0;
      const double sd = std::max(l.s_dot, kMinSpeed);
      f.d = lat.value(x) + end_slope * std::max(t - lateral_time, 0.0);
      f.d_prime = d_dot / sd;
      f.d_pprime = (d_ddot - f.d_prime * l.s_ddot) / (sd * sd);
    }
    sum_abs_d += std::abs(f.d - offset_reference(f.s));
    auto& st = states[static_cast<std::size_t>(k)];
    const bool converted = frenet_to_cartesian(frames_[static_cast<std::size_t>(k)], f, ego.t_s + k * dt, st,
                                               headings != nullptr ? headings + k : nullptr);
    if (converted && limits_ != nullptr) {
      info.rejection = check_step(&states[static_cast<std::size_t>(k - 1)], st, dt, *limits_);
    }
    if (!converted || info.rejection != Rejection::none) {
      if (!converted) info.rejection = Rejection::frenet_domain;
      for (int j = k; j <= steps_; ++j) {
        core::State& h = states[static_cast<std::size_t>(j)];
        h = states[static_cast<std::size_t>(k - 1)];
        h.t_s = ego.t_s + j * dt;
        if (j > k) h.v = h.a = 0.0;  // held in place: not a motion anyone executes
        if (headings != nullptr) headings[j] = headings[k - 1];
      }
      sum_abs_d += std::abs(f.d - offset_reference(f.s)) * (steps_ - k);
      break;
    }
  }
  info.mean_abs_offset_m = sum_abs_d / steps_;
}

void CandidateGenerator::generate(const core::ReferencePath& reference, const FrenetStart& start,
                                  const core::State& ego, const core::VehicleParameters& vehicle,
                                  const GoalTarget& goal, std::vector<core::Candidate>& candidates,
                                  std::vector<CandidateInfo>& info, const FeasibilityLimits* limits,
                                  std::vector<core::Vec2>* headings) {
  limits_ = limits;
  start_t_ = ego.t_s;
  goal_d_ = 0.0;
  goal_lead_s_ = std::numeric_limits<double>::infinity();
  if (goal.has_goal && goal.has_position && goal.d_m != 0.0) {
    // C_g measures |d - d_goal| from a lead distance before a goal that lies beside the path.
    goal_d_ = goal.d_m;
    goal_lead_s_ = goal.s_entry_m - std::max(config_.cost.goal_lateral_lead_m,
                                             config_.cost.goal_lateral_lead_s * std::max(start.s_dot, 0.0));
  }
  if (config_.sampling.goal_lateral_target) {
    lateral_[static_cast<std::size_t>(config_.sampling.lateral_offsets)] =
        std::clamp(goal.has_position ? goal.d_m : 0.0, config_.sampling.lateral_min_m - 3.5,
                   config_.sampling.lateral_max_m + 3.5);
  }
  const std::size_t total = static_cast<std::size_t>(config_.primary_count() + config_.emergency_count());
  candidates.resize(total);
  info.resize(total);
  const std::size_t stride = static_cast<std::size_t>(steps_ + 1);
  if (headings != nullptr) headings->resize(total * stride);
  const auto heading_row = [&](std::size_t c) { return headings != nullptr ? headings->data() + c * stride : nullptr; };
  const double v_limit = limits != nullptr ? limits->v_max_mps : FeasibilityLimits::from(vehicle, config_.feasibility).v_max_mps;
  const double a_range =
      config_.sampling.velocity_range_accel_mps2 > 0.0 ? config_.sampling.velocity_range_accel_mps2 : vehicle.a_max_mps2;
  plan_profiles(start, goal, v_limit, a_range);
  const bool low_speed = start.s_dot < config_.sampling.low_speed_threshold_mps;
  const bool goal_heading = config_.sampling.goal_heading_target;
  const std::size_t nv = profiles_.size();
  for (std::size_t j = 0; j < nv; ++j) {
    primary_profile(start, profiles_[j]);
    fill_frames(reference);
    for (std::size_t i = 0; i < lateral_.size(); ++i) {
      const std::size_t c = i * nv + j;
      info[c].kind = CandidateKind::primary;
      info[c].longitudinal = profiles_[j].kind;
      info[c].end_speed_mps = profiles_[j].v_end;
      info[c].end_time_s = profiles_[j].T;
      info[c].end_s_m = lon_.back().s;
      candidates[c].emergency = false;
      LateralEnd end;
      end.d_m = lateral_[i];
      end.time_s = lateral_time_[i];
      if (goal_heading && i == heading_row_) {
        end = goal_heading_end(goal);
        lateral_[i] = end.d_m;
      }
      lateral(start, ego, end, low_speed, candidates[c], info[c], heading_row(c));
    }
  }
  std::size_t c = lateral_.size() * nv;
  if (config_.emergency.enabled) {
    const int n = config_.emergency.lateral_targets;
    for (const CandidateKind kind : {CandidateKind::emergency_brake, CandidateKind::emergency_accelerate}) {
      emergency_profile(start, vehicle, kind, v_limit);
      fill_frames(reference);
      for (int j = 0; j < n; ++j, ++c) {
        // The current offset and steps around it; with an even count the extra one is to the right.
        const double d = start.d + static_cast<double>(j - n / 2) * config_.emergency.lateral_step_m;
        info[c].kind = kind;
        info[c].longitudinal = Longitudinal::velocity_keeping;
        info[c].end_speed_mps = lon_.back().s_dot;
        info[c].end_time_s = config_.sampling.horizon_s;
        info[c].end_s_m = lon_.back().s;
        candidates[c].emergency = true;
        lateral(start, ego, LateralEnd{d}, true, candidates[c], info[c], heading_row(c));  // d(s): bounded curvature
      }
    }
  }
  limits_ = nullptr;
}

}  // namespace uap::planning
